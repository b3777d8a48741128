//! One camera's passes on the GPU. Each kind of pass a plan lists ([`PassKind`]) is one type
//! implementing [`CameraPass`], in its kind's module beside its pipelines and shader: it binds
//! when the camera's plan is built ([`bind_passes`], the one place that maps a plan entry to
//! its type), writes its buffers each frame and records itself. The renderer builds the list
//! once per plan and runs it each frame without knowing which kinds are in it.
//!
//! A new pass kind is its module (the type, its `bind` and this trait) plus its plan entry: a
//! [`PassKind`] variant, where the plan builds it, and its arm in [`bind_passes`].

use std::any::{Any, TypeId};
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use glint_scene::{Camera, CameraView, RenderScene};

use crate::context::GpuContext;
use crate::frame_lights::FrameLights;
use crate::lit::{
    CameraDraws, ClusterStats, DrawList, JointTable, LitBindings, MaterialTable, MorphTable,
    Resident,
};
use crate::mesh_cache::MeshCache;
use crate::plan::{FramePlan, PassKind, TargetDesc, TargetRole};
use crate::texture_cache::TextureCache;
use crate::timing::{GpuTimer, LitStatistics};

/// One pass of one camera's frame, bound to the camera's targets when its plan was built.
pub(crate) trait CameraPass: Send + Sync {
    /// Writes this frame's buffers (uniforms, light lists, casters) and notes what the frame
    /// reports in `stats`. Every pass of a frame writes before the first is recorded.
    fn write(&mut self, frame: &FrameInputs, stats: &mut PassStats) {
        let _ = (frame, stats);
    }

    /// Records the pass.
    fn encode(&self, frame: &FrameInputs, recorder: &mut Recorder);

    /// Gives up what the pass of the next plan can reuse (buffers grown to the scene), when the
    /// camera's plan is rebuilt.
    fn recycle(self: Box<Self>, bin: &mut Recycled) {
        let _ = bin;
    }
}

/// What a camera's passes leave for the passes of its next plan: buffers already grown to the
/// scene, so that a resize or a changed stack reallocates none of them.
#[derive(Default)]
pub(crate) struct Recycled {
    /// The lit pass's bindings.
    pub lit: Option<LitBindings>,
    /// The shadow pass's casters and cascades.
    pub shadows: Option<crate::shadow::ShadowBindings>,
}

/// The passes of `plan`, bound to `targets`, in plan order (a pass may use what an earlier one
/// [published](Published) while binding), reusing what the camera's last passes left in
/// `recycled`.
pub(crate) fn bind_passes(
    plan: &FramePlan,
    cx: &mut BindContext,
    recycled: Recycled,
) -> Vec<Box<dyn CameraPass>> {
    let mut published = Published {
        recycled,
        ..Published::default()
    };
    plan.passes
        .iter()
        .map(|pass| -> Box<dyn CameraPass> {
            match &pass.kind {
                PassKind::Shadow { .. } => Box::new(crate::shadow::camera::ShadowCameraPass::bind(
                    cx,
                    &mut published,
                )),
                PassKind::DepthPrepass {
                    variants,
                    lights,
                    writes,
                } => Box::new(crate::lit::camera::DepthPrepass::bind(
                    cx,
                    &mut published,
                    (variants, *lights),
                    *writes,
                )),
                PassKind::Occlusion {
                    stage,
                    shader,
                    reads,
                    writes,
                } => Box::new(crate::ambient_occlusion::camera::OcclusionCameraPass::bind(
                    cx, *stage, *shader, reads, *writes,
                )),
                PassKind::Lit {
                    variants,
                    lights,
                    closing,
                    ..
                } => Box::new(crate::lit::camera::LitCameraPass::bind(
                    cx,
                    &mut published,
                    (variants, *lights),
                    closing.as_ref(),
                )),
                PassKind::Resolve { reads, writes } => Box::new(
                    crate::msaa::camera::ResolveCameraPass::bind(cx, reads, writes),
                ),
                PassKind::Post(p) => Box::new(crate::post::camera::PostCameraPass::bind(cx, p)),
            }
        })
        .collect()
}

/// What a pass binds with when its camera's plan is built.
pub(crate) struct BindContext<'a> {
    /// The device and queue.
    pub ctx: &'a GpuContext,
    /// The plan being bound.
    pub plan: &'a FramePlan,
    /// The camera's targets, as the plan lists them.
    pub targets: &'a CameraTargets,
    /// The material maps' bind group layout (the scene pipelines' group 1).
    pub maps_layout: &'a wgpu::BindGroupLayout,
    /// Pipelines the cameras share, one entry per kind that has them.
    pub shared: &'a mut SharedPipelines,
    /// Which plan build this is (a number no earlier build of any camera had).
    pub generation: u64,
}

