use super::EffectSettings;

/// Rec. 709 luminance in linear light, blended with the input by `amount`.
#[derive(Clone, Debug, PartialEq)]
pub struct Greyscale {
    pub enabled: bool,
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
