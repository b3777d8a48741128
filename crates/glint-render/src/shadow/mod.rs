//! Shadows: cascaded shadow maps for the first directional light that asks, cube maps for the
//! first [`MAX_POINT_SHADOWS`] point lights that ask, one perspective map for each of the first
//! [`MAX_SPOT_SHADOWS`] spot lights that ask. All of them are squares of one depth texture: row 0
//! holds the cascades side by side, then one row of six cube faces per point light, then a row
//! of the spot lights' squares. The plan has a shadow pass only when a light asks for shadows; the lit shader then has
//! the lookups (a light-slots feature), and no scene without shadows compiles one.
//!
//! - [`cascades`]: the cascades' split distances and matrices (f64, snapped to whole texels);
//! - `shadow.wgsl`: the casters' depth-only vertex shader;
//! - [`ShadowPass`] (pipeline, samplers) and [`ShadowBindings`] (one camera's casters and
//!   cascades), here.

pub(crate) mod camera;
pub mod cascades;

use bytemuck::{Pod, Zeroable};
use glam::{DVec3, Mat4, Vec3, Vec4};
use glint_scene::{CameraView, MAX_POINT_SHADOWS, MAX_SPOT_SHADOWS, RenderScene, ShadowSettings};

pub use crate::frame_lights::{MAX_MAP_WIDTH, ShadowLayout, ShadowShader};

use crate::context::GpuContext;
use crate::frame_lights::FrameLights;
use crate::gpu_buffer::GrowableBuffer;
use crate::lit::{
    DrawList, GpuObject, JointTable, MorphTable, Opacity, frustum_planes, relative_to,
    surely_outside, world_sphere,
};
use crate::mesh_cache::{GpuMesh, MeshCache, SKIN_VERTEX_LAYOUT, VERTEX_LAYOUT};
use crate::texture_cache::{MaterialMaps, TextureCache};
use cascades::{Cascade, fit};

/// The shadow maps' format (standard depth: 0 nearest the light).
pub const SHADOW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// The most cascades (the lit shader's uniform array holds this many).
pub const MAX_CASCADES: usize = 4;

/// A cube face: the axis it looks along, and its right and up axes (the same table renders the
/// faces and looks them up, `lit.wgsl`'s `cube_face`).
pub const CUBE_FACES: [[DVec3; 3]; 6] = [
    [DVec3::X, DVec3::NEG_Z, DVec3::Y],
    [DVec3::NEG_X, DVec3::Z, DVec3::Y],
    [DVec3::Y, DVec3::X, DVec3::NEG_Z],
    [DVec3::NEG_Y, DVec3::X, DVec3::Z],
    [DVec3::Z, DVec3::X, DVec3::Y],
    [DVec3::NEG_Z, DVec3::NEG_X, DVec3::Y],
];

/// A point light's shadow depth range: from `near` to `far` (its range, or 10⁴ for none).
pub fn point_depth_range(range: f32) -> (f64, f64) {
    let far = if range.is_finite() {
        f64::from(range)
    } else {
        1e4
    };
    ((far * 1e-4).max(1e-3).min(far * 0.5), far)
}

/// Face `face`'s view-projection for a light at camera-relative `light`: 90° square frustum,
/// depth = far/(far − near) × (1 − near/z), z along the face's axis.
fn cube_face_view_proj(light: DVec3, face: usize, near: f64, far: f64) -> Mat4 {
    let [f, r, u] = CUBE_FACES[face];
    let a = far / (far - near);
    let b = -far * near / (far - near);
    // Rows: x = r·(p − L), y = u·(p − L), z = a·f·(p − L) + b, w = f·(p − L).
    let row =
        |axis: DVec3, scale: f64, add: f64| (axis * scale).extend(-light.dot(axis) * scale + add);
    let rows = [
        row(r, 1.0, 0.0),
        row(u, 1.0, 0.0),
        row(f, a, b),
        row(f, 1.0, 0.0),
    ];
    glam::DMat4::from_cols_array_2d(&[
        [rows[0].x, rows[1].x, rows[2].x, rows[3].x],
        [rows[0].y, rows[1].y, rows[2].y, rows[3].y],
        [rows[0].z, rows[1].z, rows[2].z, rows[3].z],
        [rows[0].w, rows[1].w, rows[2].w, rows[3].w],
    ])
    .as_mat4()
}

