use super::EffectSettings;

/// How bloom returns to the scene.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum BloomBlend {
    /// scene + intensity × bloom.
    #[default]
    Additive,
    /// mix(scene, bloom, intensity): energy-preserving.
    EnergyPreserving,
}

/// Bloom: bright-pass (threshold with a soft knee) from the HDR scene, a Karis-weighted first
/// downsample to ½ size, a chain of `levels` half-size mips each blurred by a Gaussian, summed
/// back up and blended onto the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Bloom {
    pub enabled: bool,
    pub threshold: f32,
    /// Width of the soft knee below the threshold, as a fraction of it.
    pub knee: f32,
    pub intensity: f32,
    /// Mip levels below ½ size (1 to 8).
    pub levels: u32,
    /// Gaussian sigma, in pixels of each level.
    pub sigma: f32,
    pub blend: BloomBlend,
}

impl Default for Bloom {
    fn default() -> Self {
        Self {
            enabled: true,
            threshold: 1.0,
            knee: 0.5,
            intensity: 0.3,
            levels: 4,
            sigma: 1.5,
            blend: BloomBlend::Additive,
        }
    }
}

impl Bloom {
    /// Mip levels below ½ size: 1 to 8.
    pub fn levels(&self) -> u32 {
        self.levels.clamp(1, 8)
    }

    /// The bright-pass threshold: not negative.
    pub fn threshold(&self) -> f32 {
        self.threshold.max(0.0)
    }

    /// The soft knee as a fraction of the threshold, in [0, 1].
    pub fn knee(&self) -> f32 {
        self.knee.clamp(0.0, 1.0)
    }

    /// The blend weight: not negative.
    pub fn intensity(&self) -> f32 {
        self.intensity.max(0.0)
    }

    /// Each level's Gaussian is cut at this many σ.
    pub const BLUR_EXTENT: f32 = 3.0;
}

impl EffectSettings for Bloom {}
