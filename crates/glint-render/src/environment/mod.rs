//! The environment on the GPU: the source map with its mips (the skybox and the prefilter read
//! it), the cube map prefiltered once per Blinn-Phong lobe width, and the irradiance's
//! spherical harmonics. Made when the scene's environment map or quality
//! changes, never per frame; a scene without an environment makes none of it.

use glam::{Mat4, Vec3, Vec4};
use glint_scene::environment::{prefilter_exponent, prefilter_levels};
use glint_scene::{CameraView, Environment, EnvironmentMap, EnvironmentQuality};

use crate::context::GpuContext;

/// The format of the source map and the prefiltered cube: f16 colour, filterable everywhere.
/// Texels are stored divided by a power of two (`EnvironmentGpu::scale`) that keeps the
/// brightest under f16's largest value, so a sun of 10⁵ survives.
const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// The lit shader's environment block (`Environment` in `lit.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct EnvironmentUniforms {
    /// rgb: the irradiance's coefficients × intensity (see `sh_basis`).
    sh: [Vec4; 9],
    /// World → the map's frame, as rows.
    to_map: [Vec4; 3],
    /// Camera-relative clip position → a point along the pixel's ray in the map's frame.
    clip_to_map: Mat4,
    /// x: intensity × the texel scale, y: the cube's last level, z: its level-0 face size.
    params: Vec4,
}

impl EnvironmentUniforms {
    /// The block for `camera` under `environment`, whose GPU copy is `gpu`.
    pub(crate) fn new(
        environment: &Environment,
        gpu: &EnvironmentGpu,
        camera: &CameraView,
    ) -> Self {
        let rotation = glam::Mat3::from_rotation_y(-environment.rotation);
        let rows = |m: &glam::Mat3| {
            [
                m.row(0).extend(0.0),
                m.row(1).extend(0.0),
                m.row(2).extend(0.0),
            ]
        };
        let intensity = environment.intensity.max(0.0);
        let clip_to_world = camera.relative_view_projection().inverse().as_mat4();
        let clip_to_map = Mat4::from_mat3(rotation) * clip_to_world;
        Self {
            sh: gpu.sh.map(|c| (c * intensity).extend(0.0)),
            to_map: rows(&rotation),
            clip_to_map: if clip_to_map.is_finite() {
                clip_to_map
            } else {
                Mat4::IDENTITY
            },
            params: Vec4::new(
                intensity * gpu.scale,
                (gpu.levels - 1) as f32,
                gpu.face_size as f32,
                0.0,
            ),
        }
    }
}

/// An environment map on the GPU, prefiltered for one quality.
pub struct EnvironmentGpu {
    /// The map's id and the quality it was made for.
    key: (u64, EnvironmentQuality),
    /// The equirectangular map with its mips (f16, divided by `scale`).
    pub(crate) source: wgpu::TextureView,
    /// The prefiltered cube: level k filtered with the Phong exponent of its face size.
    pub(crate) cube: wgpu::TextureView,
    /// The irradiance's nine coefficients (intensity 1).
    pub(crate) sh: [Vec3; 9],
    /// What stored texels are multiplied by.
    pub(crate) scale: f32,
    /// The cube's level count and level-0 face size.
    pub(crate) levels: u32,
    pub(crate) face_size: u32,
    /// Changes whenever this is made anew (bind groups holding it are rebuilt then).
    pub generation: u64,
}

/// The prefilter pipeline and the samplers every environment shares, and the
/// scene's current environment on the GPU.
pub struct EnvironmentCache {
    pipeline: Option<(wgpu::BindGroupLayout, wgpu::RenderPipeline)>,
    /// Trilinear, clamped: the cube.
    pub(crate) sampler: wgpu::Sampler,
    /// Bilinear, wrapping in azimuth and clamped at the poles: the equirectangular map.
    pub(crate) equirect_sampler: wgpu::Sampler,
    current: Option<EnvironmentGpu>,
    made: u64,
}

fn f16_texels(texels: &[Vec3], scale: f32) -> Vec<half::f16> {
    texels
        .iter()
        .flat_map(|t| {
            let c = *t / scale;
            [c.x, c.y, c.z, 1.0].map(half::f16::from_f32)
        })
        .collect()
}