/// A spot light's shadow frustum for a light at camera-relative `light` shining along unit
/// `direction` with an outer half-angle `outer`: a square perspective map a little wider than
/// the cone (at most 160°), standard depth from `near` to `far`. Also returns the tangent of its
/// half-angle (a texel's world size at distance d is 2 d tan / side).
pub fn spot_view_proj(
    light: DVec3,
    direction: DVec3,
    outer: f32,
    near: f64,
    far: f64,
) -> (Mat4, f64) {
    let outer = if outer.is_finite() {
        f64::from(outer)
    } else {
        0.0
    };
    let half = (outer * 1.05 + 0.01).clamp(0.01, 80f64.to_radians());
    let up = if direction.y.abs() > 0.99 {
        DVec3::Z
    } else {
        DVec3::Y
    };
    let view = glam::DMat4::look_to_rh(light, direction, up);
    let projection = glam::DMat4::perspective_rh(2.0 * half, 1.0, near, far);
    ((projection * view).as_mat4(), half.tan())
}

/// One cascade as the lit shader reads it.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct GpuCascade {
    view_proj: Mat4,
    /// x: the view depth where the cascade ends, y: a texel's world size.
    params: Vec4,
}

/// The lit shader's shadow block (`Shadows` in `lit.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub(crate) struct GpuShadows {
    cascades: [GpuCascade; MAX_CASCADES],
    /// x: depth bias (texels), y: normal offset (texels), z: resolution.
    bias: Vec4,
    /// Per shadowed point light: x near, y far, z its row's first texel (y), w its faces' side.
    points: [Vec4; MAX_POINT_SHADOWS],
    /// Per shadowed spot light: its frustum (camera-relative world → the map).
    spot_view_proj: [Mat4; MAX_SPOT_SHADOWS],
    /// Per shadowed spot light: x, y its square's first texel, z its side, w the tangent of its
    /// frustum's half-angle.
    spots: [Vec4; MAX_SPOT_SHADOWS],
}

/// The shadow pass's pipelines: depth only, and for masked casters a fragment stage that
/// discards what their base map's opacity cuts away; each also skinned.
pub struct ShadowPass {
    layout: wgpu::BindGroupLayout,
    masked_layout: wgpu::BindGroupLayout,
    /// By (masked, skinned).
    pipelines: [[wgpu::RenderPipeline; 2]; 2],
}

impl ShadowPass {
    /// `maps`: the material maps' bind group layout (the masked pipeline reads the base map).
    pub fn new(device: &wgpu::Device, maps: &wgpu::BindGroupLayout) -> Self {
        let entry = |binding, ty| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::VERTEX,
            ty: wgpu::BindingType::Buffer {
                ty,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("glint shadow"),
            entries: &[
                entry(0, wgpu::BufferBindingType::Uniform),
                entry(1, wgpu::BufferBindingType::Storage { read_only: true }),
                entry(3, wgpu::BufferBindingType::Storage { read_only: true }),
                entry(4, wgpu::BufferBindingType::Storage { read_only: true }),
                entry(5, wgpu::BufferBindingType::Storage { read_only: true }),
                entry(6, wgpu::BufferBindingType::Storage { read_only: true }),
            ],
        });
        let masked_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("glint shadow masked"),
            entries: &[
                entry(0, wgpu::BufferBindingType::Uniform),
                entry(1, wgpu::BufferBindingType::Storage { read_only: true }),
                entry(2, wgpu::BufferBindingType::Storage { read_only: true }),
                entry(3, wgpu::BufferBindingType::Storage { read_only: true }),
                entry(4, wgpu::BufferBindingType::Storage { read_only: true }),
                entry(5, wgpu::BufferBindingType::Storage { read_only: true }),
                entry(6, wgpu::BufferBindingType::Storage { read_only: true }),
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("glint shadow"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let masked_pipeline_layout =
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("glint shadow masked"),
                bind_group_layouts: &[Some(&masked_layout), Some(maps)],
                immediate_size: 0,
            });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("glint shadow"),
            source: wgpu::ShaderSource::Wgsl(
                concat!(
                    include_str!("shadow.wgsl"),
                    include_str!("../lit/skinning.wgsl"),
                    include_str!("../lit/morphing.wgsl")
                )
                .into(),
            ),
        });
        let make = |layout: &wgpu::PipelineLayout, vertex: &str, fragment: Option<&str>| {
            let skinned = vertex.ends_with("_skinned");
            let buffers = [Some(VERTEX_LAYOUT), Some(SKIN_VERTEX_LAYOUT)];
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("glint shadow"),
                layout: Some(layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some(vertex),
                    compilation_options: Default::default(),
                    buffers: &buffers[..1 + usize::from(skinned)],
                },
                // Both faces cast: a single-sided plane shadows what is behind it too.
                primitive: wgpu::PrimitiveState {
                    cull_mode: None,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: SHADOW_FORMAT,
                    depth_write_enabled: Some(true),
                    depth_compare: Some(wgpu::CompareFunction::Less),
                    stencil: Default::default(),
                    // The receivers' lookup carries the bias (in texels, see `ShadowSettings`).
                    bias: Default::default(),
                }),
                multisample: Default::default(),
                fragment: fragment.map(|entry| wgpu::FragmentState {
                    module: &module,
                    entry_point: Some(entry),
                    compilation_options: Default::default(),
                    targets: &[],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let masked = Some("fs_masked");
        let pipelines = [
            [
                make(&pipeline_layout, "vs_shadow", None),
                make(&pipeline_layout, "vs_shadow_skinned", None),
            ],
            [
                make(&masked_pipeline_layout, "vs_masked", masked),
                make(&masked_pipeline_layout, "vs_masked_skinned", masked),
            ],
        ];
        Self {
            layout,
            masked_layout,
            pipelines,
        }
    }
}

