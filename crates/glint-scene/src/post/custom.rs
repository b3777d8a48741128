use std::sync::Arc;

use super::EffectSettings;
use glam::Vec4;

/// A user effect: a WGSL function `fn NAME(c: vec4<f32>, uv: vec2<f32>, p: vec4<f32>) -> vec4<f32>`
/// of the colour, the UV and four parameters. It fuses with neighbouring per-pixel effects.
#[derive(Clone, Debug, PartialEq)]
pub struct CustomEffect {
    /// Whether the effect runs; a disabled one costs nothing.
    pub enabled: bool,
    /// The WGSL function's name (a valid identifier, unique in the stack's source).
    pub function: String,
    /// WGSL source defining `function` (and any helpers it needs).
    pub wgsl: Arc<str>,
    /// The four parameters, passed to the function as `p`.
    pub params: Vec4,
}

impl EffectSettings for CustomEffect {}
