//! The ambient occlusion passes of one camera's frame: the search and the denoise, each bound
//! to the prepass depth and the target it writes.

use super::{OcclusionBindings, OcclusionPass, OcclusionShader, OcclusionStage};
use crate::camera_pass::{BindContext, CameraPass, FrameInputs, PassStats, Recorder};
use crate::plan::TargetRole;

/// One camera's search or denoise pass.
pub(crate) struct OcclusionCameraPass {
    bindings: OcclusionBindings,
    target: wgpu::TextureView,
}

impl OcclusionCameraPass {
    /// Binds `stage` of `shader`, reading the plan's targets `reads` (the prepass depth, and
    /// for the denoise the search's result) and writing `writes`; builds its pipelines.
    pub fn bind(
        cx: &mut BindContext,
        stage: OcclusionStage,
        shader: OcclusionShader,
        reads: &[usize],
        writes: usize,
    ) -> Self {
        let device = &cx.ctx.device;
        let depth = cx.view(reads[0]);
        let read = match reads.get(1) {
            Some(&raw) => cx.view(raw),
            None => cx
                .view_of(TargetRole::Occlusion)
                .expect("the plan has the occlusion target the lit pass reads"),
        };
        let pass = cx.shared.get_or_insert_with(|| OcclusionPass::new(device));
        pass.prepare(device, shader);
        Self {
            bindings: OcclusionBindings::new(device, pass, (shader, stage), &depth, &read),
            target: cx.view(writes),
        }
    }
}

impl CameraPass for OcclusionCameraPass {
    fn write(&mut self, frame: &FrameInputs, _: &mut PassStats) {
        self.bindings.write(&frame.ctx.queue, frame.camera);
    }

    fn encode(&self, frame: &FrameInputs, recorder: &mut Recorder) {
        let (encoder, timestamps) = recorder.pass();
        self.bindings.encode(
            encoder,
            frame.shared.bound::<OcclusionPass>(),
            &self.target,
            timestamps,
        );
    }
}
