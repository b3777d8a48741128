//! The camera's post-process stack: an ordered list of effect settings, plain structs with
//! public fields and an `enabled` flag. The renderer turns the enabled ones into passes (fusing
//! consecutive per-pixel effects into one); a disabled effect costs nothing.

use std::sync::Arc;

use glam::{Vec3, Vec4};

use crate::lut::Lut3d;

/// Scales the colour by 2^stops.
#[derive(Clone, Debug, PartialEq)]
pub struct Exposure {
    pub enabled: bool,
    pub stops: f32,
}

impl Default for Exposure {
    fn default() -> Self {
        Self {
            enabled: true,
            stops: 0.0,
        }
    }
}

/// The tonemapping curve.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum TonemapOperator {
    /// Clamp to [0, 1]: what closes a stack that has no tonemap.
    #[default]
    None,
    /// c / (1 + c), per channel.
    Reinhard,
    /// Reinhard on luminance with a white point: maps `white` to 1 and keeps hue.
    ReinhardExtended,
    /// Narkowicz's fit of the ACES filmic curve (per channel, input pre-scaled by 0.6).
    AcesFilmic,
}

/// Maps HDR to [0, 1]. Without one in the stack, [`TonemapOperator::None`] closes it.
#[derive(Clone, Debug, PartialEq)]
pub struct Tonemap {
    pub enabled: bool,
    pub operator: TonemapOperator,
    /// White point for `ReinhardExtended` (linear radiance that maps to 1).
    pub white: f32,
}

impl Default for Tonemap {
    fn default() -> Self {
        Self {
            enabled: true,
            operator: TonemapOperator::AcesFilmic,
            white: 4.0,
        }
    }
}

/// Brightness, contrast, saturation and hue, then a full 3×4 colour matrix (rows of
/// `[r, g, b, offset]`), in linear light. Applied as: matrix × (hue ∘ saturation ∘ contrast ∘
/// brightness)(c). Negative results are kept (a later effect or the output clamp decides).
#[derive(Clone, Debug, PartialEq)]
pub struct ColorCorrection {
    pub enabled: bool,
    /// Added to every channel.
    pub brightness: f32,
    /// Scales the distance from mid-grey 0.18.
    pub contrast: f32,
    /// 0 = greyscale, 1 = unchanged, > 1 = more saturated (about Rec. 709 luminance).
    pub saturation: f32,
    /// Rotation about the grey axis, radians.
    pub hue: f32,
    pub matrix: [Vec4; 3],
}

