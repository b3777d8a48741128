//! Lights: [`DirectionalLight`], [`PointLight`], [`SpotLight`] and [`AmbientLight`] components, their
//! [`ShadowSettings`], and the [`NotShadowCaster`] and [`NotShadowReceiver`] markers.

use glam::Vec3;

/// A light infinitely far away, shining along `direction` (from the light towards the scene).
///
/// ```
/// use glint_scene::{DirectionalLight, ShadowFilter, ShadowSettings, glam::Vec3};
///
/// let low_sun = DirectionalLight {
///     direction: Vec3::new(1.0, -0.3, 0.0), // need not be normalised
///     color: Vec3::new(1.0, 0.8, 0.6), // linear RGB
///     intensity: 3.0,
///     shadows: None,
/// }
/// .with_shadows(ShadowSettings { filter: ShadowFilter::Pcf3x3, ..Default::default() });
/// assert_eq!(low_sun.shadows.unwrap().cascades, ShadowSettings::default().cascades);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DirectionalLight {
    /// World-space direction the light travels, from the light towards the scene
    /// (any non-zero length; normalised where used).
    pub direction: Vec3,
    /// Linear RGB colour; the light's radiance is `color × intensity`.
    pub color: Vec3,
    /// Scales `color` (radiance = `color × intensity`).
    pub intensity: f32,
    /// Shadows cast by this light (off by default; a scene without them pays nothing). The
    /// first directional light that asks for them casts them.
    pub shadows: Option<ShadowSettings>,
}

impl Default for DirectionalLight {
    fn default() -> Self {
        Self {
            direction: Vec3::new(-0.3, -1.0, -0.2),
            color: Vec3::ONE,
            intensity: 1.0,
            shadows: None,
        }
    }
}

impl DirectionalLight {
    /// This light, casting shadows with `settings`.
    pub fn with_shadows(self, settings: ShadowSettings) -> Self {
        Self {
            shadows: Some(settings),
            ..self
        }
    }
}

/// How a depth-map shadow is filtered where a receiver looks it up.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ShadowFilter {
    /// One comparison: hard, aliased edges.
    Hard,
    /// 3×3 comparisons one texel apart.
    #[default]
    Pcf3x3,
    /// 16 comparisons on a Poisson disc of 1.5 texels, rotated per pixel by a hash of its
    /// position (not of the frame, so frames stay byte-identical).
    Poisson16,
}

/// Cascaded shadow maps of a directional light: the view from `near` to `max_distance` is split
/// into `cascades` slices (the practical scheme: `split_lambda` blends logarithmic and uniform
/// splits), each with its own map fitted around the slice's bounding sphere and snapped to whole
/// texels, so shadows hold still while the camera moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowSettings {
    /// Texels per side of each cascade's map.
    pub resolution: u32,
    /// 1 to 4.
    pub cascades: u32,
    /// How receivers filter their lookups in the map.
    pub filter: ShadowFilter,
    /// How far the receiver's lookup moves toward the light, in texels of its cascade (a
    /// constant depth bias, in world units that follow the map's resolution).
    pub depth_bias: f32,
    /// How far the receiver's lookup moves along its normal, in texels of its cascade (keeps
    /// surfaces at grazing light from shadowing themselves).
    pub normal_offset: f32,
    /// Shadows reach this far from the camera (world units), at most to its far plane.
    pub max_distance: f32,
    /// 0: uniform splits, 1: logarithmic.
    pub split_lambda: f32,
}

impl Default for ShadowSettings {
    fn default() -> Self {
        Self {
            resolution: 1024,
            cascades: 3,
            filter: ShadowFilter::Pcf3x3,
            depth_bias: 1.0,
            normal_offset: 1.5,
            max_distance: 60.0,
            split_lambda: 0.7,
        }
    }
}

impl ShadowSettings {
    /// The settings as the renderer uses them: resolution 16 to 8192, 1 to 4 cascades, finite
    /// non-negative biases, a positive distance, a lambda in [0, 1].
    pub fn sanitized(&self) -> Self {
        let finite_or = |x: f32, d: f32| if x.is_finite() { x } else { d };
        let d = Self::default();
        Self {
            resolution: self.resolution.clamp(16, 8192),
            cascades: self.cascades.clamp(1, 4),
            filter: self.filter,
            depth_bias: finite_or(self.depth_bias, d.depth_bias).clamp(0.0, 64.0),
            normal_offset: finite_or(self.normal_offset, d.normal_offset).clamp(0.0, 64.0),
            max_distance: if self.max_distance > 0.0 && self.max_distance.is_finite() {
                self.max_distance
            } else {
                d.max_distance
            },
            split_lambda: finite_or(self.split_lambda, d.split_lambda).clamp(0.0, 1.0),
        }
    }
}

/// Marks a mesh entity that casts no shadow.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct NotShadowCaster;

/// Marks a mesh entity that no shadow falls on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct NotShadowReceiver;

