//! The frame plan: which targets and passes one camera's frame needs, derived from the scene.
//!
//! A plan is plain data. The renderer builds it only when its [`PlanKey`] changes and allocates
//! exactly the targets it lists; tests assert it and it prints as a table.

use std::collections::BTreeSet;
use std::fmt;

use glam::UVec2;
use glint_scene::{CameraView, PostStack, RenderScene};

use crate::lit::{LightSlots, LitVariant};
use crate::post::{self, Composer, PostPass, Program, Structure};
pub use crate::targets::{
    DEPTH_FORMAT, HDR_FORMAT, OUTPUT_FORMAT, TargetDesc, TargetRole, VELOCITY_FORMAT,
};

/// What a pass does.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PassKind {
    /// Draws the shadow casters into each cascade of the shadow map (`writes`).
    Shadow {
        /// Where the cascades and cube faces sit in the map.
        layout: crate::shadow::ShadowLayout,
        /// The shadow map, as an index into [`FramePlan::targets`].
        writes: usize,
    },
    /// Draws the depth of the opaque and masked geometry alone, with the lit pass's vertex
    /// stages (`writes`: the prepass depth), for ambient occlusion.
    DepthPrepass {
        /// The shader variants it draws with: the lit pass's that write depth, without velocity
        /// (which moves no vertex), sorted.
        variants: Vec<LitVariant>,
        /// The light slots of the lit pass, whose bind group it shares.
        lights: LightSlots,
        /// The prepass depth, as an index into [`FramePlan::targets`].
        writes: usize,
    },
    /// Ambient occlusion: the horizon search over the prepass depth, or its denoise.
    Occlusion {
        /// Which of the two passes.
        stage: crate::ambient_occlusion::OcclusionStage,
        /// What its shader is compiled for.
        shader: crate::ambient_occlusion::OcclusionShader,
        /// The prepass depth (and, denoising, the search's result).
        reads: Vec<usize>,
        /// The search's result, or the occlusion target the lit pass reads.
        writes: usize,
    },
    /// Draws the lit geometry with the listed shader variants into `writes` (scene colour,
    /// depth and, for motion blur, velocity; or the output and depth where it closes the frame).
    Lit {
        /// The shader variants of the camera's draws, sorted.
        variants: Vec<LitVariant>,
        /// The light counts its shaders are compiled for.
        lights: LightSlots,
        /// The targets it writes, as indices into [`FramePlan::targets`].
        writes: Vec<usize>,
        /// The shadow map, where a light casts shadows.
        reads: Vec<usize>,
        /// The stack's per-pixel program, where the lit pass runs it and writes the output
        /// ([`post::closes_in_lit`]).
        closing: Option<post::LitClosing>,
    },
    /// With MSAA: resolves the lit pass's multisampled colour into the scene colour (each
    /// sample weighted by 1 / (1 + its brightest channel)) and, where an effect reads them, its
    /// depth and velocity into the single-sample targets the effects read (the sample nearest
    /// the camera). `reads`: the multisampled colour, depth and velocity; `writes`: the scene
    /// colour, depth and velocity.
    Resolve {
        /// Indices of the multisampled targets it reads.
        reads: Vec<usize>,
        /// Indices of the single-sample targets it writes.
        writes: Vec<usize>,
    },
    /// A post-process pass: a fused run of per-pixel effects, or one step of a neighbourhood
    /// effect. The last one writes the output.
    Post(PostPass),
}

/// One pass of the frame, in order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PassDesc {
    /// The pass's name, as the plan's table and the GPU timings show it.
    pub name: &'static str,
    /// What it does, with the targets it reads and writes.
    pub kind: PassKind,
}

impl PassDesc {
    /// The targets it reads, as indices into [`FramePlan::targets`].
    pub fn reads(&self) -> &[usize] {
        match &self.kind {
            PassKind::Shadow { .. } | PassKind::DepthPrepass { .. } => &[],
            PassKind::Occlusion { reads, .. } => reads,
            PassKind::Lit { reads, .. } => reads,
            PassKind::Resolve { reads, .. } => reads,
            PassKind::Post(p) => &p.inputs,
        }
    }

