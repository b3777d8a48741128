use super::EffectSettings;
use glam::Vec3;

/// Replaces colours within `tolerance` (RGB distance) of `source` by `replacement`, fading out
/// over `softness` beyond the tolerance.
#[derive(Clone, Debug, PartialEq)]
pub struct ColorReplace {
    /// Whether the effect runs; a disabled one costs nothing.
    pub enabled: bool,
    /// RGB colour to replace.
    pub source: Vec3,
    /// RGB distance from `source` within which colours are fully replaced.
    pub tolerance: f32,
    /// RGB distance beyond `tolerance` over which the replacement fades out (smoothstep).
    pub softness: f32,
    /// RGB colour that replaces them.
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
