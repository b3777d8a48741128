//! Depth of field: a CoC pass (colour + signed circle of confusion from linear depth, thin-lens
//! model, [`DepthOfField::coc_scale`]), tile-max and neighbour-max CoC passes, and a
//! scatter-as-gather pass over a disc of samples with separate near/far handling.

use glam::{UVec2, Vec4};
use glint_scene::post::DepthOfField;

use super::{Composer, ParamContext, PassEffect, Shader};

const DOF: Shader = Shader {
    name: "depth of field",
    wgsl: include_str!("dof.wgsl"),
};

const COC: u8 = 0;
const TILES: u8 = 1;
const GATHER: u8 = 2;

impl PassEffect for DepthOfField {
    fn plan(&self, index: usize, c: &mut Composer) {
        let depth = c.depth();
        let size = c.size;
        let coc = c.private("depth of field", 0, "dof colour+coc", size);
        let input = c.current;
        let dof = |entry| (DOF, entry);
        c.fixed(
            "dof coc",
            index,
            dof("fs_coc"),
            COC,
            vec![input, depth],
            coc,
        );
        let tile = DepthOfField::TILE;
        let tiles = UVec2::new(size.x.div_ceil(tile), size.y.div_ceil(tile));
        let tile_max = c.private("depth of field", 1, "dof tile max", tiles);
        let neighbour_max = c.private("depth of field", 2, "dof neighbour max", tiles);
        c.fixed(
            "dof tile max",
            index,
            dof("fs_tile_max"),
            TILES,
            vec![coc],
            tile_max,
        );
        let neighbours = dof("fs_neighbour_max");
        c.fixed(
            "dof neighbour max",
            index,
            neighbours,
            TILES,
            vec![tile_max],
            neighbour_max,
        );
        c.current = coc;
        c.step(
            "dof gather",
            index,
            dof("fs_gather"),
            GATHER,
            vec![neighbour_max],
        );
    }

    fn uniforms(&self, stage: u8, cx: &ParamContext) -> Vec<Vec4> {
        match stage {
            COC => vec![
                Vec4::new(
                    cx.camera.near,
                    cx.camera.far,
                    self.focus_distance(),
                    self.coc_scale(cx.camera.fov_y, cx.camera.size.y),
                ),
                Vec4::new(self.max_radius(), 0.0, 0.0, 0.0),
            ],
            GATHER => vec![Vec4::new(
                self.max_radius(),
                self.samples() as f32,
                0.0,
                0.0,
            )],
            _ => Vec::new(),
        }
    }
}
