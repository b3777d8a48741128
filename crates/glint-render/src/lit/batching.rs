//! Draw order and instanced batches. Once per frame: the draws grouped by what a batch shares
//! (mirroring, material maps, mesh) and their material indices. Per camera: frustum culling on
//! bounding spheres, and front-to-back order (batches by their nearest instance, instances by
//! view depth) so that early depth testing rejects most hidden fragments.

use glam::{DMat4, DVec3, DVec4, Mat4, Vec3};
use glint_scene::{CameraView, DrawItem, RenderScene};

use rustc_hash::FxHashMap;

use super::gpu_types::GpuObject;
use super::variant::{Opacity, Shading};
use super::{DrawSkins, JointTable, MaterialTable, is_mirrored};
use crate::context::GpuContext;
use crate::mesh_cache::MeshCache;
use crate::texture_cache::MaterialMaps;

/// A run of consecutive objects drawn with one instanced draw call.
#[derive(Clone, Copy, Debug)]
pub struct DrawBatch {
    pub mirrored: bool,
    pub maps: MaterialMaps,
    /// What else of its material picks the shader variant and pipeline (emission, opacity,
    /// double-sidedness).
    pub shading: Shading,
    pub mesh: u64,
    pub first_object: u32,
    pub count: u32,
}

/// The frame's draws grouped for batching, each group's range, and the draws' material
/// indices: computed once per frame and shared by every camera.
pub struct DrawList<'a> {
    pub draws: Vec<&'a DrawItem>,
    /// Ranges of `draws` that could share one instanced draw call.
    pub groups: Vec<DrawBatch>,
    pub material_indices: Vec<u32>,
    /// The draws' joint offsets and skinned bounds.
    pub skins: DrawSkins,
}

/// What decides a draw's batch: mirroring, material maps, shading, mesh.
type BatchKey = (bool, MaterialMaps, Shading, u64);

/// Per-frame scratch of the draw list, kept so that a frame allocates only the list itself.
#[derive(Default)]
pub struct DrawListScratch {
    /// Each draw's group, in extract order.
    group_of: Vec<u32>,
    keys: Vec<BatchKey>,
    index: FxHashMap<BatchKey, u32>,
    /// The draws' indices in batch order.
    order: Vec<u32>,
}

impl<'a> DrawList<'a> {
    pub fn new(
        scene: &'a RenderScene,
        materials: &mut MaterialTable,
        joints: &mut JointTable,
        meshes: &MeshCache,
        ctx: &GpuContext,
        scratch: &mut DrawListScratch,
    ) -> Self {
        let (draws, groups) = batch_draws(scene, scratch);
        let material_indices = materials.sync(&ctx.device, &ctx.queue, &draws);
        let skins = joints.sync(&ctx.device, &ctx.queue, &draws, meshes);
        Self {
            draws,
            groups,
            material_indices,
            skins,
        }
    }

    /// Draw `i`'s bounding sphere in its model's space: its mesh's, or its posed skin's.
    pub fn bounds(&self, i: usize, mesh: Option<Sphere>) -> Option<Sphere> {
        match self.skins.bounds.get(i) {
            Some(Some(posed)) => Some(*posed),
            _ => mesh,
        }
    }
}

