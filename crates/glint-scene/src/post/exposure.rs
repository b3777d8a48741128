use super::{EffectSettings, finite_or};

/// Scales the colour by 2^stops.
#[derive(Clone, Debug, PartialEq)]
pub struct Exposure {
    /// Whether the effect runs; a disabled one costs nothing.
    pub enabled: bool,
    /// Exposure change in stops: the colour scales by 2^stops.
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
        clamp_stops(self.stops)
    }
}

/// Stops of exposure as applied anywhere (this effect, a camera's exposure): 0 where not
/// finite, within ±64.
pub fn clamp_stops(stops: f32) -> f32 {
    finite_or(stops, 0.0).clamp(-64.0, 64.0)
}

impl EffectSettings for Exposure {}
