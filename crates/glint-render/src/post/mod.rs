//! The post-process stack on the GPU. Planning turns a camera's [`PostStack`] into passes: runs
//! of consecutive per-pixel effects fuse into one generated shader ([`fused`]); each
//! neighbourhood effect (blur, edges, bloom, depth of field) contributes its own passes from its
//! folder. Every pass reads textures and writes one target through the same executor
//! ([`runner`]); the composer (this module) assigns the ping-pong targets.

pub mod afterimage;
pub mod auto_exposure;
pub mod bloom;
pub mod blur;
pub(crate) mod camera;
pub mod color;
pub mod dof;
pub mod edge;
pub mod effect;
pub mod fused;
pub mod fxaa;
pub mod kawase;
pub mod lift_gamma_gain;
pub mod motion;
pub mod params;
pub mod runner;
pub mod smaa;
pub mod taa;

use std::sync::Arc;

use glam::{UVec2, Vec4};
use glint_scene::lut::Lut3d;
use glint_scene::post::{PostEffect, PostStack};

use crate::targets::{
    DEPTH_FORMAT, HDR_FORMAT, OUTPUT_FORMAT, TargetDesc, TargetRole, VELOCITY_FORMAT,
};

pub use effect::{AnyFused, AnyPasses, FusedEffect, GpuSide, PassEffect, gpu};
pub use fused::{FusedHead, FusedProgram};

/// The WGSL every post pass starts with: the uniform block and colour helpers (`pixel.wgsl`),
/// then the bindings and loads (`common.wgsl`).
pub const COMMON_WGSL: &str = concat!(
    include_str!("pixel.wgsl"),
    "\n",
    include_str!("common.wgsl")
);

/// The `vec4`s of every pass's uniform block before its parameters: output size, input size,
/// frame index (`PostUniforms` in `pixel.wgsl`).
pub const HEADER_VEC4S: usize = 3;
/// The `vec4` parameters one pass can hold: the length of `PostUniforms.p` in `pixel.wgsl` (a
/// test keeps the two equal). A fused run longer than this splits into several passes.
pub const PARAM_VEC4S: usize = 60;

/// Names the passes of a neighbourhood effect whose uniforms differ by pass:
/// `stages!(Stage { A, B })` makes `enum Stage { A, B }` and `Stage::of(u8)`; a pass stores
/// `Stage::A as u8` in [`PostPass::stage`], and the effect's uniforms match on `Stage::of`, so a
/// stage added to the enum must be given its parameters.
macro_rules! stages {
    ($name:ident { $($stage:ident),* $(,)? }) => {
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        enum $name {
            $($stage),*
        }

        impl $name {
            fn of(stage: u8) -> Option<Self> {
                [$(Self::$stage),*].get(usize::from(stage)).copied()
            }
        }
    };
}
pub(crate) use stages;

/// A neighbourhood effect's shader module: a `.wgsl` file beside its Rust.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Shader {
    /// Its name, the label of the pipelines built from it.
    pub name: &'static str,
    /// Its WGSL, compiled after [`COMMON_WGSL`] and its effect's parameter struct.
    pub wgsl: &'static str,
}

/// The shader a post pass runs.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Program {
    /// A generated shader running per-pixel effects ([`FusedProgram`]).
    Fused(FusedProgram),
    /// A fixed fragment entry of a neighbourhood effect's shader.
    Static {
        /// The effect's shader module.
        shader: Shader,
        /// The fragment entry point in it.
        entry: &'static str,
    },
}

/// A pass drawn tile by tile (`tiles.wgsl`): the pass's entry runs on the tiles where the
/// effect's shader's `tile_class` says 2, `middle` (where there is one) where it says 1, and
/// `cheap` (a copy of what the effect leaves unchanged) on the others, so a frame pays for a
/// gather only where it changes pixels.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Tiles {
    /// Tile size in pixels.
    pub size: u32,
    /// The fragment entry for the tiles that need no gather.
    pub cheap: &'static str,
    /// A third class's entry, where the effect's shader has one (`tile_class` 1): tiles that
    /// need more than the cheap entry and less than the gather.
    pub middle: Option<&'static str>,
}

