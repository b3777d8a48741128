//! Afterimage: blends the last output with the current frame. Its history target lives only
//! while the effect is in the stack; it restarts after a resize (a new target) or a camera cut.

use glam::Vec4;
use glint_scene::post::Afterimage;

use super::{Composer, Params, StaticModule};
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
    c.fixed(
        "afterimage store",
        index,
        (StaticModule::Afterimage, "fs_copy"),
        Params::AfterimageStore,
        vec![result],
        history,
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
