use super::{EffectSettings, finite_or};

/// Scales the colour by 2^stops.
#[derive(Clone, Debug, PartialEq)]
pub struct Exposure {
    pub enabled: bool,
    pub stops: f32,
}

impl Default for Exposure {
    fn default() -> Self {
        Self {
            enabled: true,
            stops: 0.0,
        }
    }
}

impl Exposure {
    /// The stops applied: finite, within ±64 (the colour scales by 2^this).
    pub fn stops(&self) -> f32 {
        finite_or(self.stops, 0.0).clamp(-64.0, 64.0)
    }
}

impl EffectSettings for Exposure {}
