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

/// Bloom: bright-pass (threshold with a soft knee) from the HDR scene to ¼ size (a Karis average
/// per 2×2 block, then a tent over 8×8 pixels), a chain of `levels` mips each taken
/// with a wide 13-tap filter, summed back up with bilinear upsamples and blended onto the scene.
/// Where the chain's own filters blur less than the Gaussian of `sigma` asks, a small blur on a
/// level makes up the variance (see [`Bloom::level_blur`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Bloom {
    /// Whether the effect runs; a disabled one costs nothing.
    pub enabled: bool,
    /// Bright-pass threshold on a pixel's brightest channel (linear HDR).
    pub threshold: f32,
    /// Width of the soft knee below the threshold, as a fraction of it.
    pub knee: f32,
    /// Weight of the bloom in the blend (see `blend`).
    pub intensity: f32,
    /// Mip levels from ¼ size down (1 to 8).
    pub levels: u32,
    /// Level l blurs by a Gaussian of σ·2^(l+1) pixels more than the level above it. The chain's
    /// own filters already blur by about σ = 1.55 per level, so smaller values change nothing.
    pub sigma: f32,
    /// How the bloom is combined with the scene.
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
    /// Mip levels from ¼ size down: 1 to 8.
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

    /// Variance, in full-resolution pixels², of the prefilter: a 2×2 box, then a \[1,3,3,1\]²/64 tent
    /// over 2×2 blocks.
    pub const PREFILTER_VARIANCE: f64 = 0.25 + 3.0;
    /// Variance, in texels² of the level taken, of one 13-tap downsample (1.75 source texels²).
    pub const DOWN_VARIANCE: f64 = 1.75 / 4.0;
    /// Variance of a bilinear upsample, in texels² of the coarser level.
    pub const UP_VARIANCE: f64 = 1.0 / 6.0;

    /// The blur level `level` needs on top of the chain's own filters, as a separable
    /// [a, 1 − 2a, a] at ±`spacing` whole texels of that level: (a, spacing). a = 0 needs none.
    ///
    /// The ideal level l is a Gaussian of variance σ² Σ_{k≤l} 4^(k+1) pixels²; each level's
    /// variance step is split between the chain's filters and this blur (variance 2 a spacing²).
    /// Whole-texel taps read texels rather than between them; the spacing widens only where a
    /// would pass ¼ (σ above about 2.2).
    pub fn level_blur(&self, level: u32) -> (f64, u32) {
        let s2 = (self.sigma.max(0.0) as f64).powi(2);
        let texel = 4.0 * 2f64.powi(level as i32);
        let missing = if level == 0 {
            // The prefilter and the final upsample to full resolution.
            (4.0 * s2 - Self::PREFILTER_VARIANCE) / (texel * texel) - Self::UP_VARIANCE
        } else {
            s2 / 4.0 - Self::DOWN_VARIANCE - Self::UP_VARIANCE
        };
        let missing = missing.clamp(0.0, 1e6);
        let spacing = (2.0 * missing).sqrt().ceil().max(1.0);
        (missing / (2.0 * spacing * spacing), spacing as u32)
    }
}

impl EffectSettings for Bloom {}

#[cfg(test)]
mod tests {
    use super::*;

    /// The make-up blur supplies exactly the variance the chain's filters leave missing, with
    /// non-negative weights, and nothing where the filters are already wide enough.
    #[test]
    fn level_blur_makes_up_the_missing_variance() {
        for sigma in [0.0, 1.0, 1.5, 2.0, 3.0, 8.0, 40.0] {
            let b = Bloom {
                sigma,
                ..Default::default()
            };
            for level in 0..8 {
                let (a, spacing) = b.level_blur(level);
                assert!(
                    (0.0..=0.25).contains(&a),
                    "σ {sigma} level {level}: a = {a}"
                );
                assert!(spacing >= 1);
                let s2 = f64::from(sigma).powi(2);
                let texel = 4.0 * 2f64.powi(level as i32);
                let chain = if level == 0 {
                    (Bloom::PREFILTER_VARIANCE + Bloom::UP_VARIANCE * texel * texel)
                        / (texel * texel)
                } else {
                    Bloom::DOWN_VARIANCE + Bloom::UP_VARIANCE
                };
                let wanted = if level == 0 {
                    4.0 * s2 / (texel * texel)
                } else {
                    s2 / 4.0
                };
                let blur = 2.0 * a * f64::from(spacing).powi(2);
                let expected = (wanted - chain).max(0.0);
                assert!(
                    (blur - expected).abs() < 1e-9,
                    "σ {sigma} level {level}: blur {blur}, missing {expected}"
                );
            }
        }
    }
}