/// Groups draws for batching: groups in the order of their keys (mirroring, material maps,
/// mesh), draws within a group in extract order (which depends only on the world). Linear
/// time: draws that share their neighbour's key (the usual run of one archetype and mesh) are
/// not even hashed.
pub fn batch_draws<'a>(
    scene: &'a RenderScene,
    scratch: &mut DrawListScratch,
) -> (Vec<&'a DrawItem>, Vec<DrawBatch>) {
    let DrawListScratch {
        group_of,
        keys,
        index,
        order,
    } = scratch;
    group_of.clear();
    keys.clear();
    index.clear();
    let mut last: Option<(BatchKey, u32)> = None;
    for d in &scene.draws {
        let key = (
            is_mirrored(d),
            MaterialMaps::of(&d.material),
            Shading::of(&d.material, d.mesh.data(), d.skin.is_some()),
            d.mesh.id(),
        );
        let group = match last {
            Some((k, g)) if k == key => g,
            _ => *index.entry(key).or_insert_with(|| {
                keys.push(key);
                keys.len() as u32 - 1
            }),
        };
        last = Some((key, group));
        group_of.push(group);
    }
    // Groups in key order, and each group's first slot: a counting sort of the draws.
    let mut groups: Vec<u32> = (0..keys.len() as u32).collect();
    groups.sort_unstable_by_key(|&g| keys[g as usize]);
    let mut counts = vec![0u32; keys.len()];
    for &g in group_of.iter() {
        counts[g as usize] += 1;
    }
    let mut next = vec![0u32; keys.len()];
    let mut batches = Vec::with_capacity(keys.len());
    let mut first = 0;
    for &g in &groups {
        let (mirrored, maps, shading, mesh) = keys[g as usize];
        next[g as usize] = first;
        batches.push(DrawBatch {
            mirrored,
            maps,
            shading,
            mesh,
            first_object: first,
            count: counts[g as usize],
        });
        first += counts[g as usize];
    }
    order.clear();
    order.resize(scene.draws.len(), 0);
    for (i, &g) in group_of.iter().enumerate() {
        let slot = &mut next[g as usize];
        order[*slot as usize] = i as u32;
        *slot += 1;
    }
    let draws = order.iter().map(|&i| &scene.draws[i as usize]).collect();
    (draws, batches)
}

/// `translation(-origin) * model`, without a full product where `model` is affine (the usual
/// case); the same values either way, as the skipped terms are exact zeros and ones.
pub fn relative_to(model: &DMat4, origin: DVec3) -> DMat4 {
    if model.row(3) == DVec4::W {
        let mut m = *model;
        m.w_axis -= origin.extend(0.0);
        m
    } else {
        DMat4::from_translation(-origin) * *model
    }
}

/// A bounding sphere in a mesh's own space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    pub center: Vec3,
    pub radius: f32,
}

/// The six planes of a view-projection (camera-relative, reverse-Z), each `n·p + d ≥ 0` inside.
fn frustum_planes(view_projection: &DMat4) -> [DVec4; 6] {
    let r = |i: usize| view_projection.row(i);
    let planes = [
        r(3) + r(0),
        r(3) - r(0),
        r(3) + r(1),
        r(3) - r(1),
        // Reverse-Z: 0 ≤ z ≤ w, near at z = w.
        r(2),
        r(3) - r(2),
    ];
    planes.map(|p| {
        let len = p.truncate().length();
        if len > 0.0 && len.is_finite() {
            p / len
        } else {
            p
        }
    })
}

/// A sort key ordering by view depth (as `f64::total_cmp` does), then by object index: one
/// integer compare per step of the sort.
fn depth_key(depth: f64, index: u32) -> u128 {
    let bits = depth.to_bits();
    let ordered = if bits >> 63 == 1 {
        !bits
    } else {
        bits | 1 << 63
    };
    (u128::from(ordered) << 32) | u128::from(index)
}

/// One camera's view of the frame's draws: the instances it draws, nearest first, in
/// instanced batches, and how many it culled. Kept from frame to frame, so that a frame
/// allocates nothing for it.
#[derive(Default)]
pub struct CameraDraws {
    /// The objects buffer, in drawing order.
    pub(crate) instances: Vec<GpuObject>,
    pub batches: Vec<DrawBatch>,
    pub culled: u32,
    /// Instances in the order they were built (the draw list's), before the depth sort.
    built: Vec<GpuObject>,
    /// Per batch group: its nearest depth, its index and its keys' range in `keys`.
    groups: Vec<(f64, usize, std::ops::Range<usize>)>,
    keys: Vec<u128>,
    /// The blended instances' keys with their group, drawn after the rest, farthest first.
    blended: Vec<(u128, usize)>,
}

