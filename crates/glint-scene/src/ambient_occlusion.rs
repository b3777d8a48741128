//! Screen-space ambient occlusion settings ([`AmbientOcclusion`], a [`crate::Camera`] field).
//!
//! What it computes, on the GPU (GTAO, Jimenez et al. 2016) and in the f64 truth alike: at a
//! visible surface point with geometric normal n, the cosine-weighted visibility
//!
//! ```text
//! V = 1/π ∫ over the hemisphere of n  (1 − o(ω)) cos θ dω,   o(ω) = fade(t(ω))
//! ```
//!
//! where t(ω) is the distance to the nearest surface along ω and `fade` is 1 up to
//! `radius × (1 − falloff)`, falls linearly to 0 at `radius`, and is 0 beyond. V multiplies only
//! the light that comes from everywhere: the ambient light, each light's ambient share and the
//! environment's light; never a light's direct light.

/// Ambient occlusion of a camera's view: the settings of its horizon search.
///
/// `None` on a camera (the default), or a radius of 0, leaves every pass, target and shader of
/// it out. The accessors clamp what the GPU and the reference read, so both see one value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AmbientOcclusion {
    /// How far around a point other surfaces occlude it, in world units (0: no occlusion).
    pub radius: f32,
    /// Directions searched per pixel (slices of the hemisphere), 1–8.
    pub slices: u32,
    /// Depth samples per side of a slice, 1–32.
    pub steps: u32,
    /// Search at half the camera's resolution in each axis (a quarter of the pixels), then
    /// upsample: about 4× cheaper, softer at silhouettes.
    pub half_resolution: bool,
    /// The part of the radius over which occlusion fades out, 0 (a hard edge at the radius) to
    /// 1 (fading from the point itself).
    pub falloff: f32,
}

impl Default for AmbientOcclusion {
    /// The report's pick (`docs/report/report.md`, ambient occlusion): 2 slices of 4 steps at
    /// half resolution, a radius of 1 and a falloff over its last fifth (a short fade: GTAO fades
    /// a horizon's height, the rays fade each direction's occlusion, and the two agree best when
    /// the fade is short).
    fn default() -> Self {
        Self {
            radius: 1.0,
            slices: 2,
            steps: 4,
            half_resolution: true,
            falloff: 0.2,
        }
    }
}

impl AmbientOcclusion {
    /// These settings with a radius of `radius` world units.
    pub fn with_radius(mut self, radius: f32) -> Self {
        self.radius = radius;
        self
    }

    /// These settings with `slices` directions of `steps` samples per side.
    pub fn with_quality(mut self, slices: u32, steps: u32) -> Self {
        self.slices = slices;
        self.steps = steps;
        self
    }

    /// These settings at full (`false`) or half (`true`) resolution.
    pub fn with_half_resolution(mut self, half: bool) -> Self {
        self.half_resolution = half;
        self
    }

    /// The radius as used: finite and at least 0 (non-finite or negative: 0), at most 10⁶.
    pub fn radius(&self) -> f32 {
        if self.radius.is_finite() {
            self.radius.clamp(0.0, 1e6)
        } else {
            0.0
        }
    }

    /// Whether it occludes anything: a radius above 0.
    pub fn active(&self) -> bool {
        self.radius() > 0.0
    }

    /// Slices as used: 1–8.
    pub fn slices(&self) -> u32 {
        self.slices.clamp(1, 8)
    }

    /// Steps per side as used: 1–32.
    pub fn steps(&self) -> u32 {
        self.steps.clamp(1, 32)
    }

    /// The falloff as used: 0–1 (NaN: the default's 0.5).
    pub fn falloff(&self) -> f32 {
        if self.falloff.is_nan() {
            0.5
        } else {
            self.falloff.clamp(0.0, 1.0)
        }
    }

    /// How much a surface at `distance` occludes: 1 up to `radius × (1 − falloff)`, linearly
    /// down to 0 at `radius`, 0 beyond (the `fade` of the module's formula).
    pub fn fade(&self, distance: f64) -> f64 {
        let radius = self.radius() as f64;
        if radius <= 0.0 || distance.is_nan() {
            return 0.0;
        }
        let width = (self.falloff() as f64 * radius).max(radius * 1e-6);
        ((radius - distance) / width).clamp(0.0, 1.0)
    }

    /// The size of the occlusion target for a camera of `size`: halved (rounded up) at half
    /// resolution.
    pub fn target_size(&self, size: glam::UVec2) -> glam::UVec2 {
        if self.half_resolution {
            (size + 1) / 2
        } else {
            size
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fade_is_one_inside_zero_outside_and_linear_between() {
        let ao = AmbientOcclusion {
            falloff: 0.5,
            ..AmbientOcclusion::default().with_radius(2.0)
        };
        assert_eq!(ao.fade(0.0), 1.0);
        assert_eq!(ao.fade(1.0), 1.0);
        assert!((ao.fade(1.5) - 0.5).abs() < 1e-12);
        assert_eq!(ao.fade(2.0), 0.0);
        assert_eq!(ao.fade(5.0), 0.0);
        assert_eq!(ao.fade(f64::NAN), 0.0);
    }

    #[test]
    fn bad_settings_are_clamped_not_propagated() {
        let ao = AmbientOcclusion {
            radius: f32::NAN,
            slices: 0,
            steps: 1000,
            half_resolution: false,
            falloff: f32::NAN,
        };
        assert!(!ao.active());
        assert_eq!((ao.slices(), ao.steps(), ao.falloff()), (1, 32, 0.5));
        assert_eq!(ao.with_radius(-1.0).radius(), 0.0);
        assert_eq!(ao.with_radius(f32::INFINITY).radius(), 0.0);
        assert_eq!(ao.fade(0.0), 0.0);
        let hard = AmbientOcclusion {
            falloff: 0.0,
            ..AmbientOcclusion::default()
        };
        assert_eq!((hard.fade(0.999), hard.fade(1.001)), (1.0, 0.0));
    }

    #[test]
    fn half_resolution_rounds_up() {
        let ao = AmbientOcclusion::default();
        assert_eq!(
            ao.target_size(glam::UVec2::new(1, 1)),
            glam::UVec2::new(1, 1)
        );
        assert_eq!(
            ao.target_size(glam::UVec2::new(1281, 720)),
            glam::UVec2::new(641, 360)
        );
        let full = ao.with_half_resolution(false);
        assert_eq!(
            full.target_size(glam::UVec2::new(7, 3)),
            glam::UVec2::new(7, 3)
        );
    }
}
