//! Sobel edge detection on luminance, and on linear depth when asked (then it reads the depth
//! target, which the plan makes sampleable only then).

use glam::Vec4;
use glint_scene::post::EdgeDetect;

use super::{Composer, ParamContext, PassEffect, Shader};

const EDGE: Shader = Shader {
    name: "edge detect",
    wgsl: include_str!("edge.wgsl"),
};

impl PassEffect for EdgeDetect {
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

    fn uniforms(&self, _: u8, cx: &ParamContext) -> Vec<Vec4> {
        vec![
            Vec4::new(
                self.threshold(),
                if self.use_depth { 1.0 } else { 0.0 },
                self.depth_threshold(),
                0.0,
            ),
            self.color.extend(0.0),
            Vec4::new(cx.camera.near, cx.camera.far, 0.0, 0.0),
        ]
    }
}