/// Casters sharing a mesh (and, for masked casters, their maps).
struct CasterBatch {
    mesh: u64,
    /// The maps of a masked caster, whose base map decides which fragments cast.
    mask: Option<MaterialMaps>,
    skinned: bool,
}

/// One caster of this frame (its object is `objects[i]` for candidate `i`): its batch and its
/// camera-relative bounding sphere (none where its bounds are unknown: it is drawn into every
/// square).
struct Caster {
    batch: usize,
    sphere: Option<(Vec3, f32)>,
}

/// The casters of one batch that reach one square: instances `first..first + count` of the
/// order list.
struct CasterDraw {
    batch: usize,
    first: u32,
    count: u32,
}

/// One camera's casters (camera-relative, not culled by the camera: a caster behind it can
/// shadow what it sees), its cascades' matrices and the lit shader's shadow block.
pub struct ShadowBindings {
    /// Every caster's object, once (`objects`).
    casters: GrowableBuffer,
    /// The casters each square draws, as indices into `casters` (`order`): an instance reads
    /// its object through it, so a caster that reaches many squares is stored once.
    caster_order: GrowableBuffer,
    /// This frame's casters, before culling per square, and their objects.
    candidates: Vec<Caster>,
    objects: Vec<GpuObject>,
    /// Per square, each batch's casters that reach it, in batch order.
    order: Vec<u32>,
    batches: Vec<CasterBatch>,
    draws: Vec<CasterDraw>,
    /// Per square (as `squares`), its range of `draws`.
    square_draws: Vec<std::ops::Range<usize>>,
    views: Vec<wgpu::Buffer>,
    groups: Vec<wgpu::BindGroup>,
    /// Per view, the masked pipeline's group 0 (with the material table), where a caster is
    /// masked; and the material table's generation they hold.
    masked_groups: Vec<wgpu::BindGroup>,
    material_generation: u64,
    /// The joint table's generation the groups hold.
    joint_generation: (u64, u64),
    /// This frame's squares of the map: first texel, side in texels, view-projection.
    squares: Vec<(glam::UVec2, u32, Mat4)>,
    pub(crate) lit_block: wgpu::Buffer,
    /// This frame's cascades (for tests and the inspector).
    pub cascades: Vec<Cascade>,
}

