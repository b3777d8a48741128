//! FXAA: one per-pixel pass reading the image around each pixel, which leads the fused pass
//! after it (so a stack ending `…, Tonemap, Fxaa` costs one pass more than without it).

use glam::Vec4;
use glint_scene::post::Fxaa;

use super::{Composer, ParamContext, PassEffect, Shader};

const FXAA: Shader = Shader {
    name: "fxaa",
    wgsl: include_str!("fxaa.wgsl"),
};

impl PassEffect for Fxaa {
    fn plan(&self, index: usize, c: &mut Composer) {
        let input = c.current;
        // Where the pass before stored the luma in alpha, gather it; else work it out per load.
        let function = if c.luma_alpha == Some(input) {
            "fxaa_at_stored_luma"
        } else {
            "fxaa_at"
        };
        c.per_pixel_tail("fxaa", index, (FXAA, function), 0, 1, vec![input]);
    }

    fn uniforms(&self, _: u8, _: &ParamContext) -> Vec<Vec4> {
        vec![Vec4::new(
            self.edge_threshold(),
            self.edge_threshold_min(),
            self.subpixel(),
            self.search_steps() as f32,
        )]
    }
}