    /// The targets it writes.
    pub fn writes(&self) -> &[usize] {
        match &self.kind {
            PassKind::Shadow { writes, .. }
            | PassKind::DepthPrepass { writes, .. }
            | PassKind::Occlusion { writes, .. } => std::slice::from_ref(writes),
            PassKind::Lit { writes, .. } => writes,
            PassKind::Resolve { writes, .. } => writes,
            PassKind::Post(p) => std::slice::from_ref(&p.output),
        }
    }
}

/// Everything the plan depends on. The renderer rebuilds the plan only when this changes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PlanKey {
    /// The frame's output size in pixels.
    pub size: UVec2,
    /// The lit shader variants the camera's draws need.
    pub lit_variants: BTreeSet<LitVariant>,
    /// The light slots the lit shaders are compiled for.
    pub lights: LightSlots,
    /// The enabled effects' positions and structure (parameters are uniforms, not structure).
    pub post: Vec<(usize, Structure)>,
    /// Fuse consecutive per-pixel effects (on unless switched off for measurement).
    pub fuse: bool,
    /// The stack's per-pixel program, where the lit pass closes the frame with it
    /// ([`post::closes_in_lit`]); none where the scene colour must stay readable.
    pub lit_closing: Option<post::FusedProgram>,
    /// The lit pass draws the scene (false: the scene colour and depth are given, by
    /// `Renderer::render_image`, and the plan has no pass that draws).
    pub draws_scene: bool,
    /// The shadow map's layout, where a light casts shadows (the filter is in `lights`).
    pub shadow_layout: Option<crate::shadow::ShadowLayout>,
    /// Samples per pixel of the lit pass (1: no MSAA), as the adapter supports them.
    pub msaa: u32,
    /// The camera's ambient occlusion, where it has one that occludes anything.
    pub ambient_occlusion: Option<crate::ambient_occlusion::OcclusionShader>,
}

impl PlanKey {
    /// The key of a frame of `size` that runs `stack` on a given scene colour and depth (see
    /// [`PlanKey::of`] for a frame that draws the scene with `lit_variants` and `lights`).
    pub fn new(
        size: UVec2,
        lit_variants: BTreeSet<LitVariant>,
        lights: LightSlots,
        stack: &PostStack,
        fuse: bool,
    ) -> Self {
        Self {
            size,
            lit_variants,
            lights,
            post: post::structure(stack),
            fuse,
            lit_closing: None,
            draws_scene: false,
            shadow_layout: None,
            msaa: 1,
            ambient_occlusion: None,
        }
    }

    /// The key of `camera`'s frame of `scene`, whose draws are grouped in `batches` (each batch
    /// is of one lit variant). `scene_color_readable` keeps the HDR scene colour in a target
    /// (the lit pass then never closes the frame); `msaa` is the camera's sample count as the
    /// adapter supports it (a multisampled frame keeps its scene colour too: it resolves there);
    /// `lights` the frame's light table and `clusters` the grid its point and spot lights are
    /// culled on (`None`: every fragment loops over every light).
    pub fn of(
        camera: &CameraView,
        scene: &RenderScene,
        batches: &[crate::lit::DrawBatch],
        fuse: bool,
        scene_color_readable: bool,
        msaa: u32,
        (lights, clusters): (&crate::FrameLights, Option<crate::lit::ClusterGrid>),
    ) -> Self {
        let velocity = camera.camera.post.needs_velocity();
        let variants: BTreeSet<LitVariant> = batches
            .iter()
            .map(|b| LitVariant::of_batch(b, velocity))
            .collect();
        // Blending mixes HDR colour: the frame cannot be closed (tonemapped) fragment by fragment.
        let blends = variants.iter().any(LitVariant::blends);
        let table = lights;
        // Clusters where they pay for this view (not where a few lamps each reach most of it).
        let clusters =
            clusters.filter(|g| g.always || crate::lit::clusters::clusters_pay(scene, camera));
        let ambient_occlusion = camera
            .camera
            .active_ambient_occlusion()
            .map(|ao| crate::ambient_occlusion::OcclusionShader::of(&ao));
        let lights = LightSlots {
            ambient_occlusion: ambient_occlusion.is_some(),
            ..LightSlots::of(scene, table, clusters)
        };
        let stack = &camera.camera.post;
        let may_close = fuse && !scene_color_readable && !blends && msaa == 1;
        Self {
            lit_closing: may_close.then(|| post::closes_in_lit(stack)).flatten(),
            draws_scene: true,
            shadow_layout: table.shadow_layout,
            msaa,
            ambient_occlusion,
            ..Self::new(camera.camera.size, variants, lights, stack, fuse)
        }
    }
}

