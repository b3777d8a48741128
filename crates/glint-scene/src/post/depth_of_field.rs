use super::EffectSettings;

/// Depth of field from a thin lens focused at `focus_distance`: a point at distance d blurs
/// into a disc of signed radius, in pixels,
/// `coc = aperture × (d − focus) / (focus × d) × height / (4 tan(fov_y / 2))`
/// (half the blur diameter `aperture × |d − focus| / (focus × d)` seen at the focus plane, mapped
/// to pixels of an image `height` tall; negative in front of the focus plane), clamped to
/// ±`max_radius`. Near (d < focus) and far fields gather separately and are composited.
#[derive(Clone, Debug, PartialEq)]
pub struct DepthOfField {
    /// Whether the effect runs; a disabled one costs nothing.
    pub enabled: bool,
    /// Distance of the plane in focus, scene units.
    pub focus_distance: f32,
    /// Aperture diameter in scene units (focal length / f-number).
    pub aperture: f32,
    /// Largest blur radius in pixels.
    pub max_radius: f32,
    /// Gather samples per pixel (the quality knob).
    pub samples: u32,
    /// Gather on a half-size image (a quarter of the pixels) and composite at full size: sharp
    /// pixels stay sharp, a blurred foreground still covers them, and a sharp foreground leaves
    /// no halo on the blur behind it.
    pub half_resolution: bool,
}

impl Default for DepthOfField {
    fn default() -> Self {
        Self {
            enabled: true,
            focus_distance: 10.0,
            aperture: 0.1,
            max_radius: 12.0,
            samples: 32,
            half_resolution: true,
        }
    }
}

impl DepthOfField {
    /// Tile size in pixels of the CoC max passes (as in the GPU shader).
    pub const TILE: u32 = 8;

    /// Distance in focus: at least 1e-4.
    pub fn focus_distance(&self) -> f32 {
        self.focus_distance.max(1e-4)
    }

    /// The largest blur radius, in [0, 64] pixels.
    pub fn max_radius(&self) -> f32 {
        self.max_radius.clamp(0.0, 64.0)
    }

    /// Gather samples: 1 to 256.
    pub fn samples(&self) -> u32 {
        self.samples.clamp(1, 256)
    }

    /// The samples a gather of `radius` pixels takes: [`samples`](Self::samples), but no more
    /// than the ≈ πr² texels its disc holds (at least 4), since more would only repeat texels.
    /// The GPU gather computes the same in f32.
    pub fn samples_for_radius(&self, radius: f64) -> u32 {
        let texels = (std::f64::consts::PI * radius * radius)
            .ceil()
            .clamp(4.0, 1e6) as u32;
        self.samples().min(texels)
    }

    /// Circle-of-confusion radius in pixels per unit of `(d − focus) / d`, for a camera of
    /// vertical field of view `fov_y` and an image `height` pixels tall (see the type's docs).
    pub fn coc_scale(&self, fov_y: f32, height: u32) -> f32 {
        let tan = (fov_y * 0.5).tan().max(1e-6);
        0.5 * self.aperture.max(0.0) * height as f32 / (2.0 * self.focus_distance() * tan)
    }
}

impl EffectSettings for DepthOfField {}
