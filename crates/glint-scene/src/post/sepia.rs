use super::EffectSettings;

/// The classic sepia matrix, blended with the input by `amount`.
#[derive(Clone, Debug, PartialEq)]
pub struct Sepia {
    /// Whether the effect runs; a disabled one costs nothing.
    pub enabled: bool,
    /// Blend towards the sepia matrix's result: 0 leaves the input, 1 is full sepia.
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
