//! FXAA: one per-pixel pass reading the image around each pixel, which leads the fused pass
//! after it (so a stack ending `…, Tonemap, Fxaa` costs one pass more than without it).

use glint_scene::post::Fxaa;

use super::params::post_params;
use super::{Composer, ParamContext, PassEffect, Shader};

const FXAA: Shader = Shader {
    name: "fxaa",
    wgsl: include_str!("fxaa.wgsl"),
};

post_params! {
    /// [`Fxaa`]'s parameters.
    pub struct FxaaParams {
        /// Local contrast, relative to the brightest luma, below which a pixel is left alone.
        edge_threshold: f32,
        /// Absolute contrast below which a pixel is left alone (the dark).
        edge_threshold_min: f32,
        /// How much the sub-pixel (speck) blend may take.
        subpixel: f32,
        /// Search steps along an edge, each way.
        search_steps: u32,
    }
}

impl PassEffect for Fxaa {
    type Params = FxaaParams;
    fn reads_luma_in_alpha(&self) -> bool {
        true
    }
    fn plan(&self, index: usize, c: &mut Composer) {
        let input = c.current;
        // Where the pass before stored the luma in alpha, gather it; else work it out per load.
        let function = if c.luma_alpha == Some(input) {
            "fxaa_at_stored_luma"
        } else {
            "fxaa_at"
        };
        c.per_pixel_tail("fxaa", index, (FXAA, function), 0, vec![input]);
    }

    fn uniforms(&self, _: u8, _: &ParamContext) -> FxaaParams {
        FxaaParams {
            edge_threshold: self.edge_threshold(),
            edge_threshold_min: self.edge_threshold_min(),
            subpixel: self.subpixel(),
            search_steps: self.search_steps(),
        }
    }
}
