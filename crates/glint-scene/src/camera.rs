//! The perspective [`Camera`] component and the [`Viewport`] size it renders at.

use glam::{DMat4, UVec2, Vec3};

use crate::ambient_occlusion::AmbientOcclusion;
use crate::post::PostStack;

/// Size in pixels of the image a camera renders.
pub type Viewport = UVec2;

/// A perspective camera at its entity's `Transform`, looking along its local -Z.
///
/// Each camera renders into its own output target of `size` pixels, then runs its `post` stack.
#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    /// Vertical field of view in radians.
    pub fov_y: f32,
    /// Near clip distance in world units (depth 1 in reverse-Z; at least 1e-7 is used).
    pub near: f32,
    /// Far clip distance in world units (depth 0 in reverse-Z; kept beyond `near`).
    pub far: f32,
    /// Linear RGB the HDR target is cleared to.
    pub clear_color: Vec3,
    /// Exposure in stops: the HDR image is scaled by 2^exposure before output.
    pub exposure: f32,
    /// Output size in pixels.
    pub size: Viewport,
    /// Cameras render in ascending `order`.
    pub order: i32,
    /// The post-process stack, applied in order after the lit pass.
    pub post: PostStack,
    /// Multisample anti-aliasing: samples per pixel of the lit pass, 1 (off, the default), 2 or
    /// 4 ([`Camera::msaa_samples`]). The lit pass then renders multisampled colour and depth and
    /// resolves them before the stack; the renderer lowers a count its adapter lacks.
    pub msaa: u32,
    /// Screen-space ambient occlusion of what it sees (`None`, the default: none, and no pass,
    /// target or shader code for it).
    pub ambient_occlusion: Option<AmbientOcclusion>,
}

impl Default for Camera {
    fn default() -> Self {
        Self {
            fov_y: 60f32.to_radians(),
            near: 0.1,
            far: 1000.0,
            clear_color: Vec3::new(0.02, 0.02, 0.03),
            exposure: 0.0,
            size: UVec2::new(256, 256),
            order: 0,
            post: PostStack::default(),
            msaa: 1,
            ambient_occlusion: None,
        }
    }
}

impl Camera {
    /// This camera with an output of `width × height` pixels.
    pub fn with_size(mut self, width: u32, height: u32) -> Self {
        self.size = UVec2::new(width, height);
        self
    }

    /// This camera asking for `samples` MSAA samples per pixel (see [`Camera::msaa_samples`]).
    pub fn with_msaa(mut self, samples: u32) -> Self {
        self.msaa = samples;
        self
    }

    /// This camera with ambient occlusion `ao` ([`AmbientOcclusion::default`] is the usual
    /// setting).
    pub fn with_ambient_occlusion(mut self, ao: AmbientOcclusion) -> Self {
        self.ambient_occlusion = Some(ao);
        self
    }

    /// The ambient occlusion it renders with: its settings where they occlude anything (a
    /// radius above 0).
    pub fn active_ambient_occlusion(&self) -> Option<AmbientOcclusion> {
        self.ambient_occlusion.filter(AmbientOcclusion::active)
    }

    /// The samples per pixel asked for, as a count the lit pass knows: 4 for 4 or more, 2 for 2
    /// or 3, else 1.
    pub fn msaa_samples(&self) -> u32 {
        match self.msaa {
            4.. => 4,
            2 | 3 => 2,
            _ => 1,
        }
    }

    /// 2^exposure, the factor the lit pass scales radiance by (non-finite exposure counts as 0
    /// stops, the stops are clamped to ±64).
    pub fn exposure_scale(&self) -> f64 {
        (crate::post::clamp_stops(self.exposure) as f64).exp2()
    }

    /// Output width over height (each side taken as at least 1 pixel).
    pub fn aspect(&self) -> f64 {
        self.size.x.max(1) as f64 / self.size.y.max(1) as f64
    }

    /// Reverse-Z perspective projection (near → depth 1, far → depth 0), built in f64.
    ///
    /// Reverse-Z with a float depth buffer keeps precision nearly uniform in log-depth, so near
    /// 1e-4 with far 1e6 still resolves. Degenerate values are clamped to a usable range rather
    /// than producing an Inf/NaN matrix.
    pub fn projection(&self) -> DMat4 {
        let fov = (self.fov_y as f64).clamp(1e-4, std::f64::consts::PI - 1e-4);
        let near = (self.near as f64).max(1e-7);
        let far = (self.far as f64).max(near * (1.0 + 1e-6));
        DMat4::perspective_rh(fov, self.aspect(), far, near)
    }
}
