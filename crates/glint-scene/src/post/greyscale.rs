use super::EffectSettings;

/// Rec. 709 luminance in linear light, blended with the input by `amount`.
#[derive(Clone, Debug, PartialEq)]
pub struct Greyscale {
    /// Whether the effect runs; a disabled one costs nothing.
    pub enabled: bool,
    /// Blend towards the luminance: 0 leaves the input, 1 is fully grey.
    pub amount: f32,
}

impl Default for Greyscale {
    fn default() -> Self {
        Self {
            enabled: true,
            amount: 1.0,
        }
    }
}

impl EffectSettings for Greyscale {}
