//! The per-pixel colour effects: exposure, tonemap, colour correction, colour grade (3D LUT),
//! greyscale, sepia, colour replacement, vignette and film grain, and the user's custom effects.
//! Each built-in is one WGSL function in a file beside this one; its [`FusedEffect`] packs its
//! settings into its parameter struct.

use std::sync::Arc;

use glam::{Vec3, Vec4};
use glint_scene::lut::Lut3d;
use glint_scene::post::{
    ColorCorrection, ColorGrade, ColorReplace, CustomEffect, Exposure, FilmGrain, Greyscale, Sepia,
    Tonemap, TonemapOperator, Vignette,
};

use super::fused::source_hash;
use super::params::post_params;
use super::{FusedEffect, ParamContext};

/// The name of the tonemap shader's function for `op` (`fx_` + this in `tonemap.wgsl`).
fn tonemap_function(op: TonemapOperator) -> &'static str {
    match op {
        TonemapOperator::None => "tonemap_none",
        TonemapOperator::Reinhard => "tonemap_reinhard",
        TonemapOperator::ReinhardExtended => "tonemap_reinhard_extended",
        TonemapOperator::AcesFilmic => "tonemap_aces",
        TonemapOperator::PbrNeutral => "tonemap_pbr_neutral",
        TonemapOperator::AgX => "tonemap_agx",
    }
}

/// The `wgsl` and `function` of a built-in colour effect whose function lives in `FILE.wgsl`.
macro_rules! builtin {
    ($file:literal) => {
        fn wgsl(&self) -> &str {
            include_str!(concat!($file, ".wgsl"))
        }
        fn function(&self) -> &str {
            $file
        }
    };
}

post_params! {
    /// [`Exposure`]'s parameters.
    pub struct ExposureParams {
        /// 2^stops.
        scale: f32,
    }
}

impl FusedEffect for Exposure {
    type Params = ExposureParams;
    builtin!("exposure");
    fn params(&self, _: &ParamContext) -> ExposureParams {
        ExposureParams {
            scale: self.stops().exp2(),
        }
    }
}

post_params! {
    /// [`Tonemap`]'s parameters (the operator is the function a pass calls, not a parameter).
    pub struct TonemapParams {
        /// The white point of the extended Reinhard.
        white: f32,
    }
}

impl FusedEffect for Tonemap {
    type Params = TonemapParams;
    fn wgsl(&self) -> &str {
        include_str!("tonemap.wgsl")
    }
    fn function(&self) -> &str {
        tonemap_function(self.operator)
    }
    fn params(&self, _: &ParamContext) -> TonemapParams {
        TonemapParams {
            white: self.white(),
        }
    }
    /// The operator chooses the function, so it shapes the shader (a change rebuilds the pass).
    fn structure(&self) -> Vec<u64> {
        vec![self.operator as u64]
    }
}

post_params! {
    /// [`ColorCorrection`]'s parameters.
    pub struct ColorCorrectionParams {
        /// Added to every channel.
        brightness: f32,
        /// Scales about mid grey (0.18).
        contrast: f32,
        /// Scales about the luminance.
        saturation: f32,
        /// A rotation about the grey axis, in radians.
        hue: f32,
        /// The rows of the 3×4 matrix applied last.
        row0: Vec4,
        /// Second row.
        row1: Vec4,
        /// Third row.
        row2: Vec4,
    }
}

impl FusedEffect for ColorCorrection {
    type Params = ColorCorrectionParams;
    builtin!("color_correction");
    fn params(&self, _: &ParamContext) -> ColorCorrectionParams {
        ColorCorrectionParams {
            brightness: self.brightness,
            contrast: self.contrast,
            saturation: self.saturation,
            hue: self.hue,
            row0: self.matrix[0],
            row1: self.matrix[1],
            row2: self.matrix[2],
        }
    }
}

post_params! {
    /// [`ColorGrade`]'s parameters.
    pub struct ColorGradeParams {
        /// 0 (none) to 1 (the LUT's colour).
        strength: f32,
        /// Texels along each axis of the LUT.
        size: f32,
        /// The colour the LUT's first texel stands for.
        domain_min: Vec3,
        /// The colour its last texel stands for.
        domain_max: Vec3,
    }
}

