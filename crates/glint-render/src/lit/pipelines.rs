//! The lit pass's pipelines, one per variant, and its bind group layouts.

use std::collections::HashMap;

use super::LitVariant;
use crate::mesh_cache::VERTEX_LAYOUT;
use crate::targets::{DEPTH_FORMAT, HDR_FORMAT, VELOCITY_FORMAT};

/// Pipelines (one per [`LitVariant`], built on first use) and the bind group layout.
pub struct LitPass {
    pub(super) layout: wgpu::BindGroupLayout,
    /// Group 0 only, for variants without maps; group 0 + the material maps otherwise.
    plain_layout: wgpu::PipelineLayout,
    maps_layout: wgpu::PipelineLayout,
    pub(super) pipelines: HashMap<LitVariant, wgpu::RenderPipeline>,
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
