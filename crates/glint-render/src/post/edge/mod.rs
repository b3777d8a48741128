//! Sobel edge detection on luminance, and on linear depth when asked (then it reads the depth
//! target, which the plan makes sampleable only then).

use glam::Vec3;
use glint_scene::post::EdgeDetect;

use super::params::post_params;
use super::{Composer, ParamContext, PassEffect, Shader};

const EDGE: Shader = Shader {
    name: "edge detect",
    wgsl: include_str!("edge.wgsl"),
};

post_params! {
    /// [`EdgeDetect`]'s parameters.
    pub struct EdgeParams {
        /// Sobel magnitude of luminance where an edge starts.
        threshold: f32,
        /// Edges of linear depth too (t1 is the depth then).
        use_depth: bool,
        /// Sobel magnitude of depth, relative to the pixel's depth, where an edge starts.
        depth_threshold: f32,
        /// The edges' colour.
        color: Vec3,
        /// The camera's near plane.
        near: f32,
        /// The camera's far plane.
        far: f32,
    }
}

impl PassEffect for EdgeDetect {
    type Params = EdgeParams;
    fn structure(&self) -> Vec<u64> {
        vec![u64::from(self.use_depth)]
    }

    fn plan(&self, index: usize, c: &mut Composer) {
        let extra = if self.use_depth {
            vec![c.depth()]
        } else {
            vec![]
        };
        c.step("edge detect", index, (EDGE, "fs_edge"), 0, extra);
    }

    fn uniforms(&self, _: u8, cx: &ParamContext) -> EdgeParams {
        EdgeParams {
            threshold: self.threshold(),
            use_depth: self.use_depth,
            depth_threshold: self.depth_threshold(),
            color: self.color,
            near: cx.camera.near,
            far: cx.camera.far,
        }
    }
}
