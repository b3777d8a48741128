use super::{EffectSettings, finite_or};

/// The classic cheap trail: blends the last output with the current frame,
/// `out = mix(current, history, persistence)`. Its history target exists only while this effect
/// is in the stack, and is reset on resize and on camera cuts.
#[derive(Clone, Debug, PartialEq)]
pub struct Afterimage {
    /// Whether the effect runs; a disabled one costs nothing.
    pub enabled: bool,
    /// Weight of the history, in [0, 1).
    pub persistence: f32,
}

impl Default for Afterimage {
    fn default() -> Self {
        Self {
            enabled: true,
            persistence: 0.6,
        }
    }
}

impl Afterimage {
    /// The history's weight, in [0, 0.999] (0 where it is not a number).
    pub fn persistence(&self) -> f32 {
        finite_or(self.persistence, 0.0).clamp(0.0, 0.999)
    }
}

impl EffectSettings for Afterimage {}
