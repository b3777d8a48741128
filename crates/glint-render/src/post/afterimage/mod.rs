//! Afterimage: blends the last output with the current frame. Its history target lives only
//! while the effect is in the stack; it restarts after a resize (a new target) or a camera cut.

use glint_scene::post::Afterimage;

use super::params::post_params;
use super::{Composer, ParamContext, PassEffect, Shader};

/// The owner name of its private target: the history (0).
pub const TARGETS: &str = "afterimage";

const AFTERIMAGE: Shader = Shader {
    name: "afterimage",
    wgsl: include_str!("afterimage.wgsl"),
};

post_params! {
    /// [`Afterimage`]'s parameters (the store, a copy, reads none).
    pub struct AfterimageParams {
        /// How much of the history stays, clamped to 0.999.
        persistence: f32,
        /// The history holds last frame's output (not right after a resize or a camera cut).
        history_valid: bool,
    }
}

impl PassEffect for Afterimage {
    type Params = AfterimageParams;

    fn plan(&self, index: usize, c: &mut Composer) {
        let size = c.size;
        let history = c.persistent(TARGETS, 0, "afterimage history", size);
        let blend = (AFTERIMAGE, "fs_blend");
        c.step("afterimage blend", index, blend, 0, vec![history]);
        let result = c.current;
        let store = (AFTERIMAGE, "fs_copy");
        c.fixed("afterimage store", index, store, 0, vec![result], history);
    }

    fn uniforms(&self, _: u8, cx: &ParamContext) -> AfterimageParams {
        AfterimageParams {
            persistence: self.persistence(),
            history_valid: cx.history_valid,
        }
    }
}
