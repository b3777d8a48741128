//! The renderer: snapshot in, frames out. `render` takes a [`RenderScene`], builds or reuses each
//! camera's [`FramePlan`], records the passes it lists and submits once.

use std::collections::{HashMap, HashSet};
use std::sync::Arc;

use glint_scene::{HdrImage, RenderScene};
use hecs::Entity;

use crate::camera_pass::{
    BindContext, CameraPass, CameraTargets, FrameInputs, PassStats, Recorder, Recycled,
    SceneInputs, SharedPipelines, bind_passes, create_target,
};
use crate::context::GpuContext;
use crate::depth_writer::DepthWriter;
use crate::error::RenderError;
use crate::frame_lights::FrameLights;
use crate::lit::{CameraDraws, DrawTable, JointTable, LitPass, MaterialTable};
use crate::mesh_cache::MeshCache;
use crate::plan::{FramePlan, PlanKey, TargetRole};
use crate::post::runner::PostRunner;
use crate::readback::{read_texture, upload_2d};
use crate::texture_cache::TextureCache;
use crate::timing::{GpuTimer, LitStatistics, PassTiming};

/// One camera's rendered frame: its plan and, when GPU timing is on, each pass's GPU time.
/// The pixels stay on the GPU until [`Renderer::read_output`] asks for them.
#[derive(Clone, Debug)]
pub struct Frame {
    /// The camera entity.
    pub camera: Entity,
    /// The frame index it was rendered at (the scene's `time.frame`, or `render_image`'s).
    pub frame_index: u64,
    /// The plan it was rendered with.
    pub plan: Arc<FramePlan>,
    /// Each timed pass's GPU time, in pass order (empty while GPU timing is off).
    pub timings: Vec<PassTiming>,
    /// Objects the lit pass drew, and those frustum culling left out.
    pub drawn: u32,
    /// Objects frustum culling left out.
    pub culled: u32,
    /// Caster instances the shadow pass drew, summed over the shadow map's squares (each
    /// caster goes only into the squares whose frustum it reaches); 0 without shadows.
    pub shadow_casters: u32,
    /// The instances it would have drawn with every caster in every square.
    pub shadow_casters_unculled: u32,
    /// Fragment shader invocations of the lit pass, with [`Renderer::set_lit_statistics`] on.
    pub lit_fragments: Option<u64>,
    /// How the point and spot lights fell into the view's clusters, where they were culled
    /// per cluster ([`Renderer::set_light_clusters`]).
    pub light_clusters: Option<crate::lit::ClusterStats>,
}

impl Frame {
    /// The total GPU time of its timed passes, in milliseconds.
    pub fn gpu_ms(&self) -> f64 {
        self.timings.iter().map(|t| t.gpu_ms).sum()
    }
}

/// Counts of what the renderer holds on the GPU, for tests and the inspector.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RendererStats {
    /// Meshes resident on the GPU.
    pub meshes: usize,
    /// Distinct materials in the material table.
    pub materials: usize,
    /// Lit-pass pipelines built.
    pub lit_pipelines: usize,
    /// Material textures resident on the GPU.
    pub textures: usize,
    /// Cameras whose GPU state (plan, targets, bindings) is kept.
    pub cameras: usize,
    /// Post-process pipelines built (fused variants and neighbourhood passes).
    pub post_pipelines: usize,
    /// Plans built since the renderer was created (a steady scene builds each camera's once).
    pub plans_built: u64,
    /// Camera targets allocated since the renderer was created.
    pub textures_created: u64,
    /// Frames that re-derived the draws' batches and material table: once, and again only
    /// when a draw was added, removed or reordered, or its mesh, material, mirroring or
    /// skinning changed (motion alone re-derives nothing).
    pub draw_tables_built: u64,
    /// Frames whose draws the renderer compared with its draw table, one by one, because the
    /// snapshot's revision was not the one it knows (`glint_scene::Draws::revision`): a
    /// snapshot `extract_into` kept, whose draws only moved, is trusted without a comparison.
    pub draw_tables_compared: u64,
}