/// The passes and targets of one camera's frame.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FramePlan {
    /// What it was built from.
    pub key: PlanKey,
    /// The textures it allocates; passes name them by index.
    pub targets: Vec<TargetDesc>,
    /// Its passes, in the order they run.
    pub passes: Vec<PassDesc>,
}

impl FramePlan {
    /// The plan for `key`; `stack` is the stack the key was taken from.
    pub fn build(key: PlanKey, stack: &PostStack) -> Self {
        if let Some(program) = key.lit_closing.clone() {
            return Self::closed_in_lit(key, post::LitClosing::new(program, stack));
        }
        let size = key.size;
        let velocity = stack.needs_velocity();
        let mut targets = vec![TargetDesc::new(
            TargetRole::SceneColor,
            "scene colour",
            HDR_FORMAT,
            size,
            true,
        )];
        let writes = if key.msaa > 1 {
            // The lit pass draws into multisampled targets; the resolve pass after it writes
            // the scene colour, and depth and velocity for the effects that read them.
            let multisampled = |role, name, format| TargetDesc {
                samples: key.msaa,
                ..TargetDesc::new(role, name, format, size, false)
            };
            targets.push(multisampled(
                TargetRole::MultisampledColor,
                "ms colour",
                HDR_FORMAT,
            ));
            targets.push(multisampled(
                TargetRole::MultisampledDepth,
                "ms depth",
                DEPTH_FORMAT,
            ));
            if velocity {
                targets.push(multisampled(
                    TargetRole::MultisampledVelocity,
                    "ms velocity",
                    VELOCITY_FORMAT,
                ));
            }
            (1..targets.len()).collect()
        } else {
            targets.push(TargetDesc::new(
                TargetRole::SceneDepth,
                "scene depth",
                DEPTH_FORMAT,
                size,
                false,
            ));
            if velocity {
                targets.push(TargetDesc::new(
                    TargetRole::Velocity,
                    "velocity",
                    VELOCITY_FORMAT,
                    size,
                    true,
                ));
            }
            (0..targets.len()).collect()
        };
        // A frame given its scene colour (`render_image`) runs the stack alone.
        let (occlusion, occlusion_target) = match key.draws_scene {
            true => occlusion_passes(&key, &mut targets),
            false => (Vec::new(), None),
        };
        let shadow = key
            .draws_scene
            .then(|| shadow_pass(&key, &mut targets))
            .flatten();
        let lit = key
            .draws_scene
            .then(|| lit_pass(&key, writes, shadow.as_ref(), occlusion_target, None));
        let post_passes = post::compose(stack, key.fuse, Composer::new(&mut targets, size));
        let resolve = (key.draws_scene && key.msaa > 1).then(|| resolve_pass(&targets));
        let passes = occlusion
            .into_iter()
            .chain(shadow.map(|(p, _)| p))
            .chain(lit)
            .chain(resolve)
            .chain(post_passes.into_iter().map(|(name, pass)| PassDesc {
                name,
                kind: PassKind::Post(pass),
            }))
            .collect();
        Self {
            key,
            targets,
            passes,
        }
    }

