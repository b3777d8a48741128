//! Screen-space ambient occlusion (GTAO) of a camera that asks for it
//! ([`glint_scene::AmbientOcclusion`]): the plan's depth prepass draws the opaque depth, the
//! search pass finds each pixel's horizons over it (`gtao.wgsl`), the denoise pass averages
//! its 3 × 3 rotation pattern, and the lit pass multiplies the light from around by the result.
//!
//! Why a prepass rather than a lit pass that writes its indirect light apart: the lit pass then
//! reads the occlusion where it adds up the ambient terms (each light's ambient share is
//! shadowed with it, so it cannot be split off after), blended and multisampled surfaces
//! included, and a frame the lit pass closes keeps closing there. The prepass costs a depth-only
//! draw of the scene (`docs/performance.md`, ambient occlusion).

use std::collections::HashMap;

use bytemuck::{Pod, Zeroable};
use glam::{UVec2, Vec4};
use glint_scene::{AmbientOcclusion, Camera};

pub(crate) mod camera;

use crate::fullscreen::{color_pass, uniform_entry};

/// The occlusion target's format: visibility 0–1 in 8 bits (the light from around, darkened by
/// at most 1/510 of it by the rounding).
pub const OCCLUSION_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R8Unorm;

/// The search's format: its visibility (a slice's share before the denoise averages the
/// rotations can pass 1) and the view distance of the point it searched from, which the denoise
/// reads instead of the depth (one load a texel).
pub const OCCLUSION_RAW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rg32Float;

/// The structure of a camera's occlusion passes: what their shaders are compiled for and the
/// targets' size (the radius and falloff are uniforms).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct OcclusionShader {
    /// Slices of the hemisphere per pixel.
    pub slices: u32,
    /// Depth samples per side of a slice.
    pub steps: u32,
    /// At half the camera's resolution.
    pub half_resolution: bool,
}

impl OcclusionShader {
    /// The structure of `ao`'s passes (as clamped by its accessors).
    pub fn of(ao: &AmbientOcclusion) -> Self {
        Self {
            slices: ao.slices(),
            steps: ao.steps(),
            half_resolution: ao.half_resolution,
        }
    }

    /// The occlusion targets' size for a frame of `size`.
    pub fn target_size(&self, size: UVec2) -> UVec2 {
        if self.half_resolution {
            (size + 1) / 2
        } else {
            size
        }
    }

    fn source(&self) -> String {
        format!(
            "const SLICES: u32 = {}u;\nconst STEPS: u32 = {}u;\n{}",
            self.slices,
            self.steps,
            include_str!("gtao.wgsl")
        )
    }
}

impl std::fmt::Display for OcclusionShader {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} slices × {} steps per side, {} resolution",
            self.slices,
            self.steps,
            if self.half_resolution { "half" } else { "full" }
        )
    }
}

/// The two passes of ambient occlusion.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum OcclusionStage {
    /// The horizon search over the prepass's depth.
    Search,
    /// The depth-aware 3 × 3 mean of the search's rotation pattern.
    Denoise,
}

/// `Occlusion` in `gtao.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct OcclusionUniforms {
    sizes: Vec4,
    view: Vec4,
    params: Vec4,
    inverse: Vec4,
}

impl OcclusionUniforms {
    fn new(camera: &Camera, ao: &AmbientOcclusion, shader: OcclusionShader) -> Self {
        let projection = camera.projection();
        // Camera::projection's own clamps: x and y scales are 1 / (tan × aspect) and 1 / tan.
        let tan_half = glam::DVec2::new(1.0 / projection.x_axis.x, 1.0 / projection.y_axis.y);
        let near = (camera.near as f64).max(1e-7);
        // Finite in f32 whatever the camera says (the shader's N·F / (N + d (F − N)) stays so).
        let far = (camera.far as f64).max(near * (1.0 + 1e-6)).min(1e30);
        let size = camera.size.max(UVec2::ONE);
        let target = shader.target_size(size);
        let radius = ao.radius();
        let width = (ao.falloff() * radius).max(radius * 1e-6);
        Self {
            inverse: Vec4::new(
                1.0 / size.x as f32,
                1.0 / size.y as f32,
                if width > 0.0 { 1.0 / width } else { 0.0 },
                0.0,
            ),
            sizes: Vec4::new(
                size.x as f32,
                size.y as f32,
                target.x as f32,
                target.y as f32,
            ),
            view: Vec4::new(
                tan_half.x as f32,
                tan_half.y as f32,
                near as f32,
                far as f32,
            ),
            params: Vec4::new(
                radius,
                width,
                (0.5 * size.y as f64 / tan_half.y) as f32,
                if shader.half_resolution { 2.0 } else { 1.0 },
            ),
        }
    }
}

