//! Afterimage: blends the last output with the current frame. Its history target lives only
//! while the effect is in the stack; it restarts after a resize (a new target) or a camera cut.

use glam::Vec4;
use glint_scene::post::Afterimage;

use super::{Composer, ParamContext, PassEffect, Shader};

const AFTERIMAGE: Shader = Shader {
    name: "afterimage",
    wgsl: include_str!("afterimage.wgsl"),
};

const BLEND: u8 = 0;
const STORE: u8 = 1;

impl PassEffect for Afterimage {
    fn plan(&self, index: usize, c: &mut Composer) {
        let size = c.size;
        let history = c.persistent("afterimage", 0, "afterimage history", size);
        let blend = (AFTERIMAGE, "fs_blend");
        c.step("afterimage blend", index, blend, BLEND, vec![history]);
        let result = c.current;
        let store = (AFTERIMAGE, "fs_copy");
        c.fixed(
            "afterimage store",
            index,
            store,
            STORE,
            vec![result],
            history,
        );
    }

    fn uniforms(&self, stage: u8, cx: &ParamContext) -> Vec<Vec4> {
        match stage {
            BLEND => vec![Vec4::new(
                self.persistence(),
                if cx.history_valid { 1.0 } else { 0.0 },
                0.0,
                0.0,
            )],
            _ => Vec::new(),
        }
    }
}