/// One camera's GPU state, kept across frames and rebuilt only when its plan changes.
struct CameraState {
    plan: Arc<FramePlan>,
    /// Textures by role (reused across plans where the description is unchanged).
    targets: CameraTargets,
    /// One per pass of the plan, in order, bound to the targets.
    passes: Vec<Box<dyn CameraPass>>,
    /// History targets hold a previous output of this camera at this size.
    history_valid: bool,
    /// The frame index this camera last rendered (from a scene), so that a history effect
    /// adapts over the fixed steps since then, not once per render.
    last_frame: Option<u64>,
}

impl CameraState {
    fn target(&self, role: TargetRole) -> &wgpu::Texture {
        &self
            .targets
            .get(role)
            .expect("a target of the plan")
            .1
            .texture
    }

    /// Writes this frame's buffers of every pass, then records them; returns what the passes
    /// reported and how many were timed.
    fn run(&mut self, inputs: &FrameInputs, mut recorder: Recorder) -> (PassStats, usize) {
        let mut stats = PassStats::default();
        for pass in &mut self.passes {
            pass.write(inputs, &mut stats);
        }
        for (desc, pass) in self.plan.passes.iter().zip(&self.passes) {
            recorder.begin(desc.name);
            pass.encode(inputs, &mut recorder);
        }
        (stats, recorder.timed())
    }
}

/// Glint's renderer: GPU caches of meshes, materials and textures, and each camera's plan,
/// targets and bindings, kept from frame to frame.
///
/// It renders a [`RenderScene`] snapshot (see `glint_scene::extract`) for every camera in it;
/// `glint::Headless` wraps the world, the clock and a renderer for the usual case.
///
/// ```no_run
/// use glint_render::Renderer;
/// use glint_scene::{Camera, DirectionalLight, Material, Mesh, MeshData, Time, Transform};
/// use glint_scene::{extract, glam::Vec3, hecs::World};
///
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let mut world = World::new();
/// world.spawn((Transform::IDENTITY, Mesh::new(MeshData::cube()), Material::default()));
/// world.spawn((DirectionalLight::default(),));
/// let eye = Transform::looking_at(Vec3::new(2.0, 2.0, 3.0), Vec3::ZERO, Vec3::Y);
/// world.spawn((Camera::default().with_size(320, 180), eye));
///
/// let mut renderer = Renderer::headless()?; // the best adapter, no window
/// let frames = renderer.render(&extract(&world, &Time::default()))?;
/// println!("{}", frames[0].plan); // passes and targets; GPU times where the adapter has them
/// renderer.read_output(frames[0].camera)?.save("cube.png")?; // sRGB RGBA8
/// # Ok(())
/// # }
/// ```
pub struct Renderer {
    ctx: GpuContext,
    meshes: MeshCache,
    materials: MaterialTable,
    joints: JointTable,
    morphs: crate::lit::MorphTable,
    /// The draws' batches and material indices, kept while the draws' makeup is unchanged.
    draw_table: DrawTable,
    /// Each camera's culled, ordered instances in turn (kept to reuse its memory).
    visible: CameraDraws,
    maps: TextureCache,
    /// Each pass kind's pipelines, shared by the cameras (made with the first plan that needs
    /// them).
    pipelines: SharedPipelines,
    cameras: HashMap<Entity, CameraState>,
    warned: HashSet<(Entity, &'static str)>,
    timer: Option<GpuTimer>,
    lit_stats: Option<LitStatistics>,
    depth_writer: Option<DepthWriter>,
    /// The environment's prefiltered copy and its samplers (made with the first environment).
    environment: Option<crate::environment::EnvironmentCache>,
    fuse_post: bool,
    scene_color_readable: bool,
    front_to_back: bool,
    light_clusters: Option<crate::lit::ClusterGrid>,
    textures_created: u64,
    plans_built: u64,
}

impl Renderer {
    /// A renderer without a window, on the adapter [`GpuContext::headless`] picks.
    pub fn headless() -> Result<Self, RenderError> {
        Ok(Self::new(GpuContext::headless()?))
    }

