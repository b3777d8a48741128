//! The renderer: snapshot in, frames out. `render` takes a [`RenderScene`], builds or reuses each
//! camera's [`FramePlan`], records the passes it lists and submits once.

use std::collections::{HashMap, HashSet};
use std::sync::Arc;

use glint_scene::{HdrImage, RenderScene};
use hecs::Entity;

use crate::context::GpuContext;
use crate::error::RenderError;
use crate::lit::{DrawList, LitBindings, LitPass, MaterialTable};
use crate::mesh_cache::MeshCache;
use crate::plan::{FramePlan, PassKind, PlanKey, TargetDesc, TargetRole};
use crate::post::runner::{PassBinding, PostRunner};
use crate::post::{ParamContext, uniforms};
use crate::readback::read_texture;
use crate::timing::{GpuTimer, PassTiming};

/// One camera's rendered frame: its plan and, when GPU timing is on, each pass's GPU time.
/// The pixels stay on the GPU until [`Renderer::read_output`] asks for them.
#[derive(Clone, Debug)]
pub struct Frame {
    pub camera: Entity,
    pub frame_index: u64,
    pub plan: Arc<FramePlan>,
    pub timings: Vec<PassTiming>,
}

impl Frame {
    pub fn gpu_ms(&self) -> f64 {
        self.timings.iter().map(|t| t.gpu_ms).sum()
    }
}

/// Counts of what the renderer holds on the GPU, for tests and the inspector.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RendererStats {
    pub meshes: usize,
    pub materials: usize,
    pub lit_pipelines: usize,
    pub cameras: usize,
    /// Post-process pipelines built (fused variants and neighbourhood passes).
    pub post_pipelines: usize,
    /// Plans built since the renderer was created (a steady scene builds each camera's once).
    pub plans_built: u64,
}

struct Target {
    texture: wgpu::Texture,
    view: wgpu::TextureView,
}

fn create_target(device: &wgpu::Device, desc: &TargetDesc) -> Target {
    let usage = match desc.role {
        TargetRole::SceneDepth if desc.sampled => {
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING
        }
        TargetRole::SceneDepth => wgpu::TextureUsages::RENDER_ATTACHMENT,
        _ => {
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC
        }
    };
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(desc.name),
        size: wgpu::Extent3d {
            width: desc.size.x,
            height: desc.size.y,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: desc.format,
        usage,
        view_formats: &[],
    });
    let view = texture.create_view(&Default::default());
    Target { texture, view }
}

/// One camera's GPU state, kept across frames and rebuilt only when its plan changes.
struct CameraState {
    plan: Arc<FramePlan>,
    /// Textures by role, with the description they were made from (reused across plans when
    /// the description is unchanged).
    targets: HashMap<TargetRole, (TargetDesc, Target)>,
    lit: LitBindings,
    /// One per post pass of the plan, in order.
    post: Vec<PassBinding>,
}

impl CameraState {
    fn target(&self, role: TargetRole) -> &Target {
        &self.targets[&role].1
    }

    fn view(&self, index: usize) -> &wgpu::TextureView {
        &self.target(self.plan.targets[index].role).view
    }
}

pub struct Renderer {
    ctx: GpuContext,
    meshes: MeshCache,
    materials: MaterialTable,
    lit: LitPass,
    post: PostRunner,
    cameras: HashMap<Entity, CameraState>,
    warned: HashSet<(Entity, &'static str)>,
    timer: Option<GpuTimer>,
    plans_built: u64,
}

impl Renderer {
    /// A renderer without a window, on the adapter [`GpuContext::headless`] picks.
    pub fn headless() -> Result<Self, RenderError> {
        Ok(Self::new(GpuContext::headless()?))
    }

    pub fn new(ctx: GpuContext) -> Self {
        let device = &ctx.device;
        Self {
            meshes: MeshCache::default(),
            materials: MaterialTable::new(device),
            lit: LitPass::new(device),
            post: PostRunner::new(device),
            cameras: HashMap::new(),
            warned: HashSet::new(),
            timer: None,
            plans_built: 0,
            ctx,
        }
    }

    pub fn context(&self) -> &GpuContext {
        &self.ctx
    }

