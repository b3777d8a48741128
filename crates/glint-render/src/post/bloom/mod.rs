//! Bloom: a bright-pass to ½ size (Karis average per 2×2 block), a tent over 8×8 pixels to ¼, a
//! chain of `levels` mips taken with a 13-tap filter, an upsample chain that sums them (with a
//! small make-up blur on the levels whose filters blur less than `sigma` asks), and a blend onto
//! the scene. Targets ([`Target`]): per level a "down" texture and, where a pass writes it, an
//! "up" one.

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

/// Bloom's passes. Each is a stage of its one parameter block ([`PostPass::stage`] holds
/// [`Stage::number`]); the up passes differ by level (each level has its own make-up blur).
///
/// [`PostPass::stage`]: super::PostPass::stage
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Stage {
    /// The bright-pass to ½ size.
    Prefilter,
    /// The tent to ¼.
    Quarter,
    /// A 13-tap step down the chain.
    Down,
    /// The blend onto the scene.
    Composite,
    /// The up pass into `level`.
    Up { level: u8 },
}

impl Stage {
    /// The up passes' numbers start here, past the others (a level fits below 8: at most 8).
    const FIRST_UP: u8 = 8;

    fn number(self) -> u8 {
        match self {
            Self::Prefilter => 0,
            Self::Quarter => 1,
            Self::Down => 2,
            Self::Composite => 3,
            Self::Up { level } => Self::FIRST_UP + level,
        }
    }

    fn of(number: u8) -> Option<Self> {
        [Self::Prefilter, Self::Quarter, Self::Down, Self::Composite]
            .into_iter()
            .find(|s| s.number() == number)
            .or_else(|| {
                let level = number.checked_sub(Self::FIRST_UP)?;
                (usize::from(level) < DOWN_NAMES.len()).then_some(Self::Up { level })
            })
    }
}

fn half(s: UVec2) -> UVec2 {
    UVec2::new(half_extent(s.x), half_extent(s.y))
}

/// The owner name of bloom's private targets (see [`Target`]).
pub const TARGETS: &str = "bloom";

/// Bloom's private targets, each at its own slot of [`TARGETS`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// Level `l` of the chain down (¼ size for 0, halving from there).
    Down(u8),
    /// The sum of level `l` and those below it, where a pass writes one.
    Up(u8),
    /// The ½-size bright-pass.
    Bright,
}

impl Target {
    /// Its slot among [`TARGETS`]' (`TargetRole::Private`'s `slot`).
    pub const fn slot(self) -> u8 {
        match self {
            Self::Down(l) => l,
            Self::Up(l) => 8 + l,
            Self::Bright => 16,
        }
    }
    /// Its role in a frame plan.
    pub const fn role(self) -> crate::TargetRole {
        crate::TargetRole::Private {
            effect: TARGETS,
            slot: self.slot(),
        }
    }
}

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
            down.push(c.private(TARGETS, Target::Down(l as u8).slot(), name, size));
        }
        let bright = c.private(
            TARGETS,
            Target::Bright.slot(),
            "bloom bright ½",
            half(c.size),
        );
        let scene = c.current;
        let bloom = |entry| (BLOOM, entry);
        c.fixed(
            "bloom prefilter",
            index,
            bloom("fs_prefilter"),
            Stage::Prefilter.number(),
            vec![scene],
            bright,
        );
        c.fixed(
            "bloom ¼",
            index,
            bloom("fs_quarter"),
            Stage::Quarter.number(),
            vec![bright],
            down[0],
        );
        for l in 1..levels {
            c.fixed(
                "bloom down",
                index,
                bloom("fs_down"),
                Stage::Down.number(),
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
                Target::Up(l as u8).slot(),
                UP_NAMES[l],
                c.targets[down[l]].size,
            );
            let inputs = [Some(down[l]), below].into_iter().flatten().collect();
            c.fixed(
                "bloom up",
                index,
                bloom("fs_up"),
                Stage::Up { level: l as u8 }.number(),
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
            Stage::Composite.number(),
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
        // An up pass blurs with its level's make-up blur.
        if let Some(Stage::Up { level }) = Stage::of(stage) {
            let level = u32::from(level);
            let (a, spacing) = self.level_blur(level);
            params.blur_weight = a as f32;
            params.blur_spacing = spacing;
            params.has_below = level + 1 < self.levels();
        }
        params
    }
}

#[cfg(test)]
mod tests {
    use super::{DOWN_NAMES, Stage, Target};

    #[test]
    fn stages_and_targets_have_numbers_of_their_own() {
        let levels = DOWN_NAMES.len() as u8;
        let mut stages = vec![
            Stage::Prefilter,
            Stage::Quarter,
            Stage::Down,
            Stage::Composite,
        ];
        stages.extend((0..levels).map(|level| Stage::Up { level }));
        for stage in &stages {
            assert_eq!(Stage::of(stage.number()), Some(*stage));
        }
        let mut numbers: Vec<u8> = stages.iter().map(|s| s.number()).collect();
        numbers.dedup();
        assert_eq!(numbers.len(), stages.len());
        let mut slots: Vec<u8> = (0..levels)
            .flat_map(|l| [Target::Down(l), Target::Up(l)])
            .chain([Target::Bright])
            .map(Target::slot)
            .collect();
        slots.sort();
        slots.dedup();
        assert_eq!(
            slots.len(),
            2 * levels as usize + 1,
            "no two targets share a slot"
        );
    }
}
