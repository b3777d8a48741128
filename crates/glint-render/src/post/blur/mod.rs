//! Box and Gaussian blurs: separable horizontal + vertical passes (the 4-sample box is one pass).

use glam::Vec4;
use glint_scene::post::{BoxBlur, GaussianBlur};

use super::{Composer, Params, StaticModule};

/// Kernel half-widths beyond this many taps are cut (a sigma of ~680 px at 3σ).
pub const MAX_RADIUS: u32 = 2048;

pub(crate) fn plan_box(b: &BoxBlur, index: usize, c: &mut Composer) {
    if b.radius == 0 {
        c.step(
            "box blur 4",
            index,
            StaticModule::Box,
            "fs_box4",
            Params::Box4,
            vec![],
        );
    } else {
        c.step(
            "box blur h",
            index,
            StaticModule::Box,
            "fs_box",
            Params::Box { horizontal: true },
            vec![],
        );
        c.step(
            "box blur v",
            index,
            StaticModule::Box,
            "fs_box",
            Params::Box { horizontal: false },
            vec![],
        );
    }
}

pub(crate) fn plan_gaussian(g: &GaussianBlur, index: usize, c: &mut Composer) {
    for _ in 0..g.repeat.clamp(1, 16) {
        c.step(
            "gaussian h",
            index,
            StaticModule::Gaussian,
            "fs_gaussian",
            Params::Gaussian { horizontal: true },
            vec![],
        );
        c.step(
            "gaussian v",
            index,
            StaticModule::Gaussian,
            "fs_gaussian",
            Params::Gaussian { horizontal: false },
            vec![],
        );
    }
}

fn direction(horizontal: bool) -> (f32, f32) {
    if horizontal { (1.0, 0.0) } else { (0.0, 1.0) }
}

pub fn box_params(b: &BoxBlur, horizontal: bool) -> Vec<Vec4> {
    let (dx, dy) = direction(horizontal);
    vec![Vec4::new(b.radius.min(MAX_RADIUS) as f32, dx, dy, 0.0)]
}

/// Taps out to `extent` σ, capped at [`MAX_RADIUS`]; weights normalised to sum to 1.
pub fn gaussian_radius(sigma: f32, extent: f32) -> u32 {
    if !sigma.is_finite() || sigma <= 0.0 {
        return 0;
    }
    ((sigma * extent.max(0.0)).ceil() as u32).min(MAX_RADIUS)
}

pub fn gaussian_params(sigma: f32, extent: f32, horizontal: bool) -> Vec<Vec4> {
    let r = gaussian_radius(sigma, extent);
    let k = -0.5 / (sigma as f64 * sigma as f64);
    let sum: f64 = (-(r as i64)..=r as i64)
        .map(|i| (k * (i * i) as f64).exp())
        .sum();
    let (dx, dy) = direction(horizontal);
    vec![
        Vec4::new(
            if r == 0 { 0.0 } else { sigma },
            r as f32,
            (1.0 / sum) as f32,
            0.0,
        ),
        Vec4::new(dx, dy, 0.0, 0.0),
    ]
}
