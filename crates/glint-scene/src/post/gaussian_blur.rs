use super::{EffectSettings, MAX_BLUR_RADIUS};

/// Separable Gaussian: `sigma` in pixels, taps out to `extent` × sigma, run `repeat` times.
#[derive(Clone, Debug, PartialEq)]
pub struct GaussianBlur {
    /// Whether the effect runs; a disabled one costs nothing.
    pub enabled: bool,
    /// Standard deviation in pixels; not positive or not finite means no blur.
    pub sigma: f32,
    /// Kernel half-width in sigmas (the quality knob: 3 keeps 99.7 % of the weight).
    pub extent: f32,
    /// How many times the blur runs (1 to 16).
    pub repeat: u32,
}

impl Default for GaussianBlur {
    fn default() -> Self {
        Self {
            enabled: true,
            sigma: 2.0,
            extent: 3.0,
            repeat: 1,
        }
    }
}

impl GaussianBlur {
    /// Passes run: 1 to 16.
    pub fn repeat(&self) -> u32 {
        self.repeat.clamp(1, 16)
    }

    /// Taps each side of the centre: `extent` σ rounded up, at most [`MAX_BLUR_RADIUS`]; 0 (no
    /// blur) for a σ that is not positive and finite.
    pub fn radius(&self) -> u32 {
        gaussian_radius(self.sigma, self.extent)
    }
}

/// Taps each side of the centre of a Gaussian of `sigma` pixels cut at `extent` σ (bloom's blur
/// uses it too).
pub fn gaussian_radius(sigma: f32, extent: f32) -> u32 {
    if !sigma.is_finite() || sigma <= 0.0 {
        return 0;
    }
    ((sigma * extent.max(0.0)).ceil() as u32).min(MAX_BLUR_RADIUS)
}

impl EffectSettings for GaussianBlur {}
