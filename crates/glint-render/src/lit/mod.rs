//! The lit pass: the only pass that knows about lights and materials. It draws every draw item
//! into the HDR scene colour and depth targets with Blinn-Phong shading.

use std::collections::HashMap;
use std::fmt;

use bytemuck::{Pod, Zeroable};
use glam::{DMat3, DMat4, DVec3, Mat4, Vec4};
use glint_scene::{CameraView, DrawItem, Material, RenderScene};

use crate::context::GpuContext;
use crate::gpu_buffer::GrowableBuffer;
use crate::mesh_cache::{GpuMesh, VERTEX_LAYOUT};
use crate::plan::{DEPTH_FORMAT, HDR_FORMAT, VELOCITY_FORMAT};
use crate::texture_cache::{MaterialMaps, TextureCache};

/// The shader variant a draw needs. Variants are cached pipelines; a scene pays only for those
/// it uses. The materials work adds normal- and specular-map features here.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct LitVariant {
    /// Negative determinant: the winding flips, so the front face is clockwise.
    pub mirrored: bool,
    /// Also writes screen-space velocity (only for cameras whose stack has motion blur).
    pub velocity: bool,
    /// The material's maps: each adds its shader path only where it is used.
    pub base_map: bool,
    pub normal_map: bool,
    pub specular_map: bool,
}

impl LitVariant {
    pub fn of(draw: &DrawItem, velocity: bool) -> Self {
        Self::with_maps(
            is_mirrored(draw),
            velocity,
            &MaterialMaps::of(&draw.material),
        )
    }

    pub fn with_maps(mirrored: bool, velocity: bool, maps: &MaterialMaps) -> Self {
        Self {
            mirrored,
            velocity,
            base_map: maps.base_color.is_some(),
            normal_map: maps.normal.is_some(),
            specular_map: maps.specular.is_some(),
        }
    }

    fn has_maps(&self) -> bool {
        self.base_map || self.normal_map || self.specular_map
    }

    /// `lit.wgsl` with the `//#if FEATURE … //#endif` blocks of the features this variant lacks
    /// removed.
    pub fn source(&self) -> String {
        let features = [
            ("BASE_MAP", self.base_map),
            ("NORMAL_MAP", self.normal_map),
            ("SPECULAR_MAP", self.specular_map),
            ("VELOCITY", self.velocity),
        ];
        let mut out = String::new();
        let mut skipping: Vec<bool> = Vec::new();
        for line in include_str!("lit.wgsl").lines() {
            let trimmed = line.trim();
            if let Some(name) = trimmed.strip_prefix("//#if ") {
                let on = features.iter().any(|(f, on)| *f == name.trim() && *on);
                skipping.push(!on);
                continue;
            }
            if trimmed == "//#endif" {
                skipping.pop();
                continue;
            }
            if !skipping.iter().any(|s| *s) {
                out.push_str(line);
                out.push('\n');
            }
        }
        out
    }
}

pub fn is_mirrored(draw: &DrawItem) -> bool {
    draw.model.determinant() < 0.0
}

