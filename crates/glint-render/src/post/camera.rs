//! A post pass of one camera's frame: its pipelines and bind group made when the plan is bound,
//! its uniforms written each frame from the camera's live stack.

use glam::UVec2;

use super::runner::{PassBinding, PostRunner};
use super::{ParamContext, PostPass, uniforms};
use crate::camera_pass::{BindContext, CameraPass, FrameInputs, PassStats, Recorder};

/// One camera's post pass.
pub(crate) struct PostCameraPass {
    pass: PostPass,
    binding: PassBinding,
    output: wgpu::TextureView,
    out_size: UVec2,
    in_size: UVec2,
}

impl PostCameraPass {
    /// Binds `pass` to its inputs and output.
    pub fn bind(cx: &mut BindContext, pass: &PostPass) -> Self {
        let ctx = cx.ctx;
        let plan = cx.plan;
        let views: Vec<(wgpu::TextureView, wgpu::TextureFormat)> = pass
            .inputs
            .iter()
            .map(|&i| (cx.view(i), plan.targets[i].format))
            .collect();
        let inputs: Vec<_> = views.iter().map(|(v, f)| (v, *f)).collect();
        let out = &plan.targets[pass.output];
        let binding = cx
            .shared
            .get_or_insert_with(|| PostRunner::new(&ctx.device))
            .bind(&ctx.device, &ctx.queue, pass, &inputs, out.format, out.size);
        Self {
            pass: pass.clone(),
            binding,
            output: cx.view(pass.output),
            out_size: out.size,
            in_size: plan.targets[pass.inputs[0]].size,
        }
    }
}

impl CameraPass for PostCameraPass {
    fn write(&mut self, frame: &FrameInputs, _: &mut PassStats) {
        let cx = ParamContext {
            stack: &frame.camera.post,
            camera: frame.camera,
            frame: frame.frame,
            out_size: self.out_size,
            in_size: self.in_size,
            history_valid: frame.history_valid,
            dt: frame.elapsed,
            view: frame.scene.as_ref().map(|s| s.view),
        };
        PostRunner::write_uniforms(&frame.ctx.queue, &self.binding, &uniforms(&self.pass, &cx));
    }

    fn encode(&self, frame: &FrameInputs, recorder: &mut Recorder) {
        let (encoder, timestamps) = recorder.pass();
        frame
            .shared
            .bound::<PostRunner>()
            .encode(encoder, &self.binding, &self.output, timestamps);
    }
}
