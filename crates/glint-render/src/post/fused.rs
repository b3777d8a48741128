//! Fusion: a run of consecutive per-pixel effects becomes one generated shader that loads the
//! pixel once, applies each effect's function in stack order and writes once. The program (the
//! list of effect kinds) is the shader variant; parameters are uniforms.

use std::fmt;
use std::hash::{Hash, Hasher};
use std::sync::Arc;

use glam::Vec4;
use glint_scene::PostStack;
use glint_scene::lut::Lut3d;

use super::{FusedEffect, GpuSide, ParamContext, RunStep, gpu};

/// The most `vec4` parameters and LUTs one fused pass holds; longer runs split.
pub const MAX_PARAMS: usize = super::PARAM_VEC4S;
pub const MAX_LUTS: usize = 4;

/// One effect of a fused pass (what else shapes its shader is in the plan's key).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct FusedStep {
    /// Index in the camera's stack.
    pub effect: usize,
    pub name: &'static str,
}

/// A fused per-pixel pass: its steps and whether it writes the final output (then it closes
/// with the default clamp to [0, 1]).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct FusedProgram {
    pub steps: Vec<FusedStep>,
    pub to_output: bool,
}

/// A hash of a string, for a structure key (a custom effect's name and source): equal strings
/// hash equal within one process, which is all a plan key needs.
pub fn source_hash(s: &str) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    s.hash(&mut h);
    h.finish()
}

impl FusedProgram {
    pub fn new(run: &[RunStep], to_output: bool) -> (Self, Vec<Arc<Lut3d>>) {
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
        (Self { steps, to_output }, luts)
    }

    /// The fused effects of this pass in `stack`, in order.
    fn effects<'a>(&self, stack: &'a PostStack) -> impl Iterator<Item = &'a dyn FusedEffect> {
        self.steps
            .iter()
            .filter_map(|step| match stack.effects.get(step.effect).map(gpu) {
                Some(GpuSide::Fused(f)) => Some(f),
                _ => None,
            })
    }

    /// The generated WGSL.
    pub fn source(&self, stack: &PostStack) -> String {
        let mut src = String::from(include_str!("common.wgsl"));
        let mut included: Vec<&str> = Vec::new();
        let mut body = String::new();
        let mut slot = 0;
        let mut lut = 0;
        for effect in self.effects(stack) {
            let params: Vec<String> = (0..effect.param_count())
                .map(|k| format!("u.p[{}]", slot + k))
                .collect();
            let lut_name = effect.lut().map(|_| {
                src.push_str(&format!(
                    "@group(0) @binding({}) var lut{lut}: texture_3d<f32>;\n",
                    5 + lut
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
        src.push_str(
            "\n@fragment\nfn fs_main(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {\n    \
             let px = vec2<u32>(pos.xy);\n    let uv = pos.xy * u.out_size.zw;\n    \
             var c = sanitize(load0(vec2<i32>(pos.xy)));\n",
        );
        src.push_str(&body);
        if self.to_output {
            src.push_str("    c = sanitize(c);\n    c = vec4<f32>(clamp(c.rgb, vec3<f32>(0.0), vec3<f32>(1.0)), 1.0);\n");
        } else {
            src.push_str("    c = sanitize(c);\n");
        }
        src.push_str("    return c;\n}\n");
        src
    }

    /// This frame's parameters, in step order.
    pub fn params(&self, cx: &ParamContext) -> Vec<Vec4> {
        self.effects(cx.stack).flat_map(|f| f.params(cx)).collect()
    }
}

impl fmt::Display for FusedProgram {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let names: Vec<&str> = self.steps.iter().map(|s| s.name).collect();
        let closing = if self.to_output { "clamp, sRGB" } else { "" };
        match (names.is_empty(), self.to_output) {
            (true, _) => write!(f, "{closing}"),
            (false, true) => write!(f, "{} → {closing}", names.join(" → ")),
            (false, false) => write!(f, "{}", names.join(" → ")),
        }
    }
}