    pub fn adapter_name(&self) -> String {
        self.ctx.adapter_name()
    }

    /// Turns per-pass GPU timing on or off; returns whether it is on (the adapter may lack
    /// timestamp queries). With timing on, `render` waits for the GPU to fill [`Frame::timings`].
    pub fn set_gpu_timing(&mut self, on: bool) -> bool {
        self.timer =
            (on && self.ctx.timestamps).then(|| GpuTimer::new(&self.ctx.device, &self.ctx.queue));
        self.timer.is_some()
    }

    pub fn stats(&self) -> RendererStats {
        RendererStats {
            meshes: self.meshes.len(),
            materials: self.materials.len(),
            lit_pipelines: self.lit.pipeline_count(),
            cameras: self.cameras.len(),
            post_pipelines: self.post.pipeline_count(),
            plans_built: self.plans_built,
        }
    }

    fn check_size(&self, size: glam::UVec2) -> Result<(), RenderError> {
        let limit = self.ctx.device.limits().max_texture_dimension_2d;
        if size.x == 0 || size.y == 0 {
            return Err(RenderError::ZeroSize {
                width: size.x,
                height: size.y,
            });
        }
        if size.x > limit || size.y > limit {
            return Err(RenderError::TooLarge {
                width: size.x,
                height: size.y,
                limit,
            });
        }
        Ok(())
    }

    /// Renders every camera of `scene` and returns one [`Frame`] per camera, in camera order.
    pub fn render(&mut self, scene: &RenderScene) -> Result<Vec<Frame>, RenderError> {
        for camera in &scene.cameras {
            self.check_size(camera.camera.size)?;
        }
        for skipped in &scene.skipped {
            if self.warned.insert((skipped.entity, skipped.reason)) {
                log::warn!(
                    "glint: entity {:?} is not rendered: {}",
                    skipped.entity,
                    skipped.reason
                );
            }
        }

        let device = &self.ctx.device;
        let queue = &self.ctx.queue;
        self.meshes.sync(device, scene);
        let list = DrawList::new(scene, &mut self.materials, &self.ctx);

        // Cameras that left the scene free their targets.
        let live: HashSet<Entity> = scene.cameras.iter().map(|c| c.entity).collect();
        self.cameras.retain(|e, _| live.contains(e));

        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("glint frame"),
        });
        if let Some(timer) = &mut self.timer {
            timer.begin_frame();
        }
        let mut frames = Vec::with_capacity(scene.cameras.len());
        for view in &scene.cameras {
            let key = PlanKey::of(view, scene);
            let rebuild = self.cameras.get(&view.entity).is_none_or(|s| s.plan.key != key);
            if rebuild {
                let plan = Arc::new(FramePlan::build(key, &view.camera.post));
                self.plans_built += 1;
                let old = self.cameras.remove(&view.entity);
                let (mut old_targets, lit) = match old {
                    Some(s) => (s.targets, s.lit),
                    None => (HashMap::new(), LitBindings::new(device)),
                };
                // Keep every texture whose description did not change; make the rest.
                let targets: HashMap<_, _> = plan
                    .targets
                    .iter()
                    .map(|desc| {
                        let reused = old_targets.remove(&desc.role).filter(|(d, _)| d == desc);
                        let entry = reused.unwrap_or_else(|| (desc.clone(), create_target(device, desc)));
                        (desc.role, entry)
                    })
                    .collect();
                let mut state = CameraState {
                    plan: plan.clone(),
                    targets,
                    lit,
                    post: Vec::new(),
                };
                for pass in &plan.passes {
                    if let PassKind::Post(p) = &pass.kind {
                        let inputs: Vec<&wgpu::TextureView> = p.inputs.iter().map(|&i| state.view(i)).collect();
                        let format = plan.targets[p.output].format;
                        let binding = self.post.bind(device, queue, p, &view.camera.post, &inputs, format);
                        state.post.push(binding);
                    }
                }
                self.cameras.insert(view.entity, state);
            }
            let state = self.cameras.get_mut(&view.entity).expect("inserted above");
            let plan = state.plan.clone();
            state
                .lit
                .write(&self.ctx, &self.lit, &self.materials, scene, view, &list);

            let mut post_index = 0;
            for pass in &plan.passes {
                let timestamps = self.timer.as_mut().and_then(|t| t.pass(pass.name));
                match &pass.kind {
                    PassKind::Lit { variants } => {
                        self.lit.prepare(device, variants);
                        let clear = view.camera.clear_color.as_dvec3() * exposure_scale(view.camera.exposure);
                        state.lit.encode(
                            &mut encoder,
                            &self.lit,
                            &self.meshes.meshes,
                            &list.batches,
                            &state.target(TargetRole::SceneColor).view,
                            &state.target(TargetRole::SceneDepth).view,
                            clear,
                            timestamps,
                        );
                    }
                    PassKind::Post(p) => {
                        let cx = ParamContext {
                            stack: &view.camera.post,
                            camera: &view.camera,
                            frame: scene.time.frame,
                            out_size: plan.targets[p.output].size,
                            in_size: plan.targets[p.inputs[0]].size,
                        };
                        self.post.encode(
                            queue,
                            &mut encoder,
                            &state.post[post_index],
                            &uniforms(p, &cx),
                            state.view(p.output),
                            timestamps,
                        );
                        post_index += 1;
                    }
                }
            }
            frames.push(Frame {
                camera: view.entity,
                frame_index: scene.time.frame,
                plan,
                timings: Vec::new(),
            });
        }
        if let Some(timer) = &self.timer {
            timer.resolve(&mut encoder);
        }
        let used_luts: HashSet<u64> = self
            .cameras
            .values()
            .flat_map(|s| s.plan.passes.iter())
            .filter_map(|p| match &p.kind {
                PassKind::Post(p) => Some(p.luts.iter().map(|l| l.id())),
                _ => None,
            })
            .flatten()
            .collect();
        self.post.retain_luts(&used_luts);
        queue.submit([encoder.finish()]);