impl FusedEffect for ColorGrade {
    type Params = ColorGradeParams;
    builtin!("color_grade");
    fn params(&self, _: &ParamContext) -> ColorGradeParams {
        let (lo, hi) = self.lut.domain();
        ColorGradeParams {
            strength: self.strength(),
            size: self.lut.size() as f32,
            domain_min: Vec3::from(lo),
            domain_max: Vec3::from(hi),
        }
    }
    fn lut(&self) -> Option<&Arc<Lut3d>> {
        Some(&self.lut)
    }
    fn structure(&self) -> Vec<u64> {
        vec![self.lut.id()]
    }
    fn call(&self, params: &str, lut: Option<&str>) -> String {
        let lut = lut.unwrap_or("lut0");
        format!("fx_color_grade({lut}, c, {params})")
    }
}

post_params! {
    /// [`Greyscale`]'s and [`Sepia`]'s parameters.
    pub struct AmountParams {
        /// 0 (unchanged) to 1 (the full effect).
        amount: f32,
    }
}

impl FusedEffect for Greyscale {
    type Params = AmountParams;
    builtin!("greyscale");
    fn params(&self, _: &ParamContext) -> AmountParams {
        AmountParams {
            amount: self.amount,
        }
    }
}

impl FusedEffect for Sepia {
    type Params = AmountParams;
    builtin!("sepia");
    fn params(&self, _: &ParamContext) -> AmountParams {
        AmountParams {
            amount: self.amount,
        }
    }
}

post_params! {
    /// [`ColorReplace`]'s parameters.
    pub struct ColorReplaceParams {
        /// The colour replaced.
        source: Vec3,
        /// Distance in RGB within which it is replaced fully.
        tolerance: f32,
        /// The colour put in its place.
        replacement: Vec3,
        /// Width of the blend past the tolerance (0: a hard edge).
        softness: f32,
    }
}

impl FusedEffect for ColorReplace {
    type Params = ColorReplaceParams;
    builtin!("color_replace");
    fn params(&self, _: &ParamContext) -> ColorReplaceParams {
        ColorReplaceParams {
            source: self.source,
            tolerance: self.tolerance(),
            replacement: self.replacement,
            softness: self.softness(),
        }
    }
}

post_params! {
    /// [`Vignette`]'s parameters.
    pub struct VignetteParams {
        /// How dark the corners get (0 to 1).
        intensity: f32,
        /// Radius where darkening starts, as a share of the half diagonal.
        radius: f32,
        /// Width of the fall-off past the radius.
        softness: f32,
        /// Output width / height.
        aspect: f32,
    }
}

impl FusedEffect for Vignette {
    type Params = VignetteParams;
    builtin!("vignette");
    fn params(&self, cx: &ParamContext) -> VignetteParams {
        VignetteParams {
            intensity: self.intensity,
            radius: self.radius,
            softness: self.softness(),
            aspect: cx.out_size.x.max(1) as f32 / cx.out_size.y.max(1) as f32,
        }
    }
}

post_params! {
    /// [`FilmGrain`]'s parameters.
    pub struct FilmGrainParams {
        /// Amplitude of the noise.
        intensity: f32,
        /// Seed of the noise (with the pixel and the frame).
        seed: u32,
    }
}

impl FusedEffect for FilmGrain {
    type Params = FilmGrainParams;
    builtin!("film_grain");
    fn params(&self, _: &ParamContext) -> FilmGrainParams {
        FilmGrainParams {
            intensity: self.intensity,
            seed: self.seed,
        }
    }
}

post_params! {
    /// A [`CustomEffect`]'s parameters: the user's `vec4`.
    pub struct CustomParams {
        /// [`CustomEffect::params`].
        params: Vec4,
    }
}

/// A user's WGSL function `fn NAME(c, uv, p) -> vec4<f32>`, fused like a built-in.
impl FusedEffect for CustomEffect {
    type Params = CustomParams;
    fn wgsl(&self) -> &str {
        &self.wgsl
    }
    fn function(&self) -> &str {
        &self.function
    }
    fn params(&self, _: &ParamContext) -> CustomParams {
        CustomParams {
            params: self.params,
        }
    }
    fn structure(&self) -> Vec<u64> {
        vec![source_hash(&self.function), source_hash(&self.wgsl)]
    }
    fn call(&self, params: &str, _: Option<&str>) -> String {
        format!("{}(c, uv, {params}.params)", self.function)
    }
}
