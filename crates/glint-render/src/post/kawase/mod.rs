//! The dual-filter Kawase blur: a chain of half-size downsamples, then upsamples back to full
//! size, in targets of its own ("down" at each level, "up" at each level above the smallest).

use glam::UVec2;
use glint_scene::post::{KawaseBlur, half_extent};

use super::params::post_params;
use super::{Composer, ParamContext, PassEffect, Shader};

const KAWASE: Shader = Shader {
    name: "kawase blur",
    wgsl: include_str!("kawase.wgsl"),
};

const DOWN_NAMES: [&str; 6] = [
    "kawase ½",
    "kawase ¼",
    "kawase ⅛",
    "kawase 1/16",
    "kawase 1/32",
    "kawase 1/64",
];
const UP_NAMES: [&str; 6] = [
    "kawase up ½",
    "kawase up ¼",
    "kawase up ⅛",
    "kawase up 1/16",
    "kawase up 1/32",
    "kawase up 1/64",
];
/// The owner name of its private targets: "down" at slot `l`, "up" at `UP_SLOT + l`.
pub const TARGETS: &str = "kawase blur";
/// First slot of the "up" targets: level `l` is at `UP_SLOT + l`.
pub const UP_SLOT: u8 = 8;

fn half(s: UVec2) -> UVec2 {
    UVec2::new(half_extent(s.x), half_extent(s.y))
}

post_params! {
    /// [`KawaseBlur`]'s parameters.
    pub struct KawaseParams {
        /// The taps' distance from the centre, in texels of the pass's input.
        offset: f32,
    }
}

impl PassEffect for KawaseBlur {
    type Params = KawaseParams;
    fn structure(&self) -> Vec<u64> {
        vec![u64::from(self.iterations())]
    }

    fn plan(&self, index: usize, c: &mut Composer) {
        let n = self.iterations() as usize;
        let mut size = c.size;
        let mut down = Vec::new();
        for (l, name) in DOWN_NAMES.iter().enumerate().take(n) {
            size = half(size);
            down.push(c.private(TARGETS, l as u8, name, size));
        }
        let pass_up = (KAWASE, "fs_up");
        let mut input = c.current;
        for (l, &level) in down.iter().enumerate() {
            // The first reads the image so far (loads that sanitise); the rest, levels this blur
            // wrote (hardware taps).
            let entry = if l == 0 {
                "fs_down"
            } else {
                "fs_down_filtered"
            };
            c.fixed("kawase down", index, (KAWASE, entry), 0, vec![input], level);
            input = level;
        }
        // Up through the levels above the smallest, then to full size in the next ping target.
        for l in (0..n - 1).rev() {
            let size = c.targets[down[l]].size;
            let up = c.private(TARGETS, UP_SLOT + l as u8, UP_NAMES[l], size);
            c.fixed("kawase up", index, pass_up, 0, vec![input], up);
            input = up;
        }
        let output = c.next_ping();
        c.fixed("kawase up", index, pass_up, 0, vec![input], output);
        c.current = output;
    }

    fn uniforms(&self, _: u8, _: &ParamContext) -> KawaseParams {
        KawaseParams {
            offset: self.offset(),
        }
    }
}
