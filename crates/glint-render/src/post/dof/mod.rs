//! Depth of field: the signed circle of confusion from linear depth (thin-lens model,
//! [`DepthOfField::coc_scale`]), tile-max and neighbour-max CoC passes, and a scatter-as-gather
//! pass over a disc of samples with separate near/far handling. At full resolution a CoC pass
//! writes colour + CoC first; at half resolution the downsample, the tile max and the composite
//! take the CoC from depth themselves, so no full-size pass is spent on it.

use glam::UVec2;
use glint_scene::post::DepthOfField;

use super::params::post_params;
use super::{Composer, ParamContext, PassEffect, Shader, Tiles};

/// The owner name of its private targets: colour + CoC (0), tile max (1), neighbour max (2).
pub const TARGETS: &str = "depth of field";

const DOF: Shader = Shader {
    name: "depth of field",
    wgsl: include_str!("dof.wgsl"),
};

/// The passes' stage numbers (they all take the same uniforms).
#[derive(Clone, Copy)]
enum Stage {
    Coc,
    Tiles,
    Gather,
    Downsample,
    Composite,
}

post_params! {
    /// [`DepthOfField`]'s parameters, the same for every pass (several work the CoC out from
    /// depth).
    pub struct DofParams {
        /// The camera's near plane.
        near: f32,
        /// The camera's far plane.
        far: f32,
        /// The distance in focus.
        focus_distance: f32,
        /// CoC radius in pixels per unit of (d − focus) / d ([`DepthOfField::coc_scale`]).
        coc_scale: f32,
        /// The largest CoC radius, in pixels.
        max_radius: f32,
        /// The most gather samples a pixel takes.
        samples: u32,
    }
}

impl PassEffect for DepthOfField {
    type Params = DofParams;
    fn structure(&self) -> Vec<u64> {
        vec![u64::from(self.half_resolution)]
    }

    fn plan(&self, index: usize, c: &mut Composer) {
        let depth = c.depth();
        let size = c.size;
        let input = c.current;
        let dof = |entry| (DOF, entry);
        let tile = DepthOfField::TILE;
        let tiles = UVec2::new(size.x.div_ceil(tile), size.y.div_ceil(tile));
        let tile_max = c.private(TARGETS, 1, "dof tile max", tiles);
        let neighbour_max = c.private(TARGETS, 2, "dof neighbour max", tiles);
        // The CoC tiles: at half resolution from depth (there is no full-size CoC target; the
        // tile max, the downsample and the composite each work the CoC out where they need it),
        // at full resolution from the colour + CoC target.
        let (tile_entry, tile_input) = if self.half_resolution {
            ("fs_tile_max_depth", depth)
        } else {
            let coc = c.private(TARGETS, 0, "dof colour+coc", size);
            c.fixed(
                "dof coc",
                index,
                dof("fs_coc"),
                Stage::Coc as u8,
                vec![input, depth],
                coc,
            );
            c.current = coc;
            ("fs_tile_max", coc)
        };
        c.fixed(
            "dof tile max",
            index,
            dof(tile_entry),
            Stage::Tiles as u8,
            vec![tile_input],
            tile_max,
        );
        c.fixed(
            "dof neighbour max",
            index,
            dof("fs_neighbour_max"),
            Stage::Tiles as u8,
            vec![tile_max],
            neighbour_max,
        );
        if self.half_resolution {
            let half = UVec2::new(size.x.div_ceil(2), size.y.div_ceil(2));
            let down = c.private(TARGETS, 3, "dof half colour+coc", half);
            let blur = c.private(TARGETS, 4, "dof half blur", half);
            c.fixed(
                "dof downsample",
                index,
                dof("fs_downsample"),
                Stage::Downsample as u8,
                vec![input, depth],
                down,
            );
            c.fixed(
                "dof gather",
                index,
                dof("fs_gather_half"),
                Stage::Gather as u8,
                vec![down, neighbour_max],
                blur,
            );
            // 16 half-size pixels: DRAW_TILES CoC tiles, as at full size.
            c.tiled(Tiles {
                size: tile * 2,
                cheap: "fs_in_focus_half",
                middle: None,
            });
            // Per pixel given its targets: the colour effects after it fuse into it.
            c.per_pixel_tail(
                "dof composite",
                index,
                dof("dof_composite"),
                Stage::Composite as u8,
                vec![input, blur, down, depth],
            );
            return;
        }
        c.step(
            "dof gather",
            index,
            dof("fs_gather"),
            Stage::Gather as u8,
            vec![neighbour_max],
        );
        c.tiled(Tiles {
            // DRAW_TILES in dof.wgsl.
            size: tile * 4,
            cheap: "fs_in_focus",
            middle: None,
        });
    }

    /// Every stage gets the same block: the CoC from depth is worked out in several of them.
    fn uniforms(&self, _: u8, cx: &ParamContext) -> DofParams {
        DofParams {
            near: cx.camera.near,
            far: cx.camera.far,
            focus_distance: self.focus_distance(),
            coc_scale: self.coc_scale(cx.camera.fov_y, cx.camera.size.y),
            max_radius: self.max_radius(),
            samples: self.samples(),
        }
    }
}