    /// One pass: the lit pass draws into the output and depth, running `closing` on each
    /// fragment (and on the background, which it draws after the geometry).
    fn closed_in_lit(key: PlanKey, closing: post::LitClosing) -> Self {
        let target =
            |role, name, format, sampled| TargetDesc::new(role, name, format, key.size, sampled);
        let mut targets = vec![
            target(TargetRole::Output, "output", OUTPUT_FORMAT, true),
            target(TargetRole::SceneDepth, "scene depth", DEPTH_FORMAT, false),
        ];
        let (occlusion, occlusion_target) = occlusion_passes(&key, &mut targets);
        let shadow = shadow_pass(&key, &mut targets);
        let lit = lit_pass(
            &key,
            vec![0, 1],
            shadow.as_ref(),
            occlusion_target,
            Some(closing),
        );
        let passes = occlusion
            .into_iter()
            .chain(shadow.map(|(p, _)| p))
            .chain([lit])
            .collect();
        Self {
            key,
            targets,
            passes,
        }
    }

    /// The stack's program the lit pass closes the frame with, if it does.
    pub fn lit_closing(&self) -> Option<&post::FusedProgram> {
        self.passes.iter().find_map(|p| match &p.kind {
            PassKind::Lit { closing, .. } => closing.as_ref().map(|c| &c.program),
            _ => None,
        })
    }

    /// The HDR target the final pass reads: the result of the stack before the output clamp.
    /// Where a composite leads the final fused pass ([`crate::post::FusedHead`]) it is the
    /// composite's first input, not the result: plan with post fusion off to read the result.
    /// Where the lit pass closes the frame there is none (reading the scene colour then fails
    /// with a clear error): keep the scene colour readable to have one.
    pub fn final_hdr_target(&self) -> TargetRole {
        if self.lit_closing().is_some() {
            return TargetRole::SceneColor;
        }
        let last = self.passes.last().expect("a plan has passes");
        self.targets[last.reads().first().copied().unwrap_or(0)].role
    }

    /// The 3D LUTs its post passes sample.
    pub fn luts(&self) -> impl Iterator<Item = &std::sync::Arc<glint_scene::lut::Lut3d>> {
        self.passes.iter().flat_map(|p| match &p.kind {
            PassKind::Post(p) => p.luts.as_slice(),
            _ => &[],
        })
    }

    /// The frame's size in pixels.
    pub fn size(&self) -> UVec2 {
        self.key.size
    }

    /// The target of `role`, where the plan has one.
    pub fn target(&self, role: TargetRole) -> Option<&TargetDesc> {
        self.targets.iter().find(|t| t.role == role)
    }

    /// The memory of all its targets in bytes (a multisampled target counts every sample).
    pub fn total_bytes(&self) -> u64 {
        self.targets.iter().map(TargetDesc::bytes).sum()
    }
}

/// The lit pass of `key`, writing `writes`, reading the shadow map and the ambient occlusion
/// where there are.
fn lit_pass(
    key: &PlanKey,
    writes: Vec<usize>,
    shadow: Option<&(PassDesc, usize)>,
    occlusion: Option<usize>,
    closing: Option<post::LitClosing>,
) -> PassDesc {
    PassDesc {
        name: "lit",
        kind: PassKind::Lit {
            variants: key.lit_variants.iter().copied().collect(),
            lights: key.lights,
            writes,
            reads: shadow.iter().map(|(_, t)| *t).chain(occlusion).collect(),
            closing,
        },
    }
}

