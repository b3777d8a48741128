//! Fusion: a run of consecutive per-pixel effects becomes one generated shader that loads the
//! pixel once, applies each effect's function in stack order and writes once. The program (the
//! list of effect kinds) is the shader variant; parameters are uniforms.
//!
//! A neighbourhood effect whose last pass is per-pixel given its own targets (bloom's composite,
//! depth of field's composite) hands that pass over as the program's [`FusedHead`]: the head
//! computes the pixel in place of the load, so the colour effects and the tonemap after it cost
//! no pass of their own.

use std::fmt;
use std::hash::{Hash, Hasher};
use std::sync::Arc;

use glam::Vec4;
use glint_scene::PostStack;
use glint_scene::lut::Lut3d;

use super::{AnyFused, GpuSide, ParamContext, RunStep, Shader, gpu};

/// The most `vec4` parameters and LUTs one fused pass holds; longer runs split.
pub const MAX_PARAMS: usize = super::PARAM_VEC4S;
/// The most 3D LUTs one fused pass binds.
pub const MAX_LUTS: usize = 4;

/// One effect of a fused pass (what else shapes its shader is in the plan's key).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct FusedStep {
    /// Index in the camera's stack.
    pub effect: usize,
    /// The effect's name.
    pub name: &'static str,
}

/// The per-pixel last pass of a neighbourhood effect, at the head of a fused program:
/// `fn FUNCTION(pos: vec2<f32>) -> vec4<f32>` in the effect's shader, reading the pass's inputs
/// (t0..t3) and its effect's parameter struct at slot 0 (`name_params(0u)`).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct FusedHead {
    /// The pass's name (the fused pass takes it).
    pub name: &'static str,
    /// The effect's shader, which defines the function.
    pub shader: Shader,
    /// The name of its WGSL function (`fn FUNCTION(pos: vec2<f32>) -> vec4<f32>`).
    pub function: &'static str,
    /// Index in the camera's stack, and the stage its uniforms are asked for.
    pub effect: usize,
    /// Which of the effect's passes it is, for its uniforms.
    pub stage: u8,
}

impl FusedHead {
    /// Its effect's parameter layout, in `stack` (none if the stack has no such effect).
    pub fn layout(&self, stack: &PostStack) -> Option<super::params::ParamLayout> {
        super::passes_layout(stack, self.effect)
    }

    /// How many `vec4`s of the uniform block its parameters take (the steps' start after them).
    pub fn param_count(&self, stack: &PostStack) -> usize {
        self.layout(stack).map_or(0, |l| l.vec4s())
    }
}

/// A fused per-pixel pass: its head (if a neighbourhood effect's last pass leads it), its steps
/// and whether it writes the final output (then it closes with the default clamp to [0, 1]).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct FusedProgram {
    /// The neighbourhood effect's last pass that leads it, if any.
    pub head: Option<FusedHead>,
    /// The per-pixel effects it applies, in stack order.
    pub steps: Vec<FusedStep>,
    /// Writes the camera's output, closing with the default clamp to [0, 1].
    pub to_output: bool,
    /// Writes FXAA's luma (`fxaa_luma`) to alpha, for the FXAA pass that reads this pass's
    /// target: FXAA then gathers four lumas in one fetch and takes the mean of two in one
    /// bilinear tap.
    pub luma_alpha: bool,
}

/// A hash of a string, for a structure key (a custom effect's name and source): equal strings
/// hash equal within one process, which is all a plan key needs.
pub fn source_hash(s: &str) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    s.hash(&mut h);
    h.finish()
}

impl FusedProgram {
    /// The program of `head` then `run`, and the LUTs its steps sample, in binding order.
    pub fn new(
        head: Option<FusedHead>,
        run: &[RunStep],
        to_output: bool,
    ) -> (Self, Vec<Arc<Lut3d>>) {
        let luts = run
            .iter()
            .filter_map(|(_, _, f)| f.lut().cloned())
            .collect();
        let steps = run
            .iter()
            .map(|&(effect, e, _)| FusedStep {
                effect,
                name: e.name(),
            })
            .collect();
        (
            Self {
                head,
                steps,
                to_output,
                luma_alpha: false,
            },
            luts,
        )
    }