impl Tiles {
    /// Tiles covering `size`.
    pub fn count(&self, size: UVec2) -> u32 {
        size.x.div_ceil(self.size) * size.y.div_ceil(self.size)
    }
}

/// A shader's WGSL as a plan holds it, generated when the plan was built. Its `Debug` gives its
/// length, not the text, so that printing a plan or a frame stays readable.
#[derive(Clone, PartialEq, Eq, Hash)]
pub struct Wgsl(pub Arc<str>);

impl std::ops::Deref for Wgsl {
    type Target = str;
    fn deref(&self) -> &str {
        &self.0
    }
}

impl std::fmt::Debug for Wgsl {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Wgsl({} bytes)", self.0.len())
    }
}

impl From<String> for Wgsl {
    fn from(s: String) -> Self {
        Self(s.into())
    }
}

/// One post pass of a frame plan.
#[derive(Clone, Debug, PartialEq)]
pub struct PostPass {
    /// The shader it runs.
    pub program: Program,
    /// The effect's index in the camera's stack (none for a fused pass, whose steps carry theirs).
    pub effect: Option<usize>,
    /// Which of its effect's passes this is, as the effect numbers them (its uniforms depend on
    /// it; computed each frame from the live settings, so editing a parameter rebuilds nothing).
    pub stage: u8,
    /// Textures read, in binding order (t0, t1, t2), as indices into the plan's targets.
    pub inputs: Vec<usize>,
    /// The target it writes, as an index into the plan's targets.
    pub output: usize,
    /// 3D LUTs the pass reads (fused colour grades), in binding order.
    pub luts: Vec<Arc<Lut3d>>,
    /// Drawn tile by tile rather than as one full-screen triangle.
    pub tiles: Option<Tiles>,
    /// Its WGSL, generated from the stack when the plan was built (the composer writes it once
    /// the pass is complete): binding the pass reads nothing of the stack.
    pub wgsl: Wgsl,
}

impl Eq for PostPass {}

impl PostPass {
    /// A pass of `program` from `inputs` to `output`, not tiled, its WGSL not yet generated.
    fn new(
        program: Program,
        effect: Option<usize>,
        stage: u8,
        inputs: Vec<usize>,
        output: usize,
    ) -> Self {
        Self {
            program,
            effect,
            stage,
            inputs,
            output,
            luts: Vec::new(),
            tiles: None,
            wgsl: String::new().into(),
        }
    }

    /// The pipeline label and the fragment entry of its shader.
    pub fn entry(&self) -> (&'static str, &'static str) {
        match &self.program {
            Program::Fused(_) => ("glint fused post", "fs_main"),
            Program::Static { shader, entry } => (shader.name, entry),
        }
    }

    /// Its WGSL in `stack` (the stack its plan is built from).
    fn generate(&self, stack: &PostStack) -> String {
        match &self.program {
            Program::Fused(f) => f.source(stack),
            Program::Static { shader, .. } => {
                let tiles = if self.tiles.is_some() {
                    include_str!("tiles.wgsl")
                } else {
                    ""
                };
                // The effect's parameter struct and reader, which its shader calls.
                let params = self
                    .effect
                    .and_then(|i| passes_layout(stack, i))
                    .map_or(String::new(), |l| l.wgsl());
                format!("{COMMON_WGSL}\n{params}\n{}\n{tiles}", shader.wgsl)
            }
        }
    }
}

/// What about an effect changes the passes or targets (anything else is a uniform): its name and
/// whatever its GPU side says shapes its passes.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Structure {
    /// The effect's name.
    pub effect: &'static str,
    /// What its GPU side says shapes its passes (its `structure()`).
    pub key: Vec<u64>,
}

