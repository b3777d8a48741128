//! Fusion: a run of consecutive per-pixel effects becomes one generated shader that loads the
//! pixel once, applies each effect's function in stack order and writes once. The program (the
//! list of effect kinds) is the shader variant; parameters are uniforms.

use std::fmt;
use std::hash::{Hash, Hasher};
use std::sync::Arc;

use glam::Vec4;
use glint_scene::lut::Lut3d;
use glint_scene::post::PostEffect;

use super::ParamContext;
use super::color;

/// The most `vec4` parameters and LUTs one fused pass holds; longer runs split.
pub const MAX_PARAMS: usize = 56;
pub const MAX_LUTS: usize = 4;

/// One effect of a fused pass.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct FusedStep {
    /// Index in the camera's stack.
    pub effect: usize,
    pub name: &'static str,
    /// For a custom effect: its function name and source.
    pub custom: Option<(String, Arc<str>)>,
}

/// A fused per-pixel pass: its steps and whether it writes the final output (then it closes
/// with the default clamp to [0, 1]).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct FusedProgram {
    pub steps: Vec<FusedStep>,
    pub to_output: bool,
}

pub fn source_hash(s: &str) -> usize {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    s.hash(&mut h);
    h.finish() as usize
}

/// How many `vec4` parameters an effect's function takes.
pub fn param_count(effect: &PostEffect) -> usize {
    match effect {
        PostEffect::ColorCorrection(_) => 4,
        PostEffect::ColorGrade(_) => 3,
        PostEffect::ColorReplace(_) => 2,
        _ => 1,
    }
}

impl FusedProgram {
    pub fn new(run: &[(usize, &PostEffect)], to_output: bool) -> (Self, Vec<Arc<Lut3d>>) {
        let mut luts = Vec::new();
        let steps = run
            .iter()
            .map(|&(effect, e)| {
                if let PostEffect::ColorGrade(g) = e {
                    luts.push(g.lut.clone());
                }
                FusedStep {
                    effect,
                    name: e.name(),
                    custom: match e {
                        PostEffect::Custom(c) => Some((c.function.clone(), c.wgsl.clone())),
                        _ => None,
                    },
                }
            })
            .collect();
        (Self { steps, to_output }, luts)
    }

    /// The generated WGSL.
    pub fn source(&self, stack: &glint_scene::PostStack) -> String {
        let mut src = String::from(include_str!("common.wgsl"));
        let mut included: Vec<&'static str> = Vec::new();
        let mut body = String::new();
        let mut slot = 0;
        let mut lut = 0;
        for step in &self.steps {
            let Some(effect) = stack.effects.get(step.effect) else {
                continue;
            };
            let p = |k: usize| format!("u.p[{}]", slot + k);
            let call = match effect {
                PostEffect::ColorGrade(_) => {
                    src.push_str(&format!(
                        "@group(0) @binding({}) var lut{lut}: texture_3d<f32>;\n",
                        5 + lut
                    ));
                    let c = format!("fx_color_grade(lut{lut}, c, {}, {}, {})", p(0), p(1), p(2));
                    lut += 1;
                    c
                }
                PostEffect::Custom(custom) => {
                    if !src.contains(&*custom.wgsl) {
                        src.push_str(&custom.wgsl);
                        src.push('\n');
                    }
                    format!("{}(c, uv, {})", custom.function, p(0))
                }
                _ => {
                    let args: Vec<String> = (0..param_count(effect)).map(p).collect();
                    format!(
                        "fx_{}(c, uv, px, {})",
                        color::function_name(effect),
                        args.join(", ")
                    )
                }
            };
            let file = color::wgsl(effect);
            if !included.contains(&step.name) {
                included.push(step.name);
                src.push_str(file);
                src.push('\n');
            }
            body.push_str(&format!("    c = {call};\n"));
            slot += param_count(effect);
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
        let mut p = Vec::new();
        for step in &self.steps {
            if let Some(effect) = cx.stack.effects.get(step.effect) {
                p.extend(color::params(effect, cx));
            }
        }
        p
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
