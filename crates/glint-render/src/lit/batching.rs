//! Draw order and instanced batches. Once per frame: the draws grouped by what a batch shares
//! (mirroring, material maps, mesh) and their material indices. Per camera: frustum culling on
//! bounding spheres, and front-to-back order (batches by their nearest instance, instances by
//! view depth) so that early depth testing rejects most hidden fragments.

use glam::{DMat4, DVec3, DVec4, Mat4, Vec3};
use glint_scene::{CameraView, DrawItem, Material, RenderScene};
use hecs::Entity;

use rustc_hash::FxHashMap;

use super::gpu_types::GpuObject;
use super::variant::{Opacity, Shading};
use super::{DrawMorphs, DrawSkins, JointTable, MaterialTable, MorphTable, is_mirrored};
use crate::context::GpuContext;
use crate::mesh_cache::MeshCache;
use crate::texture_cache::MaterialMaps;

/// A run of consecutive objects drawn with one instanced draw call.
#[derive(Clone, Copy, Debug)]
pub struct DrawBatch {
    /// Its draws' models have a negative determinant (the front faces wind clockwise).
    pub mirrored: bool,
    /// The material maps its draws bind.
    pub maps: MaterialMaps,
    /// What else of its material picks the shader variant and pipeline (emission, opacity,
    /// double-sidedness).
    pub shading: Shading,
    /// The id of the mesh all its draws use (`Mesh::id`).
    pub mesh: u64,
    /// Index of its first object: in batch order for a draw list's groups, in the objects buffer
    /// for a camera's batches.
    pub first_object: u32,
    /// How many objects (instances) it draws.
    pub count: u32,
}

/// The frame's draws in batch order, with their groups, material indices and skins: derived
/// once per frame (by [`DrawTable`], which keeps them) and shared by every camera.
pub struct DrawList<'a> {
    scene: &'a RenderScene,
    /// The draws' indices in `scene.draws`, in batch order.
    order: &'a [u32],
    /// Ranges of the batch order that could share one instanced draw call.
    pub groups: &'a [DrawBatch],
    /// Each draw's index in the material table, in batch order.
    pub material_indices: &'a [u32],
    /// The draws' joint offsets and skinned bounds, in batch order.
    pub skins: &'a DrawSkins,
    /// The draws' morph rows and reaches, in batch order.
    pub morphs: &'a DrawMorphs,
}

impl<'a> DrawList<'a> {
    /// The `i`-th draw in batch order.
    pub fn draw(&self, i: usize) -> &'a DrawItem {
        &self.scene.draws[self.order[i] as usize]
    }

    /// Draw `i`'s bounding sphere in its model's space: its mesh's, or its posed skin's, grown
    /// by what its morph targets can add.
    pub fn bounds(&self, i: usize, mesh: Option<Sphere>) -> Option<Sphere> {
        let sphere = match self.skins.bounds.get(i) {
            Some(Some(posed)) => Some(*posed),
            _ => mesh,
        }?;
        let joints = self.draw(i).skin.as_ref().map(|s| &s.joints[..]);
        Some(self.morphs.grown(i, sphere, joints))
    }
}

/// What decides a draw's batch: mirroring, material maps, shading, mesh.
type BatchKey = (bool, MaterialMaps, Shading, u64);

/// What of a draw its batch and material entry are derived from, besides its material.
#[derive(Clone, Copy, PartialEq)]
struct DrawShape {
    entity: Entity,
    mesh: u64,
    mirrored: bool,
    skinned: bool,
    morphed: bool,
}

impl DrawShape {
    fn of(d: &DrawItem) -> Self {
        Self {
            entity: d.entity,
            mesh: d.mesh.id(),
            mirrored: is_mirrored(d),
            skinned: d.skin.is_some(),
            morphed: d.morph.is_some(),
        }
    }
}

/// The persistent draw table: the batch order, groups and material indices of last frame's
/// draws, kept with what they were derived from. A frame whose draws have the same entities,
/// meshes, materials, mirroring, skinning and morphing in the same order (the usual frame, where things
/// only move) reuses them: no hashing, no material table rebuilt, nothing allocated. A snapshot
/// of the revision the table knows ([`glint_scene::Draws::revision`], which `extract_into` keeps
/// while no draw changes shape) is trusted as it is; any other is compared draw by draw. Any
/// difference re-derives the whole table.
#[derive(Default)]
pub struct DrawTable {
    shapes: Vec<DrawShape>,
    materials: Vec<Material>,
    /// Whether `shapes` and `materials` describe what the outputs were derived from.
    known: bool,
    /// The snapshot revision they describe, where the snapshot had one.
    revision: Option<std::num::NonZeroU64>,
    any_skinned: bool,
    any_morphed: bool,
    /// The outputs: the draws' indices in batch order, the groups, the material indices.
    order: Vec<u32>,
    groups: Vec<DrawBatch>,
    material_indices: Vec<u32>,
    skins: DrawSkins,
    morphs: DrawMorphs,
    /// Scratch of the grouping: each draw's group, the groups' keys and their index.
    group_of: Vec<u32>,
    keys: Vec<BatchKey>,
    index: FxHashMap<BatchKey, u32>,
    /// How many frames re-derived the table.
    rebuilds: u64,
    /// How many frames compared the draws with it one by one.
    comparisons: u64,
}

