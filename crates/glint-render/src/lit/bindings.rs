//! One camera's lit-pass buffers and bind groups, and the frame's drawing.

use std::collections::HashMap;

use bytemuck::Zeroable;
use glam::DVec3;
use glint_scene::{CameraView, RenderScene};

use super::clusters::{ClusterBuilder, ClusterLights, ClusterStats, point_bound, spot_bound};
use super::gpu_types::{FrameUniforms, GpuDirectionalLight, GpuPointLight, GpuSpotLight};
use super::pipelines::Closing;
use super::{CameraDraws, JointTable, LightSlots, LitPass, LitVariant, MaterialTable, MorphTable};
use crate::context::GpuContext;
use crate::gpu_buffer::GrowableBuffer;
use crate::mesh_cache::GpuMesh;
use crate::texture_cache::TextureCache;

/// What is resident on the GPU for drawing: meshes by id and material map bind groups.
#[derive(Clone, Copy)]
pub struct Resident<'a> {
    /// The meshes on the GPU, by mesh id.
    pub meshes: &'a HashMap<u64, GpuMesh>,
    /// The material maps' textures, samplers and bind groups.
    pub maps: &'a TextureCache,
}

/// The targets the lit pass writes.
#[derive(Clone, Copy)]
pub struct LitTargets<'a> {
    /// The HDR scene colour, or the output where the pass closes the frame; with MSAA the
    /// multisampled colour (the resolve pass reads it).
    pub color: &'a wgpu::TextureView,
    /// Samples per pixel of every attachment.
    pub samples: u32,
    /// The reverse-Z depth target (`Depth32Float`); with MSAA the multisampled depth.
    pub depth: &'a wgpu::TextureView,
    /// The velocity target, where the stack reads velocity; with MSAA the multisampled one.
    pub velocity: Option<&'a wgpu::TextureView>,
    /// Linear colour the HDR target is cleared to.
    pub clear: DVec3,
    /// The program the pass closes the frame with (its uniforms written by
    /// [`LitBindings::write_closing`]).
    pub closing: Option<&'a Closing>,
}

/// `x` rounded toward zero to a value f16 holds: what the HDR target stores when cleared to `x`
/// on lavapipe (measured; a driver that rounds to nearest differs by one f16 step), so that a
/// lit pass closing the frame shades the background from the value the fused pass would read.
fn f16_toward_zero(x: f32) -> f32 {
    let nearest = half::f16::from_f32(x);
    if nearest.to_f32().abs() > x.abs() {
        half::f16::from_bits(nearest.to_bits() - 1).to_f32()
    } else {
        nearest.to_f32()
    }
}

/// What the lit pass reads of the shadows: the shadow block, the map, and a number that changes
/// whenever the map was made anew (the bind group is rebuilt then). Which lights cast is the
/// frame's light table's ([`crate::FrameLights`]).
pub struct ShadowInputs<'a> {
    /// The lit shader's shadow block (`Shadows` in `lit.wgsl`: cascades, biases, point lights).
    pub block: &'a wgpu::Buffer,
    /// The shadow map (standard depth, `Depth32Float`).
    pub map: &'a wgpu::TextureView,
    /// Changes whenever the shadow map is made anew (the shadows' bind group is rebuilt then).
    pub generation: u64,
}

/// What the lit pass reads of the scene's environment: the component (intensity, rotation) and
/// its prefiltered copy on the GPU with the shared samplers and table.
#[derive(Clone, Copy)]
pub struct EnvironmentInputs<'a> {
    /// The scene's environment.
    pub environment: &'a glint_scene::Environment,
    /// Its GPU copy.
    pub gpu: &'a crate::environment::EnvironmentGpu,
    /// The samplers.
    pub cache: &'a crate::environment::EnvironmentCache,
}

