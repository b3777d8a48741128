//! True motion blur: tile-max and neighbour-max velocity passes, then a depth- and
//! velocity-aware gather along the dominant velocity. Reads the velocity target the lit pass
//! writes only while this effect is enabled, and the depth target.

use glam::{UVec2, Vec4};
use glint_scene::Camera;
use glint_scene::post::MotionBlur;

use super::{Composer, Params, StaticModule};
use crate::plan::TargetRole;

pub fn tile_size(m: &MotionBlur) -> u32 {
    m.tile_size.clamp(4, 64)
}

pub(crate) fn plan(m: &MotionBlur, index: usize, c: &mut Composer) {
    if m.shutter_angle <= 0.0 {
        return; // a closed shutter is no blur: nothing to run
    }
    let velocity = c
        .targets
        .iter()
        .position(|t| t.role == TargetRole::Velocity)
        .expect("the lit pass writes velocity when motion blur is on");
    let depth = c.depth();
    let size = c.size;
    let t = tile_size(m);
    let tiles = UVec2::new(size.x.div_ceil(t), size.y.div_ceil(t));
    let tile_max = c.target(TargetRole::MotionTileMax, "motion tile max", tiles);
    let neighbour_max = c.target(
        TargetRole::MotionNeighbourMax,
        "motion neighbour max",
        tiles,
    );
    for (name, entry, input, output) in [
        ("motion tile max", "fs_tile_max", velocity, tile_max),
        (
            "motion neighbour max",
            "fs_neighbour_max",
            tile_max,
            neighbour_max,
        ),
    ] {
        c.fixed(
            name,
            index,
            (StaticModule::Motion, entry),
            Params::Motion,
            vec![input],
            output,
        );
    }
    c.step(
        "motion gather",
        index,
        StaticModule::Motion,
        "fs_gather",
        Params::Motion,
        vec![velocity, neighbour_max, depth],
    );
}

pub fn params(m: &MotionBlur, camera: &Camera) -> Vec<Vec4> {
    vec![
        Vec4::new(
            m.shutter_angle.clamp(0.0, 1.0),
            m.samples.clamp(1, 128) as f32,
            m.max_radius.clamp(0.0, 256.0),
            tile_size(m) as f32,
        ),
        Vec4::new(camera.near, camera.far, 0.0, 0.0),
    ]
}
