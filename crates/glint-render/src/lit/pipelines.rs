//! The lit pass's pipelines, one per variant, and its bind group layouts.

use std::collections::HashMap;

use super::{LightSlots, LitVariant};
use crate::mesh_cache::VERTEX_LAYOUT;
use crate::targets::{DEPTH_FORMAT, HDR_FORMAT, VELOCITY_FORMAT};

/// The bind group layout of lights in uniform arrays or in storage arrays, and the pipeline
/// layouts built on it: group 0 only (variants without maps), group 0 + the material maps.
pub(super) struct Layouts {
    pub(super) group: wgpu::BindGroupLayout,
    plain: wgpu::PipelineLayout,
    maps: wgpu::PipelineLayout,
}

/// A lit pipeline: a shader variant compiled for a number of lights.
pub type PipelineKey = (LitVariant, LightSlots);

/// Pipelines (one per [`LitVariant`] and [`LightSlots`], built on first use) and the layouts.
pub struct LitPass {
    uniform_lights: Layouts,
    storage_lights: Layouts,
    pub(super) pipelines: HashMap<PipelineKey, wgpu::RenderPipeline>,
}

fn layouts(device: &wgpu::Device, maps: &wgpu::BindGroupLayout, uniform_lights: bool) -> Layouts {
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
    let plain = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("glint lit"),
        bind_group_layouts: &[Some(&group)],
        immediate_size: 0,
    });
    let maps = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("glint lit with maps"),
        bind_group_layouts: &[Some(&group), Some(maps)],
        immediate_size: 0,
    });
    Layouts { group, plain, maps }
}

impl LitPass {
    pub fn new(device: &wgpu::Device, maps: &wgpu::BindGroupLayout) -> Self {
        Self {
            uniform_lights: layouts(device, maps, true),
            storage_lights: layouts(device, maps, false),
            pipelines: HashMap::new(),
        }
    }

    /// The layouts for `lights`.
    pub(super) fn layouts(&self, lights: LightSlots) -> &Layouts {
        Self::choose(&self.uniform_lights, &self.storage_lights, lights)
    }

    // A function of the two fields rather than of `self`, so `pipeline` can hold a layout while
    // it inserts into `pipelines`.
    fn choose<'a>(uniform: &'a Layouts, storage: &'a Layouts, lights: LightSlots) -> &'a Layouts {
        if lights.uniform() { uniform } else { storage }
    }

    /// Number of pipelines built so far.
    pub fn pipeline_count(&self) -> usize {
        self.pipelines.len()
    }

    fn pipeline(&mut self, device: &wgpu::Device, key: PipelineKey) -> &wgpu::RenderPipeline {
        let (variant, lights) = key;
        let layouts = Self::choose(&self.uniform_lights, &self.storage_lights, lights);
        self.pipelines.entry(key).or_insert_with(|| {
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(&format!("glint lit ({variant})")),
                source: wgpu::ShaderSource::Wgsl(variant.source(lights).into()),
            });
            let layout = if variant.has_maps() {
                &layouts.maps
            } else {
                &layouts.plain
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

    /// Builds every pipeline `variants` need for `lights` before the pass borrows them.
    pub fn prepare(&mut self, device: &wgpu::Device, variants: &[LitVariant], lights: LightSlots) {
        for &v in variants {
            self.pipeline(device, (v, lights));
        }
    }
}