/// A point light at its entity's `Transform` translation.
///
/// Radiance at distance d: `color × intensity / max(d², MIN_DISTANCE²) × window(d)`, where
/// `window(d) = clamp(1 − (d / range)⁴, 0, 1)²` fades the light smoothly to exactly zero at
/// `range` (use `f32::INFINITY` for no cut-off). The `MIN_DISTANCE` floor keeps a light that
/// touches a surface finite.
///
/// ```
/// use glint_scene::{PointLight, Transform, glam::Vec3, hecs::World};
///
/// let mut world = World::new();
/// let warm = Vec3::new(1.0, 0.6, 0.3); // linear RGB
/// let lamp = PointLight { color: warm, intensity: 20.0, range: 8.0, shadows: None };
/// world.spawn((Transform::from_translation(Vec3::new(0.0, 2.5, 0.0)), lamp));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLight {
    /// Linear RGB colour, scaled by `intensity` and the falloff above.
    pub color: Vec3,
    /// Scales `color` in the falloff formula above.
    pub intensity: f32,
    /// Distance in world units (metres) at which the light fades to zero; must be
    /// positive, `f32::INFINITY` for no cut-off.
    pub range: f32,
    /// Shadows cast by this light through a cube shadow map (off by default). The first
    /// [`MAX_POINT_SHADOWS`] point lights that ask cast them; of the settings, `resolution`
    /// (shared with the directional light's map when there is one), `filter` (the first shadowed
    /// light's, directional first), `depth_bias` and `normal_offset` apply.
    pub shadows: Option<ShadowSettings>,
}

/// The most point lights that cast shadows in one frame.
pub const MAX_POINT_SHADOWS: usize = 4;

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
            shadows: None,
        }
    }
}

/// A spot light at its entity's translation, shining along the entity's forward axis (its
/// rotation's −Z, as glTF's `KHR_lights_punctual` spots do): a point light inside a cone.
///
/// Radiance at distance d and angle θ off the axis: the [`PointLight`] falloff × cone(cos θ),
/// where cone = t² (3 − 2t), t = clamp((cos θ − cos outer) / (cos inner − cos outer), 0, 1): full
/// inside `inner_angle`, smooth to exactly zero at `outer_angle`. Inner = outer is a hard edge
/// (the divisor is kept ≥ 10⁻⁴); an outer angle of 0 lights nothing.
///
/// ```
/// use glint_scene::{SpotLight, Transform, glam::Vec3, hecs::World};
///
/// let mut world = World::new();
/// let lamp = SpotLight { intensity: 40.0, outer_angle: 0.5, ..Default::default() };
/// // Two metres up, looking straight down.
/// let place = Transform::looking_at(Vec3::new(0.0, 2.0, 0.0), Vec3::ZERO, Vec3::Z);
/// world.spawn((place, lamp));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpotLight {
    /// Linear RGB colour, scaled by `intensity`, the falloff and the cone.
    pub color: Vec3,
    /// Scales `color`.
    pub intensity: f32,
    /// Distance (world units) at which the light fades to zero, as a point light's.
    pub range: f32,
    /// Half-angle (radians) of the fully lit core, at most `outer_angle`.
    pub inner_angle: f32,
    /// Half-angle (radians) past which nothing is lit, in [0, π/2].
    pub outer_angle: f32,
    /// Shadows cast through one perspective map in the shadow atlas, a little wider than the
    /// cone and at most 160° across (off by default): a cone whose outer angle is over about
    /// 76° is unshadowed past the map's edge. The first [`MAX_SPOT_SHADOWS`] spot lights that ask cast them; of the
    /// settings, `resolution` (of the first shadowed spot), `depth_bias` and `normal_offset`
    /// apply (the filter is the frame's, as for point lights).
    pub shadows: Option<ShadowSettings>,
}

/// The most spot lights that cast shadows in one frame.
pub const MAX_SPOT_SHADOWS: usize = 4;

impl Default for SpotLight {
    fn default() -> Self {
        Self {
            color: Vec3::ONE,
            intensity: 10.0,
            range: 20.0,
            inner_angle: 0.3,
            outer_angle: 0.5,
            shadows: None,
        }
    }
}

impl SpotLight {
    /// cos(outer) and 1 / (cos(inner) − cos(outer)) of the sanitised angles: outer in [0, π/2],
    /// inner in [0, outer], the divisor at least 10⁻⁴ (NaN angles count as 0).
    pub fn cone_terms(&self) -> (f32, f32) {
        let clean = |a: f32| if a.is_finite() { a } else { 0.0 };
        let outer = clean(self.outer_angle).clamp(0.0, std::f32::consts::FRAC_PI_2);
        let inner = clean(self.inner_angle).clamp(0.0, outer);
        let (cos_outer, cos_inner) = (outer.cos(), inner.cos());
        (cos_outer, 1.0 / (cos_inner - cos_outer).max(1e-4))
    }

    /// The cone's factor at `cos_angle` off the axis (see the type's formula).
    pub fn cone(&self, cos_angle: f64) -> f64 {
        let (cos_outer, scale) = self.cone_terms();
        let t = ((cos_angle - cos_outer as f64) * scale as f64).clamp(0.0, 1.0);
        t * t * (3.0 - 2.0 * t)
    }
}

/// Light that reaches everything equally; scaled by each material's `ambient` factor. All
/// `AmbientLight` components in a world add up.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AmbientLight {
    /// Linear RGB colour; each light adds `color × intensity` to the scene's ambient.
    pub color: Vec3,
    /// Scales `color`.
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
