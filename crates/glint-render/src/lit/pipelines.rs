//! The lit pass's pipelines, one per variant, and its bind group layouts.

use std::collections::HashMap;
use std::sync::Arc;

use super::{LightSlots, LitVariant};
use crate::mesh_cache::{EXTRA_VERTEX_LAYOUT, SKIN_VERTEX_LAYOUT, VERTEX_LAYOUT};
use crate::targets::{DEPTH_FORMAT, HDR_FORMAT, OUTPUT_FORMAT, VELOCITY_FORMAT};

/// The bind group layout of lights in uniform arrays, in storage arrays, or in storage arrays
/// with the cluster lists (group 0).
pub(super) struct Layouts {
    pub(super) group: wgpu::BindGroupLayout,
}

/// The `close_pixel` WGSL of the program a lit pass closes its frame with.
pub type Closing = Arc<str>;

/// A lit pipeline: a shader variant compiled for a number of lights, closing the frame with a
/// program or writing the scene colour, into targets of a number of samples (MSAA).
pub type PipelineKey = (LitVariant, LightSlots, Option<Closing>, u32);

/// Pipelines (one per [`LitVariant`], [`LightSlots`] and closing program, built on first use),
/// the background pipelines of closing programs, and the bind group layouts: group 0 (frame,
/// lights, objects, materials), 1 the material maps, 2 the closing program's uniforms, 3 the
/// shadows; a pipeline's layout has the groups its shader uses.
pub struct LitPass {
    /// By [`LightData`]: storage light arrays, uniform ones, storage with cluster lists.
    layouts: [Layouts; 3],
    maps_group: wgpu::BindGroupLayout,
    /// The closing program's uniform block (group 2).
    pub(super) closing_group: wgpu::BindGroupLayout,
    /// Group 3, by whether it holds the shadows (the shadow block, the map and its comparison
    /// sampler; bindings 0–2), the environment (its block, cube, sampler, map and map
    /// sampler; 3–5, 7, 8) and the ambient occlusion (its target and a bilinear sampler; 9,
    /// 10): index `shadows + 2 × environment + 4 × occlusion`.
    pub(super) lighting_groups: [Option<wgpu::BindGroupLayout>; 8],
    pub(super) shadow_sampler: wgpu::Sampler,
    /// Reads the ambient occlusion target, bilinear where it has half the resolution.
    pub(super) occlusion_sampler: wgpu::Sampler,
    /// Depth-only pipelines of the variants that write depth, for the depth prepass that
    /// ambient occlusion reads (by variant and light slots: they share group 0's layout).
    pub(super) prepass: HashMap<(LitVariant, LightSlots), wgpu::RenderPipeline>,
    pub(super) pipelines: HashMap<PipelineKey, wgpu::RenderPipeline>,
    pub(super) backgrounds: HashMap<(LightSlots, Closing), wgpu::RenderPipeline>,
    /// The skybox of frames the pass does not close, by light slots, samples and whether
    /// the pass writes velocity.
    pub(super) skies: HashMap<(LightSlots, u32, bool), wgpu::RenderPipeline>,
}

/// How group 0 holds the lights.
#[derive(Clone, Copy, PartialEq, Eq)]
enum LightData {
    Storage = 0,
    Uniform = 1,
    /// Storage arrays and, at bindings 10 and 11, the cluster lists.
    Clustered = 2,
}

impl LightData {
    fn of(lights: LightSlots) -> Self {
        if lights.clusters.is_some() {
            Self::Clustered
        } else if lights.uniform() {
            Self::Uniform
        } else {
            Self::Storage
        }
    }
}

fn layouts(device: &wgpu::Device, data: LightData) -> Layouts {
    let buffer = |binding, ty| wgpu::BindGroupLayoutEntry {
        binding,
        // The joint and morph tables are the vertex stage's alone: storage buffers a stage
        // sees count against its limit (8 on many adapters), and in storage-lights mode the
        // fragment stage has five of its own (seven with the cluster lists).
        visibility: match binding {
            5 | 6 | 8 | 9 => wgpu::ShaderStages::VERTEX,
            // The lights are the fragment stage's alone (the vertex stage would see nine
            // storage buffers with them).
            1 | 2 | 7 => wgpu::ShaderStages::FRAGMENT,
            _ => wgpu::ShaderStages::VERTEX_FRAGMENT,
        },
        ty: wgpu::BindingType::Buffer {
            ty,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    };
    let storage = wgpu::BufferBindingType::Storage { read_only: true };
    let lights = if data == LightData::Uniform {
        wgpu::BufferBindingType::Uniform
    } else {
        storage
    };
    // The cluster buffer, bound twice: its headers as vec4s (one load a fragment), its lists.
    let clusters = |binding| wgpu::BindGroupLayoutEntry {
        visibility: wgpu::ShaderStages::FRAGMENT,
        ..buffer(binding, storage)
    };
    let entries = [
        buffer(0, wgpu::BufferBindingType::Uniform),
        buffer(1, lights),
        buffer(2, lights),
        buffer(3, storage),
        buffer(4, storage),
        // The joint tables (read by the skinned variants only).
        buffer(5, storage),
        buffer(6, storage),
        buffer(7, lights),
        // The morph tables (read by the morphed variants only).
        buffer(8, storage),
        buffer(9, storage),
        clusters(10),
        clusters(11),
    ];
    let group = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("glint lit"),
        entries: &entries[..entries.len() - 2 * usize::from(data != LightData::Clustered)],
    });
    Layouts { group }
}

