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
    /// Draws the lit geometry with the listed shader variants into `writes` (scene colour,
    /// depth and, for motion blur, velocity).
    Lit {
        variants: Vec<LitVariant>,
        /// The light counts its shaders are compiled for.
        lights: LightSlots,
        writes: Vec<usize>,
    },
    /// A post-process pass: a fused run of per-pixel effects, or one step of a neighbourhood
    /// effect. The last one writes the output.
    Post(PostPass),
}

/// One pass of the frame, in order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PassDesc {
    pub name: &'static str,
    pub kind: PassKind,
}

impl PassDesc {
    /// The targets it reads, as indices into [`FramePlan::targets`].
    pub fn reads(&self) -> &[usize] {
        match &self.kind {
            PassKind::Lit { .. } => &[],
            PassKind::Post(p) => &p.inputs,
        }
    }

    /// The targets it writes.
    pub fn writes(&self) -> &[usize] {
        match &self.kind {
            PassKind::Lit { writes, .. } => writes,
            PassKind::Post(p) => std::slice::from_ref(&p.output),
        }
    }
}

/// Everything the plan depends on. The renderer rebuilds the plan only when this changes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PlanKey {
    pub size: UVec2,
    pub lit_variants: BTreeSet<LitVariant>,
    pub lights: LightSlots,
    /// The enabled effects' positions and structure (parameters are uniforms, not structure).
    pub post: Vec<(usize, Structure)>,
    /// Fuse consecutive per-pixel effects (on unless switched off for measurement).
    pub fuse: bool,
}

impl PlanKey {
    /// The key of a frame of `size` drawing with `lit_variants` and `lights`, then running
    /// `stack`.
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
        }
    }

    /// The key of `camera`'s frame of `scene`, whose draws are grouped in `batches` (each batch
    /// is of one lit variant).
    pub fn of(
        camera: &CameraView,
        scene: &RenderScene,
        batches: &[crate::lit::DrawBatch],
        fuse: bool,
    ) -> Self {
        let velocity = camera.camera.post.needs_velocity();
        let variants = batches
            .iter()
            .map(|b| LitVariant::with_maps(b.mirrored, velocity, &b.maps))
            .collect();
        let lights = LightSlots::of(scene);
        Self::new(
            camera.camera.size,
            variants,
            lights,
            &camera.camera.post,
            fuse,
        )
    }
}

/// The passes and targets of one camera's frame.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FramePlan {
    pub key: PlanKey,
    pub targets: Vec<TargetDesc>,
    pub passes: Vec<PassDesc>,
}

impl FramePlan {
    /// The plan for `key`; `stack` is the stack the key was taken from.
    pub fn build(key: PlanKey, stack: &PostStack) -> Self {
        let size = key.size;
        let mut targets = vec![
            TargetDesc {
                role: TargetRole::SceneColor,
                name: "scene colour",
                format: HDR_FORMAT,
                size,
                sampled: true,
                persistent: false,
            },
            TargetDesc {
                role: TargetRole::SceneDepth,
                name: "scene depth",
                format: DEPTH_FORMAT,
                size,
                sampled: false,
                persistent: false,
            },
        ];
        let mut writes = vec![0, 1];
        if stack.needs_velocity() {
            targets.push(TargetDesc {
                role: TargetRole::Velocity,
                name: "velocity",
                format: VELOCITY_FORMAT,
                size,
                sampled: true,
                persistent: false,
            });
            writes.push(2);
        }
        let lit = PassDesc {
            name: "lit",
            kind: PassKind::Lit {
                variants: key.lit_variants.iter().copied().collect(),
                lights: key.lights,
                writes,
            },
        };
        let post_passes = post::compose(
            stack,
            key.fuse,
            Composer {
                targets: &mut targets,
                passes: Vec::new(),
                size,
                current: 0,
                head: None,
            },
        );
        let passes = std::iter::once(lit)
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

    /// The HDR target the final pass reads: the result of the stack before the output clamp.
    /// Where a composite leads the final fused pass ([`crate::post::FusedHead`]) it is the
    /// composite's first input, not the result: plan with post fusion off to read the result.
    pub fn final_hdr_target(&self) -> TargetRole {
        let last = self.passes.last().expect("a plan has passes");
        self.targets[last.reads().first().copied().unwrap_or(0)].role
    }

    pub fn size(&self) -> UVec2 {
        self.key.size
    }

    pub fn target(&self, role: TargetRole) -> Option<&TargetDesc> {
        self.targets.iter().find(|t| t.role == role)
    }

    pub fn total_bytes(&self) -> u64 {
        self.targets.iter().map(TargetDesc::bytes).sum()
    }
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
                format!("{:?}", t.format),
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
                PassKind::Lit {
                    variants, lights, ..
                } => {
                    let v: Vec<_> = variants.iter().map(|v| v.to_string()).collect();
                    format!(
                        "variants: {}; {lights}",
                        if v.is_empty() {
                            "none".into()
                        } else {
                            v.join(", ")
                        }
                    )
                }
                PassKind::Post(p) => match (&p.program, p.tiles) {
                    (Program::Fused(f), _) => f.to_string(),
                    (Program::Static { entry, .. }, None) => {
                        entry.trim_start_matches("fs_").to_string()
                    }
                    (Program::Static { entry, .. }, Some(tiles)) => format!(
                        "{} on {} px tiles that need it, {} elsewhere",
                        entry.trim_start_matches("fs_"),
                        tiles.size,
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
