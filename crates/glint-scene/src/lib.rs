//! Glint's scene model: plain hecs components, fixed-step [`Time`], systems as plain functions
//! over a `&mut World`, and the per-frame [`RenderScene`] snapshot that the renderer and the CPU
//! ground truth both consume. Nothing here knows about the GPU.
#![warn(missing_docs)]

pub mod ambient_occlusion;
pub mod animation;
pub mod camera;
pub mod environment;
pub mod hierarchy;
pub mod image;
pub mod light;
pub mod lut;
pub mod material;
pub mod mesh;
pub mod morph;
pub mod post;
pub mod skin;
pub mod snapshot;
pub mod systems;
pub mod time;
pub mod transform;

pub use ambient_occlusion::AmbientOcclusion;
pub use animation::{AnimationClip, AnimationPlayer, Rig, play_animations};
pub use camera::{Camera, Viewport};
pub use environment::{Environment, EnvironmentError, EnvironmentMap, EnvironmentQuality, Sky};
pub use hierarchy::{
    Children, GlobalTransform, HierarchyError, LocalMatrix, Name, Parent, despawn_tree,
    despawn_trees, propagate_transforms, remove_parent, set_parent,
};
pub use image::HdrImage;
pub use light::{
    AmbientLight, DirectionalLight, MAX_POINT_SHADOWS, MAX_SPOT_SHADOWS, NotShadowCaster,
    NotShadowReceiver, PointLight, ShadowFilter, ShadowSettings, SpotLight,
};
pub use lut::Lut3d;
pub use material::{AlphaMode, Material, Texture, TextureData, UvSets, WrapMode};
pub use mesh::{MAX_MORPH_TARGETS, Mesh, MeshData, MeshError, MorphTarget};
pub use morph::{MORPH_WEIGHT_LIMIT, MorphWeights};
pub use post::{PostEffect, PostStack};
pub use skin::Skin;
pub use snapshot::{
    CameraView, DrawItem, Draws, PointLightItem, RenderScene, Skipped, SpotLightItem, extract,
    extract_into, jitter_shift,
};
pub use systems::{LinearMotion, Orbit, Spin, animate, step, sync_previous_transforms};
pub use time::Time;
pub use transform::{PreviousTransform, Teleported, Transform, normal_matrix};

pub use glam;
pub use hecs;