/// One camera's lit-pass buffers and bind group.
pub struct LitBindings {
    frame: wgpu::Buffer,
    directional: GrowableBuffer,
    points: GrowableBuffer,
    spots: GrowableBuffer,
    objects: GrowableBuffer,
    /// The cluster lists (with clusters) and what builds them.
    clusters: GrowableBuffer,
    cluster_builder: ClusterBuilder,
    bind_group: Option<wgpu::BindGroup>,
    material_generation: u64,
    joint_generation: u64,
    morph_generation: u64,
    /// The light slots the bind group and the pipelines are for, and the point and spot lights
    /// it binds (with clusters the slots say only whether there are any).
    lights: LightSlots,
    bound_lights: (u32, u32),
    /// The closing program's uniform block and its bind group (made on first use).
    closing: Option<(wgpu::Buffer, wgpu::BindGroup)>,
    /// The shadow map generation the bind groups hold, and the shadows' bind group.
    shadow_generation: Option<u64>,
    /// The environment generation group 3 holds, and the environment block (made on first use).
    environment_generation: Option<u64>,
    environment_block: Option<wgpu::Buffer>,
    /// Group 3: the shadows, the environment and the ambient occlusion, where there are any.
    lighting_group: Option<wgpu::BindGroup>,
    /// The plan build whose ambient occlusion target group 3 holds.
    occlusion_generation: Option<u64>,
    /// This frame's light arrays and cull bounds, kept to reuse their memory.
    scratch: LightScratch,
}

/// The lights of a frame as the lit pass uploads them, in slot order, and their cull bounds:
/// refilled each frame (65,536 lamps are about 5 MB of them).
#[derive(Default)]
struct LightScratch {
    directional: Vec<GpuDirectionalLight>,
    point_order: Vec<usize>,
    points: Vec<GpuPointLight>,
    point_bounds: Vec<Option<super::clusters::LightBound>>,
    spot_order: Vec<usize>,
    spots: Vec<GpuSpotLight>,
    spot_bounds: Vec<Option<super::clusters::LightBound>>,
}

/// What the lit pass reads of the camera's ambient occlusion: its target, and a number that
/// changes whenever the target was made anew.
pub struct OcclusionInputs<'a> {
    /// The occlusion target ([`crate::ambient_occlusion::OCCLUSION_FORMAT`]).
    pub target: &'a wgpu::TextureView,
    /// Changes whenever the target is made anew.
    pub generation: u64,
}

impl LitBindings {
    /// A camera's buffers at their initial sizes, without bind groups (the first `write` makes
    /// them).
    pub fn new(device: &wgpu::Device) -> Self {
        let storage =
            |label, size| GrowableBuffer::new(device, label, wgpu::BufferUsages::STORAGE, size);
        // Light arrays are uniform blocks for most scenes and storage for very many lights.
        let lights = |label, size| {
            let usage = wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::STORAGE;
            GrowableBuffer::new(device, label, usage, size)
        };
        Self {
            frame: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("glint lit frame"),
                size: std::mem::size_of::<FrameUniforms>() as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
            directional: lights("glint directional lights", 32),
            points: lights("glint point lights", 32 * 64),
            spots: lights("glint spot lights", 48),
            objects: storage("glint objects", 128 * 64),
            clusters: storage("glint light clusters", 16),
            cluster_builder: ClusterBuilder::default(),
            bind_group: None,
            material_generation: u64::MAX,
            joint_generation: u64::MAX,
            morph_generation: u64::MAX,
            lights: LightSlots::default(),
            bound_lights: (0, 0),
            closing: None,
            shadow_generation: None,
            environment_generation: None,
            environment_block: None,
            lighting_group: None,
            occlusion_generation: None,
            scratch: LightScratch::default(),
        }
    }

