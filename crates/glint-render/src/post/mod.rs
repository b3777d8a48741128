//! The post-process stack on the GPU. Planning turns a camera's [`PostStack`] into passes: runs
//! of consecutive per-pixel effects fuse into one generated shader ([`fused`]); each
//! neighbourhood effect (blur, edges, bloom, depth of field) contributes its own passes from its
//! folder. Every pass reads textures and writes one target through the same executor
//! ([`runner`]); the composer (this module) assigns the ping-pong targets.

pub mod afterimage;
pub mod bloom;
pub mod blur;
pub mod color;
pub mod dof;
pub mod edge;
pub mod fused;
pub mod motion;
pub mod runner;

use std::sync::Arc;

use glam::{UVec2, Vec4};
use glint_scene::lut::Lut3d;
use glint_scene::post::{EffectClass, PostEffect, PostStack};

use crate::plan::{
    DEPTH_FORMAT, HDR_FORMAT, OUTPUT_FORMAT, PassDesc, PassKind, TargetDesc, TargetRole,
    VELOCITY_FORMAT,
};

pub use fused::FusedProgram;

/// Shader modules of the neighbourhood effects, each a `.wgsl` file beside its Rust.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum StaticModule {
    Box,
    Gaussian,
    Edge,
    Bloom,
    Dof,
    Motion,
    Afterimage,
}

impl StaticModule {
    pub fn source(self) -> &'static str {
        match self {
            Self::Box => include_str!("blur/box.wgsl"),
            Self::Gaussian => include_str!("blur/gaussian.wgsl"),
            Self::Edge => include_str!("edge/edge.wgsl"),
            Self::Bloom => include_str!("bloom/bloom.wgsl"),
            Self::Dof => include_str!("dof/dof.wgsl"),
            Self::Motion => include_str!("motion/motion.wgsl"),
            Self::Afterimage => include_str!("afterimage/afterimage.wgsl"),
        }
    }
}

/// The shader a post pass runs.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Program {
    Fused(FusedProgram),
    Static {
        module: StaticModule,
        entry: &'static str,
    },
}

/// Where a pass's per-frame parameters come from (computed each frame from the live settings,
/// so editing a parameter never rebuilds anything).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Params {
    Fused,
    Box4,
    Box { horizontal: bool },
    Gaussian { horizontal: bool },
    Edge,
    BloomPrefilter,
    BloomDown,
    BloomBlur { horizontal: bool },
    BloomUp,
    BloomComposite,
    DofCoc,
    DofTiles,
    DofGather,
    Motion,
    AfterimageBlend,
    AfterimageStore,
}

/// One post pass of a frame plan.
#[derive(Clone, Debug, PartialEq)]
pub struct PostPass {
    pub program: Program,
    /// The effect's index in the camera's stack (none for a fused pass, whose steps carry theirs).
    pub effect: Option<usize>,
    pub params: Params,
    /// Textures read, in binding order (t0, t1, t2), as indices into the plan's targets.
    pub inputs: Vec<usize>,
    pub output: usize,
    /// 3D LUTs the pass reads (fused colour grades), in binding order.
    pub luts: Vec<Arc<Lut3d>>,
}

impl Eq for PostPass {}

/// What about an effect changes the passes or targets (anything else is a uniform).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Structure {
    PerPixel {
        name: &'static str,
        lut: Option<u64>,
        custom: Option<(String, usize)>,
    },
    Box {
        radius_zero: bool,
    },
    Gaussian {
        repeat: u32,
    },
    Edge {
        depth: bool,
    },
    Bloom {
        levels: u32,
    },
    Dof,
    Motion {
        tile: u32,
        open: bool,
    },
    Afterimage,
}

/// The structural key of a stack: enabled effects with their index and structure.
pub fn structure(stack: &PostStack) -> Vec<(usize, Structure)> {
    stack
        .enabled()
        .map(|(i, e)| {
            let s = match e {
                PostEffect::ColorGrade(g) => Structure::PerPixel {
                    name: e.name(),
                    lut: Some(g.lut.id()),
                    custom: None,
                },
                PostEffect::Custom(c) => Structure::PerPixel {
                    name: e.name(),
                    lut: None,
                    custom: Some((c.function.clone(), fused::source_hash(&c.wgsl))),
                },
                PostEffect::BoxBlur(b) => Structure::Box {
                    radius_zero: b.radius == 0,
                },
                PostEffect::GaussianBlur(g) => Structure::Gaussian {
                    repeat: g.repeat.clamp(1, 16),
                },
                PostEffect::EdgeDetect(d) => Structure::Edge { depth: d.use_depth },
                PostEffect::Bloom(b) => Structure::Bloom {
                    levels: b.levels.clamp(1, 8),
                },
                PostEffect::DepthOfField(_) => Structure::Dof,
                PostEffect::MotionBlur(m) => Structure::Motion {
                    tile: motion::tile_size(m),
                    open: m.shutter_angle > 0.0,
                },
                PostEffect::Afterimage(_) => Structure::Afterimage,
                _ => Structure::PerPixel {
                    name: e.name(),
                    lut: None,
                    custom: None,
                },
            };
            (i, s)
        })
        .collect()
}

