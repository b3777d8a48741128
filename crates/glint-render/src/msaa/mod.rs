//! Multisample anti-aliasing's resolve (`resolve.wgsl`): one full-screen pass after the lit pass
//! of a camera with MSAA, which resolves the colour into the scene colour (weighted so that a
//! bright sample does not outweigh the rest) and, where an effect reads them, depth and velocity
//! into the single-sample targets the effects read (the sample nearest the camera).

pub(crate) mod camera;

use crate::targets::{DEPTH_FORMAT, HDR_FORMAT, VELOCITY_FORMAT};

/// Which single-sample targets a resolve writes besides the scene colour, and from how many
/// samples per pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ResolveKind {
    /// Also resolves depth into the single-sample scene depth.
    pub depth: bool,
    /// Also resolves velocity into the single-sample velocity target.
    pub velocity: bool,
    /// Samples per pixel of the multisampled targets it reads.
    pub samples: u32,
}

impl ResolveKind {
    /// Its fragment entry and how many of the bindings (colour, depth, velocity) it reads: the
    /// velocity's sample is picked by depth.
    fn entry(self) -> (&'static str, usize) {
        match (self.depth, self.velocity) {
            (false, false) => ("fs_color", 1),
            (true, false) => ("fs_color_depth", 2),
            (false, true) => ("fs_color_velocity", 3),
            (true, true) => ("fs_color_depth_velocity", 3),
        }
    }
}

/// The resolve pipelines (one per [`ResolveKind`], built on first use) and their layouts.
pub struct MsaaResolve {
    /// By how many bindings the entry reads (1 to 3).
    layouts: [wgpu::BindGroupLayout; 3],
    pipelines: std::collections::HashMap<ResolveKind, wgpu::RenderPipeline>,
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

/// A resolve's bind group, made when the camera's plan is.
pub struct ResolveBinding {
    kind: ResolveKind,
    group: wgpu::BindGroup,
}

/// The single-sample targets a resolve writes.
pub struct ResolveTargets<'a> {
    /// The HDR scene colour.
    pub color: &'a wgpu::TextureView,
    /// The scene depth, where an effect reads depth.
    pub depth: Option<&'a wgpu::TextureView>,
    /// The velocity target, where an effect reads velocity.
    pub velocity: Option<&'a wgpu::TextureView>,
}

impl MsaaResolve {
    /// The bind group layouts, no pipeline yet.
    pub fn new(device: &wgpu::Device) -> Self {
        let float = wgpu::TextureSampleType::Float { filterable: false };
        let all = [
            entry(0, float),
            entry(1, wgpu::TextureSampleType::Depth),
            entry(2, float),
        ];
        let layout = |n: usize| {
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("glint msaa resolve"),
                entries: &all[..n],
            })
        };
        Self {
            layouts: [layout(1), layout(2), layout(3)],
            pipelines: Default::default(),
        }
    }

    /// The bind group of a resolve of `kind` reading the multisampled `color`, `depth` and
    /// `velocity` (those it needs).
    pub fn bind(
        &mut self,
        device: &wgpu::Device,
        kind: ResolveKind,
        color: &wgpu::TextureView,
        depth: &wgpu::TextureView,
        velocity: Option<&wgpu::TextureView>,
    ) -> ResolveBinding {
        self.pipeline(device, kind);
        let (_, n) = kind.entry();
        let views = [Some(color), Some(depth), velocity];
        let entries: Vec<wgpu::BindGroupEntry> = views[..n]
            .iter()
            .enumerate()
            .filter_map(|(i, v)| {
                v.map(|view| wgpu::BindGroupEntry {
                    binding: i as u32,
                    resource: wgpu::BindingResource::TextureView(view),
                })
            })
            .collect();
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("glint msaa resolve"),
            layout: &self.layouts[n - 1],
            entries: &entries,
        });
        ResolveBinding { kind, group }
    }

    fn pipeline(&mut self, device: &wgpu::Device, kind: ResolveKind) {
        if self.pipelines.contains_key(&kind) {
            return;
        }
        let (entry, n) = kind.entry();
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("glint msaa resolve"),
            source: wgpu::ShaderSource::Wgsl(
                format!(
                    "const SAMPLES: u32 = {}u;\n{}",
                    kind.samples,
                    include_str!("resolve.wgsl")
                )
                .into(),
            ),
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("glint msaa resolve"),
            bind_group_layouts: &[Some(&self.layouts[n - 1])],
            immediate_size: 0,
        });
        let mut targets = vec![Some(HDR_FORMAT.into())];
        if kind.velocity {
            targets.push(Some(VELOCITY_FORMAT.into()));
        }
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("glint msaa resolve"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &shader,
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
                module: &shader,
                entry_point: Some(entry),
                compilation_options: Default::default(),
                targets: &targets,
            }),
            multiview_mask: None,
            cache: None,
        });
        self.pipelines.insert(kind, pipeline);
    }

    /// Records the resolve into `targets`.
    pub fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        binding: &ResolveBinding,
        targets: ResolveTargets<'_>,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let Some(pipeline) = self.pipelines.get(&binding.kind) else {
            return;
        };
        let attachment = |view| {
            Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                    store: wgpu::StoreOp::Store,
                },
            })
        };
        let mut color = vec![attachment(targets.color)];
        if binding.kind.velocity
            && let Some(v) = targets.velocity
        {
            color.push(attachment(v));
        }
        let depth = targets.depth.filter(|_| binding.kind.depth).map(|view| {
            wgpu::RenderPassDepthStencilAttachment {
                view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(0.0),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }
        });
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("glint msaa resolve"),
            color_attachments: &color,
            depth_stencil_attachment: depth,
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, &binding.group, &[]);
        pass.draw(0..3, 0..1);
    }
}
