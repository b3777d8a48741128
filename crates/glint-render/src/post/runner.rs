//! The one executor behind every post pass: a full-screen triangle (or, for a tiled pass, a quad
//! per tile drawn by one of two pipelines, see `tiles.wgsl`), up to four input textures (t0..t3),
//! a uniform block, a bilinear clamp-to-edge sampler (`sample0`..`sample3` in `common.wgsl`:
//! one hardware tap where filtering is meant) and, for fused colour grades, 3D LUTs. Shader
//! modules and pipelines
//! are cached by source and entry point; bind groups are built when a plan is, and a frame only
//! writes each pass's uniforms.

use std::collections::{HashMap, HashSet};
use std::sync::Arc;

use glam::Vec4;
use glint_scene::lut::Lut3d;

use crate::fullscreen::{color_pass, texture_entry, uniform_entry};

use super::{PostPass, Tiles};

/// Uniform block size in `vec4`s: the header, then the parameters.
const UNIFORM_VEC4S: usize = super::HEADER_VEC4S + super::PARAM_VEC4S;
/// The binding of the bilinear sampler (`linear_clamp` in `common.wgsl`), after t0..t3, the
/// uniforms and room for the LUTs (5 + i).
const SAMPLER_BINDING: u32 = 15;

/// Which of t0..t3 (bit i) hold a filterable format: only those are declared filterable, so a
/// pass may sample them through the bilinear sampler (depth and R32Float are read by loads).
fn filterable_mask(inputs: &[(&wgpu::TextureView, wgpu::TextureFormat)]) -> u8 {
    (0..4).fold(0, |mask, i| {
        // Unbound inputs get the dummy, which is filterable.
        let format = inputs
            .get(i)
            .map_or(wgpu::TextureFormat::Rgba16Float, |input| input.1);
        let filterable = matches!(
            format.sample_type(None, None),
            Some(wgpu::TextureSampleType::Float { filterable: true })
        );
        mask | (u8::from(filterable) << i)
    })
}

/// A pass's GPU objects for one camera.
pub struct PassBinding {
    uniforms: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    pipeline: PipelineKey,
    /// A tiled pass's pipeline for its cheap tiles, and the tile count.
    cheap: Option<(PipelineKey, u32)>,
    /// A tiled pass's pipeline for its middle class of tiles, where it has one.
    middle: Option<PipelineKey>,
}

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
struct PipelineKey {
    source: Arc<str>,
    vertex: &'static str,
    entry: &'static str,
    format: wgpu::TextureFormat,
    layout: LayoutKey,
}

/// What a pass's bind group layout depends on: its LUT count and which inputs are filterable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
struct LayoutKey {
    luts: usize,
    filterable: u8,
}

struct GpuLut {
    _texture: wgpu::Texture,
    view: wgpu::TextureView,
}

/// Runs every post pass: caches shader modules, pipelines, bind group layouts and LUT
/// textures.
pub struct PostRunner {
    layouts: HashMap<LayoutKey, wgpu::BindGroupLayout>,
    modules: HashMap<Arc<str>, wgpu::ShaderModule>,
    pipelines: HashMap<PipelineKey, wgpu::RenderPipeline>,
    dummy: wgpu::TextureView,
    linear_clamp: wgpu::Sampler,
    luts: HashMap<u64, GpuLut>,
}