    /// A renderer on `ctx`, with empty caches and no camera yet.
    pub fn new(ctx: GpuContext) -> Self {
        let device = &ctx.device;
        let anisotropic = ctx
            .adapter
            .get_downlevel_capabilities()
            .flags
            .contains(wgpu::DownlevelFlags::ANISOTROPIC_FILTERING);
        // llvmpipe (Mesa 22.3) ignores mirrored repeat on its anisotropic path: a mirrored
        // texture is clamped there (measured against the reference: 23 steps off at the
        // mirror, 1 without anisotropy). Software adapters get trilinear mirrored samplers.
        let mirror_safe = ctx.adapter.get_info().device_type != wgpu::DeviceType::Cpu;
        let maps = TextureCache::new(device, &ctx.queue, anisotropic, mirror_safe);
        Self {
            meshes: MeshCache::default(),
            materials: MaterialTable::new(device),
            joints: JointTable::new(device),
            morphs: crate::lit::MorphTable::new(device),
            draw_table: DrawTable::default(),
            visible: CameraDraws::default(),
            maps,
            pipelines: SharedPipelines::default(),
            cameras: HashMap::new(),
            warned: HashSet::new(),
            timer: None,
            lit_stats: None,
            depth_writer: None,
            environment: None,
            fuse_post: true,
            scene_color_readable: false,
            front_to_back: true,
            light_clusters: Some(crate::lit::ClusterGrid::default()),
            textures_created: 0,
            plans_built: 0,
            ctx,
        }
    }

    /// The GPU context it renders with.
    pub fn context(&self) -> &GpuContext {
        &self.ctx
    }

    /// The adapter's name and backend ([`GpuContext::adapter_name`]).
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

    /// Counting the lit pass's fragment shader invocations per frame ([`Frame::lit_fragments`]),
    /// where the adapter offers pipeline statistics; returns whether counting is on. Each frame
    /// then waits for the GPU.
    pub fn set_lit_statistics(&mut self, on: bool) -> bool {
        self.lit_stats =
            (on && self.ctx.pipeline_statistics).then(|| LitStatistics::new(&self.ctx.device));
        self.lit_stats.is_some()
    }

    /// Opaque draws front to back (on by default), so early depth testing rejects hidden
    /// fragments before they are shaded. Off, back to front: for measuring what the order buys.
    pub fn set_front_to_back(&mut self, on: bool) {
        self.front_to_back = on;
    }

    /// The grid point and spot lights are culled on ([`crate::lit::ClusterGrid::default`] by
    /// default): each fragment shades only the lights whose bounds reach its cluster of the
    /// view. `None`: every fragment loops over every light, the same sum in the same order
    /// (for measuring what the clusters buy and for checking that they change nothing).
    pub fn set_light_clusters(&mut self, grid: Option<crate::lit::ClusterGrid>) {
        self.light_clusters = grid;
    }

    /// Fusion of consecutive per-pixel effects (on by default). Off, each effect runs as its own
    /// pass: for benchmarks and for checking that fusion changes nothing.
    pub fn set_post_fusion(&mut self, on: bool) {
        self.fuse_post = on;
    }

    /// Keeps each frame's HDR scene colour in a target, for [`Renderer::read_scene_color`]
    /// (off by default). Off, a camera whose stack is per-pixel only has its lit pass close the
    /// frame: the output is written directly and there is no scene colour to read.
    pub fn set_scene_color_readable(&mut self, on: bool) {
        self.scene_color_readable = on;
    }

    /// Whether frames keep their HDR scene colour readable
    /// ([`Renderer::set_scene_color_readable`]).
    pub fn scene_color_readable(&self) -> bool {
        self.scene_color_readable
    }

