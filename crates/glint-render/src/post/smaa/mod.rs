//! SMAA 1×: four passes. Edge detection writes two flags per pixel (an edge at its left side,
//! one at its top) into a small target, and a pass at 1/8 size marks the tiles that hold one;
//! the blending-weight pass, drawn tile by tile, follows each edge from every pixel on it to the
//! edge's ends and turns the shape found there into the area the
//! reconstructed line covers; the neighbourhood blend mixes each pixel with the neighbours
//! those areas name, and leads the fused pass after it (so `…, Tonemap, Smaa` closes the frame
//! in that pass).
//!
//! The areas are worked out in the shader, not read from SMAA's precomputed area texture: the
//! texture is a table of the same function (sampled at a few distances and stored in 8 bits),
//! and on lavapipe a few multiplies cost less than the fetch. `smaa` in glint-reference is the
//! same, term for term, in f64.

use glam::UVec2;
use glint_scene::post::Smaa;

use super::params::post_params;
use super::{Composer, ParamContext, PassEffect, Shader, Tiles};

/// The owner name of its private targets: the edges (0), the blending weights (1) and the
/// tiles with edges (2).
pub const TARGETS: &str = "smaa";

/// The edges target, as `Renderer::read_target` names it.
pub const EDGES: crate::TargetRole = crate::TargetRole::Private {
    effect: TARGETS,
    slot: 0,
};
/// The blending weights target, as `Renderer::read_target` names it.
pub const WEIGHTS: crate::TargetRole = crate::TargetRole::Private {
    effect: TARGETS,
    slot: 1,
};

/// The edge flags: r an edge at the pixel's left side, g at its top.
pub const EDGES_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rg8Unorm;
/// The blending weights, 8 bits each as in SMAA: r how much the pixel takes from the one above
/// it, g how much the one above takes from it, b and a the same with the pixel to its left.
pub const WEIGHTS_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// The tiles of the weights pass, in pixels: a tile without an edge pixel draws zeros (on
/// lavapipe only a separate draw skips work; a branch costs its body whether taken or not).
pub const TILE: u32 = 8;

const SMAA: Shader = Shader {
    name: "smaa",
    wgsl: include_str!("smaa.wgsl"),
};

post_params! {
    /// [`Smaa`]'s parameters (every pass reads the same).
    pub struct SmaaParams {
        /// Luma step that makes an edge.
        threshold: f32,
        /// Local contrast adaptation factor.
        local_contrast: f32,
        /// Pixels searched each way along an edge.
        search_steps: u32,
        /// The weights pass's tile size, in pixels.
        tile_size: u32,
    }
}

impl PassEffect for Smaa {
    type Params = SmaaParams;

    fn reads_luma_in_alpha(&self) -> bool {
        true
    }

    fn plan(&self, index: usize, c: &mut Composer) {
        let input = c.current;
        let size = c.size;
        // Where the pass before stored the luma in alpha, the edges read it there and the blend
        // writes an alpha of 1; else each works it out per load and keeps the alpha.
        let stored = c.luma_alpha == Some(input);
        let (edges_entry, blend) = if stored {
            ("fs_edges_stored_luma", "smaa_blend_stored_luma")
        } else {
            ("fs_edges", "smaa_blend")
        };
        let edges = c.private_in(TARGETS, 0, "smaa edges", EDGES_FORMAT, size);
        let weights = c.private_in(TARGETS, 1, "smaa weights", WEIGHTS_FORMAT, size);
        c.fixed(
            "smaa edges",
            index,
            (SMAA, edges_entry),
            0,
            vec![input],
            edges,
        );
        let tiles = UVec2::new(size.x.div_ceil(TILE), size.y.div_ceil(TILE));
        let edge_tiles = c.private_in(TARGETS, 2, "smaa edge tiles", EDGES_FORMAT, tiles);
        c.fixed(
            "smaa edge tiles",
            index,
            (SMAA, "fs_edge_tiles"),
            0,
            vec![edges],
            edge_tiles,
        );
        c.fixed(
            "smaa weights",
            index,
            (SMAA, "fs_weights"),
            0,
            vec![edges, edge_tiles],
            weights,
        );
        c.tiled(Tiles {
            size: TILE,
            cheap: "fs_no_weights",
            middle: None,
        });
        c.per_pixel_tail("smaa blend", index, (SMAA, blend), 0, vec![input, weights]);
    }

    /// Every pass reads the same parameters (stage 0).
    fn uniforms(&self, _: u8, _: &ParamContext) -> SmaaParams {
        SmaaParams {
            threshold: self.threshold(),
            local_contrast: self.local_contrast(),
            search_steps: self.search_steps(),
            tile_size: TILE,
        }
    }
}
