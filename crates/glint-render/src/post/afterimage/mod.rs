//! Afterimage: blends the last output with the current frame. Its history target lives only
//! while the effect is in the stack; it restarts after a resize (a new target) or a camera cut.

use glam::Vec4;
use glint_scene::post::Afterimage;

use super::{Composer, Params, PostPass, Program, StaticModule};
use crate::plan::TargetRole;

pub(crate) fn plan(index: usize, c: &mut Composer) {
    let size = c.size;
    let history = c.target(TargetRole::History, "afterimage history", size);
    c.step(
        "afterimage blend",
        index,
        StaticModule::Afterimage,
        "fs_blend",
        Params::AfterimageBlend,
        vec![history],
    );
    let result = c.current;
    c.push(
        "afterimage store",
        PostPass {
            program: Program::Static {
                module: StaticModule::Afterimage,
                entry: "fs_copy",
            },
            effect: Some(index),
            params: Params::AfterimageStore,
            inputs: vec![result],
            output: history,
            luts: Vec::new(),
        },
    );
}

pub fn params(a: &Afterimage, history_valid: bool) -> Vec<Vec4> {
    vec![Vec4::new(
        a.persistence.clamp(0.0, 0.999),
        if history_valid { 1.0 } else { 0.0 },
        0.0,
        0.0,
    )]
}