    /// The fused effects of this pass in `stack`, in order.
    fn effects<'a>(&self, stack: &'a PostStack) -> impl Iterator<Item = &'a dyn AnyFused> {
        self.steps
            .iter()
            .filter_map(|step| match stack.effects.get(step.effect).map(gpu) {
                Some(GpuSide::Fused(f)) => Some(f),
                _ => None,
            })
    }

    /// The generated WGSL of the pass.
    pub fn source(&self, stack: &PostStack) -> String {
        let mut src = String::from(super::COMMON_WGSL);
        if let Some(head) = &self.head {
            if let Some(layout) = head.layout(stack) {
                src.push_str(&layout.wgsl());
            }
            src.push_str(head.shader.wgsl);
            src.push('\n');
        }
        let body = self.functions(stack, &mut src, |k| {
            format!("@group(0) @binding({})", 5 + k)
        });
        src.push_str(
            "\n@fragment\nfn fs_main(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {\n    \
             let px = vec2<u32>(pos.xy);\n    let uv = pos.xy * u.out_size.zw;\n",
        );
        match &self.head {
            Some(head) => src.push_str(&format!(
                "    var c = sanitize({}(pos.xy));\n",
                head.function
            )),
            None => src.push_str("    var c = sanitize(load0(vec2<i32>(pos.xy)));\n"),
        }
        src.push_str(&body);
        src.push_str(self.closing());
        src
    }

    /// The program as `fn close_pixel(hdr: vec4<f32>, pos: vec2<f32>) -> vec4<f32>`, for the lit
    /// pass to run on each shaded fragment ([`super::closes_in_lit`]): its uniform block at
    /// group 2, binding 0, its LUTs after it. A program with a head has no such form.
    pub fn pixel_function(&self, stack: &PostStack) -> String {
        assert!(
            self.head.is_none(),
            "a head reads textures the lit pass has not written"
        );
        let mut src = String::from(include_str!("pixel.wgsl"));
        src.push_str("@group(2) @binding(0) var<uniform> u: PostUniforms;\n");
        let body = self.functions(stack, &mut src, |k| {
            format!("@group(2) @binding({})", 1 + k)
        });
        src.push_str(
            "\nfn close_pixel(hdr: vec4<f32>, pos: vec2<f32>) -> vec4<f32> {\n    \
             let px = vec2<u32>(pos);\n    let uv = pos * u.out_size.zw;\n    \
             var c = sanitize(hdr);\n",
        );
        src.push_str(&body);
        src.push_str(self.closing());
        src
    }

    /// Appends the effects' parameter structs and functions (each once) and their LUT
    /// declarations (`binding(k)` places the k-th) to `src`; returns the body that applies them
    /// to `c` in order, each reading its parameters from its slot of `u.p`.
    fn functions(
        &self,
        stack: &PostStack,
        src: &mut String,
        binding: impl Fn(usize) -> String,
    ) -> String {
        let mut included: Vec<&str> = Vec::new();
        let mut structs: Vec<&str> = Vec::new();
        let mut body = String::new();
        let mut slot = self.head.as_ref().map_or(0, |h| h.param_count(stack));
        let mut lut = 0;
        for effect in self.effects(stack) {
            let layout = effect.layout();
            if !structs.contains(&layout.name) {
                structs.push(layout.name);
                src.push_str(&layout.wgsl());
            }
            let params = format!("{}({slot}u)", layout.reader());
            let lut_name = effect.lut().map(|_| {
                src.push_str(&format!(
                    "{} var lut{lut}: texture_3d<f32>;\n",
                    binding(lut)
                ));
                lut += 1;
                format!("lut{}", lut - 1)
            });
            let wgsl = effect.wgsl();
            if !included.contains(&wgsl) {
                included.push(wgsl);
                src.push_str(wgsl);
                src.push('\n');
            }
            body.push_str(&format!(
                "    c = {};\n",
                effect.call(&params, lut_name.as_deref())
            ));
            slot += effect.param_count();
        }
        body
    }

    /// The end of the function: the output clamp where the program writes the output.
    fn closing(&self) -> &'static str {
        if self.to_output {
            "    c = sanitize(c);\n    c = vec4<f32>(clamp(c.rgb, vec3<f32>(0.0), vec3<f32>(1.0)), 1.0);\n    return c;\n}\n"
        } else if self.luma_alpha {
            "    c = sanitize(c);\n    return vec4<f32>(c.rgb, fxaa_luma(c));\n}\n"
        } else {
            "    c = sanitize(c);\n    return c;\n}\n"
        }
    }

    /// This frame's parameters: the head's, then the steps' in order.
    pub fn params(&self, cx: &ParamContext) -> Vec<Vec4> {
        let mut params = Vec::new();
        if let Some(head) = &self.head
            && let Some(GpuSide::Passes(e)) = cx.stack.effects.get(head.effect).map(gpu)
        {
            params = e.packed_uniforms(head.stage, cx);
        }
        params.extend(self.effects(cx.stack).flat_map(|f| f.packed_params(cx)));
        params
    }
}

impl fmt::Display for FusedProgram {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let names: Vec<&str> = self
            .head
            .iter()
            .map(|h| h.name)
            .chain(self.steps.iter().map(|s| s.name))
            .collect();
        let closing = if self.to_output {
            "clamp, sRGB"
        } else if self.luma_alpha {
            "luma"
        } else {
            ""
        };
        match (names.is_empty(), closing.is_empty()) {
            (_, true) => write!(f, "{}", names.join(" → ")),
            (true, false) => write!(f, "{closing}"),
            (false, false) => write!(f, "{} → {closing}", names.join(" → ")),
        }
    }
}