impl ColorCorrection {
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

/// Colour grading through a 3D LUT (trilinear), blended with the input by `strength`.
#[derive(Clone, Debug, PartialEq)]
pub struct ColorGrade {
    pub enabled: bool,
    pub lut: Arc<Lut3d>,
    pub strength: f32,
}

impl ColorGrade {
    pub fn new(lut: Lut3d) -> Self {
        Self {
            enabled: true,
            lut: Arc::new(lut),
            strength: 1.0,
        }
    }
}

/// Rec. 709 luminance in linear light, blended with the input by `amount`.
#[derive(Clone, Debug, PartialEq)]
pub struct Greyscale {
    pub enabled: bool,
    pub amount: f32,
}

impl Default for Greyscale {
    fn default() -> Self {
        Self {
            enabled: true,
            amount: 1.0,
        }
    }
}

/// The classic sepia matrix, blended with the input by `amount`.
#[derive(Clone, Debug, PartialEq)]
pub struct Sepia {
    pub enabled: bool,
    pub amount: f32,
}

impl Default for Sepia {
    fn default() -> Self {
        Self {
            enabled: true,
            amount: 1.0,
        }
    }
}

/// Replaces colours within `tolerance` (RGB distance) of `source` by `replacement`, fading out
/// over `softness` beyond the tolerance.
#[derive(Clone, Debug, PartialEq)]
pub struct ColorReplace {
    pub enabled: bool,
    pub source: Vec3,
    pub tolerance: f32,
    pub softness: f32,
    pub replacement: Vec3,
}

impl Default for ColorReplace {
    fn default() -> Self {
        Self {
            enabled: true,
            source: Vec3::new(1.0, 0.0, 0.0),
            tolerance: 0.3,
            softness: 0.1,
            replacement: Vec3::new(0.0, 0.0, 1.0),
        }
    }
}

/// Darkens towards the corners: factor = 1 − intensity × smoothstep(radius, radius + softness, r)
/// with r the distance from the centre in units of the half-diagonal.
#[derive(Clone, Debug, PartialEq)]
pub struct Vignette {
    pub enabled: bool,
    pub intensity: f32,
    pub radius: f32,
    pub softness: f32,
}

impl Default for Vignette {
    fn default() -> Self {
        Self {
            enabled: true,
            intensity: 0.5,
            radius: 0.5,
            softness: 0.5,
        }
    }
}

/// Film grain: adds (noise − 0.5) × intensity, noise hashed from the pixel, the frame index and
/// `seed`, so frames stay deterministic.
#[derive(Clone, Debug, PartialEq)]
pub struct FilmGrain {
    pub enabled: bool,
    pub intensity: f32,
    pub seed: u32,
}

impl Default for FilmGrain {
    fn default() -> Self {
        Self {
            enabled: true,
            intensity: 0.05,
            seed: 0,
        }
    }
}

/// A user effect: a WGSL function `fn NAME(c: vec4<f32>, uv: vec2<f32>, p: vec4<f32>) -> vec4<f32>`
/// of the colour, the UV and four parameters. It fuses with neighbouring per-pixel effects.
#[derive(Clone, Debug, PartialEq)]
pub struct CustomEffect {
    pub enabled: bool,
    /// The WGSL function's name (a valid identifier, unique in the stack's source).
    pub function: String,
    /// WGSL source defining `function` (and any helpers it needs).
    pub wgsl: Arc<str>,
    pub params: Vec4,
}

/// Sobel edge detection on luminance (and optionally depth): pixels whose gradient exceeds
/// `threshold` blend towards `color`.
#[derive(Clone, Debug, PartialEq)]
pub struct EdgeDetect {
    pub enabled: bool,
    pub threshold: f32,
    pub color: Vec3,
    /// Also detect edges in linear depth (gradient relative to depth).
    pub use_depth: bool,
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

/// Box blur. `radius = 0` is the simple 4-sample filter: the average of four bilinear samples
/// at (±½, ±½) texel, i.e. the 3×3 kernel [1 2 1]ᵀ[1 2 1] / 16. `radius ≥ 1` averages the
/// (2r+1)² box, run as a horizontal and a vertical pass.
#[derive(Clone, Debug, PartialEq)]
pub struct BoxBlur {
    pub enabled: bool,
    pub radius: u32,
}

impl Default for BoxBlur {
    fn default() -> Self {
        Self {
            enabled: true,
            radius: 0,
        }
    }
}

/// Separable Gaussian: `sigma` in pixels, taps out to `extent` × sigma, run `repeat` times.
#[derive(Clone, Debug, PartialEq)]
pub struct GaussianBlur {
    pub enabled: bool,
    pub sigma: f32,
    /// Kernel half-width in sigmas (the quality knob: 3 keeps 99.7 % of the weight).
    pub extent: f32,
    pub repeat: u32,
}

impl Default for GaussianBlur {
    fn default() -> Self {
        Self {
            enabled: true,
            sigma: 2.0,
            extent: 3.0,
            repeat: 1,
        }
    }
}

/// How bloom returns to the scene.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum BloomBlend {
    /// scene + intensity × bloom.
    #[default]
    Additive,
    /// mix(scene, bloom, intensity): energy-preserving.
    EnergyPreserving,
}

/// Bloom: bright-pass (threshold with a soft knee) from the HDR scene, a Karis-weighted first
/// downsample to ½ size, a chain of `levels` half-size mips each blurred by a Gaussian, summed
/// back up and blended onto the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Bloom {
    pub enabled: bool,
    pub threshold: f32,
    /// Width of the soft knee below the threshold, as a fraction of it.
    pub knee: f32,
    pub intensity: f32,
    /// Mip levels below ½ size (1 to 8).
    pub levels: u32,
    /// Gaussian sigma, in pixels of each level.
    pub sigma: f32,
    pub blend: BloomBlend,
}

impl Default for Bloom {
    fn default() -> Self {
        Self {
            enabled: true,
            threshold: 1.0,
            knee: 0.5,
            intensity: 0.3,
            levels: 4,
            sigma: 1.5,
            blend: BloomBlend::Additive,
        }
    }
}