impl ShadowBindings {
    /// No casters or cascades yet, the lit shader's shadow block allocated.
    pub fn new(device: &wgpu::Device) -> Self {
        let uniform = |label, size| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        };
        Self {
            casters: GrowableBuffer::new(
                device,
                "glint shadow casters",
                wgpu::BufferUsages::STORAGE,
                112 * 64,
            ),
            caster_order: GrowableBuffer::new(
                device,
                "glint shadow caster order",
                wgpu::BufferUsages::STORAGE,
                4 * 256,
            ),
            candidates: Vec::new(),
            objects: Vec::new(),
            order: Vec::new(),
            batches: Vec::new(),
            draws: Vec::new(),
            square_draws: Vec::new(),
            views: Vec::new(),
            groups: Vec::new(),
            masked_groups: Vec::new(),
            material_generation: u64::MAX,
            joint_generation: (u64::MAX, u64::MAX),
            squares: Vec::new(),
            lit_block: uniform(
                "glint lit shadows",
                std::mem::size_of::<GpuShadows>() as u64,
            ),
            cascades: Vec::new(),
        }
    }

    /// Builds this frame's casters, cascades and cube faces for `camera` and writes them.
    #[allow(clippy::too_many_arguments)]
    pub fn update(
        &mut self,
        ctx: &GpuContext,
        pass: &ShadowPass,
        list: &DrawList,
        materials: (&wgpu::Buffer, u64),
        (joints, morphs): (&JointTable, &MorphTable),
        meshes: &MeshCache,
        camera: &CameraView,
        scene: &RenderScene,
        lights: &FrameLights,
    ) {
        let (Some(settings), Some(layout)) = (lights.shadow_settings, lights.shadow_layout) else {
            return;
        };
        let directional = lights.sun;
        let points = &lights.point_casters;
        let direction = directional.map_or(DVec3::NEG_Y, |(i, _)| {
            scene.directional_lights[i].direction.as_dvec3()
        });
        let forward = cascades::light_basis(direction).2;
        self.candidates.clear();
        self.objects.clear();
        self.batches.clear();
        let mut toward_light: Option<f64> = None;
        for group in list.groups {
            let first = self.candidates.len();
            let mesh_bounds = meshes.bounds(group.mesh);
            // A mask cuts the shadow where its base map (first UV set) is read; without one
            // the opacity is uniform, so a caster casts fully or not at all.
            let masked = group.shading.opacity == Opacity::Mask;
            let mask = (masked && group.maps.base_color.is_some() && !group.shading.extra_stream)
                .then_some(group.maps);
            for i in group.first_object..group.first_object + group.count {
                let draw = list.draw(i as usize);
                if !draw.casts_shadows {
                    continue;
                }
                let m = &draw.material;
                if masked && mask.is_none() && m.opacity() < m.alpha_mode.cutoff() {
                    continue;
                }
                let model = relative_to(&draw.model, camera.position).as_mat4();
                let bounds = list.bounds(i as usize, mesh_bounds);
                // How far toward the light the caster reaches (its bounding sphere), in f64
                // world space; a caster of unknown or infinite bounds does not move the range.
                if let Some(b) = bounds {
                    let centre = draw.model.transform_point3(b.center.as_dvec3());
                    let scale = [draw.model.x_axis, draw.model.y_axis, draw.model.z_axis]
                        .map(|a| a.truncate().length())
                        .into_iter()
                        .fold(0.0, f64::max);
                    let reach = centre.dot(forward) - f64::from(b.radius) * scale;
                    if reach.is_finite() {
                        toward_light = Some(toward_light.map_or(reach, |t| t.min(reach)));
                    }
                }
                self.candidates.push(Caster {
                    batch: self.batches.len(),
                    sphere: bounds.map(|b| world_sphere(&model, b)),
                });
                self.objects.push(
                    GpuObject::new(
                        &model,
                        &model,
                        group.mirrored,
                        list.material_indices[i as usize],
                    )
                    .with_joints(list.skins.offsets[i as usize])
                    .with_morph(list.morphs.rows[i as usize]),
                );
            }
            if self.candidates.len() > first {
                self.batches.push(CasterBatch {
                    mesh: group.mesh,
                    mask,
                    skinned: group.shading.skinned,
                });
            }
        }
        self.cascades = match directional {
            Some((_, d)) => fit(
                camera,
                direction,
                &ShadowSettings {
                    resolution: layout.resolution,
                    ..d
                },
                toward_light,
            ),
            None => Vec::new(),
        };
        // Every square of the map: its first texel, its side and its view-projection.
        let mut block = GpuShadows::zeroed();
        self.squares.clear();
        for (i, c) in self.cascades.iter().enumerate() {
            let origin = glam::UVec2::new(i as u32 * layout.resolution, 0);
            self.squares.push((origin, layout.resolution, c.view_proj));
            block.cascades[i] = GpuCascade {
                view_proj: c.view_proj,
                params: Vec4::new(c.far, c.texel, 0.0, 0.0),
            };
        }
        for (k, &light) in points.iter().enumerate() {
            let item = &scene.point_lights[light];
            let (near, far) = point_depth_range(item.light.range);
            let position = item.position - camera.position;
            let row = layout.point_row(k as u32);
            let side = layout.point_resolution;
            for face in 0..6 {
                let view_proj = cube_face_view_proj(position, face, near, far);
                let origin = glam::UVec2::new(face as u32 * side, row);
                self.squares.push((origin, side, view_proj));
            }
            block.points[k] = Vec4::new(near as f32, far as f32, row as f32, side as f32);
        }
        for (k, &light) in lights.spot_casters.iter().enumerate() {
            let item = &scene.spot_lights[light];
            let (near, far) = point_depth_range(item.light.range);
            let position = item.position - camera.position;
            let (view_proj, tan) =
                spot_view_proj(position, item.direction, item.light.outer_angle, near, far);
            let side = layout.spot_resolution;
            let origin = glam::UVec2::new(k as u32 * side, layout.spot_row());
            self.squares.push((origin, side, view_proj));
            block.spot_view_proj[k] = view_proj;
            block.spots[k] = Vec4::new(origin.x as f32, origin.y as f32, side as f32, tan as f32);
        }
        self.cull_per_square();
        let (device, queue) = (&ctx.device, &ctx.queue);
        while self.views.len() < self.squares.len() {
            self.views
                .push(device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("glint shadow view"),
                    size: 64,
                    usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                }));
        }
        let grew = if self.order.is_empty() {
            false
        } else {
            let objects_grew = self.casters.write(device, queue, &self.objects);
            self.caster_order.write(device, queue, &self.order) | objects_grew
        };
        let joints_changed = self.joint_generation != (joints.generation, morphs.generation);
        self.joint_generation = (joints.generation, morphs.generation);
        let joint_matrices = joints.buffers().0;
        let (morph_deltas, morph_words) = morphs.buffers();
        // The masked groups are dropped whenever a buffer they bind changes, masked casters this
        // frame or not, and made again when a frame has masked casters.
        if grew || joints_changed || self.material_generation != materials.1 {
            self.masked_groups.clear();
        }
        self.material_generation = materials.1;
        let any_masked = self.batches.iter().any(|b| b.mask.is_some());
        if any_masked && self.masked_groups.len() != self.views.len() {
            self.masked_groups = self
                .views
                .iter()
                .map(|view| {
                    device.create_bind_group(&wgpu::BindGroupDescriptor {
                        label: Some("glint shadow view, masked"),
                        layout: &pass.masked_layout,
                        entries: &buffer_entries(&[
                            Some(view),
                            Some(self.casters.buffer()),
                            Some(materials.0),
                            Some(joint_matrices),
                            Some(morph_deltas),
                            Some(morph_words),
                            Some(self.caster_order.buffer()),
                        ]),
                    })
                })
                .collect();
        }
        if grew || joints_changed || self.groups.len() != self.views.len() {
            self.groups = self
                .views
                .iter()
                .map(|view| {
                    device.create_bind_group(&wgpu::BindGroupDescriptor {
                        label: Some("glint shadow view"),
                        layout: &pass.layout,
                        // Unmasked casters read no materials (binding 2).
                        entries: &buffer_entries(&[
                            Some(view),
                            Some(self.casters.buffer()),
                            None,
                            Some(joint_matrices),
                            Some(morph_deltas),
                            Some(morph_words),
                            Some(self.caster_order.buffer()),
                        ]),
                    })
                })
                .collect();
        }
        for ((_, _, view_proj), buffer) in self.squares.iter().zip(&self.views) {
            queue.write_buffer(buffer, 0, bytemuck::bytes_of(view_proj));
        }
        block.bias = Vec4::new(
            settings.depth_bias,
            settings.normal_offset,
            layout.resolution as f32,
            0.0,
        );
        queue.write_buffer(&self.lit_block, 0, bytemuck::bytes_of(&block));
    }

    /// Each square's casters: those whose bounding sphere reaches its frustum (no clamping of
    /// depth: what lies outside any of the six planes is clipped away and draws nothing there). A
    /// point light's six faces then each draw about a sixth of what is around it, and a
    /// cascade only what its slice of the view can shadow.
    fn cull_per_square(&mut self) {
        self.order.clear();
        self.draws.clear();
        self.square_draws.clear();
        for (_, _, view_proj) in &self.squares {
            let planes = frustum_planes(&view_proj.as_dmat4()).map(|p| p.as_vec4());
            let start = self.draws.len();
            for (index, caster) in self.candidates.iter().enumerate() {
                if caster
                    .sphere
                    .is_some_and(|(centre, radius)| surely_outside(&planes, centre, radius))
                {
                    continue;
                }
                match self.draws[start..].last_mut() {
                    Some(d) if d.batch == caster.batch => d.count += 1,
                    _ => self.draws.push(CasterDraw {
                        batch: caster.batch,
                        first: self.order.len() as u32,
                        count: 1,
                    }),
                }
                self.order.push(index as u32);
            }
            self.square_draws.push(start..self.draws.len());
        }
    }

    /// Caster instances this frame's shadow pass draws, summed over the map's squares, and the
    /// count the squares would draw without culling (every caster into every square).
    pub fn casters_drawn(&self) -> (u32, u32) {
        (
            self.order.len() as u32,
            (self.candidates.len() * self.squares.len()) as u32,
        )
    }

    /// Records the shadow pass: the casters into each square of the map (cascades, then cube
    /// faces, `resolution` texels each).
    pub fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        pass: &ShadowPass,
        meshes: &std::collections::HashMap<u64, GpuMesh>,
        maps: &TextureCache,
        map: &wgpu::TextureView,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let mut rp = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("glint shadow"),
            color_attachments: &[],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: map,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        let squares = self
            .squares
            .iter()
            .zip(&self.groups)
            .zip(&self.square_draws);
        for (i, (((origin, side, _), group), draws)) in squares.enumerate() {
            let (origin, size) = (origin.as_vec2(), *side as f32);
            rp.set_viewport(origin.x, origin.y, size, size, 0.0, 1.0);
            let mut bound: Option<(bool, bool)> = None;
            // Opaque casters first, then the masked ones with their maps; each unskinned, then
            // skinned.
            for kind in [(false, false), (false, true), (true, false), (true, true)] {
                let (masked, skinned) = kind;
                for draw in &self.draws[draws.clone()] {
                    let batch = &self.batches[draw.batch];
                    if (batch.mask.is_some(), batch.skinned) != kind {
                        continue;
                    }
                    let Some(mesh) = meshes.get(&batch.mesh) else {
                        continue;
                    };
                    let view_group = if masked {
                        self.masked_groups.get(i)
                    } else {
                        Some(group)
                    };
                    let Some(view_group) = view_group else {
                        continue;
                    };
                    let maps_group = match &batch.mask {
                        Some(mask) => match maps.get(mask) {
                            Some(g) => Some(g),
                            None => continue,
                        },
                        None => None,
                    };
                    if bound != Some(kind) {
                        rp.set_pipeline(&pass.pipelines[usize::from(masked)][usize::from(skinned)]);
                        rp.set_bind_group(0, view_group, &[]);
                        bound = Some(kind);
                    }
                    if let Some(g) = maps_group {
                        rp.set_bind_group(1, g, &[]);
                    }
                    rp.set_vertex_buffer(0, mesh.vertices.slice(..));
                    if skinned {
                        let Some(skin) = &mesh.skin else {
                            continue;
                        };
                        rp.set_vertex_buffer(1, skin.slice(..));
                    }
                    rp.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                    rp.draw_indexed(0..mesh.index_count, 0, draw.first..draw.first + draw.count);
                }
            }
        }
    }
}

/// A bind group's entries: `buffers[k]`, whole, at binding k, where there is one.
fn buffer_entries<'a>(buffers: &[Option<&'a wgpu::Buffer>]) -> Vec<wgpu::BindGroupEntry<'a>> {
    buffers
        .iter()
        .enumerate()
        .filter_map(|(binding, buffer)| {
            buffer.map(|b| wgpu::BindGroupEntry {
                binding: binding as u32,
                resource: b.as_entire_binding(),
            })
        })
        .collect()
}
