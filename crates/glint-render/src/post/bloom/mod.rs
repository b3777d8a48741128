//! Bloom: a bright-pass to ½ size (Karis average per 2×2 block), a tent over 8×8 pixels to ¼, a
//! chain of `levels` mips taken with a 13-tap filter, an upsample chain that sums them (with a
//! small make-up blur on the levels whose filters blur less than `sigma` asks), and a blend onto
//! the scene. Targets: per level a "down" texture and, where a pass writes it, an "up" one.

use glam::UVec2;
use glint_scene::post::{Bloom, BloomBlend, half_extent};

use super::params::post_params;
use super::{Composer, ParamContext, PassEffect, Shader};

const DOWN_NAMES: [&str; 8] = [
    "bloom ¼",
    "bloom ⅛",
    "bloom 1/16",
    "bloom 1/32",
    "bloom 1/64",
    "bloom 1/128",
    "bloom 1/256",
    "bloom 1/512",
];
const UP_NAMES: [&str; 8] = [
    "bloom up ¼",
    "bloom up ⅛",
    "bloom up 1/16",
    "bloom up 1/32",
    "bloom up 1/64",
    "bloom up 1/128",
    "bloom up 1/256",
    "bloom up 1/512",
];

const BLOOM: Shader = Shader {
    name: "bloom",
    wgsl: include_str!("bloom.wgsl"),
};

/// The passes' stage numbers (all but the up passes read the same parameters).
#[derive(Clone, Copy)]
enum Stage {
    Prefilter,
    Quarter,
    Down,
    Composite,
}

/// The up pass into level `l` is stage `UP_STAGE + l`: each level has its own make-up blur.
const UP_STAGE: u8 = 8;

fn half(s: UVec2) -> UVec2 {
    UVec2::new(half_extent(s.x), half_extent(s.y))
}

/// The owner name of bloom's private targets: "down" at slot `l`, "up" at `UP_SLOT + l`, the
/// ½-size bright-pass at `BRIGHT_SLOT`.
pub const TARGETS: &str = "bloom";
/// First slot of the "up" targets: level `l` is at `UP_SLOT + l`.
pub const UP_SLOT: u8 = 8;
/// Slot of the ½-size bright-pass target.
pub const BRIGHT_SLOT: u8 = 16;

post_params! {
    /// [`Bloom`]'s parameters, one block for all its passes.
    pub struct BloomParams {
        /// Brightness where the bright-pass starts.
        threshold: f32,
        /// The soft knee below it, as a fraction of it.
        knee: f32,
        /// An up pass's make-up blur: a of [a, 1 − 2a, a] (0: none).
        blur_weight: f32,
        /// Its taps' spacing, in whole texels.
        blur_spacing: u32,
        /// An up pass sums in the level below.
        has_below: bool,
        /// The composite's strength.
        intensity: f32,
        /// The composite blends (energy-preserving) instead of adding.
        energy_preserving: bool,
        /// Levels summed into the bloom.
        levels: u32,
    }
}

impl PassEffect for Bloom {
    type Params = BloomParams;
    fn structure(&self) -> Vec<u64> {
        // Which levels need a make-up blur decides which up passes exist.
        let blurred = (0..self.levels()).fold(0u64, |bits, l| {
            bits | (u64::from(self.level_blur(l).0 > 0.0) << l)
        });
        vec![u64::from(self.levels()), blurred]
    }

    fn plan(&self, index: usize, c: &mut Composer) {
        let levels = self.levels() as usize;
        let mut size = half(half(c.size));
        let mut down = Vec::new();
        for (l, name) in DOWN_NAMES.iter().enumerate().take(levels) {
            if l > 0 {
                size = half(size);
            }
            down.push(c.private(TARGETS, l as u8, name, size));
        }
        let bright = c.private(TARGETS, BRIGHT_SLOT, "bloom bright ½", half(c.size));
        let scene = c.current;
        let bloom = |entry| (BLOOM, entry);
        c.fixed(
            "bloom prefilter",
            index,
            bloom("fs_prefilter"),
            Stage::Prefilter as u8,
            vec![scene],
            bright,
        );
        c.fixed(
            "bloom ¼",
            index,
            bloom("fs_quarter"),
            Stage::Quarter as u8,
            vec![bright],
            down[0],
        );
        for l in 1..levels {
            c.fixed(
                "bloom down",
                index,
                bloom("fs_down"),
                Stage::Down as u8,
                vec![down[l - 1]],
                down[l],
            );
        }
        // From the smallest level up: up[l] = blur_l(down[l]) + upsample(up[l + 1]). The smallest
        // level needs no pass of its own unless it is blurred.
        let mut below = None;
        for l in (0..levels).rev() {
            if below.is_none() && self.level_blur(l as u32).0 == 0.0 {
                below = Some(down[l]);
                continue;
            }
            let up = c.private(
                TARGETS,
                UP_SLOT + l as u8,
                UP_NAMES[l],
                c.targets[down[l]].size,
            );
            let inputs = [Some(down[l]), below].into_iter().flatten().collect();
            c.fixed(
                "bloom up",
                index,
                bloom("fs_up"),
                UP_STAGE + l as u8,
                inputs,
                up,
            );
            below = Some(up);
        }
        // The blend is per pixel: the colour effects after bloom fuse into it.
        c.per_pixel_tail(
            "bloom composite",
            index,
            bloom("bloom_composite"),
            Stage::Composite as u8,
            vec![scene, below.expect("at least one level")],
        );
    }

    fn uniforms(&self, stage: u8, _: &ParamContext) -> BloomParams {
        let mut params = BloomParams {
            threshold: self.threshold(),
            knee: self.knee(),
            intensity: self.intensity(),
            energy_preserving: self.blend == BloomBlend::EnergyPreserving,
            levels: self.levels(),
            ..Default::default()
        };
        // The up pass into level l is stage UP_STAGE + l, with that level's make-up blur.
        if stage >= UP_STAGE {
            let level = u32::from(stage - UP_STAGE);
            let (a, spacing) = self.level_blur(level);
            params.blur_weight = a as f32;
            params.blur_spacing = spacing;
            params.has_below = level + 1 < self.levels();
        }
        params
    }
}
