//! The frame plan: which targets and passes one camera's frame needs, derived from the scene.
//!
//! A plan is plain data. The renderer builds it only when its [`PlanKey`] changes and allocates
//! exactly the targets it lists; tests assert it and it prints as a table.

use std::collections::BTreeSet;
use std::fmt;

use glam::UVec2;
use glint_scene::{CameraView, PostStack, RenderScene};

use crate::lit::LitVariant;
use crate::post::{self, Composer, PostPass, Program, Structure};

/// Formats of the scene targets.
pub const HDR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
pub const OUTPUT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
pub const VELOCITY_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rg16Float;

/// What a target holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TargetRole {
    /// Linear HDR colour written by the lit pass.
    SceneColor,
    /// Reverse-Z depth written by the lit pass.
    SceneDepth,
    /// Screen-space velocity in pixels per frame, written by the lit pass only for motion blur.
    Velocity,
    /// The camera's final 8-bit sRGB image.
    Output,
    /// The composer's ping-pong targets (HDR, full size).
    Ping(u8),
    /// A target of an effect's own (bloom's mip chain, depth of field's CoC, motion blur's
    /// tiles, afterimage's history…), numbered by the effect. Effects of one kind share them.
    Private { effect: &'static str, slot: u8 },
}

/// One texture the frame allocates.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TargetDesc {
    pub role: TargetRole,
    pub name: &'static str,
    pub format: wgpu::TextureFormat,
    pub size: UVec2,
    /// Read by a later pass as a texture (the depth target only when an effect reads depth).
    pub sampled: bool,
    /// Keeps its contents from one frame to the next (a history): cleared when (re)created.
    pub persistent: bool,
}

impl TargetDesc {
    pub fn bytes(&self) -> u64 {
        let texel = self.format.block_copy_size(None).unwrap_or(4) as u64;
        self.size.x as u64 * self.size.y as u64 * texel
    }
}

/// What a pass does.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PassKind {
    /// Draws the lit geometry with the listed shader variants.
    Lit { variants: Vec<LitVariant> },
    /// A post-process pass: a fused run of per-pixel effects, or one step of a neighbourhood
    /// effect. The last one writes the output.
    Post(PostPass),
}

/// One pass of the frame, in order; `reads` and `writes` index [`FramePlan::targets`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PassDesc {
    pub name: &'static str,
    pub kind: PassKind,
    pub reads: Vec<usize>,
    pub writes: Vec<usize>,
}

/// Everything the plan depends on. The renderer rebuilds the plan only when this changes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PlanKey {
    pub size: UVec2,
    pub lit_variants: BTreeSet<LitVariant>,
    /// The enabled effects' positions and structure (parameters are uniforms, not structure).
    pub post: Vec<(usize, Structure)>,
    /// Fuse consecutive per-pixel effects (on unless switched off for measurement).
    pub fuse: bool,
}

impl PlanKey {
    pub fn of(camera: &CameraView, scene: &RenderScene) -> Self {
        let velocity = camera.camera.post.needs_velocity();
        Self {
            size: camera.camera.size,
            lit_variants: scene
                .draws
                .iter()
                .map(|d| LitVariant::of(d, velocity))
                .collect(),
            post: post::structure(&camera.camera.post),
            fuse: true,
        }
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
        let mut passes = vec![PassDesc {
            name: "lit",
            kind: PassKind::Lit {
                variants: key.lit_variants.iter().copied().collect(),
            },
            reads: vec![],
            writes,
        }];
        post::compose(
            stack,
            key.fuse,
            &mut Composer {
                targets: &mut targets,
                passes: &mut passes,
                size,
                current: 0,
            },
        );
        Self {
            key,
            targets,
            passes,
        }
    }

    /// The HDR target the final pass reads: the result of the stack before the output clamp.
    pub fn final_hdr_target(&self) -> TargetRole {
        let last = self.passes.last().expect("a plan has passes");
        self.targets[last.reads.first().copied().unwrap_or(0)].role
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
                PassKind::Lit { variants } => {
                    let v: Vec<_> = variants.iter().map(|v| v.to_string()).collect();
                    format!(
                        "variants: {}",
                        if v.is_empty() {
                            "none".into()
                        } else {
                            v.join(", ")
                        }
                    )
                }
                PassKind::Post(p) => match &p.program {
                    Program::Fused(f) => f.to_string(),
                    Program::Static { entry, .. } => entry.trim_start_matches("fs_").to_string(),
                },
            };
            writeln!(
                f,
                "  {:<3} {:<14} {:<28} {:<28} {}",
                i,
                p.name,
                names(&p.reads),
                names(&p.writes),
                detail
            )?;
        }
        Ok(())
    }
}
