//! The lit pass's pipelines, one per variant, and its bind group layouts.

use std::collections::HashMap;
use std::sync::Arc;

use super::{LightSlots, LitVariant};
use crate::mesh_cache::VERTEX_LAYOUT;
use crate::targets::{DEPTH_FORMAT, HDR_FORMAT, OUTPUT_FORMAT, VELOCITY_FORMAT};

/// The bind group layout of lights in uniform arrays or in storage arrays, and the pipeline
/// layouts built on it: group 0 only (variants without maps), group 0 + the material maps; and
/// the same with the closing program's uniforms at group 2.
pub(super) struct Layouts {
    pub(super) group: wgpu::BindGroupLayout,
    plain: wgpu::PipelineLayout,
    maps: wgpu::PipelineLayout,
    plain_closing: wgpu::PipelineLayout,
    maps_closing: wgpu::PipelineLayout,
}

/// The `close_pixel` WGSL of the program a lit pass closes its frame with.
pub type Closing = Arc<str>;

/// A lit pipeline: a shader variant compiled for a number of lights, closing the frame with a
/// program or writing the scene colour.
pub type PipelineKey = (LitVariant, LightSlots, Option<Closing>);

/// Pipelines (one per [`LitVariant`], [`LightSlots`] and closing program, built on first use),
/// the background pipelines of closing programs, and the layouts.
pub struct LitPass {
    uniform_lights: Layouts,
    storage_lights: Layouts,
    /// The closing program's uniform block (group 2).
    pub(super) closing_group: wgpu::BindGroupLayout,
    pub(super) pipelines: HashMap<PipelineKey, wgpu::RenderPipeline>,
    pub(super) backgrounds: HashMap<(LightSlots, Closing), wgpu::RenderPipeline>,
}

fn layouts(
    device: &wgpu::Device,
    maps: &wgpu::BindGroupLayout,
    closing: &wgpu::BindGroupLayout,
    uniform_lights: bool,
) -> Layouts {
    let buffer = |binding, ty| wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
        ty: wgpu::BindingType::Buffer {
            ty,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    };
    let storage = wgpu::BufferBindingType::Storage { read_only: true };
    let lights = if uniform_lights {
        wgpu::BufferBindingType::Uniform
    } else {
        storage
    };
    let group = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("glint lit"),
        entries: &[
            buffer(0, wgpu::BufferBindingType::Uniform),
            buffer(1, lights),
            buffer(2, lights),
            buffer(3, storage),
            buffer(4, storage),
        ],
    });
    let layout = |label, groups: &[Option<&wgpu::BindGroupLayout>]| {
        device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(label),
            bind_group_layouts: groups,
            immediate_size: 0,
        })
    };
    Layouts {
        plain: layout("glint lit", &[Some(&group)]),
        maps: layout("glint lit with maps", &[Some(&group), Some(maps)]),
        plain_closing: layout("glint lit closing", &[Some(&group), None, Some(closing)]),
        maps_closing: layout(
            "glint lit with maps closing",
            &[Some(&group), Some(maps), Some(closing)],
        ),
        group,
    }
}

impl LitPass {
    pub fn new(device: &wgpu::Device, maps: &wgpu::BindGroupLayout) -> Self {
        let closing_group = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("glint lit closing"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        Self {
            uniform_lights: layouts(device, maps, &closing_group, true),
            storage_lights: layouts(device, maps, &closing_group, false),
            closing_group,
            pipelines: HashMap::new(),
            backgrounds: HashMap::new(),
        }
    }

    /// The layouts for `lights`.
    pub(super) fn layouts(&self, lights: LightSlots) -> &Layouts {
        if lights.uniform() {
            &self.uniform_lights
        } else {
            &self.storage_lights
        }
    }

    /// Number of pipelines built so far.
    pub fn pipeline_count(&self) -> usize {
        self.pipelines.len()
    }

    fn pipeline(&mut self, device: &wgpu::Device, key: PipelineKey) {
        if self.pipelines.contains_key(&key) {
            return;
        }
        let (variant, lights, closing) = &key;
        let layouts = self.layouts(*lights);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(&format!("glint lit ({variant})")),
            source: wgpu::ShaderSource::Wgsl(
                variant.source_closing(*lights, closing.as_deref()).into(),
            ),
        });
        let layout = match (variant.has_maps(), closing.is_some()) {
            (false, false) => &layouts.plain,
            (true, false) => &layouts.maps,
            (false, true) => &layouts.plain_closing,
            (true, true) => &layouts.maps_closing,
        };
        let target = |format| {
            Some(wgpu::ColorTargetState {
                format,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })
        };
        let (entry, targets) = match (closing.is_some(), variant.velocity) {
            // Velocity is for motion blur, which is no per-pixel effect: a closing frame has none.
            (true, _) => ("fs_closing", vec![target(OUTPUT_FORMAT)]),
            (false, true) => (
                "fs_velocity",
                vec![target(HDR_FORMAT), target(VELOCITY_FORMAT)],
            ),
            (false, false) => ("fs_main", vec![target(HDR_FORMAT)]),
        };
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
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
                entry_point: Some(entry),
                compilation_options: Default::default(),
                targets: &targets,
            }),
            multiview_mask: None,
            cache: None,
        });
        self.pipelines.insert(key, pipeline);
    }

    /// The pipeline that shades the background of a frame `closing` closes: a full-screen
    /// triangle on the far plane, kept by the depth test only where no geometry was drawn.
    fn background(&mut self, device: &wgpu::Device, lights: LightSlots, closing: &Closing) {
        let key = (lights, closing.clone());
        if self.backgrounds.contains_key(&key) {
            return;
        }
        let layout = &self.layouts(lights).plain_closing;
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("glint lit background"),
            source: wgpu::ShaderSource::Wgsl(
                LitVariant::default()
                    .source_closing(lights, Some(closing))
                    .into(),
            ),
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("glint lit background"),
            layout: Some(layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_background"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: Default::default(),
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(false),
                // At depth 0 (the far plane in reverse-Z) it passes only where the depth is still
                // the cleared 0 (not `Equal`, which would want an invariant position).
                depth_compare: Some(wgpu::CompareFunction::GreaterEqual),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_background"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: OUTPUT_FORMAT,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        self.backgrounds.insert(key, pipeline);
    }

    /// Builds every pipeline `variants` need for `lights` before the pass borrows them.
    /// With `closing`, the pipelines close the frame and its background pipeline is built too.
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        variants: &[LitVariant],
        lights: LightSlots,
        closing: Option<&Closing>,
    ) {
        for &v in variants {
            self.pipeline(device, (v, lights, closing.cloned()));
        }
        if let Some(closing) = closing {
            self.background(device, lights, closing);
        }
    }
}