/// The parameter layout of the neighbourhood effect at `index` of `stack`, if it is one.
pub fn passes_layout(stack: &PostStack, index: usize) -> Option<params::ParamLayout> {
    match stack.effects.get(index).map(gpu) {
        Some(GpuSide::Passes(e)) => Some(e.layout()),
        _ => None,
    }
}

/// The structural key of a stack: enabled effects with their index and structure.
pub fn structure(stack: &PostStack) -> Vec<(usize, Structure)> {
    stack
        .enabled()
        .map(|(i, e)| {
            let key = match gpu(e) {
                GpuSide::Fused(f) => f.structure(),
                GpuSide::Passes(p) => p.structure(),
            };
            (
                i,
                Structure {
                    effect: e.name(),
                    key,
                },
            )
        })
        .collect()
}

/// Builds targets and passes as the stack needs them: `FramePlan::build` makes one and wraps
/// the passes `compose` returns; each neighbourhood effect's [`PassEffect::plan`] adds its
/// passes through it.
pub struct Composer<'a> {
    pub(crate) targets: &'a mut Vec<TargetDesc>,
    pub(crate) passes: Vec<(&'static str, PostPass)>,
    /// The frame's size.
    pub size: UVec2,
    /// The target holding the image so far (the next effect's input).
    pub current: usize,
    /// A neighbourhood effect's per-pixel last pass, not yet placed: it leads the next fused
    /// pass (with its inputs).
    pub(crate) head: Option<(FusedHead, Vec<usize>)>,
    /// The target whose alpha holds its luma (written by the fused pass before an effect that
    /// [reads it there](PassEffect::reads_luma_in_alpha)).
    pub luma_alpha: Option<usize>,
}

impl<'a> Composer<'a> {
    /// A composer adding to `targets`, whose first is the scene colour the stack starts from.
    pub(crate) fn new(targets: &'a mut Vec<TargetDesc>, size: UVec2) -> Self {
        Self {
            targets,
            passes: Vec::new(),
            size,
            current: 0,
            head: None,
            luma_alpha: None,
        }
    }

    /// The index of the target of `role`, added (`size` in pixels, the role's format) where there
    /// is none yet.
    pub fn target(&mut self, role: TargetRole, name: &'static str, size: UVec2) -> usize {
        let format = match role {
            TargetRole::Output => OUTPUT_FORMAT,
            TargetRole::SceneDepth => DEPTH_FORMAT,
            TargetRole::Velocity => VELOCITY_FORMAT,
            TargetRole::SceneColor | TargetRole::Ping(_) | TargetRole::Private { .. } => HDR_FORMAT,
            TargetRole::ShadowMap => crate::shadow::SHADOW_FORMAT,
            TargetRole::MultisampledColor => HDR_FORMAT,
            TargetRole::MultisampledDepth | TargetRole::PrepassDepth => DEPTH_FORMAT,
            TargetRole::MultisampledVelocity => VELOCITY_FORMAT,
            TargetRole::OcclusionRaw => crate::ambient_occlusion::OCCLUSION_RAW_FORMAT,
            TargetRole::Occlusion => crate::ambient_occlusion::OCCLUSION_FORMAT,
        };
        self.add_target(role, name, format, size, false)
    }

    fn add_target(
        &mut self,
        role: TargetRole,
        name: &'static str,
        format: wgpu::TextureFormat,
        size: UVec2,
        persistent: bool,
    ) -> usize {
        if let Some(i) = self.targets.iter().position(|t| t.role == role) {
            return i;
        }
        self.targets.push(TargetDesc {
            persistent,
            ..TargetDesc::new(role, name, format, size, true)
        });
        self.targets.len() - 1
    }