/// Builds targets and passes as the stack needs them. Used only by `FramePlan::build`.
pub(crate) struct Composer<'a> {
    pub targets: &'a mut Vec<TargetDesc>,
    pub passes: &'a mut Vec<PassDesc>,
    pub size: UVec2,
    pub current: usize,
}

impl Composer<'_> {
    pub fn target(&mut self, role: TargetRole, name: &'static str, size: UVec2) -> usize {
        if let Some(i) = self.targets.iter().position(|t| t.role == role) {
            return i;
        }
        let format = match role {
            TargetRole::Output => OUTPUT_FORMAT,
            TargetRole::SceneDepth => DEPTH_FORMAT,
            TargetRole::Velocity => VELOCITY_FORMAT,
            _ => HDR_FORMAT,
        };
        self.targets.push(TargetDesc {
            role,
            name,
            format,
            size,
            sampled: true,
        });
        self.targets.len() - 1
    }

    /// The ping-pong target that is not the current input.
    pub fn next_ping(&mut self) -> usize {
        let size = self.size;
        let a = self.target(TargetRole::Ping(0), "ping A", size);
        if self.current == a {
            self.target(TargetRole::Ping(1), "ping B", size)
        } else {
            a
        }
    }

    pub fn depth(&mut self) -> usize {
        let i = self
            .targets
            .iter()
            .position(|t| t.role == TargetRole::SceneDepth)
            .expect("the lit pass's depth target exists");
        self.targets[i].sampled = true;
        i
    }

    pub fn push(&mut self, name: &'static str, pass: PostPass) {
        self.passes.push(PassDesc {
            name,
            reads: pass.inputs.clone(),
            writes: vec![pass.output],
            kind: PassKind::Post(pass),
        });
    }

    /// A pass of a neighbourhood effect's shader (`module`, `entry`) from `inputs` to `output`.
    pub fn fixed(
        &mut self,
        name: &'static str,
        effect: usize,
        (module, entry): (StaticModule, &'static str),
        params: Params,
        inputs: Vec<usize>,
        output: usize,
    ) {
        self.push(
            name,
            PostPass {
                program: Program::Static { module, entry },
                effect: Some(effect),
                params,
                inputs,
                output,
                luts: Vec::new(),
            },
        );
    }

    /// A static pass from `current` (plus `extra` inputs) to the next ping target, which becomes
    /// current.
    pub fn step(
        &mut self,
        name: &'static str,
        effect: usize,
        module: StaticModule,
        entry: &'static str,
        params: Params,
        extra: Vec<usize>,
    ) {
        let output = self.next_ping();
        let mut inputs = vec![self.current];
        inputs.extend(extra);
        self.fixed(name, effect, (module, entry), params, inputs, output);
        self.current = output;
    }
}