/// Depth of field from a thin lens: the circle of confusion of a point at distance d is
/// `coc = aperture × |d − focus| / d × (focal / (focus − focal))`, in pixels scaled to the image
/// height; near (d < focus) and far fields blur separately and are composited.
#[derive(Clone, Debug, PartialEq)]
pub struct DepthOfField {
    pub enabled: bool,
    /// Distance of the plane in focus, scene units.
    pub focus_distance: f32,
    /// Aperture diameter in scene units (focal length / f-number).
    pub aperture: f32,
    /// Largest blur radius in pixels.
    pub max_radius: f32,
    /// Gather samples per pixel (the quality knob).
    pub samples: u32,
}

impl Default for DepthOfField {
    fn default() -> Self {
        Self {
            enabled: true,
            focus_distance: 10.0,
            aperture: 0.1,
            max_radius: 12.0,
            samples: 32,
        }
    }
}

/// True motion blur from per-object velocity: while it is enabled the lit pass also writes a
/// screen-space velocity target, and a reconstruction filter (tile-max and neighbour-max
/// velocity, then a depth- and velocity-aware gather along the dominant velocity; after McGuire et
/// al., I3D 2012) spreads each moving thing along the path it swept while the shutter was open.
/// The shutter closes at the frame's time, so streaks trail behind.
#[derive(Clone, Debug, PartialEq)]
pub struct MotionBlur {
    pub enabled: bool,
    /// Fraction of the frame interval the shutter is open (0 = no blur, 1 = the whole frame).
    pub shutter_angle: f32,
    /// Gather samples per pixel.
    pub samples: u32,
    /// Longest streak in pixels; longer velocities are clamped to it.
    pub max_radius: f32,
    /// Tile size in pixels of the velocity max passes (the reach of a streak into its
    /// neighbours is one tile).
    pub tile_size: u32,
}

impl Default for MotionBlur {
    fn default() -> Self {
        Self {
            enabled: true,
            shutter_angle: 0.5,
            samples: 16,
            max_radius: 32.0,
            tile_size: 16,
        }
    }
}

/// The classic cheap trail: blends the last output with the current frame,
/// `out = mix(current, history, persistence)`. Its history target exists only while this effect
/// is in the stack, and is reset on resize and on camera cuts.
#[derive(Clone, Debug, PartialEq)]
pub struct Afterimage {
    pub enabled: bool,
    /// Weight of the history, in [0, 1).
    pub persistence: f32,
}

impl Default for Afterimage {
    fn default() -> Self {
        Self {
            enabled: true,
            persistence: 0.6,
        }
    }
}

/// Whether an effect reads only its own pixel (and so can share a pass with its neighbours in
/// the stack) or reads other pixels (and so takes passes of its own).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EffectClass {
    PerPixel,
    Neighbourhood,
}

/// One effect of a camera's post-process stack.
#[derive(Clone, Debug, PartialEq)]
pub enum PostEffect {
    Exposure(Exposure),
    Tonemap(Tonemap),
    ColorCorrection(ColorCorrection),
    ColorGrade(ColorGrade),
    Greyscale(Greyscale),
    Sepia(Sepia),
    ColorReplace(ColorReplace),
    Vignette(Vignette),
    FilmGrain(FilmGrain),
    Custom(CustomEffect),
    EdgeDetect(EdgeDetect),
    BoxBlur(BoxBlur),
    GaussianBlur(GaussianBlur),
    Bloom(Bloom),
    DepthOfField(DepthOfField),
    MotionBlur(MotionBlur),
    Afterimage(Afterimage),
}

