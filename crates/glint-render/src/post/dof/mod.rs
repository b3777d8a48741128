//! Depth of field: a CoC pass (colour + signed circle of confusion from linear depth, thin-lens
//! model) and a scatter-as-gather pass over a disc of samples with separate near/far handling.

use glam::{UVec2, Vec4};
use glint_scene::post::DepthOfField;

use super::{Composer, ParamContext, Params, StaticModule};
use crate::plan::TargetRole;

pub(crate) fn plan(index: usize, c: &mut Composer) {
    let depth = c.depth();
    let size = c.size;
    let coc = c.target(TargetRole::Coc, "dof colour+coc", size);
    let input = c.current;
    let dof = |entry| (StaticModule::Dof, entry);
    c.fixed(
        "dof coc",
        index,
        dof("fs_coc"),
        Params::DofCoc,
        vec![input, depth],
        coc,
    );
    let tiles = UVec2::new(size.x.div_ceil(TILE), size.y.div_ceil(TILE));
    let tile_max = c.target(TargetRole::DofTileMax, "dof tile max", tiles);
    let neighbour_max = c.target(TargetRole::DofNeighbourMax, "dof neighbour max", tiles);
    for (name, entry, input, output) in [
        ("dof tile max", "fs_tile_max", coc, tile_max),
        (
            "dof neighbour max",
            "fs_neighbour_max",
            tile_max,
            neighbour_max,
        ),
    ] {
        c.fixed(
            name,
            index,
            dof(entry),
            Params::DofTiles,
            vec![input],
            output,
        );
    }
    c.current = coc;
    c.step(
        "dof gather",
        index,
        StaticModule::Dof,
        "fs_gather",
        Params::DofGather,
        vec![neighbour_max],
    );
}

/// Tile size of the CoC max passes, as in `dof.wgsl`.
pub const TILE: u32 = 8;

/// Circle-of-confusion radius in pixels per unit of `(d − focus) / d`: half the thin-lens blur
/// diameter `aperture × |d − focus| / (focus × d)` mapped to pixels at the focus plane.
pub fn coc_scale(d: &DepthOfField, fov_y: f32, height: u32) -> f32 {
    let focus = d.focus_distance.max(1e-4);
    let tan = (fov_y * 0.5).tan().max(1e-6);
    0.5 * d.aperture.max(0.0) * height as f32 / (2.0 * focus * tan)
}

pub fn params(d: &DepthOfField, params: Params, cx: &ParamContext) -> Vec<Vec4> {
    let max_radius = d.max_radius.clamp(0.0, 64.0);
    match params {
        Params::DofCoc => vec![
            Vec4::new(
                cx.camera.near,
                cx.camera.far,
                d.focus_distance.max(1e-4),
                coc_scale(d, cx.camera.fov_y, cx.camera.size.y),
            ),
            Vec4::new(max_radius, 0.0, 0.0, 0.0),
        ],
        Params::DofGather => vec![Vec4::new(
            max_radius,
            d.samples.clamp(1, 256) as f32,
            0.0,
            0.0,
        )],
        _ => Vec::new(),
    }
}
