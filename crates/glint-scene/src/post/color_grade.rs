use std::sync::Arc;

use super::{EffectSettings, finite_or};
use crate::lut::Lut3d;

/// Colour grading through a 3D LUT (trilinear), blended with the input by `strength`.
#[derive(Clone, Debug, PartialEq)]
pub struct ColorGrade {
    pub enabled: bool,
    pub lut: Arc<Lut3d>,
    pub strength: f32,
}

impl ColorGrade {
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