impl DrawTable {
    /// Whether `scene`'s draws differ from those the table was derived from (in anything
    /// but their matrices, shadow flags, joint matrices and morph weights, which are read every
    /// frame).
    /// A snapshot whose draws' revision ([`glint_scene::Draws::revision`]) is the one the table
    /// was derived from (or last found equal to) is trusted without a look at its draws.
    pub fn changed(&mut self, scene: &RenderScene) -> bool {
        let revision = scene.draws.revision();
        if self.known && revision.is_some() && revision == self.revision {
            return false;
        }
        self.comparisons += u64::from(self.known);
        let draws = &scene.draws;
        let same =
            self.known
                && self.shapes.len() == draws.len()
                && draws.iter().zip(&self.shapes).zip(&self.materials).all(
                    |((d, shape), material)| DrawShape::of(d) == *shape && d.material == *material,
                );
        if same {
            self.revision = revision;
        }
        !same
    }

    /// Re-derives the batch order, groups and material indices of `scene`'s draws.
    pub fn rebuild(
        &mut self,
        scene: &RenderScene,
        materials: &mut MaterialTable,
        ctx: &GpuContext,
    ) {
        self.rebuilds += 1;
        self.revision = scene.draws.revision();
        self.shapes.clear();
        self.shapes.extend(scene.draws.iter().map(DrawShape::of));
        self.materials.clear();
        self.materials
            .extend(scene.draws.iter().map(|d| d.material.clone()));
        self.any_skinned = self.shapes.iter().any(|s| s.skinned);
        self.any_morphed = self.shapes.iter().any(|s| s.morphed);
        self.batch(scene);
        materials.sync(
            &ctx.device,
            &ctx.queue,
            self.order
                .iter()
                .map(|&i| &scene.draws[i as usize].material),
            &mut self.material_indices,
        );
        self.known = true;
    }