/// The registry: one line per effect saying its name, class and whether it reads scene depth.
impl PostEffect {
    pub fn name(&self) -> &'static str {
        self.info().0
    }

    pub fn class(&self) -> EffectClass {
        self.info().1
    }

    pub fn reads_depth(&self) -> bool {
        self.info().2
    }

    fn info(&self) -> (&'static str, EffectClass, bool) {
        use EffectClass::*;
        match self {
            Self::Exposure(_) => ("exposure", PerPixel, false),
            Self::Tonemap(_) => ("tonemap", PerPixel, false),
            Self::ColorCorrection(_) => ("colour correction", PerPixel, false),
            Self::ColorGrade(_) => ("colour grade", PerPixel, false),
            Self::Greyscale(_) => ("greyscale", PerPixel, false),
            Self::Sepia(_) => ("sepia", PerPixel, false),
            Self::ColorReplace(_) => ("colour replace", PerPixel, false),
            Self::Vignette(_) => ("vignette", PerPixel, false),
            Self::FilmGrain(_) => ("film grain", PerPixel, false),
            Self::Custom(_) => ("custom", PerPixel, false),
            Self::EdgeDetect(e) => ("edge detect", Neighbourhood, e.use_depth),
            Self::BoxBlur(_) => ("box blur", Neighbourhood, false),
            Self::GaussianBlur(_) => ("gaussian blur", Neighbourhood, false),
            Self::Bloom(_) => ("bloom", Neighbourhood, false),
            Self::DepthOfField(_) => ("depth of field", Neighbourhood, true),
            Self::MotionBlur(_) => ("motion blur", Neighbourhood, true),
            Self::Afterimage(_) => ("afterimage", Neighbourhood, false),
        }
    }

    pub fn enabled(&self) -> bool {
        match self {
            Self::Exposure(e) => e.enabled,
            Self::Tonemap(e) => e.enabled,
            Self::ColorCorrection(e) => e.enabled,
            Self::ColorGrade(e) => e.enabled,
            Self::Greyscale(e) => e.enabled,
            Self::Sepia(e) => e.enabled,
            Self::ColorReplace(e) => e.enabled,
            Self::Vignette(e) => e.enabled,
            Self::FilmGrain(e) => e.enabled,
            Self::Custom(e) => e.enabled,
            Self::EdgeDetect(e) => e.enabled,
            Self::BoxBlur(e) => e.enabled,
            Self::GaussianBlur(e) => e.enabled,
            Self::Bloom(e) => e.enabled,
            Self::DepthOfField(e) => e.enabled,
            Self::MotionBlur(e) => e.enabled,
            Self::Afterimage(e) => e.enabled,
        }
    }

    pub fn set_enabled(&mut self, on: bool) {
        match self {
            Self::Exposure(e) => e.enabled = on,
            Self::Tonemap(e) => e.enabled = on,
            Self::ColorCorrection(e) => e.enabled = on,
            Self::ColorGrade(e) => e.enabled = on,
            Self::Greyscale(e) => e.enabled = on,
            Self::Sepia(e) => e.enabled = on,
            Self::ColorReplace(e) => e.enabled = on,
            Self::Vignette(e) => e.enabled = on,
            Self::FilmGrain(e) => e.enabled = on,
            Self::Custom(e) => e.enabled = on,
            Self::EdgeDetect(e) => e.enabled = on,
            Self::BoxBlur(e) => e.enabled = on,
            Self::GaussianBlur(e) => e.enabled = on,
            Self::Bloom(e) => e.enabled = on,
            Self::DepthOfField(e) => e.enabled = on,
            Self::MotionBlur(e) => e.enabled = on,
            Self::Afterimage(e) => e.enabled = on,
        }
    }
}

macro_rules! into_effect {
    ($($t:ident),*) => {$(
        impl From<$t> for PostEffect {
            fn from(e: $t) -> Self {
                Self::$t(e)
            }
        }
    )*};
}
into_effect!(
    Exposure,
    Tonemap,
    ColorCorrection,
    ColorGrade,
    Greyscale,
    Sepia,
    ColorReplace,
    Vignette,
    FilmGrain,
    EdgeDetect,
    BoxBlur,
    GaussianBlur,
    Bloom,
    DepthOfField,
    MotionBlur,
    Afterimage
);

impl From<CustomEffect> for PostEffect {
    fn from(e: CustomEffect) -> Self {
        Self::Custom(e)
    }
}

/// A camera's ordered list of post effects; the order in the list is the order applied.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PostStack {
    pub effects: Vec<PostEffect>,
}

impl PostStack {
    pub fn new(effects: impl IntoIterator<Item = PostEffect>) -> Self {
        Self {
            effects: effects.into_iter().collect(),
        }
    }

    /// True when the stack holds an enabled motion blur with an open shutter: only then does the
    /// lit pass write velocity.
    pub fn needs_velocity(&self) -> bool {
        self.enabled()
            .any(|(_, e)| matches!(e, PostEffect::MotionBlur(m) if m.shutter_angle > 0.0))
    }

    /// The enabled effects with their index in the stack.
    pub fn enabled(&self) -> impl Iterator<Item = (usize, &PostEffect)> {
        self.effects.iter().enumerate().filter(|(_, e)| e.enabled())
    }
}
