use super::{EffectSettings, finite_or};

/// Fast approximate anti-aliasing: finds edges by contrast in luma and blends each edge pixel
/// with its neighbour across the edge, as far as its position along the edge says the true edge
/// crosses it. Place it after the tonemap, on display-referred colour in [0, 1].
///
/// Luma is the square root of the colour's Rec. 709 luminance (clamped to [0, 1]): close to its
/// sRGB encoding, a perceptual scale, so one threshold means the same visible contrast in the
/// shadows and the highlights, at a fraction of the encoding's cost.
#[derive(Clone, Debug, PartialEq)]
pub struct Fxaa {
    /// Whether the effect runs; a disabled one costs nothing.
    pub enabled: bool,
    /// An edge is where the local luma range exceeds this fraction of the brightest luma…
    pub edge_threshold: f32,
    /// …and this absolute luma (so that dark noise is left alone).
    pub edge_threshold_min: f32,
    /// How much sub-pixel detail (a one-pixel speck, a thin wire) is smoothed: 0 none, 1 full.
    pub subpixel: f32,
    /// Steps each way along an edge in search of its ends: longer edges are found at more
    /// cost (1 to [`Fxaa::MAX_SEARCH_STEPS`]).
    pub search_steps: u32,
}

impl Default for Fxaa {
    fn default() -> Self {
        Self {
            enabled: true,
            edge_threshold: 0.125,
            edge_threshold_min: 0.0312,
            subpixel: 0.75,
            search_steps: 8,
        }
    }
}

impl Fxaa {
    /// The most search steps each way along an edge.
    pub const MAX_SEARCH_STEPS: u32 = 16;

    /// The relative threshold used: in [1/64, 1].
    pub fn edge_threshold(&self) -> f32 {
        finite_or(self.edge_threshold, 0.125).clamp(1.0 / 64.0, 1.0)
    }

    /// The absolute threshold used: in [0, 1].
    pub fn edge_threshold_min(&self) -> f32 {
        finite_or(self.edge_threshold_min, 0.0312).clamp(0.0, 1.0)
    }

    /// The sub-pixel amount used: in [0, 1].
    pub fn subpixel(&self) -> f32 {
        finite_or(self.subpixel, 0.75).clamp(0.0, 1.0)
    }

    /// The search steps used: in [1, `MAX_SEARCH_STEPS`].
    pub fn search_steps(&self) -> u32 {
        self.search_steps.clamp(1, Self::MAX_SEARCH_STEPS)
    }

    /// The whole pixels each search step moves, for step `i` (0-based): one for the first five,
    /// then growing, so a few steps reach far along a long edge (8 steps: 11 pixels each way;
    /// 16 steps: 61).
    pub fn step_length(i: u32) -> u32 {
        match i {
            0..=4 => 1,
            5..=8 => 2,
            9..=10 => 4,
            _ => 8,
        }
    }
}

impl EffectSettings for Fxaa {}