/// The vertex streams a variant reads, in slot order: the vertices, then the second stream
/// and the skinning stream where it has them.
pub(super) fn vertex_buffers(
    variant: &LitVariant,
) -> Vec<Option<wgpu::VertexBufferLayout<'static>>> {
    [
        Some(VERTEX_LAYOUT),
        variant.extra_stream.then_some(EXTRA_VERTEX_LAYOUT),
        variant.skinned.then_some(SKIN_VERTEX_LAYOUT),
    ]
    .into_iter()
    .flatten()
    .map(Some)
    .collect()
}

/// A variant's triangles: its winding (a mirrored model's flips) and back-face culling (none
/// where double-sided).
fn primitive(variant: &LitVariant) -> wgpu::PrimitiveState {
    wgpu::PrimitiveState {
        topology: wgpu::PrimitiveTopology::TriangleList,
        front_face: if variant.mirrored {
            wgpu::FrontFace::Cw
        } else {
            wgpu::FrontFace::Ccw
        },
        cull_mode: (!variant.double_sided).then_some(wgpu::Face::Back),
        ..Default::default()
    }
}

impl LitPass {
    /// The bind group layouts and the shadow comparison sampler, no pipeline yet; `maps` is the
    /// material maps' layout (group 1).
    pub fn new(device: &wgpu::Device, maps: &wgpu::BindGroupLayout) -> Self {
        let uniform = crate::fullscreen::uniform_entry;
        let closing_group = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("glint lit closing"),
            entries: &[uniform(0, wgpu::ShaderStages::FRAGMENT)],
        });
        // The shadow map is a depth texture with a comparison sampler: the PCF filter's 4×4
        // texels are four bilinear comparisons in hardware (a one-tap filter and the Poisson
        // disc compare single texels they load).
        let texture = |binding, sample_type, view_dimension| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type,
                view_dimension,
                multisampled: false,
            },
            count: None,
        };
        let sampler = |binding, ty| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Sampler(ty),
            count: None,
        };
        let float = wgpu::TextureSampleType::Float { filterable: true };
        let d2 = wgpu::TextureViewDimension::D2;
        let shadow_entries = [
            uniform(0, wgpu::ShaderStages::FRAGMENT),
            texture(1, wgpu::TextureSampleType::Depth, d2),
            sampler(2, wgpu::SamplerBindingType::Comparison),
        ];
        let environment_entries = [
            uniform(3, wgpu::ShaderStages::FRAGMENT),
            texture(4, float, wgpu::TextureViewDimension::Cube),
            sampler(5, wgpu::SamplerBindingType::Filtering),
            texture(7, float, d2),
            sampler(8, wgpu::SamplerBindingType::Filtering),
        ];
        let occlusion_entries = [
            texture(9, float, d2),
            sampler(10, wgpu::SamplerBindingType::Filtering),
        ];
        let lighting_groups = std::array::from_fn(|i| {
            let entries: Vec<_> = [
                (i & 1 != 0).then_some(&shadow_entries[..]),
                (i & 2 != 0).then_some(&environment_entries[..]),
                (i & 4 != 0).then_some(&occlusion_entries[..]),
            ]
            .into_iter()
            .flatten()
            .flatten()
            .copied()
            .collect();
            (i != 0).then(|| {
                device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                    label: Some("glint lit lighting"),
                    entries: &entries,
                })
            })
        });
        // Lit where the receiver is no deeper than the map (`depth <= texel`), filtered
        // bilinearly; the filter's taps never leave their square, so the edge mode is moot.
        let shadow_sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("glint shadow comparison"),
            address_mode_u: wgpu::AddressMode::ClampToEdge,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            compare: Some(wgpu::CompareFunction::LessEqual),
            ..Default::default()
        });
        let occlusion_sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("glint lit occlusion"),
            address_mode_u: wgpu::AddressMode::ClampToEdge,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        Self {
            occlusion_sampler,
            prepass: HashMap::new(),
            layouts: [
                layouts(device, LightData::Storage),
                layouts(device, LightData::Uniform),
                layouts(device, LightData::Clustered),
            ],
            maps_group: maps.clone(),
            closing_group,
            lighting_groups,
            shadow_sampler,
            pipelines: HashMap::new(),
            backgrounds: HashMap::new(),
            skies: HashMap::new(),
        }
    }

    /// Group 3's layout for `lights`, where it has shadows or an environment.
    pub(super) fn lighting_group(&self, lights: LightSlots) -> Option<&wgpu::BindGroupLayout> {
        let i = usize::from(lights.shadow.is_some())
            + 2 * usize::from(lights.environment.is_some())
            + 4 * usize::from(lights.ambient_occlusion);
        self.lighting_groups[i].as_ref()
    }

    /// The layouts for `lights`.
    pub(super) fn layouts(&self, lights: LightSlots) -> &Layouts {
        &self.layouts[LightData::of(lights) as usize]
    }

    /// The pipeline layout of a shader with closing and shadows as given. Every layout has the
    /// maps group, used or not: layouts that differ in group 1 disturb the groups after it on
    /// Vulkan, which wgpu does not rebind (measured on lavapipe: a plain draw after a textured
    /// one read a garbage shadow group and came out fully shadowed). Plain draws bind the
    /// texture cache's empty group there.
    fn pipeline_layout(
        &self,
        device: &wgpu::Device,
        lights: LightSlots,
        closing: bool,
    ) -> wgpu::PipelineLayout {
        let groups = [
            Some(&self.layouts(lights).group),
            Some(&self.maps_group),
            closing.then_some(&self.closing_group),
            self.lighting_group(lights),
        ];
        let used = groups
            .iter()
            .rposition(Option::is_some)
            .map_or(1, |i| i + 1);
        device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("glint lit"),
            bind_group_layouts: &groups[..used],
            immediate_size: 0,
        })
    }

    /// Number of pipelines built so far.
    pub fn pipeline_count(&self) -> usize {
        self.pipelines.len()
    }

    fn pipeline(&mut self, device: &wgpu::Device, key: PipelineKey) {
        if self.pipelines.contains_key(&key) {
            return;
        }
        let (variant, lights, closing, samples) = &key;
        let layout = self.pipeline_layout(device, *lights, closing.is_some());
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(&format!("glint lit ({variant})")),
            source: wgpu::ShaderSource::Wgsl(
                variant.source_closing(*lights, closing.as_deref()).into(),
            ),
        });
        // A blended surface is mixed over the colour behind it (its shader outputs its opacity
        // as alpha) and leaves velocity alone: motion blur streaks what it sees through it.
        let blends = variant.blends();
        let color = |format| {
            Some(wgpu::ColorTargetState {
                format,
                blend: blends.then_some(wgpu::BlendState::ALPHA_BLENDING),
                write_mask: wgpu::ColorWrites::ALL,
            })
        };
        let velocity = Some(wgpu::ColorTargetState {
            format: VELOCITY_FORMAT,
            blend: None,
            write_mask: if blends {
                wgpu::ColorWrites::empty()
            } else {
                wgpu::ColorWrites::ALL
            },
        });
        let (entry, targets) = match (closing.is_some(), variant.velocity) {
            // Velocity is for motion blur, which is no per-pixel effect: a closing frame has none.
            (true, _) => ("fs_closing", vec![color(OUTPUT_FORMAT)]),
            (false, true) => ("fs_velocity", vec![color(HDR_FORMAT), velocity]),
            (false, false) => ("fs_main", vec![color(HDR_FORMAT)]),
        };
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(&format!("glint lit ({variant})")),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &vertex_buffers(variant),
            },
            primitive: primitive(variant),
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                // Blended surfaces are drawn after the opaque ones, tested against their depth
                // but not hiding each other.
                depth_write_enabled: Some(!blends),
                // Reverse-Z: nearer is greater.
                depth_compare: Some(wgpu::CompareFunction::Greater),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: wgpu::MultisampleState {
                count: *samples,
                ..Default::default()
            },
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

    /// The depth-only pipeline of `variant` for the depth prepass: the lit pass's vertex stage
    /// (so its depth is the lit pass's, bit for bit), no fragment stage but an alpha mask's
    /// cut-out test. Blended variants write no depth and have none.
    fn prepass_pipeline(&mut self, device: &wgpu::Device, variant: LitVariant, lights: LightSlots) {
        let key = (variant, lights);
        if variant.blends() || self.prepass.contains_key(&key) {
            return;
        }
        let groups = [Some(&self.layouts(lights).group), Some(&self.maps_group)];
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("glint depth prepass"),
            bind_group_layouts: &groups,
            immediate_size: 0,
        });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(&format!("glint depth prepass ({variant})")),
            source: wgpu::ShaderSource::Wgsl(variant.source(lights).into()),
        });
        let masked = variant.opacity == super::variant::Opacity::Mask;
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(&format!("glint depth prepass ({variant})")),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &vertex_buffers(&variant),
            },
            primitive: primitive(&variant),
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Greater),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: masked.then(|| wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_depth_mask"),
                compilation_options: Default::default(),
                targets: &[],
            }),
            multiview_mask: None,
            cache: None,
        });
        self.prepass.insert(key, pipeline);
    }

    /// Builds the depth prepass's pipelines for `variants` and `lights`.
    pub fn prepare_prepass(
        &mut self,
        device: &wgpu::Device,
        variants: &[LitVariant],
        lights: LightSlots,
    ) {
        for &v in variants {
            self.prepass_pipeline(device, v, lights);
        }
    }

    /// A full-screen triangle on the far plane through `module`'s `vs_*`/`fs_*` entries, kept by
    /// the depth test only where no geometry was drawn: the background of a closing frame, or
    /// the skybox.
    #[allow(clippy::too_many_arguments)]
    fn far_plane_pipeline(
        &self,
        device: &wgpu::Device,
        label: &str,
        layout: &wgpu::PipelineLayout,
        source: String,
        (vertex, fragment): (&str, &str),
        targets: &[Option<wgpu::ColorTargetState>],
        samples: u32,
    ) -> wgpu::RenderPipeline {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(label),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        });
        device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(label),
            layout: Some(layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some(vertex),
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
            multisample: wgpu::MultisampleState {
                count: samples,
                ..Default::default()
            },
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some(fragment),
                compilation_options: Default::default(),
                targets,
            }),
            multiview_mask: None,
            cache: None,
        })
    }

    /// The pipeline that shades the background of a frame `closing` closes (one sample).
    fn background(&mut self, device: &wgpu::Device, lights: LightSlots, closing: &Closing) {
        let key = (lights, closing.clone());
        if self.backgrounds.contains_key(&key) {
            return;
        }
        let layout = self.pipeline_layout(device, lights, true);
        let source = LitVariant::default().source_closing(lights, Some(closing));
        let target = wgpu::ColorTargetState::from(OUTPUT_FORMAT);
        let pipeline = self.far_plane_pipeline(
            device,
            "glint lit background",
            &layout,
            source,
            ("vs_background", "fs_background"),
            &[Some(target)],
            1,
        );
        self.backgrounds.insert(key, pipeline);
    }

    /// The skybox pipeline of a frame the pass does not close: into the HDR target (and the
    /// velocity target, with what it was cleared to).
    fn sky(&mut self, device: &wgpu::Device, lights: LightSlots, samples: u32, velocity: bool) {
        let key = (lights, samples, velocity);
        if self.skies.contains_key(&key) {
            return;
        }
        let layout = self.pipeline_layout(device, lights, false);
        let color = Some(wgpu::ColorTargetState::from(HDR_FORMAT));
        let targets = if velocity {
            vec![color, Some(VELOCITY_FORMAT.into())]
        } else {
            vec![color]
        };
        let fragment = if velocity {
            "fs_sky_velocity"
        } else {
            "fs_sky"
        };
        let pipeline = self.far_plane_pipeline(
            device,
            "glint lit sky",
            &layout,
            LitVariant::default().source(lights),
            ("vs_sky", fragment),
            &targets,
            samples,
        );
        self.skies.insert(key, pipeline);
    }

    /// Builds every pipeline `variants` need for `lights` and `samples` per pixel before the
    /// pass borrows them. With `closing`, the pipelines close the frame and its background
    /// pipeline is built too (a closing frame has one sample).
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        variants: &[LitVariant],
        lights: LightSlots,
        closing: Option<&Closing>,
        samples: u32,
        velocity: bool,
    ) {
        for &v in variants {
            self.pipeline(device, (v, lights, closing.cloned(), samples));
        }
        if let Some(closing) = closing {
            self.background(device, lights, closing);
        } else if lights.environment.is_some_and(|e| e.skybox) {
            self.sky(device, lights, samples, velocity);
        }
    }
}
