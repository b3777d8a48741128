//! The lit pass and the depth prepass of one camera's frame: their pipelines made when the plan
//! is bound, their buffers written each frame, their draws recorded.

use std::sync::{Arc, Mutex, MutexGuard, PoisonError};

use super::{
    Closing, EnvironmentInputs, LightSlots, LitBindings, LitPass, LitTargets, LitVariant,
    OcclusionInputs, ShadowInputs,
};
use crate::camera_pass::{
    BindContext, CameraPass, FrameInputs, PassStats, Published, Recorder, Recycled,
};
use crate::plan::TargetRole;
use crate::post::{FusedProgram, LitClosing, ParamContext, closing_uniforms};

/// The lit pass of one camera: draws the visible batches into the scene colour (or the output,
/// where it closes the frame), depth and velocity.
pub(crate) struct LitCameraPass {
    bindings: Arc<Mutex<LitBindings>>,
    lights: LightSlots,
    /// The stack's program it closes the frame with, and its WGSL, where it does.
    closing: Option<(FusedProgram, Closing)>,
    samples: u32,
    color: wgpu::TextureView,
    depth: wgpu::TextureView,
    velocity: Option<wgpu::TextureView>,
    /// The shadow block and map, where a light casts shadows.
    shadows: Option<(wgpu::Buffer, wgpu::TextureView)>,
    /// The ambient occlusion target, where the camera has ambient occlusion.
    occlusion: Option<wgpu::TextureView>,
    generation: u64,
}

/// The shared bindings, locked: the passes of a camera run one after another.
fn locked(bindings: &Mutex<LitBindings>) -> MutexGuard<'_, LitBindings> {
    bindings.lock().unwrap_or_else(PoisonError::into_inner)
}

impl LitCameraPass {
    /// Binds the lit pass of `variants` and `lights`, closing the frame with `closing` where
    /// the plan says so, and builds its pipelines.
    pub fn bind(
        cx: &mut BindContext,
        published: &mut Published,
        (variants, lights): (&[LitVariant], LightSlots),
        closing: Option<&LitClosing>,
    ) -> Self {
        let device = &cx.ctx.device;
        let closing = closing.map(|c| (c.program.clone(), c.wgsl.0.clone()));
        let samples = cx.plan.key.msaa;
        let (color, depth, velocity) = if samples > 1 {
            (
                TargetRole::MultisampledColor,
                TargetRole::MultisampledDepth,
                TargetRole::MultisampledVelocity,
            )
        } else if closing.is_some() {
            (
                TargetRole::Output,
                TargetRole::SceneDepth,
                TargetRole::Velocity,
            )
        } else {
            (
                TargetRole::SceneColor,
                TargetRole::SceneDepth,
                TargetRole::Velocity,
            )
        };
        let written = |role| {
            cx.view_of(role)
                .expect("the lit pass writes its plan's targets")
        };
        let (color, depth, velocity) = (written(color), written(depth), cx.view_of(velocity));
        let maps = cx.maps_layout;
        cx.shared
            .get_or_insert_with(|| LitPass::new(device, maps))
            .prepare(
                device,
                variants,
                lights,
                closing.as_ref().map(|(_, c)| c),
                samples,
                velocity.is_some(),
            );
        let shadows = published.shadow_block.clone().map(|block| {
            let map = cx.view_of(TargetRole::ShadowMap);
            (block, map.expect("a shadow pass writes the shadow map"))
        });
        Self {
            bindings: published.lit_bindings(device),
            lights,
            closing,
            samples,
            color,
            depth,
            velocity,
            shadows,
            occlusion: cx.view_of(TargetRole::Occlusion),
            generation: cx.generation,
        }
    }
}

impl CameraPass for LitCameraPass {
    fn write(&mut self, frame: &FrameInputs, stats: &mut PassStats) {
        let s = frame.scene();
        let lit = frame.shared.bound::<LitPass>();
        let environment = match (&s.scene.environment, s.environment) {
            (Some(environment), Some(cache)) if self.lights.environment.is_some() => {
                cache.current().map(|gpu| EnvironmentInputs {
                    environment,
                    gpu,
                    cache,
                })
            }
            _ => None,
        };
        let shadow = self.shadows.as_ref().map(|(block, map)| ShadowInputs {
            block,
            map,
            generation: self.generation,
        });
        let occlusion = self.occlusion.as_ref().map(|target| OcclusionInputs {
            target,
            generation: self.generation,
        });
        let mut bindings = locked(&self.bindings);
        stats.light_clusters = bindings.write(
            frame.ctx,
            lit,
            s.materials,
            (s.joints, s.morphs),
            s.scene,
            s.view,
            s.visible,
            (self.lights, s.lights),
            (shadow.as_ref(), occlusion.as_ref()),
            environment,
        );
        if let Some((program, _)) = &self.closing {
            let size = frame.camera.size;
            let cx = ParamContext {
                stack: &frame.camera.post,
                camera: frame.camera,
                frame: frame.frame,
                out_size: size,
                in_size: size,
                history_valid: false,
                dt: frame.elapsed,
                view: Some(s.view),
            };
            bindings.write_closing(frame.ctx, lit, &closing_uniforms(program, &cx));
        }
    }

    fn encode(&self, frame: &FrameInputs, recorder: &mut Recorder) {
        let s = frame.scene();
        let camera = frame.camera;
        let targets = LitTargets {
            color: &self.color,
            samples: self.samples,
            depth: &self.depth,
            velocity: self.velocity.as_ref(),
            clear: camera.clear_color.as_dvec3() * camera.exposure_scale(),
            closing: self.closing.as_ref().map(|(_, c)| c),
        };
        let (encoder, timestamps, statistics) = recorder.counted_pass();
        locked(&self.bindings).encode(
            encoder,
            frame.shared.bound::<LitPass>(),
            s.resident(),
            s.visible,
            targets,
            timestamps,
            statistics,
        );
    }

    fn recycle(self: Box<Self>, bin: &mut Recycled) {
        // The depth prepass, earlier in the plan, has let go of its share by now.
        if let Ok(bindings) = Arc::try_unwrap(self.bindings) {
            bin.lit = Some(
                bindings
                    .into_inner()
                    .unwrap_or_else(PoisonError::into_inner),
            );
        }
    }
}

/// The depth prepass of one camera: the opaque and masked surfaces' depth, drawn with the lit
/// pass's vertex stages and bind groups (it shares the lit pass's bindings).
pub(crate) struct DepthPrepass {
    bindings: Arc<Mutex<LitBindings>>,
    depth: wgpu::TextureView,
}

impl DepthPrepass {
    /// Binds the prepass of `variants` into the plan's target number `writes`, and builds its
    /// pipelines.
    pub fn bind(
        cx: &mut BindContext,
        published: &mut Published,
        (variants, lights): (&[LitVariant], LightSlots),
        writes: usize,
    ) -> Self {
        let device = &cx.ctx.device;
        let maps = cx.maps_layout;
        cx.shared
            .get_or_insert_with(|| LitPass::new(device, maps))
            .prepare_prepass(device, variants, lights);
        Self {
            bindings: published.lit_bindings(device),
            depth: cx.view(writes),
        }
    }
}

impl CameraPass for DepthPrepass {
    fn encode(&self, frame: &FrameInputs, recorder: &mut Recorder) {
        let s = frame.scene();
        let (encoder, timestamps) = recorder.pass();
        locked(&self.bindings).encode_prepass(
            encoder,
            frame.shared.bound::<LitPass>(),
            s.resident(),
            s.visible,
            &self.depth,
            timestamps,
        );
    }
}
