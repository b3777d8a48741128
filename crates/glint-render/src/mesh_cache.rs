//! Meshes on the GPU, uploaded once per [`Mesh`] and freed when no draw item uses them.

use std::collections::{HashMap, HashSet};

use bytemuck::{Pod, Zeroable};
use glint_scene::{Mesh, RenderScene};
use wgpu::util::DeviceExt;

use crate::lit::Sphere;

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Vertex {
    position: [f32; 3],
    normal: [f32; 3],
    uv: [f32; 2],
    tangent: [f32; 4],
}

pub const VERTEX_LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
    array_stride: std::mem::size_of::<Vertex>() as u64,
    step_mode: wgpu::VertexStepMode::Vertex,
    attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x2, 3 => Float32x4],
};

/// The second stream, only of meshes with a second UV set or vertex colours (only the lit
/// variants of such meshes read it).
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct ExtraVertex {
    uv1: [f32; 2],
    color: [f32; 4],
}

pub const EXTRA_VERTEX_LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
    array_stride: std::mem::size_of::<ExtraVertex>() as u64,
    step_mode: wgpu::VertexStepMode::Vertex,
    attributes: &wgpu::vertex_attr_array![4 => Float32x2, 5 => Float32x4],
};

/// The skinning stream, only of meshes with joints (only skinned variants read it).
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct SkinVertex {
    joints: [u16; 4],
    weights: [f32; 4],
}

pub const SKIN_VERTEX_LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
    array_stride: std::mem::size_of::<SkinVertex>() as u64,
    step_mode: wgpu::VertexStepMode::Vertex,
    attributes: &wgpu::vertex_attr_array![6 => Uint16x4, 7 => Float32x4],
};

pub struct GpuMesh {
    pub vertices: wgpu::Buffer,
    /// [`EXTRA_VERTEX_LAYOUT`]'s stream, where the mesh has one.
    pub extra: Option<wgpu::Buffer>,
    /// [`SKIN_VERTEX_LAYOUT`]'s stream, where the mesh has joints.
    pub skin: Option<wgpu::Buffer>,
    pub indices: wgpu::Buffer,
    pub index_count: u32,
    /// Encloses every vertex (for culling).
    pub bounds: Sphere,
}

/// GPU copies of meshes keyed by [`Mesh::id`].
#[derive(Default)]
pub struct MeshCache {
    pub(crate) meshes: HashMap<u64, GpuMesh>,
    rejected: HashSet<u64>,
    /// The meshes this frame uses (kept between frames to reuse its memory).
    used: HashSet<u64>,
}

impl MeshCache {
    /// Uploads meshes the scene uses for the first time and frees those it no longer uses.
    pub fn sync(&mut self, device: &wgpu::Device, scene: &RenderScene) {
        // Draws of one mesh mostly come in runs: each run is looked at once.
        let mut used = std::mem::take(&mut self.used);
        used.clear();
        let mut last = None;
        for draw in &scene.draws {
            let id = draw.mesh.id();
            if last == Some(id) {
                continue;
            }
            last = Some(id);
            if !used.insert(id) {
                continue;
            }
            if self.meshes.contains_key(&id) || self.rejected.contains(&id) {
                continue;
            }
            match upload(device, &draw.mesh) {
                Ok(Some(gpu)) => {
                    self.meshes.insert(id, gpu);
                }
                Ok(None) => {
                    self.rejected.insert(id);
                }
                Err(e) => {
                    log::warn!(
                        "glint: mesh {id} (entity {:?}) is skipped: {e}",
                        draw.entity
                    );
                    self.rejected.insert(id);
                }
            }
        }
        self.meshes.retain(|id, _| used.contains(id));
        self.rejected.retain(|id| used.contains(id));
        self.used = used;
    }

    /// The bounding sphere of a resident mesh.
    pub fn bounds(&self, id: u64) -> Option<Sphere> {
        self.meshes.get(&id).map(|m| m.bounds)
    }

    /// Number of meshes resident on the GPU.
    pub fn len(&self) -> usize {
        self.meshes.len()
    }
}

fn upload(device: &wgpu::Device, mesh: &Mesh) -> Result<Option<GpuMesh>, glint_scene::MeshError> {
    let data = mesh.data();
    data.validate()?;
    if data.indices.is_empty() {
        return Ok(None);
    }
    let vertices: Vec<Vertex> = (0..data.vertex_count())
        .map(|i| Vertex {
            position: data.positions[i].into(),
            normal: data.normals[i].into(),
            uv: data.uvs[i].into(),
            tangent: data.tangents[i].into(),
        })
        .collect();
    let label = format!("glint mesh {}", mesh.id());
    // A missing second set reads as the first; missing colours as white.
    let extra: Option<Vec<ExtraVertex>> = data.has_extra_stream().then(|| {
        (0..data.vertex_count())
            .map(|i| ExtraVertex {
                uv1: data.uvs1.get(i).unwrap_or(&data.uvs[i]).to_array(),
                color: data.colors.get(i).map_or([1.0; 4], |c| c.to_array()),
            })
            .collect()
    });
    // Normalised as the reference does (the validated weights sum to more than 0).
    let skin: Option<Vec<SkinVertex>> = data.is_skinned().then(|| {
        data.joints
            .iter()
            .zip(&data.weights)
            .map(|(&joints, w)| SkinVertex {
                joints,
                weights: (*w / w.element_sum()).to_array(),
            })
            .collect()
    });
    let buffer = |contents: &[u8]| {
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(&label),
            contents,
            usage: wgpu::BufferUsages::VERTEX,
        })
    };
    Ok(Some(GpuMesh {
        skin: skin.map(|skin| buffer(bytemuck::cast_slice(&skin))),
        extra: extra.map(|extra| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(&label),
                contents: bytemuck::cast_slice(&extra),
                usage: wgpu::BufferUsages::VERTEX,
            })
        }),
        vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(&label),
            contents: bytemuck::cast_slice(&vertices),
            usage: wgpu::BufferUsages::VERTEX,
        }),
        indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(&label),
            contents: bytemuck::cast_slice(&data.indices),
            usage: wgpu::BufferUsages::INDEX,
        }),
        index_count: data.indices.len() as u32,
        bounds: bounding_sphere(data),
    }))
}

/// A sphere around the box of `positions` (validated finite at upload): not the smallest, but
/// tight for the boxes, spheres and planes scenes are made of.
fn bounding_sphere(data: &glint_scene::MeshData) -> Sphere {
    let (min, max) = data.bounds().unwrap_or_default();
    let center = (min + max) * 0.5;
    let radius = data
        .positions
        .iter()
        .map(|p| p.distance(center))
        .fold(0.0f32, f32::max);
    // One part in 10^5 of slack against rounding in the transform.
    Sphere {
        center,
        radius: radius * 1.00001 + 1e-6,
    }
}
