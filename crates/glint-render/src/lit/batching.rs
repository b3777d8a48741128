//! Draw order and instanced batches. Once per frame: the draws grouped by what a batch shares
//! (mirroring, material maps, mesh) and their material indices. Per camera: frustum culling on
//! bounding spheres, and front-to-back order (batches by their nearest instance, instances by
//! view depth) so that early depth testing rejects most hidden fragments.

use glam::{DMat4, DVec3, DVec4, Vec3};
use glint_scene::{CameraView, DrawItem, RenderScene};

use super::{MaterialTable, is_mirrored};
use crate::context::GpuContext;
use crate::mesh_cache::MeshCache;
use crate::texture_cache::MaterialMaps;

/// A run of consecutive objects drawn with one instanced draw call.
pub struct DrawBatch {
    pub mirrored: bool,
    pub maps: MaterialMaps,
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
}

impl<'a> DrawList<'a> {
    pub fn new(scene: &'a RenderScene, materials: &mut MaterialTable, ctx: &GpuContext) -> Self {
        let (draws, groups) = batch_draws(scene);
        let material_indices = materials.sync(&ctx.device, &ctx.queue, &draws);
        Self {
            draws,
            groups,
            material_indices,
        }
    }
}

/// Orders draws for batching (by variant, then mesh) and groups equal neighbours.
pub fn batch_draws(scene: &RenderScene) -> (Vec<&DrawItem>, Vec<DrawBatch>) {
    let mut draws: Vec<&DrawItem> = scene.draws.iter().collect();
    draws.sort_by_cached_key(|d| {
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

/// A batch group's nearest view depth, its index in [`DrawList::groups`], and its visible
/// objects with their view depths.
type VisibleGroup = (f64, usize, Vec<(f64, u32)>);

/// One camera's view of the frame's draws: the objects it draws, nearest first, in instanced
/// batches, and how many it culled.
pub struct CameraDraws {
    /// Indices into [`DrawList::draws`], in drawing order (the objects buffer's order).
    pub objects: Vec<u32>,
    pub batches: Vec<DrawBatch>,
    pub culled: u32,
}

impl CameraDraws {
    /// Culls `list` against `camera`'s frustum and orders what is left front to back. A draw
    /// whose mesh is not resident, or whose bounds are not finite, is kept (the draw itself
    /// decides), so culling can only remove what cannot be seen.
    pub fn new(list: &DrawList, camera: &CameraView, meshes: &MeshCache) -> Self {
        let view_projection = camera.relative_view_projection();
        let planes = frustum_planes(&view_projection);
        let origin = DMat4::from_translation(-camera.position);
        let mut culled = 0;
        // Per group: its nearest depth, its index, its visible objects with their view depth.
        let mut groups: Vec<VisibleGroup> = Vec::with_capacity(list.groups.len());
        for (g, group) in list.groups.iter().enumerate() {
            let bounds = meshes.bounds(group.mesh);
            let mut visible = Vec::with_capacity(group.count as usize);
            for i in group.first_object..group.first_object + group.count {
                let draw = list.draws[i as usize];
                let model = origin * draw.model;
                let (center, radius) = match bounds {
                    Some(s) => world_sphere(&model, s),
                    None => (model.w_axis.truncate(), f64::INFINITY),
                };
                // Outside only when surely outside: a NaN distance keeps the object.
                let outside = planes
                    .iter()
                    .any(|p| p.truncate().dot(center) + p.w < -radius);
                if outside {
                    culled += 1;
                    continue;
                }
                let depth = view_projection.row(3).dot(center.extend(1.0));
                let depth = if depth.is_finite() { depth } else { f64::MAX };
                visible.push((depth, i));
            }
            if visible.is_empty() {
                continue;
            }
            visible.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            groups.push((visible[0].0, g, visible));
        }
        groups.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut objects = Vec::with_capacity(list.draws.len());
        let mut batches = Vec::with_capacity(groups.len());
        for (_, g, visible) in groups {
            let group = &list.groups[g];
            batches.push(DrawBatch {
                mirrored: group.mirrored,
                maps: group.maps,
                mesh: group.mesh,
                first_object: objects.len() as u32,
                count: visible.len() as u32,
            });
            objects.extend(visible.into_iter().map(|(_, i)| i));
        }
        Self {
            objects,
            batches,
            culled,
        }
    }

    pub fn drawn(&self) -> u32 {
        self.objects.len() as u32
    }
}

/// A mesh's bounding sphere under `model`: the centre transformed, the radius scaled by the
/// largest axis scale.
fn world_sphere(model: &DMat4, s: Sphere) -> (DVec3, f64) {
    let center = model.transform_point3(s.center.as_dvec3());
    let scale = model
        .x_axis
        .truncate()
        .length()
        .max(model.y_axis.truncate().length())
        .max(model.z_axis.truncate().length());
    let radius = f64::from(s.radius) * scale;
    (
        center,
        if radius.is_finite() {
            radius
        } else {
            f64::INFINITY
        },
    )
}
