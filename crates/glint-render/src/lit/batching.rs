//! Draw order and instanced batches, computed once per frame for every camera.

use glint_scene::{DrawItem, RenderScene};

use super::{MaterialTable, is_mirrored};
use crate::context::GpuContext;
use crate::texture_cache::MaterialMaps;

/// A run of consecutive objects drawn with one instanced draw call.
pub struct DrawBatch {
    pub mirrored: bool,
    pub maps: MaterialMaps,
    pub mesh: u64,
    pub first_object: u32,
    pub count: u32,
}

/// The frame's draws in submission order, their batches and their material indices: computed
/// once per frame and shared by every camera.
pub struct DrawList<'a> {
    pub draws: Vec<&'a DrawItem>,
    pub batches: Vec<DrawBatch>,
    pub material_indices: Vec<u32>,
}

impl<'a> DrawList<'a> {
    pub fn new(scene: &'a RenderScene, materials: &mut MaterialTable, ctx: &GpuContext) -> Self {
        let (draws, batches) = batch_draws(scene);
        let material_indices = materials.sync(&ctx.device, &ctx.queue, &draws);
        Self {
            draws,
            batches,
            material_indices,
        }
    }
}

/// Orders draws for batching (by variant, then mesh) and groups equal neighbours.
pub fn batch_draws(scene: &RenderScene) -> (Vec<&DrawItem>, Vec<DrawBatch>) {
    let mut draws: Vec<&DrawItem> = scene.draws.iter().collect();
    draws.sort_by_key(|d| {
        (
            is_mirrored(d),
            MaterialMaps::of(&d.material),
            d.mesh.id(),
            d.entity.id(),
        )
    });
    let mut batches: Vec<DrawBatch> = Vec::new();
    for (i, d) in draws.iter().enumerate() {
        let mirrored = is_mirrored(d);
        let maps = MaterialMaps::of(&d.material);
        match batches.last_mut() {
            Some(b) if b.mirrored == mirrored && b.maps == maps && b.mesh == d.mesh.id() => {
                b.count += 1
            }
            _ => batches.push(DrawBatch {
                mirrored,
                maps,
                mesh: d.mesh.id(),
                first_object: i as u32,
                count: 1,
            }),
        }
    }
    (draws, batches)
}