/// Appends the post passes of `stack` after the lit pass. The last pass always writes the
/// output: a fused per-pixel pass whose closing step clamps to [0, 1] (the default tonemap,
/// `TonemapOperator::None`, where the stack has no tonemap of its own).
/// With `fuse` off every per-pixel effect gets a pass of its own (for measuring what fusion
/// saves and checking that it changes nothing).
pub(crate) fn compose(stack: &PostStack, fuse: bool, c: &mut Composer) {
    let enabled: Vec<(usize, &PostEffect)> = stack.enabled().collect();
    let mut i = 0;
    loop {
        // A run of per-pixel effects (possibly empty) fuses into one pass.
        let start = i;
        while i < enabled.len() && enabled[i].1.class() == EffectClass::PerPixel {
            i += 1;
        }
        let last = i == enabled.len();
        let chunks = split_run(&enabled[start..i], fuse);
        let n = chunks.len().max(usize::from(last));
        for k in 0..n {
            let run = chunks.get(k).copied().unwrap_or(&[]);
            let to_output = last && k + 1 == n;
            let output = if to_output {
                let size = c.size;
                c.target(TargetRole::Output, "output", size)
            } else {
                c.next_ping()
            };
            let (program, luts) = FusedProgram::new(run, to_output);
            c.push(
                "fused",
                PostPass {
                    program: Program::Fused(program),
                    effect: None,
                    params: Params::Fused,
                    inputs: vec![c.current],
                    output,
                    luts,
                },
            );
            c.current = output;
        }
        if last {
            break;
        }
        let (index, effect) = enabled[i];
        match effect {
            PostEffect::BoxBlur(b) => blur::plan_box(b, index, c),
            PostEffect::GaussianBlur(g) => blur::plan_gaussian(g, index, c),
            PostEffect::EdgeDetect(e) => edge::plan(e, index, c),
            PostEffect::Bloom(b) => bloom::plan(b, index, c),
            PostEffect::DepthOfField(_) => dof::plan(index, c),
            PostEffect::MotionBlur(m) => motion::plan(m, index, c),
            PostEffect::Afterimage(_) => afterimage::plan(index, c),
            _ => unreachable!("per-pixel effects are fused above"),
        }
        i += 1;
    }
}

/// Splits a per-pixel run into passes: one when fusing (more only past the uniform or LUT
/// budget of a pass), one per effect when not.
fn split_run<'a, 'b>(
    run: &'b [(usize, &'a PostEffect)],
    fuse: bool,
) -> Vec<&'b [(usize, &'a PostEffect)]> {
    if !fuse {
        return run.chunks(1).collect();
    }
    let mut chunks = Vec::new();
    let (mut start, mut params, mut luts) = (0, 0, 0);
    for (i, (_, e)) in run.iter().enumerate() {
        let p = fused::param_count(e);
        let l = usize::from(matches!(e, PostEffect::ColorGrade(_)));
        if params + p > fused::MAX_PARAMS || luts + l > fused::MAX_LUTS {
            chunks.push(&run[start..i]);
            (start, params, luts) = (i, 0, 0);
        }
        params += p;
        luts += l;
    }
    if start < run.len() {
        chunks.push(&run[start..]);
    }
    chunks
}

/// What the per-frame parameters of a pass are computed from.
pub struct ParamContext<'a> {
    pub stack: &'a PostStack,
    pub camera: &'a glint_scene::Camera,
    pub frame: u64,
    /// Size of the pass's output and of its first input.
    pub out_size: UVec2,
    pub in_size: UVec2,
    /// The afterimage history holds last frame's output (false after a resize or camera cut).
    pub history_valid: bool,
}

/// The uniform block of one pass this frame: out size, in size, frame, then `p[..]`.
pub fn uniforms(pass: &PostPass, cx: &ParamContext) -> Vec<Vec4> {
    let o = cx.out_size.as_vec2();
    let mut u = vec![
        Vec4::new(o.x, o.y, 1.0 / o.x, 1.0 / o.y),
        cx.in_size.as_vec2().extend(0.0).extend(0.0),
        Vec4::from_array(bytemuck::cast([cx.frame as u32, 0u32, 0, 0])),
    ];
    let effect = pass.effect.and_then(|i| cx.stack.effects.get(i));
    let p = match (pass.params, effect) {
        (Params::Fused, _) => match &pass.program {
            Program::Fused(f) => f.params(cx),
            _ => Vec::new(),
        },
        (Params::Box4, _) => Vec::new(),
        (Params::Box { horizontal }, Some(PostEffect::BoxBlur(b))) => {
            blur::box_params(b, horizontal)
        }
        (Params::Gaussian { horizontal }, Some(PostEffect::GaussianBlur(g))) => {
            blur::gaussian_params(g.sigma, g.extent, horizontal)
        }
        (Params::Edge, Some(PostEffect::EdgeDetect(e))) => edge::params(e, cx.camera),
        (params, Some(PostEffect::Bloom(b))) => bloom::params(b, params),
        (params, Some(PostEffect::DepthOfField(d))) => dof::params(d, params, cx),
        (Params::Motion, Some(PostEffect::MotionBlur(m))) => motion::params(m, cx.camera),
        (Params::AfterimageBlend, Some(PostEffect::Afterimage(a))) => {
            afterimage::params(a, cx.history_valid)
        }
        _ => Vec::new(),
    };
    u.extend(p);
    u
}