        if let Some(timer) = &self.timer {
            let mut timings = timer.read(device).into_iter();
            for frame in &mut frames {
                frame.timings = timings.by_ref().take(frame.plan.passes.len()).collect();
            }
        }
        Ok(frames)
    }

    /// Blocks until all submitted work is done (benchmarks time whole frames with it).
    pub fn wait_idle(&self) {
        let _ = self.ctx.device.poll(wgpu::PollType::wait_indefinitely());
    }

    fn state(&self, camera: Entity) -> Result<&CameraState, RenderError> {
        self.cameras
            .get(&camera)
            .ok_or(RenderError::UnknownCamera(camera))
    }

    /// The camera's final output texture (8-bit sRGB), e.g. to present or copy.
    pub fn output_texture(&self, camera: Entity) -> Result<&wgpu::Texture, RenderError> {
        Ok(&self.state(camera)?.target(TargetRole::Output).texture)
    }

    /// Reads the camera's last output back as an sRGB RGBA8 image.
    pub fn read_output(&self, camera: Entity) -> Result<image::RgbaImage, RenderError> {
        let texture = self.output_texture(camera)?;
        let bytes = read_texture(&self.ctx.device, &self.ctx.queue, texture)?;
        image::RgbaImage::from_raw(texture.width(), texture.height(), bytes)
            .ok_or_else(|| RenderError::Readback("output size mismatch".into()))
    }

    /// Reads the camera's last HDR scene colour (linear, × 2^exposure, before the post stack).
    pub fn read_scene_color(&self, camera: Entity) -> Result<HdrImage, RenderError> {
        let texture = &self.state(camera)?.target(TargetRole::SceneColor).texture;
        let bytes = read_texture(&self.ctx.device, &self.ctx.queue, texture)?;
        let halves: &[half::f16] = bytemuck::cast_slice(&bytes);
        let pixels = halves
            .chunks_exact(4)
            .map(|c| [c[0].to_f32(), c[1].to_f32(), c[2].to_f32(), c[3].to_f32()])
            .collect();
        Ok(HdrImage {
            width: texture.width(),
            height: texture.height(),
            pixels,
        })
    }
}

/// 2^stops, with non-finite exposure treated as 0 stops.
pub fn exposure_scale(stops: f32) -> f64 {
    if stops.is_finite() {
        (stops as f64).clamp(-64.0, 64.0).exp2()
    } else {
        1.0
    }
}
