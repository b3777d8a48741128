use glam::Vec3;

/// A light infinitely far away, shining along `direction` (from the light towards the scene).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DirectionalLight {
    pub direction: Vec3,
    pub color: Vec3,
    pub intensity: f32,
}

impl Default for DirectionalLight {
    fn default() -> Self {
        Self {
            direction: Vec3::new(-0.3, -1.0, -0.2),
            color: Vec3::ONE,
            intensity: 1.0,
        }
    }
}

/// A point light at its entity's `Transform` translation.
///
/// Radiance at distance d: `color × intensity / max(d², MIN_DISTANCE²) × window(d)`, where
/// `window(d) = clamp(1 − (d / range)⁴, 0, 1)²` fades the light smoothly to exactly zero at
/// `range` (use `f32::INFINITY` for no cut-off). The `MIN_DISTANCE` floor keeps a light that
/// touches a surface finite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLight {
    pub color: Vec3,
    pub intensity: f32,
    pub range: f32,
}

impl PointLight {
    /// Distance below which inverse-square falloff stops growing (1 cm in scene units of metres).
    pub const MIN_DISTANCE: f32 = 0.01;
}

impl Default for PointLight {
    fn default() -> Self {
        Self {
            color: Vec3::ONE,
            intensity: 10.0,
            range: 20.0,
        }
    }
}

/// Light that reaches everything equally; scaled by each material's `ambient` factor. All
/// `AmbientLight` components in a world add up.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AmbientLight {
    pub color: Vec3,
    pub intensity: f32,
}

impl Default for AmbientLight {
    fn default() -> Self {
        Self {
            color: Vec3::ONE,
            intensity: 1.0,
        }
    }
}