impl fmt::Display for LitVariant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(if self.mirrored { "mirrored" } else { "plain" })?;
        for (on, name) in [
            (self.base_map, "+base map"),
            (self.normal_map, "+normal map"),
            (self.specular_map, "+specular map"),
            (self.velocity, "+velocity"),
        ] {
            if on {
                f.write_str(name)?;
            }
        }
        Ok(())
    }
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct FrameUniforms {
    view_proj: Mat4,
    prev_view_proj: Mat4,
    ambient: Vec4,
    counts: [u32; 4],
    // xy: viewport size in pixels.
    viewport: Vec4,
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct GpuDirectionalLight {
    to_light: Vec4,
    radiance: Vec4,
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct GpuPointLight {
    position_range: Vec4,
    radiance: Vec4,
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct GpuObject {
    model: Mat4,
    prev_model: Mat4,
    normal: [Vec4; 3],
    material: [u32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable, PartialEq)]
struct GpuMaterial {
    base_ambient: Vec4,
    specular_shininess: Vec4,
    params: Vec4,
}

impl GpuMaterial {
    fn of(m: &Material) -> Self {
        let finite = |v: f32, fallback: f32| if v.is_finite() { v } else { fallback };
        let base = m.base_color.max(glam::Vec3::ZERO);
        let specular = (m.specular_color * m.specular_strength).max(glam::Vec3::ZERO);
        Self {
            base_ambient: base.extend(finite(m.ambient, 0.0).max(0.0)),
            specular_shininess: specular.extend(finite(m.shininess, 0.0).max(0.0)),
            params: Vec4::new(finite(m.normal_scale, 1.0), 0.0, 0.0, 0.0),
        }
    }
}

/// The normal matrix of `model`: the cofactor matrix (= det × inverse-transpose), which stays
/// defined for a singular matrix (a scale of 0 on one axis), sign-corrected so mirrored models
/// keep outward normals, and scaled so tiny or huge scales do not underflow or overflow f32.
pub fn normal_matrix(model: &DMat4) -> DMat3 {
    let m = DMat3::from_mat4(*model);
    let cofactor = DMat3::from_cols(
        m.y_axis.cross(m.z_axis),
        m.z_axis.cross(m.x_axis),
        m.x_axis.cross(m.y_axis),
    );
    let sign = if m.determinant() < 0.0 { -1.0 } else { 1.0 };
    let largest = [cofactor.x_axis, cofactor.y_axis, cofactor.z_axis]
        .iter()
        .map(|c| c.length())
        .fold(0.0, f64::max);
    if largest > 0.0 && largest.is_finite() {
        cofactor * (sign / largest)
    } else {
        DMat3::IDENTITY
    }
}

/// Material parameters shared by all cameras, deduplicated; rewritten only when they change.
pub struct MaterialTable {
    buffer: GrowableBuffer,
    uploaded: Vec<GpuMaterial>,
    generation: u64,
}

impl MaterialTable {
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
        }
    }

    /// Returns each draw's material index.
    pub fn sync(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        draws: &[&DrawItem],
    ) -> Vec<u32> {
        let mut table: Vec<GpuMaterial> = Vec::new();
        let mut index: HashMap<[u32; 12], u32> = HashMap::new();
        let indices = draws
            .iter()
            .map(|d| {
                let gpu = GpuMaterial::of(&d.material);
                let key: [u32; 12] =
                    bytemuck::cast([gpu.base_ambient, gpu.specular_shininess, gpu.params]);
                *index.entry(key).or_insert_with(|| {
                    table.push(gpu);
                    table.len() as u32 - 1
                })
            })
            .collect();
        if table.is_empty() {
            table.push(GpuMaterial::of(&Material::default()));
        }
        if table != self.uploaded {
            if self.buffer.write(device, queue, &table) {
                self.generation += 1;
            }
            self.uploaded = table;
        }
        indices
    }

    /// Number of distinct materials on the GPU now.
    pub fn len(&self) -> usize {
        self.uploaded.len()
    }

    pub fn is_empty(&self) -> bool {
        self.uploaded.is_empty()
    }
}

/// Pipelines (one per [`LitVariant`], built on first use) and the bind group layout.
pub struct LitPass {
    layout: wgpu::BindGroupLayout,
    /// Group 0 only, for variants without maps; group 0 + the material maps otherwise.
    plain_layout: wgpu::PipelineLayout,
    maps_layout: wgpu::PipelineLayout,
    pipelines: HashMap<LitVariant, wgpu::RenderPipeline>,
}

impl LitPass {
    pub fn new(device: &wgpu::Device, maps: &wgpu::BindGroupLayout) -> Self {
        let storage = |binding| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Storage { read_only: true },
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("glint lit"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
                storage(1),
                storage(2),
                storage(3),
                storage(4),
            ],
        });
        let plain_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("glint lit"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let maps_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("glint lit with maps"),
            bind_group_layouts: &[Some(&layout), Some(maps)],
            immediate_size: 0,
        });
        Self {
            layout,
            plain_layout,
            maps_layout,
            pipelines: HashMap::new(),
        }
    }

    /// Number of pipelines built so far.
    pub fn pipeline_count(&self) -> usize {
        self.pipelines.len()
    }

    fn pipeline(&mut self, device: &wgpu::Device, variant: LitVariant) -> &wgpu::RenderPipeline {
        self.pipelines.entry(variant).or_insert_with(|| {
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(&format!("glint lit ({variant})")),
                source: wgpu::ShaderSource::Wgsl(variant.source().into()),
            });
            let layout = if variant.has_maps() {
                &self.maps_layout
            } else {
                &self.plain_layout
            };
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(&format!("glint lit ({variant})")),
                layout: Some(layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: &[Some(VERTEX_LAYOUT)],
                },
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    front_face: if variant.mirrored {
                        wgpu::FrontFace::Cw
                    } else {
                        wgpu::FrontFace::Ccw
                    },
                    cull_mode: Some(wgpu::Face::Back),
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(true),
                    // Reverse-Z: nearer is greater.
                    depth_compare: Some(wgpu::CompareFunction::Greater),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some(if variant.velocity {
                        "fs_velocity"
                    } else {
                        "fs_main"
                    }),
                    compilation_options: Default::default(),
                    targets: if variant.velocity {
                        &[
                            Some(wgpu::ColorTargetState {
                                format: HDR_FORMAT,
                                blend: None,
                                write_mask: wgpu::ColorWrites::ALL,
                            }),
                            Some(wgpu::ColorTargetState {
                                format: VELOCITY_FORMAT,
                                blend: None,
                                write_mask: wgpu::ColorWrites::ALL,
                            }),
                        ]
                    } else {
                        &[Some(wgpu::ColorTargetState {
                            format: HDR_FORMAT,
                            blend: None,
                            write_mask: wgpu::ColorWrites::ALL,
                        })]
                    },
                }),
                multiview_mask: None,
                cache: None,
            })
        })
    }

    /// Builds every pipeline `variants` need before the pass borrows them.
    pub fn prepare(&mut self, device: &wgpu::Device, variants: &[LitVariant]) {
        for &v in variants {
            self.pipeline(device, v);
        }
    }
}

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

