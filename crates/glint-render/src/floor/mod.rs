//! The floor passes: what a full-screen pass costs on this adapter, measured in the same process
//! as the frame it is compared with (absolute times differ from machine to machine; ratios to
//! the floor do not). `copy` reads and writes one HDR texel per pixel; `lights` shades a ground
//! plane with a scene's lights and one material compiled into the shader as constants, the
//! cheapest form of the lit pass's maths. `copy output` is the copy into the camera's 8-bit
//! sRGB image, the floor of a pass that closes a frame (the target encodes sRGB; encoding it in
//! the shader into the bytes view measured 1.35 × slower on lavapipe).

use std::fmt::Write;

use glam::{UVec2, Vec3};
use glint_scene::{CameraView, Material, RenderScene};

use crate::context::GpuContext;
use crate::fullscreen::{color_pass, texture_entry, uniform_entry};
use crate::targets::{HDR_FORMAT, OUTPUT_FORMAT};
use crate::timing::GpuTimer;

/// GPU ms of one run of each floor pass.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FloorTimes {
    /// The copy pass (one HDR texel read and written per pixel), in milliseconds.
    pub copy_ms: f64,
    /// The light pass (the scene's lights and the material as shader constants), in milliseconds.
    pub lights_ms: f64,
    /// The light pass with the same lights read from a uniform array in loops of constant
    /// count, as the lit pass reads them: what constants buy over buffers.
    pub lights_uniform_ms: f64,
    /// The copy into the 8-bit sRGB output format, encoded by the target as the closing pass's
    /// write is: the floor of a pass that writes the camera's image.
    pub copy_output_ms: f64,
}

/// The floor passes' pipelines, their HDR source and target at the camera's size, and a timer.
pub struct FloorProbe {
    copy: wgpu::RenderPipeline,
    lights: wgpu::RenderPipeline,
    lights_uniform: wgpu::RenderPipeline,
    copy_output: wgpu::RenderPipeline,
    bind_group: wgpu::BindGroup,
    target: wgpu::TextureView,
    output: wgpu::TextureView,
    timer: GpuTimer,
}

fn vec3(v: Vec3) -> String {
    format!("vec3<f32>({:?}, {:?}, {:?})", v.x, v.y, v.z)
}

/// The WGSL constants and the unrolled `scene_lights` of `scene` seen from `camera`.
pub fn light_constants(scene: &RenderScene, camera: &CameraView, material: &Material) -> String {
    let size = camera.camera.size.as_vec2();
    let rotation = camera.rotation.as_quat();
    let tan = (camera.camera.fov_y * 0.5).tan();
    let aspect = size.x / size.y;
    let mut s = String::new();
    let consts = [
        ("EYE", camera.position.as_vec3()),
        ("RAY_X", rotation * Vec3::X * tan * aspect),
        ("RAY_Y", rotation * Vec3::Y * tan),
        ("RAY_Z", rotation * Vec3::NEG_Z),
        ("AMBIENT_LIGHT", scene.ambient),
        ("ALBEDO", material.base_color),
        (
            "SPECULAR",
            material.specular_color * material.specular_strength,
        ),
    ];
    for (name, v) in consts {
        writeln!(s, "const {name} = {};", vec3(v)).unwrap();
    }
    writeln!(s, "const VIEWPORT = vec2<f32>({:?}, {:?});", size.x, size.y).unwrap();
    writeln!(s, "const AMBIENT: f32 = {:?};", material.ambient).unwrap();
    writeln!(s, "const SHININESS: f32 = {:?};", material.shininess).unwrap();
    s.push_str("fn scene_lights(p: vec3<f32>, n: vec3<f32>, v: vec3<f32>) -> vec3<f32> {\n");
    s.push_str("    var c = vec3<f32>(0.0);\n");
    for l in &scene.directional_lights {
        let to_light = -l.direction.normalize_or(Vec3::NEG_Y);
        let radiance = l.color * l.intensity;
        writeln!(
            s,
            "    c += directional(n, v, {}, {});",
            vec3(to_light),
            vec3(radiance)
        )
        .unwrap();
    }
    for p in &scene.point_lights {
        let at = p.position.as_vec3();
        let radiance = p.light.color * p.light.intensity;
        writeln!(
            s,
            "    c += point(p, n, v, vec4<f32>({:?}, {:?}, {:?}, {:?}), {});",
            at.x,
            at.y,
            at.z,
            p.light.range,
            vec3(radiance)
        )
        .unwrap();
    }
    s.push_str("    return c;\n}\n");
    // The same lights from a uniform array (two vec4 per light, directional ones first).
    let (dirs, points) = (scene.directional_lights.len(), scene.point_lights.len());
    writeln!(
        s,
        "const DIRS: u32 = {dirs}u;\nconst POINTS: u32 = {points}u;\n\
         @group(0) @binding(1) var<uniform> light_data: array<vec4<f32>, {}>;\n\
         fn scene_lights_uniform(p: vec3<f32>, n: vec3<f32>, v: vec3<f32>) -> vec3<f32> {{\n    \
         var c = vec3<f32>(0.0);\n    \
         for (var i = 0u; i < DIRS; i = i + 1u) {{\n        \
         c += directional(n, v, light_data[2u * i].xyz, light_data[2u * i + 1u].xyz);\n    }}\n    \
         for (var i = 0u; i < POINTS; i = i + 1u) {{\n        \
         let k = 2u * (DIRS + i);\n        \
         c += point(p, n, v, light_data[k], light_data[k + 1u].xyz);\n    }}\n    \
         return c;\n}}",
        2 * (dirs + points).max(1)
    )
    .unwrap();
    s
}

