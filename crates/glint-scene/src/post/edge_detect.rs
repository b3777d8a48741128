use super::EffectSettings;
use glam::Vec3;

/// Sobel edge detection on luminance (and optionally depth): pixels whose gradient exceeds
/// `threshold` blend towards `color`.
#[derive(Clone, Debug, PartialEq)]
pub struct EdgeDetect {
    /// Whether the effect runs; a disabled one costs nothing.
    pub enabled: bool,
    /// Sobel magnitude of luminance where a pixel starts to count as an edge (fully at 1.25 × it).
    pub threshold: f32,
    /// RGB colour that edge pixels blend towards.
    pub color: Vec3,
    /// Also detect edges in linear depth (gradient relative to depth).
    pub use_depth: bool,
    /// Sobel magnitude of linear depth, relative to the pixel's depth, where a
    /// pixel starts to count as an edge (fully at 1.25 × it).
    pub depth_threshold: f32,
}

impl Default for EdgeDetect {
    fn default() -> Self {
        Self {
            enabled: true,
            threshold: 0.2,
            color: Vec3::ZERO,
            use_depth: false,
            depth_threshold: 0.1,
        }
    }
}

impl EdgeDetect {
    /// The luminance threshold used: not negative.
    pub fn threshold(&self) -> f32 {
        self.threshold.max(0.0)
    }

    /// The depth threshold used: not negative.
    pub fn depth_threshold(&self) -> f32 {
        self.depth_threshold.max(0.0)
    }
}

impl EffectSettings for EdgeDetect {}