    /// Counts of what it holds on the GPU now.
    pub fn stats(&self) -> RendererStats {
        RendererStats {
            meshes: self.meshes.len(),
            materials: self.materials.len(),
            lit_pipelines: self
                .pipelines
                .get::<LitPass>()
                .map_or(0, LitPass::pipeline_count),
            textures: self.maps.len(),
            cameras: self.cameras.len(),
            post_pipelines: self
                .pipelines
                .get::<PostRunner>()
                .map_or(0, PostRunner::pipeline_count)
                + self
                    .pipelines
                    .get::<crate::ambient_occlusion::OcclusionPass>()
                    .map_or(0, |o| o.pipeline_count()),
            plans_built: self.plans_built,
            textures_created: self.textures_created,
            draw_tables_built: self.draw_table.rebuilds(),
            draw_tables_compared: self.draw_table.comparisons(),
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

        if let Some(environment) = &scene.environment {
            let cache = self
                .environment
                .get_or_insert_with(|| crate::environment::EnvironmentCache::new(&self.ctx.device));
            cache.prepare(&self.ctx, environment);
        }

        let device = &self.ctx.device;
        // What the draws' batches, materials and resident meshes and maps are derived from
        // changes rarely: a frame where things only moved skips it all.
        let mut table = std::mem::take(&mut self.draw_table);
        let rebuilt = table.changed(scene);
        if rebuilt {
            self.meshes.sync(device, scene);
            self.maps.sync(
                device,
                &self.ctx.queue,
                scene.draws.iter().map(|d| &d.material),
            );
            table.rebuild(scene, &mut self.materials, &self.ctx);
        }
        let tables = (&mut self.joints, &mut self.morphs);
        let list = table.list(scene, tables, &self.meshes, &self.ctx, rebuilt);

        // Which lights cast shadows, where their maps sit and the slot order: once per frame.
        let frame_lights = FrameLights::of(scene);

        // Cameras that left the scene free their targets.
        let live: HashSet<Entity> = scene.cameras.iter().map(|c| c.entity).collect();
        self.cameras.retain(|e, _| live.contains(e));

        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("glint frame"),
        });
        if let Some(timer) = &mut self.timer {
            timer.begin_frame();
        }
        if let Some(stats) = &mut self.lit_stats {
            stats.begin_frame();
        }
        let mut frames = Vec::with_capacity(scene.cameras.len());
        let mut timed = Vec::with_capacity(scene.cameras.len());
        for view in &scene.cameras {
            let asked = view.camera.msaa_samples();
            let msaa = self.ctx.msaa_samples(asked);
            if msaa < asked && self.warned.insert((view.entity, "msaa")) {
                log::warn!(
                    "glint: camera {:?} asks for {asked}× MSAA; this adapter offers {:?}, so it renders with {msaa}×",
                    view.entity,
                    self.ctx.msaa_counts
                );
            }
            let key = PlanKey::of(
                view,
                scene,
                list.groups,
                self.fuse_post,
                self.scene_color_readable,
                msaa,
                (&frame_lights, self.light_clusters),
            );
            let plan = self.prepare_camera(view.entity, key, &view.camera.post);
            let mut visible = std::mem::take(&mut self.visible);
            visible.update(&list, view, &self.meshes, self.front_to_back);
            let state = self.cameras.get_mut(&view.entity).expect("prepared above");
            let history_valid = state.history_valid && !view.cut;
            state.history_valid = true;
            // The fixed steps since this camera's last frame: none for a repeat of one, many
            // where a window renders less often than the simulation steps.
            let steps = state
                .last_frame
                .map_or(0, |last| scene.time.frame.saturating_sub(last));
            state.last_frame = Some(scene.time.frame);
            let inputs = FrameInputs {
                ctx: &self.ctx,
                shared: &self.pipelines,
                camera: &view.camera,
                frame: scene.time.frame,
                history_valid,
                elapsed: steps as f64 * scene.time.dt(),
                scene: Some(SceneInputs {
                    scene,
                    view,
                    list: &list,
                    visible: &visible,
                    lights: &frame_lights,
                    materials: &self.materials,
                    joints: &self.joints,
                    morphs: &self.morphs,
                    meshes: &self.meshes,
                    maps: &self.maps,
                    environment: self.environment.as_ref(),
                }),
            };
            let recorder =
                Recorder::new(&mut encoder, self.timer.as_mut(), self.lit_stats.as_mut());
            let (stats, passes_timed) = state.run(&inputs, recorder);
            timed.push(passes_timed);
            let light_clusters = stats.light_clusters;
            if let Some(stats) = light_clusters.filter(|s| s.overflowed > 0)
                && self.warned.insert((view.entity, "clusters"))
            {
                log::warn!(
                    "glint: camera {:?}: {} of {} light clusters are reached by more than {} lights and shade every light instead (slower, not wrong); the most in one cluster is {}",
                    view.entity,
                    stats.overflowed,
                    stats.clusters(),
                    crate::lit::clusters::MAX_CLUSTER_LIGHTS,
                    stats.max_lights
                );
            }
            frames.push(Frame {
                camera: view.entity,
                frame_index: scene.time.frame,
                plan,
                timings: Vec::new(),
                lit_fragments: None,
                drawn: visible.drawn(),
                culled: visible.culled,
                shadow_casters: stats.shadow_casters.0,
                shadow_casters_unculled: stats.shadow_casters.1,
                light_clusters,
            });
            self.visible = visible;
        }
        self.draw_table = table;
        self.finish(encoder, &mut frames, &timed);
        Ok(frames)
    }

