use super::EffectSettings;

/// Darkens towards the corners: factor = 1 − intensity × smoothstep(radius, radius + softness, r)
/// with r the distance from the centre in units of the half-diagonal.
#[derive(Clone, Debug, PartialEq)]
pub struct Vignette {
    pub enabled: bool,
    pub intensity: f32,
    pub radius: f32,
    pub softness: f32,
}

impl Default for Vignette {
    fn default() -> Self {
        Self {
            enabled: true,
            intensity: 0.5,
            radius: 0.5,
            softness: 0.5,
        }
    }
}

impl Vignette {
    /// The softness used: not negative.
    pub fn softness(&self) -> f32 {
        self.softness.max(0.0)
    }
}

impl EffectSettings for Vignette {}
