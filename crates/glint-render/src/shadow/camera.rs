//! The shadow pass of a camera's frame: its casters and cascades, written each frame and drawn
//! into the shadow map the lit pass reads.

use super::{ShadowBindings, ShadowPass};
use crate::camera_pass::{
    BindContext, CameraPass, FrameInputs, PassStats, Published, Recorder, Recycled,
};
use crate::plan::TargetRole;

/// One camera's shadow pass.
pub(crate) struct ShadowCameraPass {
    bindings: ShadowBindings,
    map: wgpu::TextureView,
}

impl ShadowCameraPass {
    /// Binds the shadow map; publishes the lit shader's shadow block.
    pub fn bind(cx: &mut BindContext, published: &mut Published) -> Self {
        let device = &cx.ctx.device;
        let maps = cx.maps_layout;
        cx.shared
            .get_or_insert_with(|| ShadowPass::new(device, maps));
        let recycled = published.recycled.shadows.take();
        let bindings = recycled.unwrap_or_else(|| ShadowBindings::new(device));
        published.shadow_block = Some(bindings.lit_block.clone());
        Self {
            bindings,
            map: cx
                .view_of(TargetRole::ShadowMap)
                .expect("a shadow pass writes the shadow map"),
        }
    }
}

impl CameraPass for ShadowCameraPass {
    fn write(&mut self, frame: &FrameInputs, stats: &mut PassStats) {
        let s = frame.scene();
        self.bindings.update(
            frame.ctx,
            frame.shared.bound::<ShadowPass>(),
            s.list,
            s.materials.gpu_buffer(),
            (s.joints, s.morphs),
            s.meshes,
            s.view,
            s.scene,
            s.lights,
        );
        stats.shadow_casters = self.bindings.casters_drawn();
    }

    fn encode(&self, frame: &FrameInputs, recorder: &mut Recorder) {
        let s = frame.scene();
        let (encoder, timestamps) = recorder.pass();
        self.bindings.encode(
            encoder,
            frame.shared.bound::<ShadowPass>(),
            &s.meshes.meshes,
            s.maps,
            &self.map,
            timestamps,
        );
    }

    fn recycle(self: Box<Self>, bin: &mut Recycled) {
        bin.shadows = Some(self.bindings);
    }
}
