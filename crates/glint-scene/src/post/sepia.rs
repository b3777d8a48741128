use super::EffectSettings;

/// The classic sepia matrix, blended with the input by `amount`.
#[derive(Clone, Debug, PartialEq)]
pub struct Sepia {
    pub enabled: bool,
    pub amount: f32,
}

impl Default for Sepia {
    fn default() -> Self {
        Self {
            enabled: true,
            amount: 1.0,
        }
    }
}

impl EffectSettings for Sepia {}
