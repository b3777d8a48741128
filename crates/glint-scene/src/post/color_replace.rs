use super::EffectSettings;
use glam::Vec3;

/// Replaces colours within `tolerance` (RGB distance) of `source` by `replacement`, fading out
/// over `softness` beyond the tolerance.
#[derive(Clone, Debug, PartialEq)]
pub struct ColorReplace {
    pub enabled: bool,
    pub source: Vec3,
    pub tolerance: f32,
    pub softness: f32,
    pub replacement: Vec3,
}

impl Default for ColorReplace {
    fn default() -> Self {
        Self {
            enabled: true,
            source: Vec3::new(1.0, 0.0, 0.0),
            tolerance: 0.3,
            softness: 0.1,
            replacement: Vec3::new(0.0, 0.0, 1.0),
        }
    }
}

impl ColorReplace {
    /// The tolerance used: not negative.
    pub fn tolerance(&self) -> f32 {
        self.tolerance.max(0.0)
    }

    /// The softness used: not negative.
    pub fn softness(&self) -> f32 {
        self.softness.max(0.0)
    }
}

impl EffectSettings for ColorReplace {}