    /// Builds the camera's plan and GPU state when its key changed (reusing every target whose
    /// description is unchanged) and returns the plan.
    fn prepare_camera(
        &mut self,
        entity: Entity,
        key: PlanKey,
        stack: &glint_scene::PostStack,
    ) -> Arc<FramePlan> {
        if let Some(state) = self.cameras.get(&entity).filter(|s| s.plan.key == key) {
            return state.plan.clone();
        }
        let plan = Arc::new(FramePlan::build(key, stack));
        self.plans_built += 1;
        let mut recycled = Recycled::default();
        let (mut old_targets, mut history_valid, last_frame) = match self.cameras.remove(&entity) {
            Some(s) => {
                for pass in s.passes {
                    pass.recycle(&mut recycled);
                }
                (s.targets, s.history_valid, s.last_frame)
            }
            None => (CameraTargets::default(), false, None),
        };
        let mut targets = CameraTargets::default();
        for desc in &plan.targets {
            let reused = old_targets.0.remove(&desc.role).filter(|(d, _)| d == desc);
            let entry = reused.unwrap_or_else(|| {
                self.textures_created += 1;
                if desc.persistent {
                    history_valid = false;
                }
                (desc.clone(), create_target(&self.ctx.device, desc))
            });
            targets.0.insert(desc.role, entry);
        }
        let passes = bind_passes(
            &plan,
            &mut BindContext {
                ctx: &self.ctx,
                plan: &plan,
                targets: &targets,
                maps_layout: &self.maps.layout,
                shared: &mut self.pipelines,
                generation: self.plans_built,
            },
            recycled,
        );
        self.cameras.insert(
            entity,
            CameraState {
                plan: plan.clone(),
                targets,
                passes,
                history_valid,
                last_frame,
            },
        );
        plan
    }

    /// How many times an environment was prefiltered (0 for scenes without one).
    pub fn environment_prefilters(&self) -> u64 {
        self.environment.as_ref().map_or(0, |e| e.prefilters())
    }

    /// Submits the frame, frees unused LUTs and fills the frames' GPU timings (`timed[i]`
    /// passes were timed for frame i).
    fn finish(&mut self, mut encoder: wgpu::CommandEncoder, frames: &mut [Frame], timed: &[usize]) {
        if let Some(timer) = &self.timer {
            timer.resolve(&mut encoder);
        }
        if let Some(stats) = &self.lit_stats {
            stats.resolve(&mut encoder);
        }
        let used_luts: HashSet<u64> = self
            .cameras
            .values()
            .flat_map(|s| s.plan.luts())
            .map(|l| l.id())
            .collect();
        if let Some(post) = self.pipelines.get_mut::<PostRunner>() {
            post.retain_luts(&used_luts);
        }
        self.ctx.queue.submit([encoder.finish()]);

        if let Some(timer) = &self.timer {
            let mut timings = timer.read(&self.ctx.device).into_iter();
            for (frame, &n) in frames.iter_mut().zip(timed) {
                frame.timings = timings.by_ref().take(n).collect();
            }
        }
        if let Some(stats) = &self.lit_stats {
            // One query per camera with a lit pass, in camera order.
            let counts = stats.read(&self.ctx.device);
            for (frame, count) in frames.iter_mut().zip(counts) {
                frame.lit_fragments = Some(count);
            }
        }
    }

