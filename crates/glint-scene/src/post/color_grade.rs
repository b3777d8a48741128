use std::sync::Arc;

use super::{EffectSettings, finite_or};
use crate::lut::Lut3d;

/// Colour grading through a 3D LUT (trilinear), blended with the input by `strength`.
#[derive(Clone, Debug, PartialEq)]
pub struct ColorGrade {
    /// Whether the effect runs; a disabled one costs nothing.
    pub enabled: bool,
    /// The 3D lookup table, sampled trilinearly.
    pub lut: Arc<Lut3d>,
    /// Blend with the input: 0 leaves it, 1 is fully graded (clamped to [0, 1]).
    pub strength: f32,
}

impl ColorGrade {
    /// An enabled grade through `lut` at full strength.
    pub fn new(lut: Lut3d) -> Self {
        Self {
            enabled: true,
            lut: Arc::new(lut),
            strength: 1.0,
        }
    }
}

impl ColorGrade {
    /// The blend with the input, in [0, 1].
    pub fn strength(&self) -> f32 {
        finite_or(self.strength, 1.0).clamp(0.0, 1.0)
    }
}

impl EffectSettings for ColorGrade {}