impl PostRunner {
    /// An empty runner with its dummy input texture and bilinear sampler.
    pub fn new(device: &wgpu::Device) -> Self {
        let dummy = device
            .create_texture(&wgpu::TextureDescriptor {
                label: Some("glint post dummy"),
                size: wgpu::Extent3d {
                    width: 1,
                    height: 1,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: wgpu::TextureFormat::Rgba16Float,
                usage: wgpu::TextureUsages::TEXTURE_BINDING,
                view_formats: &[],
            })
            .create_view(&Default::default());
        let linear_clamp = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("glint post bilinear"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        Self {
            layouts: HashMap::new(),
            modules: HashMap::new(),
            pipelines: HashMap::new(),
            dummy,
            linear_clamp,
            luts: HashMap::new(),
        }
    }

    /// Shader modules and pipelines built so far.
    pub fn pipeline_count(&self) -> usize {
        self.pipelines.len()
    }

    fn layout(&mut self, device: &wgpu::Device, key: LayoutKey) -> &wgpu::BindGroupLayout {
        self.layouts.entry(key).or_insert_with(|| {
            let input = |i: u32| {
                let mut entry = texture_entry(i, wgpu::TextureViewDimension::D2);
                if key.filterable & (1 << i) != 0 {
                    entry.ty = wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    };
                }
                entry
            };
            let mut entries = vec![
                input(0),
                input(1),
                input(2),
                input(3),
                wgpu::BindGroupLayoutEntry {
                    binding: SAMPLER_BINDING,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
                uniform_entry(4, wgpu::ShaderStages::VERTEX_FRAGMENT),
            ];
            for i in 0..key.luts {
                entries.push(texture_entry(5 + i as u32, wgpu::TextureViewDimension::D3));
            }
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("glint post"),
                entries: &entries,
            })
        })
    }

    fn lut_view(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        lut: &Lut3d,
    ) -> &wgpu::TextureView {
        &self
            .luts
            .entry(lut.id())
            .or_insert_with(|| {
                let n = lut.size();
                let size = wgpu::Extent3d {
                    width: n,
                    height: n,
                    depth_or_array_layers: n,
                };
                let texture = device.create_texture(&wgpu::TextureDescriptor {
                    label: Some("glint lut"),
                    size,
                    mip_level_count: 1,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D3,
                    format: wgpu::TextureFormat::Rgba32Float,
                    usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                    view_formats: &[],
                });
                let texels: Vec<[f32; 4]> =
                    lut.data().iter().map(|c| [c[0], c[1], c[2], 1.0]).collect();
                queue.write_texture(
                    wgpu::TexelCopyTextureInfo {
                        texture: &texture,
                        mip_level: 0,
                        origin: wgpu::Origin3d::ZERO,
                        aspect: wgpu::TextureAspect::All,
                    },
                    bytemuck::cast_slice(&texels),
                    wgpu::TexelCopyBufferLayout {
                        offset: 0,
                        bytes_per_row: Some(n * 16),
                        rows_per_image: Some(n),
                    },
                    size,
                );
                let view = texture.create_view(&Default::default());
                GpuLut {
                    _texture: texture,
                    view,
                }
            })
            .view
    }

    /// Frees LUT textures no plan uses any more.
    pub fn retain_luts(&mut self, used: &HashSet<u64>) {
        self.luts.retain(|id, _| used.contains(id));
    }

