//! The per-pixel colour effects: exposure, tonemap, colour correction, colour grade (3D LUT),
//! greyscale, sepia, colour replacement, vignette and film grain, and the user's custom effects.
//! Each built-in is one WGSL function in a file beside this one; its [`FusedEffect`] packs its
//! settings into the fused pass's uniforms.

use std::sync::Arc;

use glam::{Vec3, Vec4};
use glint_scene::lut::Lut3d;
use glint_scene::post::{
    ColorCorrection, ColorGrade, ColorReplace, CustomEffect, Exposure, FilmGrain, Greyscale, Sepia,
    Tonemap, TonemapOperator, Vignette,
};

use super::fused::source_hash;
use super::{FusedEffect, ParamContext};

/// The operator as the tonemap shader reads it (`p0.x` in `tonemap.wgsl`): 0 to 3.
pub fn tonemap_code(op: TonemapOperator) -> f32 {
    match op {
        TonemapOperator::None => 0.0,
        TonemapOperator::Reinhard => 1.0,
        TonemapOperator::ReinhardExtended => 2.0,
        TonemapOperator::AcesFilmic => 3.0,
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

impl FusedEffect for Exposure {
    builtin!("exposure");
    fn params(&self, _: &ParamContext) -> Vec<Vec4> {
        vec![Vec4::new(self.stops().exp2(), 0.0, 0.0, 0.0)]
    }
}

impl FusedEffect for Tonemap {
    builtin!("tonemap");
    fn params(&self, _: &ParamContext) -> Vec<Vec4> {
        vec![Vec4::new(
            tonemap_code(self.operator),
            self.white(),
            0.0,
            0.0,
        )]
    }
}

impl FusedEffect for ColorCorrection {
    builtin!("color_correction");
    fn param_count(&self) -> usize {
        4
    }
    fn params(&self, _: &ParamContext) -> Vec<Vec4> {
        vec![
            Vec4::new(self.brightness, self.contrast, self.saturation, self.hue),
            self.matrix[0],
            self.matrix[1],
            self.matrix[2],
        ]
    }
}

impl FusedEffect for ColorGrade {
    builtin!("color_grade");
    fn param_count(&self) -> usize {
        3
    }
    fn params(&self, _: &ParamContext) -> Vec<Vec4> {
        let (lo, hi) = self.lut.domain();
        vec![
            Vec4::new(self.strength(), self.lut.size() as f32, 0.0, 0.0),
            Vec3::from(lo).extend(0.0),
            Vec3::from(hi).extend(0.0),
        ]
    }
    fn lut(&self) -> Option<&Arc<Lut3d>> {
        Some(&self.lut)
    }
    fn structure(&self) -> Vec<u64> {
        vec![self.lut.id()]
    }
    fn call(&self, p: &[String], lut: Option<&str>) -> String {
        let lut = lut.unwrap_or("lut0");
        format!("fx_color_grade({lut}, c, {}, {}, {})", p[0], p[1], p[2])
    }
}

impl FusedEffect for Greyscale {
    builtin!("greyscale");
    fn params(&self, _: &ParamContext) -> Vec<Vec4> {
        vec![Vec4::new(self.amount, 0.0, 0.0, 0.0)]
    }
}

impl FusedEffect for Sepia {
    builtin!("sepia");
    fn params(&self, _: &ParamContext) -> Vec<Vec4> {
        vec![Vec4::new(self.amount, 0.0, 0.0, 0.0)]
    }
}

impl FusedEffect for ColorReplace {
    builtin!("color_replace");
    fn param_count(&self) -> usize {
        2
    }
    fn params(&self, _: &ParamContext) -> Vec<Vec4> {
        vec![
            self.source.extend(self.tolerance()),
            self.replacement.extend(self.softness()),
        ]
    }
}

impl FusedEffect for Vignette {
    builtin!("vignette");
    fn params(&self, cx: &ParamContext) -> Vec<Vec4> {
        let aspect = cx.out_size.x.max(1) as f32 / cx.out_size.y.max(1) as f32;
        vec![Vec4::new(
            self.intensity,
            self.radius,
            self.softness(),
            aspect,
        )]
    }
}

impl FusedEffect for FilmGrain {
    builtin!("film_grain");
    fn params(&self, _: &ParamContext) -> Vec<Vec4> {
        vec![Vec4::new(
            self.intensity,
            f32::from_bits(self.seed),
            0.0,
            0.0,
        )]
    }
}

/// A user's WGSL function `fn NAME(c, uv, p) -> vec4<f32>`, fused like a built-in.
impl FusedEffect for CustomEffect {
    fn wgsl(&self) -> &str {
        &self.wgsl
    }
    fn function(&self) -> &str {
        &self.function
    }
    fn params(&self, _: &ParamContext) -> Vec<Vec4> {
        vec![self.params]
    }
    fn structure(&self) -> Vec<u64> {
        vec![source_hash(&self.function), source_hash(&self.wgsl)]
    }
    fn call(&self, p: &[String], _: Option<&str>) -> String {
        format!("{}(c, uv, {})", self.function, p[0])
    }
}
