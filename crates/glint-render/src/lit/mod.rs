//! The lit pass: the only pass that knows about lights and materials. It draws every draw item
//! into the HDR scene colour and depth targets with Blinn-Phong shading.
//!
//! - `variant`: the shader variant a draw needs (maps, mirroring, velocity) and its WGSL,
//!   chosen by `preprocess`; `lights`: the light counts a shader is compiled for;
//! - `gpu_types`: the structs as the shader reads them; `materials`: the material table;
//!   `joints`: the skinned draws' joint matrices; `morphs`: the morphed draws' targets and
//!   weights;
//! - `pipelines`: a pipeline per variant; `batching`: draw order and instanced batches;
//! - `bindings`: one camera's buffers and bind groups, and the draws; `clusters`: the point
//!   and spot lights that reach each cluster of the view;
//! - `camera`: the lit pass and the depth prepass of one camera's frame, as the renderer runs
//!   them.

mod batching;
mod bindings;
pub(crate) mod camera;
pub mod clusters;
mod gpu_types;
mod joints;
mod lights;
mod materials;
mod morphs;
mod pipelines;
mod preprocess;
mod variant;

pub use batching::{CameraDraws, DrawBatch, DrawList, DrawTable, Sphere, relative_to};
pub(crate) use batching::{frustum_planes, surely_outside, world_sphere};
pub use bindings::{
    EnvironmentInputs, LitBindings, LitTargets, OcclusionInputs, Resident, ShadowInputs,
};
pub use clusters::{ClusterGrid, ClusterStats};
pub use glint_scene::normal_matrix;
pub(crate) use gpu_types::GpuObject;
pub use joints::{DrawSkins, JointTable};
pub use lights::{EnvironmentShader, LightSlots, MAX_UNIFORM_LIGHTS};
pub use materials::MaterialTable;
pub use morphs::{DrawMorphs, MorphTable};
pub use pipelines::{Closing, LitPass};
pub use variant::{LitVariant, Opacity, Shading, is_mirrored};