/// The uniform array `scene_lights_uniform` reads: per light two vec4 (directional: to the
/// light, radiance; point: position and range, radiance).
fn light_data(scene: &RenderScene) -> Vec<[f32; 4]> {
    let mut data = Vec::new();
    for l in &scene.directional_lights {
        data.push(
            (-l.direction.normalize_or(Vec3::NEG_Y))
                .extend(0.0)
                .to_array(),
        );
        data.push((l.color * l.intensity).extend(0.0).to_array());
    }
    for p in &scene.point_lights {
        data.push(p.position.as_vec3().extend(p.light.range).to_array());
        data.push((p.light.color * p.light.intensity).extend(0.0).to_array());
    }
    if data.is_empty() {
        data.resize(2, [0.0; 4]);
    }
    data
}

impl FloorProbe {
    /// The floor passes at `camera`'s size, the light pass with `scene`'s lights and `material`.
    /// `None` where the adapter has no timestamp queries.
    pub fn new(
        ctx: &GpuContext,
        scene: &RenderScene,
        camera: &CameraView,
        material: &Material,
    ) -> Option<Self> {
        if !ctx.timestamps {
            return None;
        }
        let device = &ctx.device;
        let size: UVec2 = camera.camera.size;
        let source = format!(
            "{}\n{}",
            include_str!("floor.wgsl"),
            light_constants(scene, camera, material)
        );
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("glint floor"),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("glint floor"),
            entries: &[
                texture_entry(0, wgpu::TextureViewDimension::D2),
                uniform_entry(1, wgpu::ShaderStages::FRAGMENT),
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("glint floor"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline_to = |entry, format: wgpu::TextureFormat| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(entry),
                layout: Some(&pipeline_layout),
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
        let pipeline = |entry| pipeline_to(entry, HDR_FORMAT);
        let texture = |label, format: wgpu::TextureFormat| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: wgpu::Extent3d {
                        width: size.x,
                        height: size.y,
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                        | wgpu::TextureUsages::TEXTURE_BINDING,
                    view_formats: &[],
                })
                .create_view(&Default::default())
        };
        let source_view = texture("glint floor source", HDR_FORMAT);
        let lights_buffer = wgpu::util::DeviceExt::create_buffer_init(
            device,
            &wgpu::util::BufferInitDescriptor {
                label: Some("glint floor lights"),
                contents: bytemuck::cast_slice(&light_data(scene)),
                usage: wgpu::BufferUsages::UNIFORM,
            },
        );
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("glint floor"),
            layout: &layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&source_view),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: lights_buffer.as_entire_binding(),
                },
            ],
        });
        Some(Self {
            copy: pipeline("fs_copy"),
            lights: pipeline("fs_lights"),
            lights_uniform: pipeline("fs_lights_uniform"),
            copy_output: pipeline_to("fs_copy", OUTPUT_FORMAT),
            output: texture("glint floor output", OUTPUT_FORMAT),
            bind_group,
            target: texture("glint floor target", HDR_FORMAT),
            timer: GpuTimer::new(device, &ctx.queue),
        })
    }

    /// Runs each floor pass once and returns their GPU times.
    pub fn measure(&mut self, ctx: &GpuContext) -> FloorTimes {
        let mut encoder = ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("glint floor"),
            });
        self.timer.begin_frame();
        for (name, pipeline, target) in [
            ("copy", &self.copy, &self.target),
            ("lights", &self.lights, &self.target),
            ("lights uniform", &self.lights_uniform, &self.target),
            ("copy output", &self.copy_output, &self.output),
        ] {
            let mut pass = color_pass(&mut encoder, name, target, self.timer.pass(name));
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, &self.bind_group, &[]);
            pass.draw(0..3, 0..1);
        }
        self.timer.resolve(&mut encoder);
        ctx.queue.submit([encoder.finish()]);
        let times = self.timer.read(&ctx.device);
        let ms = |name: &str| {
            times
                .iter()
                .find(|t| t.pass == name)
                .map_or(f64::NAN, |t| t.gpu_ms)
        };
        FloorTimes {
            copy_ms: ms("copy"),
            lights_ms: ms("lights"),
            lights_uniform_ms: ms("lights uniform"),
            copy_output_ms: ms("copy output"),
        }
    }
}
