//! Sobel edge detection on luminance, and on linear depth when asked (then it reads the depth
//! target, which the plan makes sampleable only then).

use glam::Vec4;
use glint_scene::Camera;
use glint_scene::post::EdgeDetect;

use super::{Composer, Params, StaticModule};

pub(crate) fn plan(e: &EdgeDetect, index: usize, c: &mut Composer) {
    let extra = if e.use_depth { vec![c.depth()] } else { vec![] };
    c.step(
        "edge detect",
        index,
        StaticModule::Edge,
        "fs_edge",
        Params::Edge,
        extra,
    );
}

pub fn params(e: &EdgeDetect, camera: &Camera) -> Vec<Vec4> {
    vec![
        Vec4::new(
            e.threshold.max(0.0),
            if e.use_depth { 1.0 } else { 0.0 },
            e.depth_threshold.max(0.0),
            0.0,
        ),
        e.color.extend(0.0),
        Vec4::new(camera.near, camera.far, 0.0, 0.0),
    ]
}
