//! The MSAA resolve of one camera's frame, bound to its multisampled and single-sample targets.

use super::{MsaaResolve, ResolveBinding, ResolveKind, ResolveTargets};
use crate::camera_pass::{BindContext, CameraPass, FrameInputs, Recorder};
use crate::plan::TargetRole;

/// One camera's resolve pass.
pub(crate) struct ResolveCameraPass {
    binding: ResolveBinding,
    color: wgpu::TextureView,
    depth: Option<wgpu::TextureView>,
    velocity: Option<wgpu::TextureView>,
}

impl ResolveCameraPass {
    /// Binds the resolve from the plan's targets `reads` (the multisampled colour, depth and
    /// velocity) into `writes` (the scene colour, and depth and velocity where an effect reads
    /// them).
    pub fn bind(cx: &mut BindContext, reads: &[usize], writes: &[usize]) -> Self {
        let role = |i: &usize| cx.plan.targets[*i].role;
        let kind = ResolveKind {
            depth: writes.iter().any(|i| role(i) == TargetRole::SceneDepth),
            velocity: writes.iter().any(|i| role(i) == TargetRole::Velocity),
            samples: cx.plan.key.msaa,
        };
        let read = |r: TargetRole| reads.iter().find(|i| role(i) == r).map(|&i| cx.view(i));
        let color = read(TargetRole::MultisampledColor).expect("a resolve reads the colour");
        let depth = read(TargetRole::MultisampledDepth).expect("a resolve reads the depth");
        let velocity = read(TargetRole::MultisampledVelocity);
        let device = &cx.ctx.device;
        let binding = cx
            .shared
            .get_or_insert_with(|| MsaaResolve::new(device))
            .bind(device, kind, &color, &depth, velocity.as_ref());
        Self {
            binding,
            color: cx
                .view_of(TargetRole::SceneColor)
                .expect("a resolve writes the scene colour"),
            depth: cx.view_of(TargetRole::SceneDepth),
            velocity: cx.view_of(TargetRole::Velocity),
        }
    }
}

impl CameraPass for ResolveCameraPass {
    fn encode(&self, frame: &FrameInputs, recorder: &mut Recorder) {
        let targets = ResolveTargets {
            color: &self.color,
            depth: self.depth.as_ref(),
            velocity: self.velocity.as_ref(),
        };
        let (encoder, timestamps) = recorder.pass();
        frame
            .shared
            .bound::<MsaaResolve>()
            .encode(encoder, &self.binding, targets, timestamps);
    }
}