impl BindContext<'_> {
    /// The view of the plan's target number `index`.
    pub fn view(&self, index: usize) -> wgpu::TextureView {
        self.targets
            .view(self.plan.targets[index].role)
            .expect("the camera has every target of its plan")
            .clone()
    }

    /// The view of the target of `role`, where the plan has one.
    pub fn view_of(&self, role: TargetRole) -> Option<wgpu::TextureView> {
        self.targets.view(role).cloned()
    }
}

/// GPU resources a pass makes for the passes after it, handed on while a plan's passes are
/// bound (in plan order).
#[derive(Default)]
pub(crate) struct Published {
    /// The shadow pass's block of cascades and biases, which the lit shader reads.
    pub shadow_block: Option<wgpu::Buffer>,
    /// The lit pass's buffers and bind groups, which the depth prepass draws with too (it
    /// shares the lit shaders' vertex stages and layouts).
    pub lit_bindings: Option<Arc<Mutex<LitBindings>>>,
    /// What the camera's last passes left.
    pub recycled: Recycled,
}

impl Published {
    /// The lit bindings the depth prepass and the lit pass share, made (or taken from the last
    /// plan's) by whichever binds first.
    pub fn lit_bindings(&mut self, device: &wgpu::Device) -> Arc<Mutex<LitBindings>> {
        let recycled = &mut self.recycled.lit;
        self.lit_bindings
            .get_or_insert_with(|| {
                let bindings = recycled.take();
                Arc::new(Mutex::new(
                    bindings.unwrap_or_else(|| LitBindings::new(device)),
                ))
            })
            .clone()
    }
}

/// What a frame's passes report besides their pixels.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct PassStats {
    /// Caster instances the shadow pass draws, and how many it would without culling.
    pub shadow_casters: (u32, u32),
    /// How the point and spot lights fell into the view's clusters, where they were culled.
    pub light_clusters: Option<ClusterStats>,
}

/// What a frame gives its passes.
pub(crate) struct FrameInputs<'a> {
    /// The device and queue.
    pub ctx: &'a GpuContext,
    /// The pipelines the cameras share.
    pub shared: &'a SharedPipelines,
    /// The camera rendered (its live settings: parameters are uniforms).
    pub camera: &'a Camera,
    /// The frame index.
    pub frame: u64,
    /// History targets hold this camera's previous frame (false after a resize or a cut).
    pub history_valid: bool,
    /// Seconds of fixed steps since this camera's last frame: 0 on its first, for a repeat of
    /// the same frame and for an image given to render.
    pub elapsed: f64,
    /// The scene, where the frame draws one (`Renderer::render_image` gives an image instead,
    /// and its plan has no pass that draws).
    pub scene: Option<SceneInputs<'a>>,
}

impl<'a> FrameInputs<'a> {
    /// The scene being drawn: only a plan that draws the scene has passes that ask.
    pub fn scene(&self) -> &SceneInputs<'a> {
        self.scene
            .as_ref()
            .expect("a pass that draws the scene is planned only for a scene's camera")
    }
}

/// The scene a frame draws, and the renderer's tables of it.
pub(crate) struct SceneInputs<'a> {
    /// The snapshot.
    pub scene: &'a RenderScene,
    /// This camera's view of it.
    pub view: &'a CameraView,
    /// The draws' batches.
    pub list: &'a DrawList<'a>,
    /// This camera's culled, ordered instances.
    pub visible: &'a CameraDraws,
    /// The frame's light table.
    pub lights: &'a FrameLights,
    /// The material table.
    pub materials: &'a MaterialTable,
    /// The joint table.
    pub joints: &'a JointTable,
    /// The morph tables.
    pub morphs: &'a MorphTable,
    /// The resident meshes.
    pub meshes: &'a MeshCache,
    /// The material maps.
    pub maps: &'a TextureCache,
    /// The environment's prefiltered copy and samplers, where the scene has an environment.
    pub environment: Option<&'a crate::environment::EnvironmentCache>,
}

impl SceneInputs<'_> {
    /// What is resident for drawing.
    pub fn resident(&self) -> Resident<'_> {
        Resident {
            meshes: &self.meshes.meshes,
            maps: self.maps,
        }
    }
}

/// The frame's command encoder, with the GPU timer and the lit statistics where they are on.
pub(crate) struct Recorder<'a> {
    encoder: &'a mut wgpu::CommandEncoder,
    timer: Option<&'a mut GpuTimer>,
    statistics: Option<&'a mut LitStatistics>,
    timed: usize,
    /// The plan's name of the pass being recorded, as the timings show it.
    name: &'static str,
}

impl<'a> Recorder<'a> {
    pub fn new(
        encoder: &'a mut wgpu::CommandEncoder,
        timer: Option<&'a mut GpuTimer>,
        statistics: Option<&'a mut LitStatistics>,
    ) -> Self {
        Self {
            encoder,
            timer,
            statistics,
            timed: 0,
            name: "",
        }
    }

