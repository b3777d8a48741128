use super::EffectSettings;
use glam::Vec4;

/// Brightness, contrast, saturation and hue, then a full 3×4 colour matrix (rows of
/// `[r, g, b, offset]`), in linear light. Applied as: matrix × (hue ∘ saturation ∘ contrast ∘
/// brightness)(c). Negative results are kept (a later effect or the output clamp decides).
#[derive(Clone, Debug, PartialEq)]
pub struct ColorCorrection {
    /// Whether the effect runs; a disabled one costs nothing.
    pub enabled: bool,
    /// Added to every channel.
    pub brightness: f32,
    /// Scales the distance from mid-grey 0.18.
    pub contrast: f32,
    /// 0 = greyscale, 1 = unchanged, > 1 = more saturated (about Rec. 709 luminance).
    pub saturation: f32,
    /// Rotation about the grey axis, radians.
    pub hue: f32,
    /// Applied last: output channel i = row i · (r, g, b, 1).
    pub matrix: [Vec4; 3],
}

impl ColorCorrection {
    /// The matrix that leaves the colour unchanged.
    pub const IDENTITY_MATRIX: [Vec4; 3] = [Vec4::X, Vec4::Y, Vec4::Z];

    /// A "day for night" grade: darker, desaturated, shifted to blue.
    pub fn day_for_night() -> Self {
        Self {
            brightness: 0.0,
            contrast: 1.1,
            saturation: 0.45,
            hue: 0.0,
            matrix: [
                Vec4::new(0.30, 0.05, 0.05, 0.0),
                Vec4::new(0.05, 0.35, 0.10, 0.0),
                Vec4::new(0.10, 0.15, 0.70, 0.005),
            ],
            ..Self::default()
        }
    }
}

impl Default for ColorCorrection {
    fn default() -> Self {
        Self {
            enabled: true,
            brightness: 0.0,
            contrast: 1.0,
            saturation: 1.0,
            hue: 0.0,
            matrix: Self::IDENTITY_MATRIX,
        }
    }
}

impl EffectSettings for ColorCorrection {}
