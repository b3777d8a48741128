//! The joint table: every skinned draw's joint matrices, this frame's and last frame's, in two
//! storage buffers shared by all cameras and the shadow pass (the matrices are relative to the
//! draw's model, so no camera changes them). A skinned object finds its first joint at the
//! offset in its instance data; the vertex shader blends four of them.

use glam::{Mat4, Vec3, Vec4};
use glint_scene::DrawItem;

use super::Sphere;
use crate::gpu_buffer::GrowableBuffer;
use crate::mesh_cache::MeshCache;

/// A matrix as the shader reads it: the three rows of its affine form.
type Rows = [Vec4; 3];

fn rows(m: &Mat4) -> Rows {
    [m.row(0), m.row(1), m.row(2)]
}

/// The skinned draws' joint matrices, this frame's and last frame's, in two storage buffers.
pub struct JointTable {
    current: GrowableBuffer,
    previous: GrowableBuffer,
    /// Changes whenever a buffer is made anew (bind groups holding them are rebuilt then).
    pub(crate) generation: u64,
    /// This frame's rows, kept between frames so that a frame allocates nothing.
    current_rows: Vec<Rows>,
    previous_rows: Vec<Rows>,
}

/// Per draw of a frame: where its joints start, and the bounds of a skinned draw in its
/// model's space (those of its mesh in any pose its joints give it).
#[derive(Default)]
pub struct DrawSkins {
    /// Per draw, the index of its first joint matrix in the joint table (0 for an unskinned draw).
    pub offsets: Vec<u32>,
    /// Per draw, its posed bounding sphere in model space (`None` for an unskinned draw, or where
    /// its mesh is not resident).
    pub bounds: Vec<Option<Sphere>>,
}

impl JointTable {
    /// A table holding no matrices yet, its buffers at their initial size.
    pub fn new(device: &wgpu::Device) -> Self {
        let buffer =
            |label| GrowableBuffer::new(device, label, wgpu::BufferUsages::STORAGE, 48 * 64);
        Self {
            current: buffer("glint joints"),
            previous: buffer("glint previous joints"),
            generation: 0,
            current_rows: Vec::new(),
            previous_rows: Vec::new(),
        }
    }

    /// Uploads the skinned draws' matrices; writes each draw's offset (0 for an unskinned one)
    /// and skinned bounds into `out`.
    pub fn sync<'a>(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        draws: impl Iterator<Item = &'a DrawItem>,
        meshes: &MeshCache,
        out: &mut DrawSkins,
    ) {
        self.current_rows.clear();
        self.previous_rows.clear();
        out.offsets.clear();
        out.bounds.clear();
        for d in draws {
            let Some(skin) = &d.skin else {
                out.offsets.push(0);
                out.bounds.push(None);
                continue;
            };
            out.offsets.push(self.current_rows.len() as u32);
            self.current_rows.extend(skin.joints.iter().map(rows));
            self.previous_rows
                .extend(skin.previous_or_current().iter().map(rows));
            let used = &skin.joints[..d.mesh.joints_needed().min(skin.joints.len())];
            out.bounds
                .push(meshes.bounds(d.mesh.id()).map(|s| posed_bounds(s, used)));
        }
        if self.current_rows.is_empty() {
            // Bindings may not be empty.
            self.current_rows.push(rows(&Mat4::IDENTITY));
            self.previous_rows.push(rows(&Mat4::IDENTITY));
        }
        let grew = self.current.write(device, queue, &self.current_rows)
            | self.previous.write(device, queue, &self.previous_rows);
        if grew {
            self.generation += 1;
        }
    }

    /// This frame's and last frame's joint buffers.
    pub fn buffers(&self) -> (&wgpu::Buffer, &wgpu::Buffer) {
        (self.current.buffer(), self.previous.buffer())
    }
}

/// A sphere holding `mesh` under every one of `joints`: a skinned vertex is a weighted mean of
/// its joints' transforms of it, so it lies in the hull of those spheres. A joint's radius
/// scales by its Frobenius norm, which is at least its largest stretch in any direction.
fn posed_bounds(mesh: Sphere, joints: &[Mat4]) -> Sphere {
    let spheres = joints.iter().map(|m| {
        let stretch = (m.x_axis.truncate().length_squared()
            + m.y_axis.truncate().length_squared()
            + m.z_axis.truncate().length_squared())
        .sqrt();
        (m.transform_point3(mesh.center), mesh.radius * stretch)
    });
    let (lo, hi) = spheres.clone().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), (c, r)| (lo.min(c - r), hi.max(c + r)),
    );
    if lo.x > hi.x {
        return mesh;
    }
    let center = (lo + hi) * 0.5;
    let radius = spheres
        .map(|(c, r)| c.distance(center) + r)
        .fold(0.0f32, f32::max);
    // The same slack as a mesh's own sphere, against rounding.
    Sphere {
        center,
        radius: radius * 1.00001 + 1e-6,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn posed_bounds_hold_every_joints_copy_of_the_mesh() {
        let mesh = Sphere {
            center: Vec3::Y,
            radius: 1.0,
        };
        let joints = [
            Mat4::IDENTITY,
            Mat4::from_translation(Vec3::X * 4.0) * Mat4::from_scale(Vec3::splat(2.0)),
            Mat4::from_rotation_z(1.0),
        ];
        let b = posed_bounds(mesh, &joints);
        for m in &joints {
            let stretch = m.x_axis.truncate().length();
            let c = m.transform_point3(mesh.center);
            assert!(c.distance(b.center) + mesh.radius * stretch <= b.radius);
        }
        assert_eq!(posed_bounds(mesh, &[]), mesh);
    }
}
