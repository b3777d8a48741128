use glam::Vec3;

use super::EffectSettings;

/// The colourist's three-way grade, per channel: `gain` scales, `lift` raises the blacks
/// (leaving white where it is), `gamma` bends the mid-tones:
/// `out = max(gain × (x + lift × (1 − x)), 0)^(1 / gamma)` with `x = max(c, 0)`. Meant for
/// display-referred colour, after the tonemap; neutral at lift 0, gamma 1, gain 1.
#[derive(Clone, Debug, PartialEq)]
pub struct LiftGammaGain {
    /// Whether the effect runs; a disabled one costs nothing.
    pub enabled: bool,
    /// Per channel (RGB): the black level, `x + lift × (1 − x)`; 0 is neutral.
    pub lift: Vec3,
    /// Per channel (RGB): the result is raised to the power 1 / gamma; 1 is neutral.
    pub gamma: Vec3,
    /// Per channel (RGB): scales the lifted value; 1 is neutral.
    pub gain: Vec3,
}

impl Default for LiftGammaGain {
    fn default() -> Self {
        Self {
            enabled: true,
            lift: Vec3::ZERO,
            gamma: Vec3::ONE,
            gain: Vec3::ONE,
        }
    }
}

impl LiftGammaGain {
    /// The exponent applied, 1 / gamma per channel: gamma is held to [0.01, 100] (and 1 where it
    /// is not finite), so the power is always defined.
    pub fn exponent(&self) -> Vec3 {
        let g = |v: f32| {
            if v.is_finite() {
                v.clamp(0.01, 100.0)
            } else {
                1.0
            }
        };
        Vec3::new(
            1.0 / g(self.gamma.x),
            1.0 / g(self.gamma.y),
            1.0 / g(self.gamma.z),
        )
    }
}

impl EffectSettings for LiftGammaGain {}
