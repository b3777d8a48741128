//! True motion blur: tile-max and neighbour-max velocity passes (each keeping a dominant and a
//! second direction), then a depth- and velocity-aware gather along two lines. Reads the velocity target the lit pass
//! writes only while this effect is enabled with an open shutter (which holds each pixel's
//! inverse depth too, so the gather needs no depth target).

use glam::UVec2;
use glint_scene::post::MotionBlur;

use super::params::post_params;
use super::{Composer, ParamContext, PassEffect, Shader, Tiles};

/// The owner name of its private targets: tile max (0), neighbour max (1).
pub const TARGETS: &str = "motion blur";

const MOTION: Shader = Shader {
    name: "motion blur",
    wgsl: include_str!("motion.wgsl"),
};

post_params! {
    /// [`MotionBlur`]'s parameters, the same for its three passes.
    pub struct MotionParams {
        /// The share of the frame the shutter is open (velocities scale by it).
        shutter: f32,
        /// The most samples a gathering pixel takes.
        samples: u32,
        /// The longest streak, in pixels.
        max_radius: f32,
        /// Tile size of the tile and neighbour max, in pixels.
        tile_size: u32,
        /// The camera's far plane, the depth of what nothing covers.
        far: f32,
    }
}

impl PassEffect for MotionBlur {
    type Params = MotionParams;
    fn structure(&self) -> Vec<u64> {
        vec![
            u64::from(self.tile_size()),
            u64::from(self.shutter_angle > 0.0),
        ]
    }

    fn plan(&self, index: usize, c: &mut Composer) {
        if self.shutter_angle <= 0.0 {
            return; // a closed shutter is no blur: nothing to run
        }
        let velocity = c.velocity();
        let size = c.size;
        let t = self.tile_size();
        let tiles = UVec2::new(size.x.div_ceil(t), size.y.div_ceil(t));
        let tile_max = c.private(TARGETS, 0, "motion tile max", tiles);
        let neighbour_max = c.private(TARGETS, 1, "motion neighbour max", tiles);
        let motion = |entry| (MOTION, entry);
        c.fixed(
            "motion tile max",
            index,
            motion("fs_tile_max"),
            0,
            vec![velocity],
            tile_max,
        );
        let neighbours = motion("fs_neighbour_max");
        c.fixed(
            "motion neighbour max",
            index,
            neighbours,
            0,
            vec![tile_max],
            neighbour_max,
        );
        let extra = vec![velocity, neighbour_max];
        c.step("motion gather", index, motion("fs_gather"), 0, extra);
        c.tiled(Tiles {
            size: t,
            cheap: "fs_still",
            middle: Some("fs_subpixel"),
        });
    }

    fn uniforms(&self, _: u8, cx: &ParamContext) -> MotionParams {
        MotionParams {
            shutter: self.shutter(),
            samples: self.samples(),
            max_radius: self.max_radius(),
            tile_size: self.tile_size(),
            far: cx.camera.far.max(cx.camera.near),
        }
    }
}