impl CameraDraws {
    /// Culls `list` against `camera`'s frustum, builds the instance data of what is left (in
    /// the draw list's order, so the draws are read front to back in memory) and orders it
    /// front to back. A draw whose mesh is not resident, or whose bounds are not finite, is
    /// kept (the draw itself decides), so culling can only remove what cannot be seen.
    /// `front_to_back` off reverses the order (for measuring what the order buys).
    pub fn update(
        &mut self,
        list: &DrawList,
        camera: &CameraView,
        meshes: &MeshCache,
        front_to_back: bool,
    ) {
        let view_projection = camera.relative_view_projection();
        // Camera-relative, f32 is exact enough for culling and ordering (and is what the GPU
        // draws with).
        let planes = frustum_planes(&view_projection).map(|p| p.as_vec4());
        let depth_row = view_projection.row(3).as_vec4();
        self.culled = 0;
        self.built.clear();
        self.groups.clear();
        self.keys.clear();
        self.blended.clear();
        for (g, group) in list.groups.iter().enumerate() {
            let mesh_bounds = meshes.bounds(group.mesh);
            let start = self.keys.len();
            let mut nearest = f64::MAX;
            for i in group.first_object..group.first_object + group.count {
                let draw = list.draws[i as usize];
                let bounds = list.bounds(i as usize, mesh_bounds);
                let model = relative_to(&draw.model, camera.position).as_mat4();
                let (center, radius) = match bounds {
                    Some(s) => world_sphere(&model, s),
                    None => (model.w_axis.truncate(), f32::INFINITY),
                };
                // Outside only when surely outside: a NaN distance keeps the object, and a margin
                // of f32's rounding at the centre's distance keeps one that only rounding culls.
                let margin = radius + center.abs().max_element() * 1e-6;
                let outside = planes
                    .iter()
                    .any(|p| p.truncate().dot(center) + p.w < -margin);
                if outside {
                    self.culled += 1;
                    continue;
                }
                let depth = f64::from(depth_row.dot(center.extend(1.0)));
                let depth = if depth.is_finite() { depth } else { f64::MAX };
                nearest = nearest.min(depth);
                self.keys.push(depth_key(depth, self.built.len() as u32));
                self.built.push(
                    GpuObject::new(
                        &model,
                        &relative_to(&draw.prev_model, camera.position).as_mat4(),
                        group.mirrored,
                        list.material_indices[i as usize],
                    )
                    .receiving_shadows(draw.receives_shadows)
                    .with_joints(list.skins.offsets[i as usize]),
                );
            }
            if group.shading.opacity == Opacity::Blend {
                self.blended
                    .extend(self.keys.drain(start..).map(|k| (k, g)));
            } else if self.keys.len() > start {
                // Keys are unique: an unstable sort is deterministic.
                self.keys[start..].sort_unstable();
                self.groups.push((nearest, g, start..self.keys.len()));
            }
        }
        self.groups
            .sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        if !front_to_back {
            self.groups.reverse();
            for (_, _, range) in &self.groups {
                self.keys[range.clone()].reverse();
            }
        }
        self.instances.clear();
        self.batches.clear();
        for (_, g, range) in &self.groups {
            let group = &list.groups[*g];
            self.batches.push(DrawBatch {
                first_object: self.instances.len() as u32,
                count: range.len() as u32,
                ..*group
            });
            let built = &self.built;
            self.instances.extend(
                self.keys[range.clone()]
                    .iter()
                    .map(|&k| built[k as u32 as usize]),
            );
        }
        // Blended surfaces after everything opaque, each object behind the ones in front of it
        // (the farthest first; ties by build order): runs of one group share a batch.
        self.blended
            .sort_unstable_by(|a, b| b.0.cmp(&a.0).then(a.1.cmp(&b.1)));
        let mut last = None;
        for &(k, g) in &self.blended {
            if last == Some(g)
                && let Some(b) = self.batches.last_mut()
            {
                b.count += 1;
            } else {
                self.batches.push(DrawBatch {
                    first_object: self.instances.len() as u32,
                    count: 1,
                    ..list.groups[g]
                });
            }
            last = Some(g);
            self.instances.push(self.built[k as u32 as usize]);
        }
    }

    pub fn drawn(&self) -> u32 {
        self.instances.len() as u32
    }
}

/// A mesh's bounding sphere under `model`: the centre transformed, the radius scaled by the
/// largest axis scale.
fn world_sphere(model: &Mat4, s: Sphere) -> (Vec3, f32) {
    let center = model.transform_point3(s.center);
    let scale = model
        .x_axis
        .truncate()
        .length_squared()
        .max(model.y_axis.truncate().length_squared())
        .max(model.z_axis.truncate().length_squared())
        .sqrt();
    let radius = s.radius * scale;
    (
        center,
        if radius.is_finite() {
            radius
        } else {
            f32::INFINITY
        },
    )
}
