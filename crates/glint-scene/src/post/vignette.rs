use super::EffectSettings;

/// Darkens towards the corners: factor = 1 − intensity × smoothstep(radius, radius + softness, r)
/// with r the distance from the centre in units of the half-diagonal.
#[derive(Clone, Debug, PartialEq)]
pub struct Vignette {
    /// Whether the effect runs; a disabled one costs nothing.
    pub enabled: bool,
    /// Darkening where the ramp is complete: 0 none, 1 black.
    pub intensity: f32,
    /// Distance from the centre, in half-diagonals, where the darkening begins.
    pub radius: f32,
    /// Width of the ramp beyond `radius`, in half-diagonals (0: a hard edge).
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