    /// Builds the pipeline of `key` unless it exists.
    fn pipeline(&mut self, device: &wgpu::Device, key: &PipelineKey, label: &'static str) {
        self.layout(device, key.layout);
        if self.pipelines.contains_key(key) {
            return;
        }
        let module = self.modules.entry(key.source.clone()).or_insert_with(|| {
            device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(label),
                source: wgpu::ShaderSource::Wgsl(key.source.to_string().into()),
            })
        });
        let layout = &self.layouts[&key.layout];
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("glint post"),
            bind_group_layouts: &[Some(layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(key.entry),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module,
                entry_point: Some(key.vertex),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: Default::default(),
            depth_stencil: None,
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module,
                entry_point: Some(key.entry),
                compilation_options: Default::default(),
                targets: &[Some(key.format.into())],
            }),
            multiview_mask: None,
            cache: None,
        });
        self.pipelines.insert(key.clone(), pipeline);
    }

    /// Builds (or finds) the pipelines and creates the bind group and uniform buffer of `pass`,
    /// which reads `inputs` (each view with its texture's format) and writes a target of
    /// `format` and `size`.
    #[allow(clippy::too_many_arguments)]
    pub fn bind(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        pass: &PostPass,
        inputs: &[(&wgpu::TextureView, wgpu::TextureFormat)],
        format: wgpu::TextureFormat,
        size: glam::UVec2,
    ) -> PassBinding {
        let (label, entry) = pass.entry();
        let key = PipelineKey {
            source: pass.wgsl.0.clone(),
            vertex: if pass.tiles.is_some() {
                "vs_tile_costly"
            } else {
                "vs_fullscreen"
            },
            entry,
            format,
            layout: LayoutKey {
                luts: pass.luts.len(),
                filterable: filterable_mask(inputs),
            },
        };
        self.pipeline(device, &key, label);
        let cheap = pass.tiles.map(|tiles: Tiles| {
            let cheap = PipelineKey {
                vertex: "vs_tile_cheap",
                entry: tiles.cheap,
                ..key.clone()
            };
            self.pipeline(device, &cheap, label);
            (cheap, tiles.count(size))
        });
        let middle = pass.tiles.and_then(|t| t.middle).map(|entry| {
            let middle = PipelineKey {
                vertex: "vs_tile_middle",
                entry,
                ..key.clone()
            };
            self.pipeline(device, &middle, label);
            middle
        });

        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("glint post uniforms"),
            size: (UNIFORM_VEC4S * 16) as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let lut_views: Vec<wgpu::TextureView> = pass
            .luts
            .iter()
            .map(|l| self.lut_view(device, queue, l).clone())
            .collect();
        let mut entries: Vec<wgpu::BindGroupEntry> = (0..4)
            .map(|i| wgpu::BindGroupEntry {
                binding: i as u32,
                resource: wgpu::BindingResource::TextureView(
                    inputs.get(i).map_or(&self.dummy, |input| input.0),
                ),
            })
            .collect();
        entries.push(wgpu::BindGroupEntry {
            binding: SAMPLER_BINDING,
            resource: wgpu::BindingResource::Sampler(&self.linear_clamp),
        });
        entries.push(wgpu::BindGroupEntry {
            binding: 4,
            resource: uniforms.as_entire_binding(),
        });
        for (i, view) in lut_views.iter().enumerate() {
            entries.push(wgpu::BindGroupEntry {
                binding: 5 + i as u32,
                resource: wgpu::BindingResource::TextureView(view),
            });
        }
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("glint post"),
            layout: &self.layouts[&key.layout],
            entries: &entries,
        });
        PassBinding {
            uniforms,
            bind_group,
            pipeline: key,
            cheap,
            middle,
        }
    }

    /// Writes this frame's uniforms of the pass `binding` binds.
    pub fn write_uniforms(queue: &wgpu::Queue, binding: &PassBinding, uniforms: &[Vec4]) {
        // Fused runs split at the budget and no other pass comes near it, so this cannot be
        // short; if it ever were, the log says so instead of the picture quietly changing.
        if uniforms.len() > UNIFORM_VEC4S {
            log::error!(
                "glint: pass {} has {} uniform vec4s, more than the {UNIFORM_VEC4S} it can hold",
                binding.pipeline.entry,
                uniforms.len()
            );
        }
        let mut block = [Vec4::ZERO; UNIFORM_VEC4S];
        for (dst, src) in block.iter_mut().zip(uniforms) {
            *dst = *src;
        }
        queue.write_buffer(&binding.uniforms, 0, bytemuck::cast_slice(&block));
    }

    /// Records the pass `binding` binds into `output`.
    pub fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        binding: &PassBinding,
        output: &wgpu::TextureView,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let mut pass = color_pass(encoder, binding.pipeline.entry, output, timestamps);
        pass.set_bind_group(0, &binding.bind_group, &[]);
        pass.set_pipeline(&self.pipelines[&binding.pipeline]);
        match &binding.cheap {
            None => pass.draw(0..3, 0..1),
            Some((cheap, tiles)) => {
                pass.draw(0..6, 0..*tiles);
                if let Some(middle) = &binding.middle {
                    pass.set_pipeline(&self.pipelines[middle]);
                    pass.draw(0..6, 0..*tiles);
                }
                pass.set_pipeline(&self.pipelines[cheap]);
                pass.draw(0..6, 0..*tiles);
            }
        }
    }
}