/// With ambient occlusion: the depth prepass, the search and the denoise, and the target the
/// lit pass reads (their three targets added to `targets`).
fn occlusion_passes(
    key: &PlanKey,
    targets: &mut Vec<TargetDesc>,
) -> (Vec<PassDesc>, Option<usize>) {
    use crate::ambient_occlusion::{OCCLUSION_FORMAT, OCCLUSION_RAW_FORMAT, OcclusionStage};
    let Some(shader) = key.ambient_occlusion else {
        return (Vec::new(), None);
    };
    let mut add = |role, name, format, size| {
        targets.push(TargetDesc::new(role, name, format, size, true));
        targets.len() - 1
    };
    let depth = add(
        TargetRole::PrepassDepth,
        "prepass depth",
        DEPTH_FORMAT,
        key.size,
    );
    let size = shader.target_size(key.size);
    let raw = add(
        TargetRole::OcclusionRaw,
        "ao search",
        OCCLUSION_RAW_FORMAT,
        size,
    );
    let result = add(TargetRole::Occlusion, "ao", OCCLUSION_FORMAT, size);
    let passes = vec![
        PassDesc {
            name: "ao prepass",
            kind: PassKind::DepthPrepass {
                variants: key
                    .lit_variants
                    .iter()
                    .filter(|v| !v.blends())
                    .map(|v| LitVariant {
                        velocity: false,
                        ..*v
                    })
                    .collect::<BTreeSet<_>>()
                    .into_iter()
                    .collect(),
                lights: key.lights,
                writes: depth,
            },
        },
        PassDesc {
            name: "ao search",
            kind: PassKind::Occlusion {
                stage: OcclusionStage::Search,
                shader,
                reads: vec![depth],
                writes: raw,
            },
        },
        PassDesc {
            name: "ao denoise",
            kind: PassKind::Occlusion {
                stage: OcclusionStage::Denoise,
                shader,
                reads: vec![depth, raw],
                writes: result,
            },
        },
    ];
    (passes, Some(result))
}

/// With MSAA, the pass that resolves the colour, and depth and velocity for the effects that
/// read them (they made the single-sample targets while the stack was composed).
fn resolve_pass(targets: &[TargetDesc]) -> PassDesc {
    let find = |role| targets.iter().position(|t| t.role == role);
    let writes = [
        TargetRole::SceneColor,
        TargetRole::SceneDepth,
        TargetRole::Velocity,
    ]
    .into_iter()
    .filter_map(find)
    .collect();
    let reads = [
        TargetRole::MultisampledColor,
        TargetRole::MultisampledDepth,
        TargetRole::MultisampledVelocity,
    ]
    .into_iter()
    .filter_map(find)
    .collect();
    PassDesc {
        name: "msaa resolve",
        kind: PassKind::Resolve { reads, writes },
    }
}

/// The shadow pass and its map (added to `targets`), where a light casts shadows.
fn shadow_pass(key: &PlanKey, targets: &mut Vec<TargetDesc>) -> Option<(PassDesc, usize)> {
    key.lights.shadow?;
    let layout = key.shadow_layout?;
    targets.push(TargetDesc::new(
        TargetRole::ShadowMap,
        "shadow map",
        crate::shadow::SHADOW_FORMAT,
        layout.size(),
        true,
    ));
    let writes = targets.len() - 1;
    let pass = PassDesc {
        name: "shadow",
        kind: PassKind::Shadow { layout, writes },
    };
    Some((pass, writes))
}

fn kib(bytes: u64) -> String {
    format!("{:.1} KiB", bytes as f64 / 1024.0)
}