/// What is resident on the GPU for drawing: meshes by id and material map bind groups.
#[derive(Clone, Copy)]
pub struct Resident<'a> {
    pub meshes: &'a HashMap<u64, GpuMesh>,
    pub maps: &'a TextureCache,
}

/// The targets the lit pass writes.
#[derive(Clone, Copy)]
pub struct LitTargets<'a> {
    pub color: &'a wgpu::TextureView,
    pub depth: &'a wgpu::TextureView,
    pub velocity: Option<&'a wgpu::TextureView>,
    /// Linear colour the HDR target is cleared to.
    pub clear: DVec3,
}

/// One camera's lit-pass buffers and bind group.
pub struct LitBindings {
    frame: wgpu::Buffer,
    directional: GrowableBuffer,
    points: GrowableBuffer,
    objects: GrowableBuffer,
    bind_group: Option<wgpu::BindGroup>,
    material_generation: u64,
}

impl LitBindings {
    pub fn new(device: &wgpu::Device) -> Self {
        let storage =
            |label, size| GrowableBuffer::new(device, label, wgpu::BufferUsages::STORAGE, size);
        Self {
            frame: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("glint lit frame"),
                size: std::mem::size_of::<FrameUniforms>() as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
            directional: storage("glint directional lights", 32),
            points: storage("glint point lights", 32 * 64),
            objects: storage("glint objects", 128 * 64),
            bind_group: None,
            material_generation: u64::MAX,
        }
    }

