//! Afterimage: blends the last output with the current frame. Its history target lives only
//! while the effect is in the stack; it restarts after a resize (a new target) or a camera cut.

use glam::Vec4;
use glint_scene::post::Afterimage;

use super::{Composer, ParamContext, PassEffect, Shader, stages};

/// The owner name of its private target: the history (0).
pub const TARGETS: &str = "afterimage";

const AFTERIMAGE: Shader = Shader {
    name: "afterimage",
    wgsl: include_str!("afterimage.wgsl"),
};

stages!(Stage { Blend, Store });

impl PassEffect for Afterimage {
    fn plan(&self, index: usize, c: &mut Composer) {
        let size = c.size;
        let history = c.persistent(TARGETS, 0, "afterimage history", size);
        let blend = (AFTERIMAGE, "fs_blend");
        c.step(
            "afterimage blend",
            index,
            blend,
            Stage::Blend as u8,
            vec![history],
        );
        let result = c.current;
        let store = (AFTERIMAGE, "fs_copy");
        c.fixed(
            "afterimage store",
            index,
            store,
            Stage::Store as u8,
            vec![result],
            history,
        );
    }

    fn uniforms(&self, stage: u8, cx: &ParamContext) -> Vec<Vec4> {
        match Stage::of(stage) {
            Some(Stage::Blend) => vec![Vec4::new(
                self.persistence(),
                if cx.history_valid { 1.0 } else { 0.0 },
                0.0,
                0.0,
            )],
            // The store is a plain copy; there is no other stage.
            Some(Stage::Store) | None => Vec::new(),
        }
    }
}
