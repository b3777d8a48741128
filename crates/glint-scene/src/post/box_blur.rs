use super::{EffectSettings, MAX_BLUR_RADIUS};

/// Box blur. `radius = 0` is the simple 4-sample filter: the average of four bilinear samples
/// at (±½, ±½) texel, i.e. the 3×3 kernel [1 2 1]ᵀ[1 2 1] / 16. `radius ≥ 1` averages the
/// (2r+1)² box, run as a horizontal and a vertical pass.
#[derive(Clone, Debug, PartialEq)]
pub struct BoxBlur {
    /// Whether the effect runs; a disabled one costs nothing.
    pub enabled: bool,
    /// Box half-width in pixels (taps each side of the centre); 0 is the 4-sample filter.
    pub radius: u32,
}

impl Default for BoxBlur {
    fn default() -> Self {
        Self {
            enabled: true,
            radius: 0,
        }
    }
}

impl BoxBlur {
    /// The radius used: at most [`MAX_BLUR_RADIUS`].
    pub fn radius(&self) -> u32 {
        self.radius.min(MAX_BLUR_RADIUS)
    }
}

impl EffectSettings for BoxBlur {}
