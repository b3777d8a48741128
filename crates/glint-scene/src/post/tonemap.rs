use super::{EffectSettings, finite_or};

/// The tonemapping curve.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum TonemapOperator {
    /// Clamp to [0, 1]: what closes a stack that has no tonemap.
    #[default]
    None,
    /// c / (1 + c), per channel.
    Reinhard,
    /// Reinhard on luminance with a white point: maps `white` to 1 and keeps hue.
    ReinhardExtended,
    /// Narkowicz's fit of the ACES filmic curve (per channel, input pre-scaled by 0.6).
    AcesFilmic,
}

/// Maps HDR to [0, 1]. Without one in the stack, [`TonemapOperator::None`] closes it.
#[derive(Clone, Debug, PartialEq)]
pub struct Tonemap {
    /// Whether the effect runs; a disabled one costs nothing.
    pub enabled: bool,
    /// The curve applied.
    pub operator: TonemapOperator,
    /// White point for `ReinhardExtended` (linear radiance that maps to 1).
    pub white: f32,
}

impl Default for Tonemap {
    fn default() -> Self {
        Self {
            enabled: true,
            operator: TonemapOperator::AcesFilmic,
            white: 4.0,
        }
    }
}

impl Tonemap {
    /// The white point used: finite and at least 1e-3 (1 where it is not finite).
    pub fn white(&self) -> f32 {
        finite_or(self.white, 1.0).max(1e-3)
    }
}

impl EffectSettings for Tonemap {}