    /// Runs `camera`'s post stack on a given image instead of a rendered scene: `color` is the
    /// linear HDR scene colour (rounded to f16 on upload, like the lit pass's target) and `depth`
    /// the reverse-Z depth per pixel (effects that read depth need it). `key` names the camera
    /// state to use (any entity; its targets are kept for the next call).
    pub fn render_image(
        &mut self,
        key: Entity,
        camera: &glint_scene::Camera,
        color: &HdrImage,
        depth: Option<&[f32]>,
        frame: u64,
    ) -> Result<Frame, RenderError> {
        let size = glam::UVec2::new(color.width, color.height);
        self.check_size(size)?;
        if let Some(depth) = depth
            && depth.len() != color.pixels.len()
        {
            return Err(RenderError::BadInput(format!(
                "depth has {} values for {} pixels",
                depth.len(),
                color.pixels.len()
            )));
        }
        let mut camera = camera.clone();
        camera.size = size;
        let plan_key = PlanKey::new(
            size,
            Default::default(),
            Default::default(),
            &camera.post,
            self.fuse_post,
        );
        let plan = self.prepare_camera(key, plan_key, &camera.post);
        let state = &self.cameras[&key];
        let halves: Vec<half::f16> = color
            .pixels
            .iter()
            .flatten()
            .map(|&v| half::f16::from_f32(v))
            .collect();
        upload_2d(
            &self.ctx.queue,
            state.target(TargetRole::SceneColor),
            bytemuck::cast_slice(&halves),
            8,
        );
        let mut encoder = self.ctx.device.create_command_encoder(&Default::default());
        if let Some(depth) = depth {
            let target = state
                .targets
                .view(TargetRole::SceneDepth)
                .expect("an image's plan has a scene depth");
            self.depth_writer
                .get_or_insert_with(|| DepthWriter::new(&self.ctx.device))
                .write(&self.ctx, &mut encoder, target, size, depth);
        }
        if let Some(timer) = &mut self.timer {
            timer.begin_frame();
        }
        let state = self.cameras.get_mut(&key).expect("prepared above");
        let history_valid = state.history_valid;
        state.history_valid = true;
        let inputs = FrameInputs {
            ctx: &self.ctx,
            shared: &self.pipelines,
            camera: &camera,
            frame,
            history_valid,
            elapsed: 0.0,
            scene: None,
        };
        let recorder = Recorder::new(&mut encoder, self.timer.as_mut(), None);
        let (_, timed) = state.run(&inputs, recorder);
        let mut frames = [Frame {
            camera: key,
            frame_index: frame,
            plan,
            timings: Vec::new(),
            lit_fragments: None,
            drawn: 0,
            culled: 0,
            shadow_casters: 0,
            shadow_casters_unculled: 0,
            light_clusters: None,
        }];
        self.finish(encoder, &mut frames, &[timed]);
        let [frame] = frames;
        Ok(frame)
    }

    /// Reads any HDR or data target of the camera's last frame (scene colour, a ping target, a
    /// bloom level, auto exposure's exposure, SMAA's weights…) as f32.
    pub fn read_target(&self, camera: Entity, role: TargetRole) -> Result<HdrImage, RenderError> {
        read_hdr(&self.ctx, self.readable(camera, role)?)
    }

    /// The camera's single-sample target of `role`, or why it cannot be read back.
    fn readable(&self, camera: Entity, role: TargetRole) -> Result<&wgpu::Texture, RenderError> {
        let state = self.state(camera)?;
        let (desc, target) = state
            .targets
            .get(role)
            .ok_or_else(|| RenderError::Readback(format!("the plan has no {role:?} target")))?;
        if desc.samples > 1 {
            return Err(RenderError::Readback(format!(
                "{role:?} is multisampled ({}×): read its resolved target",
                desc.samples
            )));
        }
        Ok(&target.texture)
    }

    /// Reads the depth target of the camera's last frame (reverse-Z: 1 at near, 0 at far). With
    /// MSAA there is one only where an effect reads depth (the resolve pass writes it).
    pub fn read_depth(&self, camera: Entity) -> Result<Vec<f32>, RenderError> {
        let texture = self.readable(camera, TargetRole::SceneDepth)?;
        let bytes = read_texture(&self.ctx.device, &self.ctx.queue, texture)?;
        Ok(bytemuck::cast_slice(&bytes).to_vec())
    }

