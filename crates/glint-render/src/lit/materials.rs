//! The material table: every material's parameters, deduplicated, in one buffer.

use glint_scene::Material;
use rustc_hash::FxHashMap;

use super::gpu_types::GpuMaterial;
use crate::gpu_buffer::GrowableBuffer;

/// Material parameters shared by all cameras, deduplicated; rewritten only when they change.
pub struct MaterialTable {
    pub(super) buffer: GrowableBuffer,
    uploaded: Vec<GpuMaterial>,
    pub(super) generation: u64,
    /// This frame's table and index, kept between frames so that a frame allocates nothing.
    table: Vec<GpuMaterial>,
    index: FxHashMap<[u32; 24], u32>,
}

impl MaterialTable {
    /// An empty table, its buffer sized for one material.
    pub fn new(device: &wgpu::Device) -> Self {
        Self {
            buffer: GrowableBuffer::new(
                device,
                "glint materials",
                wgpu::BufferUsages::STORAGE,
                std::mem::size_of::<GpuMaterial>() as u64,
            ),
            uploaded: Vec::new(),
            generation: 0,
            table: Vec::new(),
            index: FxHashMap::default(),
        }
    }

    /// Builds the table of `materials` (each draw's, in drawing order) and writes each one's
    /// index into `indices`; uploads the table where it changed.
    pub fn sync<'a>(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        materials: impl Iterator<Item = &'a Material>,
        indices: &mut Vec<u32>,
    ) {
        let (table, index) = (&mut self.table, &mut self.index);
        table.clear();
        index.clear();
        indices.clear();
        indices.extend(materials.map(|material| {
            let gpu = GpuMaterial::of(material);
            let key: [u32; 24] = bytemuck::cast([
                gpu.base_ambient,
                gpu.specular_shininess,
                gpu.params,
                gpu.extra,
                gpu.uv_rows[0],
                gpu.uv_rows[1],
            ]);
            *index.entry(key).or_insert_with(|| {
                table.push(gpu);
                table.len() as u32 - 1
            })
        }));
        if table.is_empty() {
            table.push(GpuMaterial::of(&Material::default()));
        }
        if *table != self.uploaded {
            if self.buffer.write(device, queue, table) {
                self.generation += 1;
            }
            std::mem::swap(table, &mut self.uploaded);
        }
    }

    /// The table's buffer and a number that changes whenever the buffer is made anew (bind
    /// groups holding it are rebuilt then).
    pub fn gpu_buffer(&self) -> (&wgpu::Buffer, u64) {
        (self.buffer.buffer(), self.generation)
    }

    /// Number of distinct materials on the GPU now.
    pub fn len(&self) -> usize {
        self.uploaded.len()
    }

    /// Whether no material has been uploaded yet.
    pub fn is_empty(&self) -> bool {
        self.uploaded.is_empty()
    }
}