impl EnvironmentCache {
    /// The samplers; the pipeline is made with the first environment.
    pub fn new(device: &wgpu::Device) -> Self {
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("glint environment"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            mipmap_filter: wgpu::MipmapFilterMode::Linear,
            ..Default::default()
        });
        let equirect_sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("glint environment equirect"),
            address_mode_u: wgpu::AddressMode::Repeat,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            mipmap_filter: wgpu::MipmapFilterMode::Linear,
            ..Default::default()
        });
        Self {
            pipeline: None,
            sampler,
            equirect_sampler,
            current: None,
            made: 0,
        }
    }

    /// The current environment on the GPU, if one was prepared.
    pub fn current(&self) -> Option<&EnvironmentGpu> {
        self.current.as_ref()
    }

    /// How many times an environment was prefiltered (a test checks that frames reuse it).
    pub fn prefilters(&self) -> u64 {
        self.made
    }

    /// Makes `environment`'s GPU copy unless the current one is of the same map and quality.
    pub fn prepare(&mut self, ctx: &GpuContext, environment: &Environment) {
        let quality = environment.quality.sanitized();
        let key = (environment.map.id(), quality);
        if self.current.as_ref().is_some_and(|c| c.key == key) {
            return;
        }
        let started = std::time::Instant::now();
        let gpu = self.make(ctx, &environment.map, quality);
        log::info!(
            "glint: environment {}×{} prefiltered into a {}² cube of {} levels ({} samples) in {:.0} ms",
            environment.map.width(),
            environment.map.height(),
            gpu.face_size,
            gpu.levels,
            quality.prefilter_samples,
            started.elapsed().as_secs_f64() * 1e3
        );
        self.current = Some(gpu);
    }

    fn pipeline(
        &mut self,
        device: &wgpu::Device,
    ) -> &(wgpu::BindGroupLayout, wgpu::RenderPipeline) {
        self.pipeline.get_or_insert_with(|| {
            let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("glint environment prefilter"),
                entries: &[
                    crate::fullscreen::uniform_entry(0, wgpu::ShaderStages::FRAGMENT),
                    wgpu::BindGroupLayoutEntry {
                        binding: 1,
                        visibility: wgpu::ShaderStages::FRAGMENT,
                        ty: wgpu::BindingType::Texture {
                            sample_type: wgpu::TextureSampleType::Float { filterable: true },
                            view_dimension: wgpu::TextureViewDimension::D2,
                            multisampled: false,
                        },
                        count: None,
                    },
                    wgpu::BindGroupLayoutEntry {
                        binding: 2,
                        visibility: wgpu::ShaderStages::FRAGMENT,
                        ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                        count: None,
                    },
                ],
            });
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("glint environment prefilter"),
                source: wgpu::ShaderSource::Wgsl(include_str!("prefilter.wgsl").into()),
            });
            let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("glint environment prefilter"),
                bind_group_layouts: &[Some(&layout)],
                immediate_size: 0,
            });
            let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("glint environment prefilter"),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: &[],
                },
                primitive: Default::default(),
                depth_stencil: None,
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some("fs_main"),
                    compilation_options: Default::default(),
                    targets: &[Some(FORMAT.into())],
                }),
                multiview_mask: None,
                cache: None,
            });
            (layout, pipeline)
        })
    }

    fn make(
        &mut self,
        ctx: &GpuContext,
        map: &EnvironmentMap,
        quality: EnvironmentQuality,
    ) -> EnvironmentGpu {
        let (device, queue) = (&ctx.device, &ctx.queue);
        // The smallest power of two that brings the brightest texel under f16's largest value.
        let max = map.max_radiance();
        let scale = if max > 60000.0 {
            (max / 60000.0).log2().ceil().exp2()
        } else {
            1.0
        };
        // The source and its mips, each the 2×2 mean of the one above, made on the CPU, sized
        // as the GPU sizes mips (halving rounds down).
        let mut mips = vec![(map.width(), map.height(), map.texels().to_vec())];
        while let Some((w, h, texels)) = mips.last() {
            if (*w, *h) == (1, 1) {
                break;
            }
            let next = glint_scene::environment::half_size(*w, *h, texels);
            mips.push(next);
        }
        let source = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("glint environment source"),
            size: wgpu::Extent3d {
                width: map.width(),
                height: map.height(),
                depth_or_array_layers: 1,
            },
            mip_level_count: mips.len() as u32,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: FORMAT,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        for (level, (w, h, texels)) in mips.iter().enumerate() {
            queue.write_texture(
                wgpu::TexelCopyTextureInfo {
                    texture: &source,
                    mip_level: level as u32,
                    origin: wgpu::Origin3d::ZERO,
                    aspect: wgpu::TextureAspect::All,
                },
                bytemuck::cast_slice(&f16_texels(texels, scale)),
                wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(w * 8),
                    rows_per_image: None,
                },
                wgpu::Extent3d {
                    width: *w,
                    height: *h,
                    depth_or_array_layers: 1,
                },
            );
        }
        let source_view = source.create_view(&Default::default());

        let face_size = quality.specular_size;
        let levels = prefilter_levels(face_size);
        let cube = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("glint environment cube"),
            size: wgpu::Extent3d {
                width: face_size,
                height: face_size,
                depth_or_array_layers: 6,
            },
            mip_level_count: levels,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: FORMAT,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        });
        let texel_solid_angle = 4.0 * std::f32::consts::PI / (map.width() * map.height()) as f32;
        let mip_count = mips.len() as f32;
        let sampler = self.equirect_sampler.clone();
        let (layout, pipeline) = self.pipeline(device);
        // One uniform slot per face and level, at the device's offset alignment.
        let stride = u64::from(device.limits().min_uniform_buffer_offset_alignment).max(32);
        let draws = 6 * levels as u64;
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("glint environment prefilter"),
            size: stride * draws,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        for level in 0..levels {
            // One submission per level, so no single one runs long (the largest quality is
            // 6 × 1024² texels × 4096 samples at its widest levels).
            let mut encoder = device.create_command_encoder(&Default::default());
            let size = (face_size >> level).max(1);
            let exponent = prefilter_exponent(size) as f32;
            for face in 0..6u32 {
                let slot = (level as u64 * 6 + face as u64) * stride;
                // Wider lobes on smaller faces: each level down has a quarter of the texels
                // and twice the samples (its lobe reaches over four times the sky), to 4096.
                let samples = (quality.prefilter_samples << level).min(4096);
                let block: [u32; 8] = [
                    face,
                    samples,
                    0,
                    0,
                    (size as f32).to_bits(),
                    exponent.to_bits(),
                    mip_count.to_bits(),
                    texel_solid_angle.to_bits(),
                ];
                queue.write_buffer(&uniforms, slot, bytemuck::cast_slice(&block));
                let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("glint environment prefilter"),
                    layout,
                    entries: &[
                        wgpu::BindGroupEntry {
                            binding: 0,
                            resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                                buffer: &uniforms,
                                offset: slot,
                                size: std::num::NonZeroU64::new(32),
                            }),
                        },
                        wgpu::BindGroupEntry {
                            binding: 1,
                            resource: wgpu::BindingResource::TextureView(&source_view),
                        },
                        wgpu::BindGroupEntry {
                            binding: 2,
                            resource: wgpu::BindingResource::Sampler(&sampler),
                        },
                    ],
                });
                let target = cube.create_view(&wgpu::TextureViewDescriptor {
                    label: Some("glint environment cube face"),
                    dimension: Some(wgpu::TextureViewDimension::D2),
                    base_mip_level: level,
                    mip_level_count: Some(1),
                    base_array_layer: face,
                    array_layer_count: Some(1),
                    ..Default::default()
                });
                let mut pass = crate::fullscreen::color_pass(
                    &mut encoder,
                    "glint environment prefilter",
                    &target,
                    None,
                );
                pass.set_pipeline(pipeline);
                pass.set_bind_group(0, &group, &[]);
                pass.draw(0..3, 0..1);
            }
            queue.submit([encoder.finish()]);
        }
        self.made += 1;
        let sh = map
            .irradiance_sh(quality.irradiance_order)
            .map(|c| c.as_vec3());
        EnvironmentGpu {
            key: (map.id(), quality),
            source: source_view,
            cube: cube.create_view(&wgpu::TextureViewDescriptor {
                label: Some("glint environment cube"),
                dimension: Some(wgpu::TextureViewDimension::Cube),
                ..Default::default()
            }),
            sh,
            scale,
            levels,
            face_size,
            generation: self.made,
        }
    }
}