    /// Writes this frame's uniforms for `camera`: per-frame work writes buffers and nothing else
    /// (the bind group is rebuilt only when a buffer had to grow).
    pub fn write(
        &mut self,
        ctx: &GpuContext,
        lit: &LitPass,
        materials: &MaterialTable,
        scene: &RenderScene,
        camera: &CameraView,
        list: &DrawList,
    ) {
        let (device, queue) = (&ctx.device, &ctx.queue);
        let origin = camera.position;
        let to_relative = DMat4::from_translation(-origin);
        let uniforms = FrameUniforms {
            view_proj: camera.relative_view_projection().as_mat4(),
            prev_view_proj: camera.prev_relative_view_projection().as_mat4(),
            viewport: camera.camera.size.as_vec2().extend(0.0).extend(0.0),
            ambient: scene.ambient.extend(camera.camera.exposure_scale() as f32),
            counts: [
                scene.directional_lights.len() as u32,
                scene.point_lights.len() as u32,
                0,
                0,
            ],
        };
        queue.write_buffer(&self.frame, 0, bytemuck::bytes_of(&uniforms));

        let mut directional: Vec<GpuDirectionalLight> = scene
            .directional_lights
            .iter()
            .map(|l| GpuDirectionalLight {
                to_light: (-l.direction.normalize()).extend(0.0),
                radiance: (l.color * l.intensity).extend(0.0),
            })
            .collect();
        let mut points: Vec<GpuPointLight> = scene
            .point_lights
            .iter()
            .map(|p| GpuPointLight {
                position_range: (p.position - origin).as_vec3().extend(p.light.range),
                radiance: (p.light.color * p.light.intensity).extend(0.0),
            })
            .collect();
        let objects: Vec<GpuObject> = list
            .draws
            .iter()
            .zip(&list.material_indices)
            .map(|(d, &material)| {
                let model = to_relative * d.model;
                let n = normal_matrix(&model).as_mat3();
                // The bitangent flips with a mirroring model matrix.
                let det_sign = if model.determinant() < 0.0 { -1.0 } else { 1.0 };
                GpuObject {
                    model: model.as_mat4(),
                    prev_model: (to_relative * d.prev_model).as_mat4(),
                    normal: [
                        n.x_axis.extend(det_sign),
                        n.y_axis.extend(0.0),
                        n.z_axis.extend(0.0),
                    ],
                    material: [material, 0, 0, 0],
                }
            })
            .collect();
        // Storage bindings may not be empty; a zero count in the uniforms keeps the padding unread.
        if directional.is_empty() {
            directional.push(GpuDirectionalLight::zeroed());
        }
        if points.is_empty() {
            points.push(GpuPointLight::zeroed());
        }
        let mut rebind =
            self.bind_group.is_none() || self.material_generation != materials.generation;
        rebind |= self.directional.write(device, queue, &directional);
        rebind |= self.points.write(device, queue, &points);
        if !objects.is_empty() {
            rebind |= self.objects.write(device, queue, &objects);
        }
        if rebind {
            self.material_generation = materials.generation;
            self.bind_group = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("glint lit"),
                layout: &lit.layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: self.frame.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: self.directional.buffer().as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 2,
                        resource: self.points.buffer().as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 3,
                        resource: self.objects.buffer().as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 4,
                        resource: materials.buffer.buffer().as_entire_binding(),
                    },
                ],
            }));
        }
    }

    /// Records the lit pass.
    pub fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        lit: &LitPass,
        resident: Resident<'_>,
        batches: &[DrawBatch],
        targets: LitTargets<'_>,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let velocity_attachment = targets
            .velocity
            .map(|view| wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                    store: wgpu::StoreOp::Store,
                },
            });
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("glint lit"),
            color_attachments: &[
                Some(wgpu::RenderPassColorAttachment {
                    view: targets.color,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color {
                            r: targets.clear.x,
                            g: targets.clear.y,
                            b: targets.clear.z,
                            a: 1.0,
                        }),
                        store: wgpu::StoreOp::Store,
                    },
                }),
                velocity_attachment,
            ][..1 + usize::from(targets.velocity.is_some())],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: targets.depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(0.0),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        let Some(bind_group) = &self.bind_group else {
            return;
        };
        pass.set_bind_group(0, bind_group, &[]);
        let mut current: Option<LitVariant> = None;
        for batch in batches {
            let Some(mesh) = resident.meshes.get(&batch.mesh) else {
                continue; // Rejected at upload (logged there).
            };
            let variant =
                LitVariant::with_maps(batch.mirrored, targets.velocity.is_some(), &batch.maps);
            if current != Some(variant) {
                let Some(pipeline) = lit.pipelines.get(&variant) else {
                    continue;
                };
                pass.set_pipeline(pipeline);
                current = Some(variant);
            }
            if !batch.maps.is_empty() {
                let Some(group) = resident.maps.get(&batch.maps) else {
                    continue;
                };
                pass.set_bind_group(1, group, &[]);
            }
            pass.set_vertex_buffer(0, mesh.vertices.slice(..));
            pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(
                0..mesh.index_count,
                0,
                batch.first_object..batch.first_object + batch.count,
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_matrix_handles_scale_mirror_and_singularity() {
        let n = |m: DMat4, v: DVec3| (normal_matrix(&m) * v).normalize();
        // Non-uniform scale: a 45° face normal tilts towards the squashed axis.
        let squash = DMat4::from_scale(DVec3::new(1.0, 0.5, 1.0));
        let got = n(squash, DVec3::new(1.0, 1.0, 0.0).normalize());
        let want = DVec3::new(0.5, 1.0, 0.0).normalize();
        assert!((got - want).length() < 1e-12, "{got:?}");
        // Mirroring X keeps the +X face's normal pointing out (to -X after the mirror).
        let mirror = DMat4::from_scale(DVec3::new(-1.0, 1.0, 1.0));
        assert!((n(mirror, DVec3::X) - DVec3::NEG_X).length() < 1e-12);
        assert!((n(mirror, DVec3::Y) - DVec3::Y).length() < 1e-12);
        // A zero scale on Y: the top face still has normal +Y, finite.
        let flat = DMat4::from_scale(DVec3::new(2.0, 0.0, 3.0));
        assert!((n(flat, DVec3::Y) - DVec3::Y).length() < 1e-12);
        // Tiny uniform scale does not underflow.
        let tiny = normal_matrix(&DMat4::from_scale(DVec3::splat(1e-30)));
        assert!((tiny * DVec3::Z - DVec3::Z).length() < 1e-12);
    }
}
