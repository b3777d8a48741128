//! The per-pixel colour effects: exposure, tonemap, colour correction, colour grade (3D LUT),
//! greyscale, sepia, colour replacement, vignette and film grain. Each is one WGSL function
//! beside this file; [`params`] packs its settings into the fused pass's uniforms.

use glam::{Vec3, Vec4};
use glint_scene::post::{PostEffect, TonemapOperator};

use super::ParamContext;

pub fn function_name(effect: &PostEffect) -> &'static str {
    match effect {
        PostEffect::Exposure(_) => "exposure",
        PostEffect::Tonemap(_) => "tonemap",
        PostEffect::ColorCorrection(_) => "color_correction",
        PostEffect::ColorGrade(_) => "color_grade",
        PostEffect::Greyscale(_) => "greyscale",
        PostEffect::Sepia(_) => "sepia",
        PostEffect::ColorReplace(_) => "color_replace",
        PostEffect::Vignette(_) => "vignette",
        PostEffect::FilmGrain(_) => "film_grain",
        _ => "",
    }
}

pub fn wgsl(effect: &PostEffect) -> &'static str {
    match effect {
        PostEffect::Exposure(_) => include_str!("exposure.wgsl"),
        PostEffect::Tonemap(_) => include_str!("tonemap.wgsl"),
        PostEffect::ColorCorrection(_) => include_str!("color_correction.wgsl"),
        PostEffect::ColorGrade(_) => include_str!("color_grade.wgsl"),
        PostEffect::Greyscale(_) => include_str!("greyscale.wgsl"),
        PostEffect::Sepia(_) => include_str!("sepia.wgsl"),
        PostEffect::ColorReplace(_) => include_str!("color_replace.wgsl"),
        PostEffect::Vignette(_) => include_str!("vignette.wgsl"),
        PostEffect::FilmGrain(_) => include_str!("film_grain.wgsl"),
        _ => "",
    }
}

fn finite(x: f32, fallback: f32) -> f32 {
    if x.is_finite() { x } else { fallback }
}

pub fn tonemap_code(op: TonemapOperator) -> f32 {
    match op {
        TonemapOperator::None => 0.0,
        TonemapOperator::Reinhard => 1.0,
        TonemapOperator::ReinhardExtended => 2.0,
        TonemapOperator::AcesFilmic => 3.0,
    }
}

/// The effect's parameters as `vec4`s, matching its WGSL function's `p0, p1, …`.
pub fn params(effect: &PostEffect, cx: &ParamContext) -> Vec<Vec4> {
    match effect {
        PostEffect::Exposure(e) => vec![Vec4::new(
            finite(e.stops, 0.0).clamp(-64.0, 64.0).exp2(),
            0.0,
            0.0,
            0.0,
        )],
        PostEffect::Tonemap(t) => vec![Vec4::new(
            tonemap_code(t.operator),
            finite(t.white, 1.0).max(1e-3),
            0.0,
            0.0,
        )],
        PostEffect::ColorCorrection(c) => vec![
            Vec4::new(c.brightness, c.contrast, c.saturation, c.hue),
            c.matrix[0],
            c.matrix[1],
            c.matrix[2],
        ],
        PostEffect::ColorGrade(g) => {
            let (lo, hi) = g.lut.domain();
            vec![
                Vec4::new(g.strength.clamp(0.0, 1.0), g.lut.size() as f32, 0.0, 0.0),
                Vec3::from(lo).extend(0.0),
                Vec3::from(hi).extend(0.0),
            ]
        }
        PostEffect::Greyscale(g) => vec![Vec4::new(g.amount, 0.0, 0.0, 0.0)],
        PostEffect::Sepia(s) => vec![Vec4::new(s.amount, 0.0, 0.0, 0.0)],
        PostEffect::ColorReplace(r) => vec![
            r.source.extend(r.tolerance.max(0.0)),
            r.replacement.extend(r.softness.max(0.0)),
        ],
        PostEffect::Vignette(v) => {
            let aspect = cx.out_size.x.max(1) as f32 / cx.out_size.y.max(1) as f32;
            vec![Vec4::new(
                v.intensity,
                v.radius,
                v.softness.max(0.0),
                aspect,
            )]
        }
        PostEffect::FilmGrain(g) => vec![Vec4::new(g.intensity, f32::from_bits(g.seed), 0.0, 0.0)],
        PostEffect::Custom(c) => vec![c.params],
        _ => Vec::new(),
    }
}
