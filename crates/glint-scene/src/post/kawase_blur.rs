use super::{EffectSettings, finite_or};

/// The dual-filter Kawase blur: `iterations` half-size downsamples of 5 bilinear taps each (the
/// centre and four diagonal corners `offset` texels out), then as many upsamples of 8 taps back to
/// full size. A wide, smooth blur for a few cheap passes at falling resolution: the usual choice
/// for frosted-glass UI backgrounds and for bloom in many engines. The blur's width roughly
/// doubles with each iteration.
#[derive(Clone, Debug, PartialEq)]
pub struct KawaseBlur {
    /// Whether the effect runs; a disabled one costs nothing.
    pub enabled: bool,
    /// Downsample (and upsample) steps, 1 to 6.
    pub iterations: u32,
    /// Spread of the taps in texels of each pass's input (0 to 8; 1 is the classic filter).
    pub offset: f32,
}

impl Default for KawaseBlur {
    fn default() -> Self {
        Self {
            enabled: true,
            iterations: 3,
            offset: 1.0,
        }
    }
}

impl KawaseBlur {
    /// Steps each way: 1 to 6.
    pub fn iterations(&self) -> u32 {
        self.iterations.clamp(1, 6)
    }

    /// The tap spread: finite, 0 to 8 texels.
    pub fn offset(&self) -> f32 {
        finite_or(self.offset, 1.0).clamp(0.0, 8.0)
    }
}

impl EffectSettings for KawaseBlur {}
