//! The morph tables: every morphed mesh's target offsets in one storage buffer (made anew only
//! when the set of morphed meshes changes), and per frame each morphed draw's row (where its
//! mesh's offsets start, its target and vertex counts, where its weights start) with its
//! weights, this frame's and last frame's. Shared by all cameras and the shadow pass, as the
//! joint table is. A morphed object finds its row in its instance data; a scene without morph
//! targets writes one placeholder word to each and nothing else.

use glam::{Mat4, Vec4};
use glint_scene::DrawItem;

use super::Sphere;
use crate::gpu_buffer::GrowableBuffer;
use crate::mesh_cache::MeshCache;

/// The morphed meshes' offsets and the frame's rows and weights, in two storage buffers.
pub struct MorphTable {
    deltas: GrowableBuffer,
    words: GrowableBuffer,
    /// Changes whenever a buffer is made anew (bind groups holding them are rebuilt then).
    pub(crate) generation: u64,
    /// The meshes in `deltas`, in order, with where each starts (in vec4s) and each target's
    /// longest position offset.
    resident: Vec<(u64, u32, Vec<f32>)>,
    /// Meshes left out because the table would pass the device's binding limit (said once).
    too_large: Vec<u64>,
    /// This frame's words, kept between frames so that a frame allocates nothing.
    frame_words: Vec<u32>,
    delta_scratch: Vec<Vec4>,
    set_scratch: Vec<u64>,
}

/// Per draw of a frame: its row in the morph table plus one (0 for a draw without targets),
/// and how far its weighted targets can move a vertex.
#[derive(Default)]
pub struct DrawMorphs {
    /// Per draw, its row + 1, or 0.
    pub rows: Vec<u32>,
    /// Per draw, Σ |weight| × the target's longest offset (0 without targets): its bounding
    /// sphere's radius grows by this (times the largest stretch of its joints where skinned).
    pub reach: Vec<f32>,
}

impl DrawMorphs {
    /// `sphere` (a draw's, in its model's space, posed where skinned) grown by what draw `i`'s
    /// targets can add, after `joints` where skinned.
    pub fn grown(&self, i: usize, sphere: Sphere, joints: Option<&[Mat4]>) -> Sphere {
        let reach = self.reach.get(i).copied().unwrap_or(0.0);
        if reach == 0.0 {
            return sphere;
        }
        let stretch = joints.map_or(1.0, |joints| {
            joints
                .iter()
                .map(|m| {
                    (m.x_axis.truncate().length_squared()
                        + m.y_axis.truncate().length_squared()
                        + m.z_axis.truncate().length_squared())
                    .sqrt()
                })
                .fold(0.0, f32::max)
        });
        Sphere {
            center: sphere.center,
            radius: sphere.radius + reach * stretch,
        }
    }
}

impl MorphTable {
    /// A table holding nothing yet, its buffers at their initial size.
    pub fn new(device: &wgpu::Device) -> Self {
        let buffer = |label| GrowableBuffer::new(device, label, wgpu::BufferUsages::STORAGE, 64);
        Self {
            deltas: buffer("glint morph targets"),
            words: buffer("glint morph weights"),
            generation: 0,
            resident: Vec::new(),
            frame_words: Vec::new(),
            delta_scratch: Vec::new(),
            set_scratch: Vec::new(),
            too_large: Vec::new(),
        }
    }

    /// Uploads the morphed draws' rows and weights (and the meshes' offsets where the set of
    /// morphed meshes changed); writes each draw's row and reach into `out`.
    pub fn sync<'a>(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        draws: impl Iterator<Item = &'a DrawItem> + Clone,
        meshes: &MeshCache,
        out: &mut DrawMorphs,
    ) {
        out.rows.clear();
        out.reach.clear();
        // The morphed meshes, in order of first use; their offsets are rewritten when it changes.
        let mut set = std::mem::take(&mut self.set_scratch);
        set.clear();
        for d in draws.clone() {
            let id = d.mesh.id();
            if d.morph.is_some() && meshes.bounds(id).is_some() && !set.contains(&id) {
                set.push(id);
            }
        }
        let same = set.len() == self.resident.len()
            && set.iter().zip(&self.resident).all(|(a, (b, _, _))| a == b);
        let mut grew = false;
        if !same {
            self.resident.clear();
            self.delta_scratch.clear();
            for &id in &set {
                let Some(d) = draws.clone().find(|d| d.mesh.id() == id) else {
                    continue;
                };
                let data = d.mesh.data();
                let n = data.vertex_count();
                // Three vec4s a target a vertex; a table past the binding limit cannot be bound.
                let bytes = (self.delta_scratch.len() + 3 * n * data.morph_targets.len()) * 16;
                if bytes as u64 > device.limits().max_storage_buffer_binding_size / 2 {
                    if !self.too_large.contains(&id) {
                        self.too_large.push(id);
                        log::warn!(
                            "glint: a mesh's {} morph targets of {n} vertices do not fit the \
                             morph table's binding limit; it is drawn unmorphed",
                            data.morph_targets.len()
                        );
                    }
                    continue;
                }
                let reach = data.morph_targets.iter().map(|t| t.reach()).collect();
                self.resident
                    .push((id, self.delta_scratch.len() as u32, reach));
                for target in &data.morph_targets {
                    let at =
                        |s: &[glam::Vec3], v: usize| s.get(v).map_or(Vec4::ZERO, |d| d.extend(0.0));
                    for v in 0..n {
                        self.delta_scratch.push(at(&target.positions, v));
                        self.delta_scratch.push(at(&target.normals, v));
                        self.delta_scratch.push(at(&target.tangents, v));
                    }
                }
            }
            if self.delta_scratch.is_empty() {
                self.delta_scratch.push(Vec4::ZERO); // bindings may not be empty
            }
            grew |= self.deltas.write(device, queue, &self.delta_scratch);
        }
        self.set_scratch = set;
        // Rows first (four words per morphed draw), then the weights.
        let morphed = draws.clone().filter(|d| d.morph.is_some()).count();
        self.frame_words.clear();
        self.frame_words.resize(morphed * 4, 0);
        let mut row = 0usize;
        for d in draws {
            let (Some(m), Some((_, first, reaches))) = (
                &d.morph,
                self.resident.iter().find(|(id, _, _)| *id == d.mesh.id()),
            ) else {
                out.rows.push(0);
                out.reach.push(0.0);
                continue;
            };
            let data = d.mesh.data();
            let targets = data.morph_targets.len();
            let weights_at = self.frame_words.len() as u32;
            self.frame_words[row * 4..row * 4 + 4].copy_from_slice(&[
                *first,
                targets as u32,
                data.vertex_count() as u32,
                weights_at,
            ]);
            let weight = |w: &[f32], t: usize| w.get(t).copied().unwrap_or(0.0);
            self.frame_words
                .extend((0..targets).map(|t| weight(&m.weights, t).to_bits()));
            self.frame_words
                .extend((0..targets).map(|t| weight(&m.previous, t).to_bits()));
            let reach = reaches
                .iter()
                .enumerate()
                .map(|(t, r)| weight(&m.weights, t).abs() * r)
                .sum();
            out.rows.push(row as u32 + 1);
            out.reach.push(reach);
            row += 1;
        }
        if self.frame_words.is_empty() {
            self.frame_words.push(0);
        }
        grew |= self.words.write(device, queue, &self.frame_words);
        if grew {
            self.generation += 1;
        }
    }

    /// The offsets' and the frame's words' buffers.
    pub fn buffers(&self) -> (&wgpu::Buffer, &wgpu::Buffer) {
        (self.deltas.buffer(), self.words.buffer())
    }
}
