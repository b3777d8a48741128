//! Temporal anti-aliasing: the resolve blends this frame's jittered sample into the history
//! reprojected along the velocity of the nearest surface about the pixel, clipped to the
//! pixel's neighbourhood and dropped where depth says the surface is new; the store keeps the
//! result, with the pixel's inverse view depth in alpha, as next frame's history (a pass cannot
//! read the target it writes). The jitter itself
//! is the camera's lens shift (`glint_scene::jitter_shift`), so the lit pass needs no code of
//! its own for it and its velocity leaves it out.

use glam::{DMat4, Vec2, Vec4};
use glint_scene::CameraView;
use glint_scene::post::{Taa, TaaClip};

use super::params::post_params;
use super::{Composer, ParamContext, PassEffect, Shader};

/// The owner name of its private target: the history (0).
pub const TARGETS: &str = "taa";

/// The history: the resolved colour of last frame in rgb, its inverse view depth in alpha (0
/// for the background), what a test reads back with `Renderer::read_target`.
pub const HISTORY: crate::TargetRole = crate::TargetRole::Private {
    effect: TARGETS,
    slot: 0,
};

const TAA: Shader = Shader {
    name: "taa",
    wgsl: include_str!("taa.wgsl"),
};

post_params! {
    /// [`Taa`]'s parameters (the store reads none).
    pub struct TaaParams {
        /// The current frame's weight where the history is read at a texel's centre…
        blend: f32,
        /// …and where it is read halfway between two.
        motion_blend: f32,
        /// Relative depth difference that makes a disocclusion.
        depth_tolerance: f32,
        /// 0: variance clipping, 1: min/max.
        clip: u32,
        /// The history holds last frame's resolve.
        history_valid: bool,
        /// Last frame's view depth of a point of this frame's view space: minus the z row of
        /// (last frame's view) × (this frame's view)⁻¹.
        previous_depth_row: Vec4,
        /// View-space x and y of the ray through NDC (1, 1) at depth 1: tan(fov/2) × aspect,
        /// tan(fov/2).
        ray: Vec2,
        /// Where the background (at infinity, whose velocity is 0) was last frame: the x, y and
        /// w rows of last frame's projection × its rotation⁻¹ × this frame's rotation, applied to
        /// a view-space direction.
        background_x: Vec4,
        /// …
        background_y: Vec4,
        /// …
        background_w: Vec4,
    }
}

impl PassEffect for Taa {
    type Params = TaaParams;

    fn plan(&self, index: usize, c: &mut Composer) {
        let size = c.size;
        let history = c.persistent(TARGETS, 0, "taa history", size);
        let velocity = c.velocity();
        let resolve = (TAA, "fs_resolve");
        c.step("taa resolve", index, resolve, 0, vec![history, velocity]);
        let resolved = c.current;
        let store = (TAA, "fs_store");
        c.fixed(
            "taa store",
            index,
            store,
            1,
            vec![resolved, velocity],
            history,
        );
    }

    fn uniforms(&self, _: u8, cx: &ParamContext) -> TaaParams {
        let (previous_depth_row, ray) = cx.view.map_or((Vec4::ZERO, Vec2::ONE), reprojection);
        let [background_x, background_y, background_w] = cx
            .view
            .map_or([Vec4::X, Vec4::Y, Vec4::W], background_reprojection);
        TaaParams {
            blend: self.blend(),
            motion_blend: self.motion_blend(),
            depth_tolerance: self.depth_tolerance(),
            clip: match self.clip {
                TaaClip::Variance => 0,
                TaaClip::MinMax => 1,
            },
            // Without a scene (an image given to render) there is no velocity to reproject by.
            history_valid: cx.history_valid && cx.view.is_some(),
            previous_depth_row,
            ray,
            background_x,
            background_y,
            background_w,
        }
    }
}

/// What the resolve reprojects depth with: last frame's view depth of a point of this frame's
/// view space as a row, and the ray's scale ([`TaaParams`]). Built in f64 from the camera
/// positions' difference, so it stays precise far from the origin.
fn reprojection(view: &CameraView) -> (Vec4, Vec2) {
    let shift = DMat4::from_translation(view.position - view.prev_position);
    let previous_from_current =
        DMat4::from_quat(view.prev_rotation.inverse()) * shift * DMat4::from_quat(view.rotation);
    let tan = (f64::from(view.camera.fov_y) * 0.5).tan();
    let row = -previous_from_current.row(2);
    let ray = Vec2::new((tan * view.camera.aspect()) as f32, tan as f32);
    (row.as_vec4(), ray)
}

/// The x, y and w rows that take a direction in this frame's view space to last frame's clip
/// space ([`TaaParams`]): what the background moved by, where the camera turned.
fn background_reprojection(view: &CameraView) -> [Vec4; 3] {
    let m = view.camera.projection()
        * DMat4::from_quat(view.prev_rotation.inverse())
        * DMat4::from_quat(view.rotation);
    [m.row(0), m.row(1), m.row(3)].map(|r| r.as_vec4())
}