    /// Reads the ambient occlusion of the camera's last frame (visibility 0–1 per texel of the
    /// occlusion target, rows top to bottom) and its size; an error where its plan has none.
    pub fn read_ambient_occlusion(
        &self,
        camera: Entity,
    ) -> Result<(glam::UVec2, Vec<f32>), RenderError> {
        let texture = self.readable(camera, TargetRole::Occlusion)?;
        let bytes = read_texture(&self.ctx.device, &self.ctx.queue, texture)?;
        let size = glam::UVec2::new(texture.width(), texture.height());
        Ok((size, bytes.iter().map(|&b| f32::from(b) / 255.0).collect()))
    }

    /// Reads the depth prepass's depth of the camera's last frame (reverse-Z), where its plan
    /// has ambient occlusion.
    pub fn read_prepass_depth(&self, camera: Entity) -> Result<Vec<f32>, RenderError> {
        let texture = self.readable(camera, TargetRole::PrepassDepth)?;
        let bytes = read_texture(&self.ctx.device, &self.ctx.queue, texture)?;
        Ok(bytemuck::cast_slice(&bytes).to_vec())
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
        self.readable(camera, TargetRole::Output)
    }

    /// Reads the camera's last output back as an sRGB RGBA8 image.
    pub fn read_output(&self, camera: Entity) -> Result<image::RgbaImage, RenderError> {
        let texture = self.output_texture(camera)?;
        let bytes = read_texture(&self.ctx.device, &self.ctx.queue, texture)?;
        image::RgbaImage::from_raw(texture.width(), texture.height(), bytes)
            .ok_or_else(|| RenderError::Readback("output size mismatch".into()))
    }

    /// Reads the camera's last HDR scene colour (linear, × 2^exposure, before the post stack).
    /// A frame whose lit pass writes the output itself (a stack it can close, such as a lone
    /// tonemap) keeps no scene colour unless [`Renderer::set_scene_color_readable`] asked for it
    /// before the frame; the error then says so.
    pub fn read_scene_color(&self, camera: Entity) -> Result<HdrImage, RenderError> {
        let planned = self
            .state(camera)?
            .targets
            .get(TargetRole::SceneColor)
            .is_some();
        if !planned && !self.scene_color_readable {
            return Err(RenderError::Readback(
                "this frame kept no HDR scene colour: its lit pass wrote the output directly. \
                 Call Renderer::set_scene_color_readable(true) before rendering to keep it"
                    .into(),
            ));
        }
        self.read_target(camera, TargetRole::SceneColor)
    }
}

fn read_hdr(ctx: &GpuContext, texture: &wgpu::Texture) -> Result<HdrImage, RenderError> {
    use wgpu::TextureFormat as F;
    let bytes = read_texture(&ctx.device, &ctx.queue, texture)?;
    // Rgba16Float targets (the velocity target among them), two-channel ones, the 32-bit float
    // targets (auto exposure's) and 8-bit data targets; the channels a target lacks read as 0.
    let texels: Vec<Vec<f32>> = match texture.format() {
        F::R32Float | F::Rgba32Float => {
            let channels = if texture.format() == F::R32Float {
                1
            } else {
                4
            };
            let floats: &[f32] = bytemuck::cast_slice(&bytes);
            floats.chunks_exact(channels).map(<[f32]>::to_vec).collect()
        }
        // 8-bit unorm data targets (SMAA's edges and weights), in [0, 1].
        F::Rg8Unorm | F::Rgba8Unorm => {
            let channels = if texture.format() == F::Rg8Unorm {
                2
            } else {
                4
            };
            let unorm = |b: &u8| f32::from(*b) / 255.0;
            bytes
                .chunks_exact(channels)
                .map(|c| c.iter().map(unorm).collect())
                .collect()
        }
        format => {
            let channels = if format == F::Rg16Float { 2 } else { 4 };
            let halves: &[half::f16] = bytemuck::cast_slice(&bytes);
            halves
                .chunks_exact(channels)
                .map(|c| c.iter().map(|v| v.to_f32()).collect())
                .collect()
        }
    };
    let pixels = texels
        .iter()
        .map(|c| std::array::from_fn(|i| c.get(i).copied().unwrap_or(0.0)))
        .collect();
    Ok(HdrImage {
        width: texture.width(),
        height: texture.height(),
        pixels,
    })
}
