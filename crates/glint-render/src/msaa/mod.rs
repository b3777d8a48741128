//! Multisample anti-aliasing's resolve of depth and velocity (`resolve.wgsl`): one full-screen
//! pass, only where a camera has MSAA and an effect of its stack reads depth or velocity. The
//! colour needs no pass of its own: the lit pass resolves it into the scene colour as it ends.

use crate::fullscreen::colour_pass;
use crate::targets::{DEPTH_FORMAT, VELOCITY_FORMAT};

/// Which single-sample targets a resolve writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ResolveKind {
    pub depth: bool,
    pub velocity: bool,
}

/// The resolve pipelines (one per [`ResolveKind`], built on first use).
pub struct MsaaResolve {
    layouts: [wgpu::BindGroupLayout; 3],
    pipelines: std::collections::HashMap<ResolveKind, wgpu::RenderPipeline>,
    shader: wgpu::ShaderModule,
}

fn entry(binding: u32, sample_type: wgpu::TextureSampleType) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type,
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: true,
        },
        count: None,
    }
}

impl ResolveKind {
    fn index(self) -> usize {
        match (self.depth, self.velocity) {
            (true, false) => 0,
            (false, true) => 1,
            _ => 2,
        }
    }
}

/// A resolve's bind group, made when the camera's plan is.
pub struct ResolveBinding {
    kind: ResolveKind,
    group: wgpu::BindGroup,
}

impl MsaaResolve {
    pub fn new(device: &wgpu::Device) -> Self {
        let depth = entry(0, wgpu::TextureSampleType::Depth);
        let velocity = entry(1, wgpu::TextureSampleType::Float { filterable: false });
        let layout = |entries: &[wgpu::BindGroupLayoutEntry]| {
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("glint msaa resolve"),
                entries,
            })
        };
        Self {
            // The multisampled depth is read in every kind: it picks the sample.
            layouts: [
                layout(&[depth]),
                layout(&[depth, velocity]),
                layout(&[depth, velocity]),
            ],
            pipelines: Default::default(),
            shader: device.create_shader_module(wgpu::include_wgsl!("resolve.wgsl")),
        }
    }

    /// The bind group of a resolve reading `depth` (and `velocity`) into the targets `kind` says.
    pub fn bind(
        &mut self,
        device: &wgpu::Device,
        kind: ResolveKind,
        depth: &wgpu::TextureView,
        velocity: Option<&wgpu::TextureView>,
    ) -> ResolveBinding {
        self.pipeline(device, kind);
        let mut entries = vec![wgpu::BindGroupEntry {
            binding: 0,
            resource: wgpu::BindingResource::TextureView(depth),
        }];
        if let Some(v) = velocity.filter(|_| kind.velocity) {
            entries.push(wgpu::BindGroupEntry {
                binding: 1,
                resource: wgpu::BindingResource::TextureView(v),
            });
        }
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("glint msaa resolve"),
            layout: &self.layouts[kind.index()],
            entries: &entries,
        });
        ResolveBinding { kind, group }
    }

    fn pipeline(&mut self, device: &wgpu::Device, kind: ResolveKind) {
        if self.pipelines.contains_key(&kind) {
            return;
        }
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("glint msaa resolve"),
            bind_group_layouts: &[Some(&self.layouts[kind.index()])],
            immediate_size: 0,
        });
        let (entry, targets) = match (kind.depth, kind.velocity) {
            (true, false) => ("fs_depth", vec![]),
            (false, _) => ("fs_velocity", vec![Some(VELOCITY_FORMAT.into())]),
            (true, true) => ("fs_depth_velocity", vec![Some(VELOCITY_FORMAT.into())]),
        };
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("glint msaa resolve"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &self.shader,
                entry_point: Some("vs_fullscreen"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: Default::default(),
            depth_stencil: kind.depth.then_some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Always),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &self.shader,
                entry_point: Some(entry),
                compilation_options: Default::default(),
                targets: &targets,
            }),
            multiview_mask: None,
            cache: None,
        });
        self.pipelines.insert(kind, pipeline);
    }

    /// Records the resolve into `depth` and `velocity` (those its kind writes).
    pub fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        binding: &ResolveBinding,
        depth: Option<&wgpu::TextureView>,
        velocity: Option<&wgpu::TextureView>,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let Some(pipeline) = self.pipelines.get(&binding.kind) else {
            return;
        };
        let depth_attachment = depth.map(|view| wgpu::RenderPassDepthStencilAttachment {
            view,
            depth_ops: Some(wgpu::Operations {
                load: wgpu::LoadOp::Clear(0.0),
                store: wgpu::StoreOp::Store,
            }),
            stencil_ops: None,
        });
        let mut pass = match (velocity, depth_attachment) {
            (Some(v), None) => colour_pass(encoder, "glint msaa resolve", v, timestamps),
            (v, d) => encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("glint msaa resolve"),
                color_attachments: &[v.map(|view| wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                        store: wgpu::StoreOp::Store,
                    },
                })][..usize::from(v.is_some())],
                depth_stencil_attachment: d,
                timestamp_writes: timestamps,
                occlusion_query_set: None,
                multiview_mask: None,
            }),
        };
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, &binding.group, &[]);
        pass.draw(0..3, 0..1);
    }
}