    /// Uploads this frame's joint matrices and morph weights (where any draw is skinned or
    /// morphed, or the table was just re-derived) and returns the frame's draw list.
    pub fn list<'a>(
        &'a mut self,
        scene: &'a RenderScene,
        (joints, morphs): (&mut JointTable, &mut MorphTable),
        meshes: &MeshCache,
        ctx: &GpuContext,
        rebuilt: bool,
    ) -> DrawList<'a> {
        if self.any_skinned || rebuilt {
            let draws = self.order.iter().map(|&i| &scene.draws[i as usize]);
            joints.sync(&ctx.device, &ctx.queue, draws, meshes, &mut self.skins);
        }
        if self.any_morphed || rebuilt {
            let draws = self.order.iter().map(|&i| &scene.draws[i as usize]);
            morphs.sync(&ctx.device, &ctx.queue, draws, meshes, &mut self.morphs);
        }
        DrawList {
            scene,
            order: &self.order,
            groups: &self.groups,
            material_indices: &self.material_indices,
            skins: &self.skins,
            morphs: &self.morphs,
        }
    }

    /// How many frames re-derived the table since it was made.
    pub fn rebuilds(&self) -> u64 {
        self.rebuilds
    }

    /// How many frames compared the draws with the table one by one.
    pub fn comparisons(&self) -> u64 {
        self.comparisons
    }

    /// Groups draws for batching: groups in the order of their keys (mirroring, material maps,
    /// mesh), draws within a group in extract order (which depends only on the world). Linear
    /// time: draws that share their neighbour's key (the usual run of one archetype and mesh)
    /// are not even hashed.
    fn batch(&mut self, scene: &RenderScene) {
        let Self {
            shapes,
            order,
            groups: batches,
            group_of,
            keys,
            index,
            ..
        } = self;
        group_of.clear();
        keys.clear();
        index.clear();
        let mut last: Option<(BatchKey, u32)> = None;
        for (d, shape) in scene.draws.iter().zip(shapes.iter()) {
            let key = (
                shape.mirrored,
                MaterialMaps::of(&d.material),
                Shading::of(&d.material, d.mesh.data(), shape.skinned, shape.morphed),
                shape.mesh,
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
        let mut sorted: Vec<u32> = (0..keys.len() as u32).collect();
        sorted.sort_unstable_by_key(|&g| keys[g as usize]);
        let mut counts = vec![0u32; keys.len()];
        for &g in group_of.iter() {
            counts[g as usize] += 1;
        }
        let mut next = vec![0u32; keys.len()];
        batches.clear();
        let mut first = 0;
        for &g in &sorted {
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
    }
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
    /// Centre, in the mesh's own space.
    pub center: Vec3,
    /// Radius, in the mesh's own units.
    pub radius: f32,
}

/// The six planes of a view-projection (camera-relative; reverse-Z or standard depth, both keep
/// 0 ≤ z ≤ w), each `n·p + d ≥ 0` inside.
pub(crate) fn frustum_planes(view_projection: &DMat4) -> [DVec4; 6] {
    let r = |i: usize| view_projection.row(i);
    let planes = [
        r(3) + r(0),
        r(3) - r(0),
        r(3) + r(1),
        r(3) - r(1),
        // 0 ≤ z ≤ w (reverse-Z: near at z = w; standard depth: near at z = 0).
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

/// A sort key ordering by view depth (as `f32::total_cmp` does), then by object index: one
/// 64-bit integer compare per step of the sort.
fn depth_key(depth: f32, index: u32) -> u64 {
    let bits = depth.to_bits();
    let ordered = if bits >> 31 == 1 {
        !bits
    } else {
        bits | 1 << 31
    };
    (u64::from(ordered) << 32) | u64::from(index)
}

/// One camera's view of the frame's draws: the instances it draws, nearest first, in
/// instanced batches, and how many it culled. Kept from frame to frame, so that a frame
/// allocates nothing for it.
#[derive(Default)]
pub struct CameraDraws {
    /// The objects buffer, in drawing order.
    pub(crate) instances: Vec<GpuObject>,
    /// Instanced batches over the objects buffer, in drawing order: the opaque ones, then the
    /// blended ones farthest first.
    pub batches: Vec<DrawBatch>,
    /// Objects that frustum culling left out this frame.
    pub culled: u32,
    /// Instances in the order they were built (the draw list's), before the depth sort.
    built: Vec<GpuObject>,
    /// Per batch group: its nearest depth, its index and its keys' range in `keys`.
    groups: Vec<(f32, usize, std::ops::Range<usize>)>,
    keys: Vec<u64>,
    /// The blended instances' keys with their group, drawn after the rest, farthest first.
    blended: Vec<(u64, usize)>,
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
        let velocity = camera.camera.post.needs_velocity();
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
            let mut nearest = f32::MAX;
            for i in group.first_object..group.first_object + group.count {
                let draw = list.draw(i as usize);
                let bounds = list.bounds(i as usize, mesh_bounds);
                let model = relative_to(&draw.model, camera.position).as_mat4();
                let (center, radius) = match bounds {
                    Some(s) => world_sphere(&model, s),
                    None => (model.w_axis.truncate(), f32::INFINITY),
                };
                if surely_outside(&planes, center, radius) {
                    self.culled += 1;
                    continue;
                }
                let depth = depth_row.dot(center.extend(1.0));
                let depth = if depth.is_finite() { depth } else { f32::MAX };
                nearest = nearest.min(depth);
                self.keys.push(depth_key(depth, self.built.len() as u32));
                // Last frame's model is read only by the variants that write velocity.
                let prev_model = if velocity {
                    relative_to(&draw.prev_model, camera.position).as_mat4()
                } else {
                    model
                };
                self.built.push(
                    GpuObject::new(
                        &model,
                        &prev_model,
                        group.mirrored,
                        list.material_indices[i as usize],
                    )
                    .receiving_shadows(draw.receives_shadows)
                    .with_joints(list.skins.offsets[i as usize])
                    .with_morph(list.morphs.rows[i as usize]),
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

    /// Objects the camera draws this frame (those culling left).
    pub fn drawn(&self) -> u32 {
        self.instances.len() as u32
    }
}

/// Whether the sphere at `center` of `radius` lies outside one of `planes` (`frustum_planes`):
/// only when surely outside, so a NaN distance keeps it, and a margin of f32's rounding (at the
/// centre's distance, or the plane's, whichever is larger: a shadow map's planes lie far from
/// the camera) keeps one that only rounding would cull.
pub(crate) fn surely_outside(planes: &[glam::Vec4; 6], center: Vec3, radius: f32) -> bool {
    let reach = center.abs().max_element();
    planes.iter().any(|p| {
        let margin = radius + reach.max(p.w.abs()) * 1e-6;
        p.truncate().dot(center) + p.w < -margin
    })
}

/// A mesh's bounding sphere under `model`: the centre transformed, the radius scaled by the
/// largest axis scale.
pub(crate) fn world_sphere(model: &Mat4, s: Sphere) -> (Vec3, f32) {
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
