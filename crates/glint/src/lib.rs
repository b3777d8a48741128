//! Glint: a small ECS game engine. `use glint::prelude::*` brings in the scene model, the
//! renderer and the headless runner.
//!
//! One frame: `World` → [`extract`](glint_scene::extract) → `RenderScene` → `FramePlan` per camera
//! → passes → `Frame`. The CPU ground truth lives in [`glint_reference`].

pub mod ground_truth;
pub mod headless;
pub mod label;
pub mod scenes;
pub mod showcase;
pub mod test_images;

pub use glint_app as app;
pub use glint_assets as assets;
pub use glint_reference as reference;
pub use glint_render as render;
pub use glint_scene as scene;

pub use glint_app::parse_size;

/// The README's Rust blocks, compiled (and, where they need no window, run) as doctests.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;
pub use headless::Headless;

pub mod prelude {
    pub use crate::headless::Headless;
    pub use glam::{DVec3, Mat4, Quat, UVec2, Vec2, Vec3, Vec4};
    pub use glint_render::{Frame, FramePlan, RenderError, Renderer};
    pub use glint_scene::lut::Lut3d;
    pub use glint_scene::post::{
        Afterimage, Bloom, BloomBlend, BoxBlur, ColorCorrection, ColorGrade, ColorReplace,
        CustomEffect, DepthOfField, EdgeDetect, Exposure, FilmGrain, Fxaa, GaussianBlur, Greyscale,
        KawaseBlur, LiftGammaGain, MotionBlur, PostEffect, Sepia, Tonemap, TonemapOperator,
        Vignette,
    };
    pub use glint_scene::{
        AlphaMode, AmbientLight, AnimationPlayer, Camera, DirectionalLight, HdrImage, LinearMotion,
        Material, Mesh, MeshData, Orbit, PointLight, PostStack, PreviousTransform, RenderScene,
        Spin, Teleported, Texture, TextureData, Time, Transform, WrapMode, animate, extract, step,
    };
    pub use hecs::{Entity, World};
}
