//! Glint's wgpu renderer. Data path of one frame: [`RenderScene`](glint_scene::RenderScene) →
//! [`FramePlan`] per camera → passes (shadow, lit, post stack) → [`Frame`].
#![warn(missing_docs)]

pub mod ambient_occlusion;
mod camera_pass;
pub mod context;
mod depth_writer;
pub mod environment;
pub mod error;
pub mod floor;
pub mod frame_lights;
mod fullscreen;
mod gpu_buffer;
pub mod lit;
mod mesh_cache;
pub mod msaa;
pub mod plan;
pub mod post;
pub mod readback;
pub mod renderer;
pub mod shadow;
pub mod targets;
pub mod texture_cache;
pub mod timing;

/// WGSL parsed and validated by naga, for the tests that check generated shaders without a GPU.
#[cfg(test)]
pub(crate) fn validate_wgsl(label: &str, src: &str) -> naga::Module {
    let module = naga::front::wgsl::parse_str(src)
        .unwrap_or_else(|e| panic!("{label}: {}", e.emit_to_string(src)));
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    )
    .validate(&module)
    .unwrap_or_else(|e| panic!("{label}: {}", e.emit_to_string(src)));
    module
}

pub use context::GpuContext;
pub use error::RenderError;
pub use frame_lights::FrameLights;
pub use lit::{LitVariant, normal_matrix};
pub use plan::{FramePlan, PassDesc, PassKind, PlanKey, TargetDesc, TargetRole};
pub use renderer::{Frame, Renderer, RendererStats};
pub use timing::PassTiming;

pub use wgpu;
