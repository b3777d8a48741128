//! Box and Gaussian blurs: separable horizontal + vertical passes (the 4-sample box is one pass).

use glam::Vec4;
use glint_scene::post::{BoxBlur, GaussianBlur, gaussian_radius};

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

impl PassEffect for BoxBlur {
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

    fn uniforms(&self, stage: u8, _: &ParamContext) -> Vec<Vec4> {
        if self.radius == 0 {
            return Vec::new();
        }
        let (dx, dy) = direction(Stage::of(stage) == Some(Stage::Horizontal));
        vec![Vec4::new(self.radius() as f32, dx, dy, 0.0)]
    }
}

impl PassEffect for GaussianBlur {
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

    fn uniforms(&self, stage: u8, _: &ParamContext) -> Vec<Vec4> {
        let horizontal = Stage::of(stage) == Some(Stage::Horizontal);
        gaussian_params(self.sigma, self.extent, horizontal)
    }
}

fn direction(horizontal: bool) -> (f32, f32) {
    if horizontal { (1.0, 0.0) } else { (0.0, 1.0) }
}

/// The Gaussian shader's parameters: σ, radius, 1 / Σ weights, and the direction.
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
