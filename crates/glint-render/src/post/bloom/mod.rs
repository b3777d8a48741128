//! Bloom: bright-pass with a Karis-weighted ½-size downsample, a mip chain of `levels`, a
//! Gaussian on each level, an upsample chain that sums them, and a blend onto the scene.
//! Targets: per level a "down" texture and a "temp" one (blur scratch, then the upsampled sum).

use glam::{UVec2, Vec4};
use glint_scene::post::{Bloom, BloomBlend, half_extent};

use super::blur::{GAUSSIAN, gaussian_params};
use super::{Composer, ParamContext, PassEffect, Shader, stages};

const DOWN_NAMES: [&str; 8] = [
    "bloom ½",
    "bloom ¼",
    "bloom ⅛",
    "bloom 1/16",
    "bloom 1/32",
    "bloom 1/64",
    "bloom 1/128",
    "bloom 1/256",
];
const TEMP_NAMES: [&str; 8] = [
    "bloom tmp ½",
    "bloom tmp ¼",
    "bloom tmp ⅛",
    "bloom tmp 1/16",
    "bloom tmp 1/32",
    "bloom tmp 1/64",
    "bloom tmp 1/128",
    "bloom tmp 1/256",
];

const BLOOM: Shader = Shader {
    name: "bloom",
    wgsl: include_str!("bloom.wgsl"),
};

stages!(Stage {
    Prefilter,
    Down,
    BlurH,
    BlurV,
    Up,
    Composite,
});

fn half(s: UVec2) -> UVec2 {
    UVec2::new(half_extent(s.x), half_extent(s.y))
}

/// The owner name of bloom's private targets: "down" at slot `l`, "temp" at `TEMP_SLOT + l`.
pub const TARGETS: &str = "bloom";
pub const TEMP_SLOT: u8 = 8;

impl PassEffect for Bloom {
    fn structure(&self) -> Vec<u64> {
        vec![u64::from(self.levels())]
    }

    fn plan(&self, index: usize, c: &mut Composer) {
        let levels = self.levels() as usize;
        let mut size = c.size;
        let mut down = Vec::new();
        let mut temp = Vec::new();
        for l in 0..levels {
            size = half(size);
            down.push(c.private(TARGETS, l as u8, DOWN_NAMES[l], size));
            temp.push(c.private(TARGETS, TEMP_SLOT + l as u8, TEMP_NAMES[l], size));
        }
        let scene = c.current;
        let bloom = |entry| (BLOOM, entry);
        // The blur steps reuse the Gaussian's shader.
        let blur = (GAUSSIAN, "fs_gaussian");
        let prefilter = bloom("fs_prefilter");
        c.fixed(
            "bloom prefilter",
            index,
            prefilter,
            Stage::Prefilter as u8,
            vec![scene],
            down[0],
        );
        // Each level is blurred before the next is taken from it, so blur widens level by level.
        for l in 0..levels {
            if l > 0 {
                c.fixed(
                    "bloom down",
                    index,
                    bloom("fs_down"),
                    Stage::Down as u8,
                    vec![down[l - 1]],
                    down[l],
                );
            }
            c.fixed(
                "bloom blur h",
                index,
                blur,
                Stage::BlurH as u8,
                vec![down[l]],
                temp[l],
            );
            c.fixed(
                "bloom blur v",
                index,
                blur,
                Stage::BlurV as u8,
                vec![temp[l]],
                down[l],
            );
        }
        // Sum from the smallest level up: temp[l] = down[l] + upsample(sum below).
        let mut below = down[levels - 1];
        for l in (0..levels - 1).rev() {
            c.fixed(
                "bloom up",
                index,
                bloom("fs_up"),
                Stage::Up as u8,
                vec![down[l], below],
                temp[l],
            );
            below = temp[l];
        }
        let output = c.next_ping();
        let composite = bloom("fs_composite");
        c.fixed(
            "bloom composite",
            index,
            composite,
            Stage::Composite as u8,
            vec![scene, below],
            output,
        );
        c.current = output;
    }

    fn uniforms(&self, stage: u8, _: &ParamContext) -> Vec<Vec4> {
        match Stage::of(stage) {
            Some(Stage::Prefilter) => vec![Vec4::new(self.threshold(), self.knee(), 0.0, 0.0)],
            Some(blur @ (Stage::BlurH | Stage::BlurV)) => {
                gaussian_params(self.sigma, Bloom::BLUR_EXTENT, blur == Stage::BlurH)
            }
            Some(Stage::Composite) => vec![Vec4::new(
                self.intensity(),
                if self.blend == BloomBlend::EnergyPreserving {
                    1.0
                } else {
                    0.0
                },
                self.levels() as f32,
                0.0,
            )],
            // The box down- and upsamples take no parameters; there is no other stage.
            Some(Stage::Down | Stage::Up) | None => Vec::new(),
        }
    }
}