    /// An HDR target of the effect named `effect` (its `slot`-th). Effects of one kind share
    /// their targets, one after the other.
    pub fn private(
        &mut self,
        effect: &'static str,
        slot: u8,
        name: &'static str,
        size: UVec2,
    ) -> usize {
        self.private_in(effect, slot, name, HDR_FORMAT, size)
    }

    /// A private target of the effect named `effect` (its `slot`-th) in `format`, for what is
    /// not a colour (edge flags, blend weights).
    pub fn private_in(
        &mut self,
        effect: &'static str,
        slot: u8,
        name: &'static str,
        format: wgpu::TextureFormat,
        size: UVec2,
    ) -> usize {
        let role = TargetRole::Private { effect, slot };
        self.add_target(role, name, format, size, false)
    }

    /// A private target in `format` that keeps its contents from one frame to the next.
    pub fn persistent_in(
        &mut self,
        effect: &'static str,
        slot: u8,
        name: &'static str,
        format: wgpu::TextureFormat,
        size: UVec2,
    ) -> usize {
        let i = self.private_in(effect, slot, name, format, size);
        self.targets[i].persistent = true;
        i
    }

    /// A private target that keeps its contents from one frame to the next (a history).
    pub fn persistent(
        &mut self,
        effect: &'static str,
        slot: u8,
        name: &'static str,
        size: UVec2,
    ) -> usize {
        self.persistent_in(effect, slot, name, HDR_FORMAT, size)
    }

