//! Box and Gaussian blurs: separable horizontal + vertical passes (the 4-sample box is one pass).

use glam::Vec2;
use glint_scene::post::{BoxBlur, GaussianBlur, gaussian_radius};

use super::params::post_params;
use super::{Composer, ParamContext, PassEffect, Shader, stages};

const BOX: Shader = Shader {
    name: "box blur",
    wgsl: include_str!("box.wgsl"),
};
pub(crate) const GAUSSIAN: Shader = Shader {
    name: "gaussian blur",
    wgsl: include_str!("gaussian.wgsl"),
};

// The horizontal and the vertical pass (the 4-sample box is one pass, taking no parameters).
stages!(Stage {
    Horizontal,
    Vertical,
});

post_params! {
    /// [`BoxBlur`]'s parameters, per axis (the 4-sample box reads none).
    pub struct BoxBlurParams {
        /// Taps each side of the centre.
        radius: u32,
        /// The axis: (1, 0) or (0, 1).
        direction: Vec2,
    }
}

impl PassEffect for BoxBlur {
    type Params = BoxBlurParams;
    fn structure(&self) -> Vec<u64> {
        vec![u64::from(self.radius == 0)]
    }

    fn plan(&self, index: usize, c: &mut Composer) {
        if self.radius == 0 {
            c.step(
                "box blur 4",
                index,
                (BOX, "fs_box4"),
                Stage::Horizontal as u8,
                vec![],
            );
        } else {
            c.step(
                "box blur h",
                index,
                (BOX, "fs_box"),
                Stage::Horizontal as u8,
                vec![],
            );
            c.step(
                "box blur v",
                index,
                (BOX, "fs_box"),
                Stage::Vertical as u8,
                vec![],
            );
        }
    }

    fn uniforms(&self, stage: u8, _: &ParamContext) -> BoxBlurParams {
        BoxBlurParams {
            radius: self.radius(),
            direction: direction(Stage::of(stage) == Some(Stage::Horizontal)),
        }
    }
}

post_params! {
    /// One axis of a separable Gaussian.
    pub struct GaussianParams {
        /// σ in pixels (0: no blur).
        sigma: f32,
        /// Taps each side of the centre.
        radius: u32,
        /// 1 / Σ weights.
        norm: f32,
        /// The axis: (1, 0) or (0, 1).
        direction: Vec2,
    }
}

impl PassEffect for GaussianBlur {
    type Params = GaussianParams;
    fn structure(&self) -> Vec<u64> {
        vec![u64::from(self.repeat())]
    }

    fn plan(&self, index: usize, c: &mut Composer) {
        for _ in 0..self.repeat() {
            let pass = (GAUSSIAN, "fs_gaussian");
            c.step("gaussian h", index, pass, Stage::Horizontal as u8, vec![]);
            c.step("gaussian v", index, pass, Stage::Vertical as u8, vec![]);
        }
    }

    fn uniforms(&self, stage: u8, _: &ParamContext) -> GaussianParams {
        let horizontal = Stage::of(stage) == Some(Stage::Horizontal);
        gaussian_params(self.sigma, self.extent, horizontal)
    }
}

fn direction(horizontal: bool) -> Vec2 {
    if horizontal { Vec2::X } else { Vec2::Y }
}

/// The Gaussian shader's parameters along one axis, for σ and an extent in σ.
pub fn gaussian_params(sigma: f32, extent: f32, horizontal: bool) -> GaussianParams {
    let r = gaussian_radius(sigma, extent);
    let k = -0.5 / (sigma as f64 * sigma as f64);
    let sum: f64 = (-(r as i64)..=r as i64)
        .map(|i| (k * (i * i) as f64).exp())
        .sum();
    GaussianParams {
        sigma: if r == 0 { 0.0 } else { sigma },
        radius: r,
        norm: (1.0 / sum) as f32,
        direction: direction(horizontal),
    }
}