    /// Writes this frame's uniform block of the program the pass closes the frame with.
    pub fn write_closing(&mut self, ctx: &GpuContext, lit: &LitPass, uniforms: &[glam::Vec4]) {
        let (buffer, _) = self.closing.get_or_insert_with(|| {
            let buffer = ctx.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("glint lit closing"),
                // The whole `PostUniforms` block, whatever the program uses of it.
                size: ((crate::post::HEADER_VEC4S + crate::post::PARAM_VEC4S) * 16) as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            let group = ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("glint lit closing"),
                layout: &lit.closing_group,
                entries: &[wgpu::BindGroupEntry {
                    binding: 0,
                    resource: buffer.as_entire_binding(),
                }],
            });
            (buffer, group)
        });
        ctx.queue
            .write_buffer(buffer, 0, bytemuck::cast_slice(uniforms));
    }

    /// Writes this frame's uniforms for `camera`, its lights padded to `lights` (or, with
    /// clusters, its cluster lists): per-frame work writes buffers and nothing else (the bind
    /// group is rebuilt only when a buffer had to grow or the light slots changed). Returns how
    /// the clusters came out, where there are clusters.
    #[allow(clippy::too_many_arguments)]
    pub fn write(
        &mut self,
        ctx: &GpuContext,
        lit: &LitPass,
        materials: &MaterialTable,
        (joints, morphs): (&JointTable, &MorphTable),
        scene: &RenderScene,
        camera: &CameraView,
        visible: &CameraDraws,
        (lights, table): (LightSlots, &crate::FrameLights),
        (shadow, occlusion): (Option<&ShadowInputs<'_>>, Option<&OcclusionInputs<'_>>),
        environment: Option<EnvironmentInputs<'_>>,
    ) -> Option<ClusterStats> {
        let (device, queue) = (&ctx.device, &ctx.queue);
        if let Some(env) = environment {
            let block =
                crate::environment::EnvironmentUniforms::new(env.environment, env.gpu, camera);
            let buffer = self.environment_block.get_or_insert_with(|| {
                device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("glint lit environment"),
                    size: std::mem::size_of::<crate::environment::EnvironmentUniforms>() as u64,
                    usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                })
            });
            queue.write_buffer(buffer, 0, bytemuck::bytes_of(&block));
        }
        let environment_generation = environment.map(|e| e.gpu.generation);
        let origin = camera.position;
        let mut uniforms = FrameUniforms {
            view_proj: camera.relative_view_projection().as_mat4(),
            prev_view_proj: camera.prev_relative_view_projection().as_mat4(),
            viewport: camera.camera.size.as_vec2().extend(0.0).extend(0.0),
            ambient: scene.ambient.extend(camera.camera.exposure_scale() as f32),
            clear: (camera.camera.clear_color.as_dvec3() * camera.camera.exposure_scale())
                .as_vec3()
                .map(f16_toward_zero)
                .extend(1.0),
            cluster_view: glam::Vec4::ZERO,
            cluster_grid: glam::Vec4::ZERO,
            cluster_tile: glam::Vec4::ZERO,
        };

        // Each kind in slot order, its shadow-casting lights first, where the shader looks
        // their shadows up (the light table's order).
        let LightScratch {
            directional,
            point_order,
            points,
            point_bounds,
            spot_order,
            spots,
            spot_bounds,
        } = &mut self.scratch;
        directional.clear();
        directional.extend(
            table
                .directional_slots(scene.directional_lights.len())
                .map(|i| &scene.directional_lights[i])
                .map(|l| GpuDirectionalLight {
                    to_light: (-l.direction.normalize()).extend(0.0),
                    radiance: (l.color * l.intensity).extend(0.0),
                }),
        );
        point_order.clear();
        point_order.extend(table.point_slots(scene.point_lights.len()));
        let point_items = || point_order.iter().map(|&i| &scene.point_lights[i]);
        points.clear();
        points.extend(point_items().map(|p| {
            let range = p.light.range;
            // A light of no range (or NaN) reaches nothing: it gets no radiance and a
            // 1/range² that puts every surface out of its reach. An infinite range is 0.
            let reaches = range > 0.0;
            let inv_range2 = if reaches {
                1.0 / (range * range)
            } else {
                f32::MAX
            };
            let radiance = p.light.color * p.light.intensity;
            GpuPointLight {
                position_inv_range2: (p.position - origin).as_vec3().extend(inv_range2),
                radiance: if reaches { radiance } else { glam::Vec3::ZERO }.extend(0.0),
            }
        }));
        // Padding slots are dark (and, for point lights, of range 0: out of reach of every
        // surface); an empty kind keeps one unread slot, as bindings may not be empty.
        directional.resize(
            lights.directional.max(1) as usize,
            GpuDirectionalLight::zeroed(),
        );
        // With clusters the arrays are as long as the scene's lights (at least one slot).
        let slots = |kind: u32, count: usize| {
            if lights.clusters.is_some() {
                count.max(1)
            } else {
                kind.max(1) as usize
            }
        };
        points.resize(slots(lights.point, points.len()), GpuPointLight::zeroed());
        spot_order.clear();
        spot_order.extend(table.spot_slots(scene.spot_lights.len()));
        let spot_items = || spot_order.iter().map(|&i| &scene.spot_lights[i]);
        spots.clear();
        spots.extend(spot_items().map(|s| {
            let range = s.light.range;
            let reaches = range > 0.0;
            let (cos_outer, scale) = s.light.cone_terms();
            let radiance = if reaches {
                s.light.color * s.light.intensity
            } else {
                glam::Vec3::ZERO
            };
            GpuSpotLight {
                position_inv_range2: (s.position - origin).as_vec3().extend(if reaches {
                    1.0 / (range * range)
                } else {
                    f32::MAX
                }),
                radiance_cone: radiance.extend(scale),
                direction_cos_outer: s.direction.as_vec3().extend(cos_outer),
            }
        }));
        // Padding slots: dark, out of reach, and outside their (zero) cone.
        spots.resize(
            slots(lights.spot, spots.len()),
            GpuSpotLight {
                position_inv_range2: glam::Vec4::new(0.0, 0.0, 0.0, f32::MAX),
                radiance_cone: glam::Vec4::ZERO,
                direction_cos_outer: glam::Vec4::new(0.0, 0.0, -1.0, 1.0),
            },
        );
        let (point_slots, spot_slots) = (points.len() as u32, spots.len() as u32);
        let mut cluster_stats = None;
        let mut clusters_grew = false;
        if let Some(grid) = lights.clusters {
            let start = std::time::Instant::now();
            point_bounds.clear();
            point_bounds.extend(point_items().map(|p| point_bound(p, origin)));
            spot_bounds.clear();
            spot_bounds.extend(spot_items().map(|s| spot_bound(s, origin)));
            let input = ClusterLights {
                points: point_bounds,
                point_casters: table.point_casters.len(),
                spots: spot_bounds,
                spot_casters: table.spot_casters.len(),
            };
            let (words, placement, mut stats) =
                self.cluster_builder
                    .build(grid, camera, camera.camera.size, &input);
            clusters_grew = self.clusters.write(device, queue, words);
            uniforms.cluster_view = placement.view;
            uniforms.cluster_grid = placement.grid;
            uniforms.cluster_tile = placement.tile;
            stats.build_ms = start.elapsed().as_secs_f64() * 1e3;
            cluster_stats = Some(stats);
        }
        queue.write_buffer(&self.frame, 0, bytemuck::bytes_of(&uniforms));
        let shadow_generation = shadow.map(|s| s.generation);
        let mut rebind = clusters_grew
            || self.bind_group.is_none()
            || self.material_generation != materials.generation
            || self.joint_generation != joints.generation
            || self.morph_generation != morphs.generation
            || self.lights != lights
            || self.bound_lights != (point_slots, spot_slots)
            || self.shadow_generation != shadow_generation
            || self.environment_generation != environment_generation
            || self.occlusion_generation != occlusion.map(|o| o.generation);
        self.occlusion_generation = occlusion.map(|o| o.generation);
        self.shadow_generation = shadow_generation;
        self.environment_generation = environment_generation;
        self.lights = lights;
        self.bound_lights = (point_slots, spot_slots);
        rebind |= self.directional.write(device, queue, directional);
        rebind |= self.points.write(device, queue, points);
        rebind |= self.spots.write(device, queue, spots);
        if !visible.instances.is_empty() {
            rebind |= self.objects.write(device, queue, &visible.instances);
        }
        if rebind {
            self.material_generation = materials.generation;
            self.joint_generation = joints.generation;
            self.morph_generation = morphs.generation;
            let (current_joints, previous_joints) = joints.buffers();
            let (morph_deltas, morph_words) = morphs.buffers();
            // Exact sizes: a uniform block binds no more than the shader's array.
            fn lights_binding(
                buffer: &GrowableBuffer,
                slots: u32,
                stride: u64,
            ) -> wgpu::BindingResource<'_> {
                wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: buffer.buffer(),
                    offset: 0,
                    size: std::num::NonZeroU64::new(u64::from(slots.max(1)) * stride),
                })
            }
            let entries = [
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: self.frame.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: lights_binding(&self.directional, lights.directional, 32),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: lights_binding(&self.points, point_slots, 32),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: self.objects.buffer().as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 4,
                    resource: materials.buffer.buffer().as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 5,
                    resource: current_joints.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 6,
                    resource: previous_joints.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 7,
                    resource: lights_binding(&self.spots, spot_slots, 48),
                },
                wgpu::BindGroupEntry {
                    binding: 8,
                    resource: morph_deltas.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 9,
                    resource: morph_words.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 10,
                    resource: self.clusters.buffer().as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 11,
                    resource: self.clusters.buffer().as_entire_binding(),
                },
            ];
            let entries = &entries[..entries.len() - 2 * usize::from(lights.clusters.is_none())];
            let mut lighting = Vec::new();
            if let Some(s) = shadow {
                lighting.extend([
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: s.block.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::TextureView(s.map),
                    },
                    wgpu::BindGroupEntry {
                        binding: 2,
                        resource: wgpu::BindingResource::Sampler(&lit.shadow_sampler),
                    },
                ]);
            }
            if let (Some(env), Some(block)) = (environment, &self.environment_block) {
                lighting.extend([
                    wgpu::BindGroupEntry {
                        binding: 3,
                        resource: block.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 4,
                        resource: wgpu::BindingResource::TextureView(&env.gpu.cube),
                    },
                    wgpu::BindGroupEntry {
                        binding: 5,
                        resource: wgpu::BindingResource::Sampler(&env.cache.sampler),
                    },
                    wgpu::BindGroupEntry {
                        binding: 7,
                        resource: wgpu::BindingResource::TextureView(&env.gpu.source),
                    },
                    wgpu::BindGroupEntry {
                        binding: 8,
                        resource: wgpu::BindingResource::Sampler(&env.cache.equirect_sampler),
                    },
                ]);
            }
            if let Some(o) = occlusion {
                lighting.extend([
                    wgpu::BindGroupEntry {
                        binding: 9,
                        resource: wgpu::BindingResource::TextureView(o.target),
                    },
                    wgpu::BindGroupEntry {
                        binding: 10,
                        resource: wgpu::BindingResource::Sampler(&lit.occlusion_sampler),
                    },
                ]);
            }
            self.lighting_group = lit.lighting_group(lights).map(|layout| {
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("glint lit lighting"),
                    layout,
                    entries: &lighting,
                })
            });
            self.bind_group = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("glint lit"),
                layout: &lit.layouts(lights).group,
                entries,
            }));
        }
        cluster_stats
    }

    /// Records the lit pass.
    #[allow(clippy::too_many_arguments)]
    pub fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        lit: &LitPass,
        resident: Resident<'_>,
        visible: &CameraDraws,
        targets: LitTargets<'_>,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
        statistics: Option<(&wgpu::QuerySet, u32)>,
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
        if let Some((set, index)) = statistics {
            pass.begin_pipeline_statistics_query(set, index);
        }
        if let Some(bind_group) = &self.bind_group {
            let closing = targets.closing.zip(self.closing.as_ref());
            if let Some((_, (_, group))) = closing {
                pass.set_bind_group(2, group, &[]);
            }
            if let Some(group) = &self.lighting_group {
                pass.set_bind_group(3, group, &[]);
            }
            // After the opaque geometry, so that the depth test leaves the background only the
            // pixels nothing covers, and before the blended, which are seen over it.
            let background = match closing {
                Some((c, _)) => lit.backgrounds.get(&(self.lights, c.clone())),
                None => lit
                    .skies
                    .get(&(self.lights, targets.samples, targets.velocity.is_some())),
            };
            self.draw(
                &mut pass, lit, resident, visible, targets, bind_group, background,
            );
        }
        if statistics.is_some() {
            pass.end_pipeline_statistics_query();
        }
    }

    /// Records the depth prepass into `depth`: the visible opaque and masked batches with
    /// their depth-only pipelines ([`LitPass::prepare_prepass`]).
    pub fn encode_prepass(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        lit: &LitPass,
        resident: Resident<'_>,
        visible: &CameraDraws,
        depth: &wgpu::TextureView,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("glint depth prepass"),
            color_attachments: &[],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: depth,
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
        for batch in &visible.batches {
            // The velocity flag changes no vertex position: the prepass takes the variant
            // without it, shared by every camera.
            let variant = LitVariant::of_batch(batch, false);
            if variant.blends() {
                continue;
            }
            let Some(mesh) = resident.meshes.get(&batch.mesh) else {
                continue;
            };
            if current != Some(variant) {
                let Some(pipeline) = lit.prepass.get(&(variant, self.lights)) else {
                    continue;
                };
                pass.set_pipeline(pipeline);
                current = Some(variant);
            }
            let Some(group) = resident.maps.get(&batch.maps) else {
                continue;
            };
            pass.set_bind_group(1, group, &[]);
            if !bind_vertex_streams(&mut pass, mesh, variant) {
                continue;
            }
            pass.draw_indexed(
                0..mesh.index_count,
                0,
                batch.first_object..batch.first_object + batch.count,
            );
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn draw(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        lit: &LitPass,
        resident: Resident<'_>,
        visible: &CameraDraws,
        targets: LitTargets<'_>,
        bind_group: &wgpu::BindGroup,
        background: Option<&wgpu::RenderPipeline>,
    ) {
        pass.set_bind_group(0, bind_group, &[]);
        if let Some(empty) = resident.maps.get(&Default::default()) {
            // For the background draw of a closing frame, should no batch bind one.
            pass.set_bind_group(1, empty, &[]);
        }
        let mut current: Option<LitVariant> = None;
        let mut background = background;
        let mut draw_background = |pass: &mut wgpu::RenderPass<'_>| {
            if let Some(pipeline) = background.take() {
                pass.set_pipeline(pipeline);
                pass.draw(0..3, 0..1);
            }
        };
        for batch in &visible.batches {
            let Some(mesh) = resident.meshes.get(&batch.mesh) else {
                continue; // Rejected at upload (logged there).
            };
            let variant = LitVariant::of_batch(batch, targets.velocity.is_some());
            if variant.blends() && current.is_none_or(|c| !c.blends()) {
                draw_background(pass);
                current = None;
            }
            if current != Some(variant) {
                let key = (
                    variant,
                    self.lights,
                    targets.closing.cloned(),
                    targets.samples,
                );
                let Some(pipeline) = lit.pipelines.get(&key) else {
                    continue;
                };
                pass.set_pipeline(pipeline);
                current = Some(variant);
            }
            // Every pipeline has the maps group; plain draws bind the empty one.
            let Some(group) = resident.maps.get(&batch.maps) else {
                continue;
            };
            pass.set_bind_group(1, group, &[]);
            if !bind_vertex_streams(pass, mesh, variant) {
                continue;
            }
            pass.draw_indexed(
                0..mesh.index_count,
                0,
                batch.first_object..batch.first_object + batch.count,
            );
        }
        draw_background(pass);
    }
}

/// Binds `mesh`'s vertex streams that `variant` reads and its indices; false where the mesh
/// lacks a stream the variant needs (the batch is skipped).
fn bind_vertex_streams(
    pass: &mut wgpu::RenderPass<'_>,
    mesh: &crate::mesh_cache::GpuMesh,
    variant: LitVariant,
) -> bool {
    pass.set_vertex_buffer(0, mesh.vertices.slice(..));
    let mut slot = 1;
    if variant.extra_stream {
        let Some(extra) = &mesh.extra else {
            return false;
        };
        pass.set_vertex_buffer(slot, extra.slice(..));
        slot += 1;
    }
    if variant.skinned {
        let Some(skin) = &mesh.skin else {
            return false;
        };
        pass.set_vertex_buffer(slot, skin.slice(..));
    }
    pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
    true
}
