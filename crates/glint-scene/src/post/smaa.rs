use super::{EffectSettings, finite_or};

/// Subpixel morphological anti-aliasing, SMAA 1× (Jimenez et al. 2012): finds edges by luma
/// contrast (with local contrast adaptation), follows each edge to its ends, reads from the
/// crossing edges there which shape (L, Z or U) the aliased step comes from, and blends each
/// pixel along the edge with its neighbour across it by the area the reconstructed line covers.
/// Place it after the tonemap, on display-referred colour in [0, 1].
///
/// Luma is FXAA's: the square root of the Rec. 709 luminance, clamped to [0, 1].
#[derive(Clone, Debug, PartialEq)]
pub struct Smaa {
    /// Whether the effect runs; a disabled one costs nothing.
    pub enabled: bool,
    /// Luma step between two neighbours that makes an edge.
    pub threshold: f32,
    /// Local contrast adaptation: an edge is dropped where a neighbouring step is more than this
    /// many times as strong (the weaker edge of a double edge is then no edge of its own).
    pub local_contrast: f32,
    /// Pixels searched each way along an edge for its ends (1 to [`Smaa::MAX_SEARCH_STEPS`]);
    /// an end further away counts as no step there.
    pub search_steps: u32,
}

impl Default for Smaa {
    fn default() -> Self {
        Self {
            enabled: true,
            threshold: 0.1,
            local_contrast: 2.0,
            search_steps: 32,
        }
    }
}

impl Smaa {
    /// The most pixels searched each way along an edge.
    pub const MAX_SEARCH_STEPS: u32 = 64;

    /// The threshold used: in [1/256, 1].
    pub fn threshold(&self) -> f32 {
        finite_or(self.threshold, 0.1).clamp(1.0 / 256.0, 1.0)
    }

    /// The local contrast factor used: in [1, 64].
    pub fn local_contrast(&self) -> f32 {
        finite_or(self.local_contrast, 2.0).clamp(1.0, 64.0)
    }

    /// The search steps used: in [1, `MAX_SEARCH_STEPS`].
    pub fn search_steps(&self) -> u32 {
        self.search_steps.clamp(1, Self::MAX_SEARCH_STEPS)
    }
}

impl EffectSettings for Smaa {}