impl fmt::Display for FramePlan {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let size = self.size();
        writeln!(
            f,
            "FramePlan {}×{}: {} passes, {} targets, {}",
            size.x,
            size.y,
            self.passes.len(),
            self.targets.len(),
            kib(self.total_bytes())
        )?;
        writeln!(
            f,
            "  {:<3} {:<14} {:<16} {:>11} {:>12}",
            "#", "target", "format", "size", "bytes"
        )?;
        for (i, t) in self.targets.iter().enumerate() {
            writeln!(
                f,
                "  {:<3} {:<14} {:<16} {:>11} {:>12}",
                i,
                if t.role == TargetRole::SceneDepth && t.sampled {
                    "scene depth*"
                } else {
                    t.name
                },
                if t.samples > 1 {
                    format!("{:?} ×{}", t.format, t.samples)
                } else {
                    format!("{:?}", t.format)
                },
                format!("{}×{}", t.size.x, t.size.y),
                kib(t.bytes())
            )?;
        }
        writeln!(
            f,
            "  {:<3} {:<14} {:<28} {:<28} detail",
            "#", "pass", "reads", "writes"
        )?;
        let names = |ids: &[usize]| {
            let v: Vec<_> = ids.iter().map(|&i| self.targets[i].name).collect();
            if v.is_empty() {
                "-".to_string()
            } else {
                v.join(", ")
            }
        };
        for (i, p) in self.passes.iter().enumerate() {
            let detail = match &p.kind {
                PassKind::Shadow { layout, .. } => {
                    let mut d = format!(
                        "casters' depth: {} cascades of {}², {} cube faces of {}²",
                        layout.cascades,
                        layout.resolution,
                        6 * layout.points,
                        layout.point_resolution
                    );
                    if layout.spots > 0 {
                        d += &format!(
                            ", {} spot maps of {}²",
                            layout.spots, layout.spot_resolution
                        );
                    }
                    d
                }
                PassKind::Lit {
                    variants,
                    lights,
                    closing,
                    ..
                } => {
                    let v: Vec<_> = variants.iter().map(|v| v.to_string()).collect();
                    let closes = closing
                        .as_ref()
                        .map_or(String::new(), |c| format!("; then {}", c.program));
                    let msaa = if self.key.msaa > 1 {
                        format!("; {}× MSAA", self.key.msaa)
                    } else {
                        String::new()
                    };
                    let grid = lights.clusters.map_or(String::new(), |g| {
                        let most = g.tile_size(self.key.size);
                        let least = crate::lit::clusters::MIN_TILE.min(most);
                        format!(
                            " (tiles of {least}–{most} px and up to {} depth slices, as small as the lights on screen)",
                            g.slices
                        )
                    });
                    format!(
                        "variants: {}; {lights}{grid}{msaa}{closes}",
                        if v.is_empty() {
                            "none".into()
                        } else {
                            v.join(", ")
                        }
                    )
                }
                PassKind::DepthPrepass { .. } => {
                    "opaque and masked surfaces' depth, the lit pass's vertex stages".to_string()
                }
                PassKind::Occlusion {
                    stage: crate::ambient_occlusion::OcclusionStage::Search,
                    shader,
                    ..
                } => format!("GTAO horizon search: {shader}"),
                PassKind::Occlusion { .. } => {
                    "3×3 mean of the rotation pattern on each texel's surface".to_string()
                }
                PassKind::Resolve { writes, .. } => {
                    let more = if writes.len() > 1 {
                        "; depth and velocity of the sample nearest the camera"
                    } else {
                        ""
                    };
                    format!("colour weighted by 1 / (1 + brightest channel){more}")
                }
                PassKind::Post(p) => match (&p.program, p.tiles) {
                    (Program::Fused(f), _) => f.to_string(),
                    (Program::Static { entry, .. }, None) => {
                        entry.trim_start_matches("fs_").to_string()
                    }
                    (Program::Static { entry, .. }, Some(tiles)) => format!(
                        "{} on {} px tiles that need it, {}{} elsewhere",
                        entry.trim_start_matches("fs_"),
                        tiles.size,
                        tiles.middle.map_or(String::new(), |m| format!(
                            "{} on those that need less, ",
                            m.trim_start_matches("fs_")
                        )),
                        tiles.cheap.trim_start_matches("fs_")
                    ),
                },
            };
            writeln!(
                f,
                "  {:<3} {:<14} {:<28} {:<28} {}",
                i,
                p.name,
                names(p.reads()),
                names(p.writes()),
                detail
            )?;
        }
        Ok(())
    }
}