/// The search and denoise pipelines (by structure) and their layout.
pub struct OcclusionPass {
    layout: wgpu::BindGroupLayout,
    pipelines: HashMap<OcclusionShader, [wgpu::RenderPipeline; 2]>,
}

impl OcclusionPass {
    /// The layout: the uniforms, the depth, the search's result.
    pub fn new(device: &wgpu::Device) -> Self {
        let texture = |binding, sample_type| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type,
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("glint ambient occlusion"),
            entries: &[
                uniform_entry(0, wgpu::ShaderStages::FRAGMENT),
                texture(1, wgpu::TextureSampleType::Depth),
                texture(2, wgpu::TextureSampleType::Float { filterable: false }),
            ],
        });
        Self {
            layout,
            pipelines: HashMap::new(),
        }
    }

    /// Builds `shader`'s pipelines if they are not yet.
    pub fn prepare(&mut self, device: &wgpu::Device, shader: OcclusionShader) {
        if self.pipelines.contains_key(&shader) {
            return;
        }
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("glint ambient occlusion"),
            source: wgpu::ShaderSource::Wgsl(shader.source().into()),
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("glint ambient occlusion"),
            bind_group_layouts: &[Some(&self.layout)],
            immediate_size: 0,
        });
        let make = |entry: &str, format: wgpu::TextureFormat| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(&format!("glint ambient occlusion {entry}")),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_fullscreen"),
                    compilation_options: Default::default(),
                    buffers: &[],
                },
                primitive: Default::default(),
                depth_stencil: None,
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some(entry),
                    compilation_options: Default::default(),
                    targets: &[Some(format.into())],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        self.pipelines.insert(
            shader,
            [
                make("fs_search", OCCLUSION_RAW_FORMAT),
                make("fs_denoise", OCCLUSION_FORMAT),
            ],
        );
    }

    /// Number of pipelines built.
    pub fn pipeline_count(&self) -> usize {
        2 * self.pipelines.len()
    }
}

/// One camera's uniforms and bind group of one occlusion pass.
pub struct OcclusionBindings {
    shader: OcclusionShader,
    stage: OcclusionStage,
    uniforms: wgpu::Buffer,
    group: wgpu::BindGroup,
}

impl OcclusionBindings {
    /// Binds `stage` of `shader`'s passes to the prepass's `depth` and `read`: the search's
    /// result for the denoise, the final target for the search (which reads none; a pass never
    /// binds the target it writes).
    pub fn new(
        device: &wgpu::Device,
        pass: &OcclusionPass,
        (shader, stage): (OcclusionShader, OcclusionStage),
        depth: &wgpu::TextureView,
        read: &wgpu::TextureView,
    ) -> Self {
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("glint ambient occlusion"),
            size: std::mem::size_of::<OcclusionUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("glint ambient occlusion"),
            layout: &pass.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: uniforms.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(depth),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(read),
                },
            ],
        });
        Self {
            shader,
            stage,
            uniforms,
            group,
        }
    }

    /// Writes this frame's uniforms for `camera` (whose settings made the plan).
    pub fn write(&self, queue: &wgpu::Queue, camera: &Camera) {
        let ao = camera.ambient_occlusion.unwrap_or_default();
        let uniforms = OcclusionUniforms::new(camera, &ao, self.shader);
        queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&uniforms));
    }

    /// Records the pass into `target`.
    pub fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        pass: &OcclusionPass,
        target: &wgpu::TextureView,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let Some(pipelines) = pass.pipelines.get(&self.shader) else {
            return;
        };
        let label = match self.stage {
            OcclusionStage::Search => "glint ambient occlusion search",
            OcclusionStage::Denoise => "glint ambient occlusion denoise",
        };
        let mut rp = color_pass(encoder, label, target, timestamps);
        rp.set_pipeline(&pipelines[self.stage as usize]);
        rp.set_bind_group(0, &self.group, &[]);
        rp.draw(0..3, 0..1);
    }
}