    /// The velocity target: the lit pass writes it when an effect reads velocity, or with
    /// MSAA the resolve pass does (it is made here then).
    pub fn velocity(&mut self) -> usize {
        let size = self.size;
        self.target(TargetRole::Velocity, "velocity", size)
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

    /// The scene depth, as a texture: the lit pass's depth target, or with MSAA the resolve
    /// pass's (made here then).
    pub fn depth(&mut self) -> usize {
        let size = self.size;
        let i = self.target(TargetRole::SceneDepth, "scene depth", size);
        self.targets[i].sampled = true;
        i
    }

    /// Appends pass `pass`, named `name`.
    pub fn push(&mut self, name: &'static str, pass: PostPass) {
        // Whatever the new pass writes, no target is known to hold a stored luma any more (a
        // ping target is written again and again): the fused pass that stores it marks it anew.
        self.luma_alpha = None;
        self.passes.push((name, pass));
    }

    /// A pass of a neighbourhood effect's shader (`shader`, `entry`) from `inputs` to `output`.
    pub fn fixed(
        &mut self,
        name: &'static str,
        effect: usize,
        (shader, entry): (Shader, &'static str),
        stage: u8,
        inputs: Vec<usize>,
        output: usize,
    ) {
        let program = Program::Static { shader, entry };
        self.push(
            name,
            PostPass::new(program, Some(effect), stage, inputs, output),
        );
    }

    /// Makes the last pass added a tiled one.
    pub fn tiled(&mut self, tiles: Tiles) {
        if let Some((_, pass)) = self.passes.last_mut() {
            pass.tiles = Some(tiles);
        }
    }

    /// Ends an effect with a per-pixel pass: `function(pos)` in `shader` (see [`FusedHead`]),
    /// reading `inputs` and the uniforms of `stage`. The per-pixel effects that follow fuse
    /// into it; where a neighbourhood effect follows, it runs alone.
    pub fn per_pixel_tail(
        &mut self,
        name: &'static str,
        effect: usize,
        (shader, function): (Shader, &'static str),
        stage: u8,
        inputs: Vec<usize>,
    ) {
        let head = FusedHead {
            name,
            shader,
            function,
            effect,
            stage,
        };
        self.head = Some((head, inputs));
    }

    /// A pass of `shader`'s `entry` from `current` (plus `extra` inputs) to the next ping target,
    /// which then becomes current.
    pub fn step(
        &mut self,
        name: &'static str,
        effect: usize,
        (shader, entry): (Shader, &'static str),
        stage: u8,
        extra: Vec<usize>,
    ) {
        let output = self.next_ping();
        let mut inputs = vec![self.current];
        inputs.extend(extra);
        self.fixed(name, effect, (shader, entry), stage, inputs, output);
        self.current = output;
    }
}

/// Appends the post passes of `stack` after the lit pass. The last pass always writes the
/// output: a fused per-pixel pass whose closing step clamps to [0, 1] (the default tonemap,
/// `TonemapOperator::None`, where the stack has no tonemap of its own).
/// With `fuse` off every per-pixel effect gets a pass of its own (for measuring what fusion
/// saves and checking that it changes nothing).
pub(crate) fn compose(
    stack: &PostStack,
    fuse: bool,
    mut c: Composer,
) -> Vec<(&'static str, PostPass)> {
    let c = &mut c;
    let enabled: Vec<(usize, &PostEffect)> = stack.enabled().collect();
    let mut i = 0;
    loop {
        // A run of per-pixel effects (possibly empty) fuses into one pass.
        let mut run = Vec::new();
        while let Some(&(index, effect)) = enabled.get(i)
            && let GpuSide::Fused(f) = gpu(effect)
        {
            run.push((index, effect, f));
            i += 1;
        }
        let last = i == enabled.len();
        let mut head = c.head.take();
        let head_params = head.as_ref().map_or(0, |(h, _)| h.param_count(stack));
        let mut chunks = split_run(&run, fuse, head_params);
        // A pending head leads the first pass; unfused, or with no per-pixel effect after it,
        // it is a pass of its own. Unfused, it never writes the output itself, so its HDR result
        // stays readable in a target.
        if head.is_some() && (!fuse || chunks.is_empty()) {
            chunks.insert(0, &[]);
            if !fuse && last && run.is_empty() {
                chunks.push(&[]);
            }
        }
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
            let (head, inputs) = match head.take() {
                Some((h, inputs)) => (Some(h), inputs),
                None => (None, vec![c.current]),
            };
            let name = head.as_ref().map_or("fused", |h| h.name);
            let (mut program, luts) = FusedProgram::new(head, run, to_output);
            // The pass right before an effect that reads luma in alpha stores it there.
            program.luma_alpha = !to_output
                && k + 1 == n
                && enabled.get(i).is_some_and(|(_, next)| match gpu(next) {
                    GpuSide::Passes(p) => p.reads_luma_in_alpha(),
                    GpuSide::Fused(_) => false,
                });
            let stores_luma = program.luma_alpha;
            c.push(
                name,
                PostPass {
                    luts,
                    ..PostPass::new(Program::Fused(program), None, 0, inputs, output)
                },
            );
            if stores_luma {
                c.luma_alpha = Some(output);
            }
            c.current = output;
        }
        let Some(&(index, effect)) = enabled.get(i) else {
            break;
        };
        if let GpuSide::Passes(p) = gpu(effect) {
            p.plan(index, c);
        }
        i += 1;
    }
    let mut passes = std::mem::take(&mut c.passes);
    for (_, pass) in &mut passes {
        pass.wgsl = pass.generate(stack).into();
    }
    passes
}

/// The program that closes the frame inside the lit pass, where every enabled effect of the
/// stack is per-pixel and one pass holds them all: the lit pass then runs it on each shaded
/// fragment and writes the output, so the frame has no HDR target to write and read back and
/// no post pass. Not for a stack with a LUT (the lit pass binds none) or a custom effect (its
/// helpers could clash with the lit shader's names); those keep their fused pass.
pub fn closes_in_lit(stack: &PostStack) -> Option<FusedProgram> {
    let mut run: Vec<RunStep> = Vec::new();
    for (index, effect) in stack.enabled() {
        let GpuSide::Fused(f) = gpu(effect) else {
            return None;
        };
        if f.lut().is_some() || matches!(effect, PostEffect::Custom(_)) {
            return None;
        }
        run.push((index, effect, f));
    }
    let params: usize = run.iter().map(|(_, _, f)| f.param_count()).sum();
    (params <= fused::MAX_PARAMS).then(|| FusedProgram::new(None, &run, true).0)
}

/// The program a lit pass closes the frame with ([`closes_in_lit`]), and its WGSL as the lit
/// shader includes it (`close_pixel`), generated when the plan was built.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LitClosing {
    /// The per-pixel program.
    pub program: FusedProgram,
    /// [`FusedProgram::pixel_function`] of the stack the plan was built from.
    pub wgsl: Wgsl,
}

impl LitClosing {
    /// `program` with its WGSL generated from `stack`.
    pub fn new(program: FusedProgram, stack: &PostStack) -> Self {
        let wgsl = program.pixel_function(stack).into();
        Self { program, wgsl }
    }
}

/// A per-pixel effect of a run: its index in the stack, the effect and its GPU side.
pub type RunStep<'a> = (usize, &'a PostEffect, &'a dyn AnyFused);

/// Splits a per-pixel run into passes: one when fusing (more only past the uniform or LUT
/// budget of a pass, whose first holds `head_params` of a head already), one per effect when not.
fn split_run<'a, 'b>(
    run: &'b [RunStep<'a>],
    fuse: bool,
    head_params: usize,
) -> Vec<&'b [RunStep<'a>]> {
    if !fuse {
        return run.chunks(1).collect();
    }
    let mut chunks = Vec::new();
    let (mut start, mut params, mut luts) = (0, head_params, 0);
    for (i, (_, _, f)) in run.iter().enumerate() {
        let p = f.param_count();
        let l = usize::from(f.lut().is_some());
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
    /// The camera's post stack.
    pub stack: &'a PostStack,
    /// The camera being rendered.
    pub camera: &'a glint_scene::Camera,
    /// The frame index (the scene's `time.frame`).
    pub frame: u64,
    /// Size of the pass's output and of its first input.
    pub out_size: UVec2,
    /// Size of the pass's first input, in pixels.
    pub in_size: UVec2,
    /// The afterimage history holds last frame's output (false after a resize or camera cut).
    pub history_valid: bool,
    /// Seconds of fixed steps since the camera's last frame (0 on its first, for a repeat of a
    /// frame and for an image given to render): what a history effect adapts over.
    pub dt: f64,
    /// The camera's placement this frame and last, where the frame draws a scene (none for an
    /// image given to render): TAA reprojects depth with it.
    pub view: Option<&'a glint_scene::CameraView>,
}

/// The head of a uniform block: out size, in size, frame and a tiled pass's tile size.
fn header(cx: &ParamContext, tile: u32) -> Vec<Vec4> {
    let o = cx.out_size.as_vec2();
    vec![
        Vec4::new(o.x, o.y, 1.0 / o.x, 1.0 / o.y),
        cx.in_size.as_vec2().extend(0.0).extend(0.0),
        // y: a tiled pass's tile size (tiles.wgsl).
        Vec4::from_array(bytemuck::cast([cx.frame as u32, tile, 0, 0])),
    ]
}

/// The uniform block of a program that closes the frame in the lit pass ([`closes_in_lit`]).
pub fn closing_uniforms(program: &FusedProgram, cx: &ParamContext) -> Vec<Vec4> {
    let mut u = header(cx, 0);
    u.extend(program.params(cx));
    u
}

/// The uniform block of one pass this frame: out size, in size, frame, then `p[..]`.
pub fn uniforms(pass: &PostPass, cx: &ParamContext) -> Vec<Vec4> {
    let mut u = header(cx, pass.tiles.map_or(0, |t| t.size));
    match &pass.program {
        Program::Fused(f) => u.extend(f.params(cx)),
        // A static pass belongs to a neighbourhood effect of the stack its plan was built from.
        Program::Static { .. } => {
            let effect = pass.effect.and_then(|i| cx.stack.effects.get(i));
            if let Some(GpuSide::Passes(e)) = effect.map(gpu) {
                u.extend(e.packed_uniforms(pass.stage, cx));
            }
        }
    }
    u
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every pass of `stack`'s plan (fused and not), parsed and validated as the runner builds it.
    fn validate_passes(stack: &PostStack) -> usize {
        let mut checked = 0;
        for fuse in [true, false] {
            let size = UVec2::new(64, 48);
            let mut targets = vec![TargetDesc::new(
                TargetRole::SceneColor,
                "scene colour",
                HDR_FORMAT,
                size,
                false,
            )];
            for (name, pass) in compose(stack, fuse, Composer::new(&mut targets, size)) {
                let (_, entry) = pass.entry();
                let module = crate::validate_wgsl(name, &pass.wgsl);
                assert!(
                    module.entry_points.iter().any(|e| e.name == entry),
                    "{name}: no entry {entry}"
                );
                checked += 1;
            }
        }
        checked
    }

    #[test]
    fn every_effect_s_passes_compile_with_their_parameter_structs() {
        use glint_scene::post::*;
        let custom = CustomEffect {
            enabled: true,
            function: "tint".into(),
            wgsl:
                "fn tint(c: vec4<f32>, uv: vec2<f32>, p: vec4<f32>) -> vec4<f32> { return c * p; }"
                    .into(),
            params: Vec4::ONE,
        };
        let per_pixel: Vec<PostEffect> = vec![
            Exposure::default().into(),
            ColorCorrection::default().into(),
            ColorGrade::new(Lut3d::identity(4)).into(),
            Greyscale::default().into(),
            Sepia::default().into(),
            ColorReplace::default().into(),
            Vignette::default().into(),
            FilmGrain::default().into(),
            LiftGammaGain::default().into(),
            custom.into(),
            Tonemap::default().into(),
        ];
        let neighbourhood: Vec<PostEffect> = vec![
            EdgeDetect::default().into(),
            EdgeDetect {
                use_depth: true,
                ..Default::default()
            }
            .into(),
            BoxBlur::default().into(),
            BoxBlur {
                radius: 0,
                ..Default::default()
            }
            .into(),
            GaussianBlur::default().into(),
            KawaseBlur::default().into(),
            Bloom::default().into(),
            DepthOfField::default().into(),
            DepthOfField {
                half_resolution: !DepthOfField::default().half_resolution,
                ..Default::default()
            }
            .into(),
            MotionBlur::default().into(),
            Afterimage::default().into(),
            Fxaa::default().into(),
            Smaa::default().into(),
            Taa::default().into(),
            AutoExposure::default().into(),
        ];
        let mut checked = 0;
        // Each neighbourhood effect alone, and with the per-pixel run after it (a fused head),
        // and before it (FXAA reads a stored luma then).
        for effect in &neighbourhood {
            checked += validate_passes(&PostStack::new([effect.clone()]));
            let mut after = vec![effect.clone()];
            after.extend(per_pixel.iter().cloned());
            checked += validate_passes(&PostStack::new(after));
            let mut before = per_pixel.clone();
            before.push(effect.clone());
            checked += validate_passes(&PostStack::new(before));
        }
        checked += validate_passes(&PostStack::new(per_pixel.clone()));
        // Each tonemap operator is a function of its own.
        for operator in TonemapOperator::ALL {
            let tonemap = Tonemap {
                operator,
                ..Default::default()
            };
            checked += validate_passes(&PostStack::new([tonemap.into()]));
        }
        assert!(checked > 100, "{checked} passes checked");
    }

    #[test]
    fn the_shader_holds_the_parameter_budget() {
        let declared = format!("p: array<vec4<u32>, {PARAM_VEC4S}>");
        assert!(include_str!("pixel.wgsl").contains(&declared));
    }
}
