//! Bloom: bright-pass with a Karis-weighted ½-size downsample, a mip chain of `levels`, a
//! Gaussian on each level, an upsample chain that sums them, and a blend onto the scene.
//! Targets: per level a "down" texture and a "temp" one (blur scratch, then the upsampled sum).

use glam::{UVec2, Vec4};
use glint_scene::post::{Bloom, BloomBlend};

use super::blur::gaussian_params;
use super::{Composer, Params, StaticModule};
use crate::plan::TargetRole;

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

fn half(s: UVec2) -> UVec2 {
    UVec2::new(s.x.div_ceil(2), s.y.div_ceil(2)).max(UVec2::ONE)
}

fn pass(
    c: &mut Composer,
    name: &'static str,
    index: usize,
    entry: &'static str,
    params: Params,
    inputs: Vec<usize>,
    output: usize,
) {
    // The blur steps reuse the Gaussian's shader.
    let module = if entry == "fs_gaussian" {
        StaticModule::Gaussian
    } else {
        StaticModule::Bloom
    };
    c.fixed(name, index, (module, entry), params, inputs, output);
}

pub(crate) fn plan(b: &Bloom, index: usize, c: &mut Composer) {
    let levels = b.levels.clamp(1, 8) as usize;
    let mut size = c.size;
    let mut down = Vec::new();
    let mut temp = Vec::new();
    for l in 0..levels {
        size = half(size);
        down.push(c.target(TargetRole::BloomDown(l as u8), DOWN_NAMES[l], size));
        temp.push(c.target(TargetRole::BloomTemp(l as u8), TEMP_NAMES[l], size));
    }
    let scene = c.current;
    pass(
        c,
        "bloom prefilter",
        index,
        "fs_prefilter",
        Params::BloomPrefilter,
        vec![scene],
        down[0],
    );
    // Each level is blurred before the next is taken from it, so blur widens level by level.
    for l in 0..levels {
        if l > 0 {
            pass(
                c,
                "bloom down",
                index,
                "fs_down",
                Params::BloomDown,
                vec![down[l - 1]],
                down[l],
            );
        }
        pass(
            c,
            "bloom blur h",
            index,
            "fs_gaussian",
            Params::BloomBlur { horizontal: true },
            vec![down[l]],
            temp[l],
        );
        pass(
            c,
            "bloom blur v",
            index,
            "fs_gaussian",
            Params::BloomBlur { horizontal: false },
            vec![temp[l]],
            down[l],
        );
    }
    // Sum from the smallest level up: temp[l] = down[l] + upsample(sum below).
    let mut below = down[levels - 1];
    for l in (0..levels - 1).rev() {
        pass(
            c,
            "bloom up",
            index,
            "fs_up",
            Params::BloomUp,
            vec![down[l], below],
            temp[l],
        );
        below = temp[l];
    }
    let output = c.next_ping();
    pass(
        c,
        "bloom composite",
        index,
        "fs_composite",
        Params::BloomComposite,
        vec![scene, below],
        output,
    );
    c.current = output;
}

pub fn params(b: &Bloom, params: Params) -> Vec<Vec4> {
    match params {
        Params::BloomPrefilter => vec![Vec4::new(
            b.threshold.max(0.0),
            b.knee.clamp(0.0, 1.0),
            0.0,
            0.0,
        )],
        Params::BloomBlur { horizontal } => gaussian_params(b.sigma, 3.0, horizontal),
        Params::BloomComposite => vec![Vec4::new(
            b.intensity.max(0.0),
            if b.blend == BloomBlend::EnergyPreserving {
                1.0
            } else {
                0.0
            },
            b.levels.clamp(1, 8) as f32,
            0.0,
        )],
        _ => Vec::new(),
    }
}