    /// Names the pass recorded next (the plan's name for it).
    pub fn begin(&mut self, name: &'static str) {
        self.name = name;
    }

    /// The encoder and the timestamp writes of the pass being recorded.
    pub fn pass(
        &mut self,
    ) -> (
        &mut wgpu::CommandEncoder,
        Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let timestamps = self.timer.as_deref_mut().and_then(|t| t.pass(self.name));
        self.timed += usize::from(timestamps.is_some());
        (self.encoder, timestamps)
    }

    /// As [`Recorder::pass`], with the next pipeline-statistics query where counting is on.
    pub fn counted_pass(
        &mut self,
    ) -> (
        &mut wgpu::CommandEncoder,
        Option<wgpu::RenderPassTimestampWrites<'_>>,
        Option<(&wgpu::QuerySet, u32)>,
    ) {
        let timestamps = self.timer.as_deref_mut().and_then(|t| t.pass(self.name));
        self.timed += usize::from(timestamps.is_some());
        let statistics = self.statistics.as_deref_mut().and_then(|s| s.next_query());
        (self.encoder, timestamps, statistics)
    }

    /// How many passes it timed.
    pub fn timed(&self) -> usize {
        self.timed
    }
}

/// Pipelines and layouts every camera shares, one entry per pass kind that has them (keyed by
/// their type), made when the first plan that needs them is bound.
#[derive(Default)]
pub(crate) struct SharedPipelines(HashMap<TypeId, Box<dyn Any + Send + Sync>>);

impl SharedPipelines {
    /// The entry of type `T`, made by `make` where there is none yet.
    pub fn get_or_insert_with<T: Any + Send + Sync>(&mut self, make: impl FnOnce() -> T) -> &mut T {
        self.0
            .entry(TypeId::of::<T>())
            .or_insert_with(|| Box::new(make()))
            .downcast_mut()
            .expect("entries are keyed by their type")
    }

    /// The entry of type `T`, where one was made.
    pub fn get<T: Any>(&self) -> Option<&T> {
        self.0.get(&TypeId::of::<T>())?.downcast_ref()
    }

    /// The entry of type `T`, made by the pass's `bind` before any frame records it.
    pub fn bound<T: Any>(&self) -> &T {
        self.get()
            .expect("a pass kind's pipelines are made when its first plan is bound")
    }

    /// The entry of type `T`, mutable, where one was made.
    pub fn get_mut<T: Any>(&mut self) -> Option<&mut T> {
        self.0.get_mut(&TypeId::of::<T>())?.downcast_mut()
    }
}

/// A texture of a camera's frame and its default view.
pub(crate) struct Target {
    pub texture: wgpu::Texture,
    pub view: wgpu::TextureView,
}

/// One camera's targets by role, each with the description it was made from (reused across
/// plans where the description is unchanged).
#[derive(Default)]
pub(crate) struct CameraTargets(pub HashMap<TargetRole, (TargetDesc, Target)>);

impl CameraTargets {
    /// The view of the target of `role`, where there is one.
    pub fn view(&self, role: TargetRole) -> Option<&wgpu::TextureView> {
        self.0.get(&role).map(|(_, t)| &t.view)
    }

    /// The target of `role`, where there is one.
    pub fn get(&self, role: TargetRole) -> Option<&(TargetDesc, Target)> {
        self.0.get(&role)
    }
}

/// Makes the texture `desc` describes, with the usages its role needs.
pub(crate) fn create_target(device: &wgpu::Device, desc: &TargetDesc) -> Target {
    let usage = match desc.role {
        // Read by the resolve pass.
        TargetRole::MultisampledColor
        | TargetRole::MultisampledDepth
        | TargetRole::MultisampledVelocity => {
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING
        }
        // Depth is a texture binding only when an effect reads it; copies serve readback.
        TargetRole::SceneDepth if desc.sampled => {
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC
        }
        TargetRole::SceneDepth => {
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC
        }
        TargetRole::ShadowMap | TargetRole::PrepassDepth => {
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC
        }
        // COPY_DST lets `render_image` feed the stack a given image.
        _ => {
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::COPY_DST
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
        sample_count: desc.samples.max(1),
        dimension: wgpu::TextureDimension::D2,
        format: desc.format,
        usage,
        // The output can also be viewed without its sRGB decode, so a presenter can copy its
        // bytes as they are into a plain 8-bit surface.
        view_formats: if desc.format == crate::targets::OUTPUT_FORMAT {
            &[crate::targets::OUTPUT_BYTES_FORMAT]
        } else {
            &[]
        },
    });
    let view = texture.create_view(&Default::default());
    Target { texture, view }
}
