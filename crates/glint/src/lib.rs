//! Glint: a small ECS game engine. `use glint::prelude::*` brings in the scene model, the
//! renderer and the headless runner.
//!
//! One frame: `World` → [`extract`](glint_scene::extract) → `RenderScene` → `FramePlan` per camera
//! → passes → `Frame`. The CPU ground truth lives in [`glint_reference`].
#![warn(missing_docs)]

pub mod ground_truth;
pub mod headless;
pub mod label;
pub mod scenes;
pub mod showcase;
pub mod test_images;
pub mod viewer;

pub use glint_app as app;
pub use glint_assets as assets;
pub use glint_reference as reference;
pub use glint_render as render;
pub use glint_scene as scene;

pub use glint_app::parse_size;

/// Writes `image` as a PNG at the best compression (slower to write, about half the default's
/// size for rendered sheets): the examples whose sheets are docs pictures use it, so that
/// `docs/images` stays small.
pub fn save_png(image: &image::RgbaImage, path: &std::path::Path) -> image::ImageResult<()> {
    use image::ImageEncoder;
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    let file = std::io::BufWriter::new(std::fs::File::create(path)?);
    PngEncoder::new_with_quality(file, CompressionType::Best, FilterType::Adaptive).write_image(
        image.as_raw(),
        image.width(),
        image.height(),
        image::ExtendedColorType::Rgba8,
    )
}

/// The Rust blocks of the README and of every guide page in `docs/`, compiled (and, where they
/// need no window, run) as doctests.
#[cfg(doctest)]
pub mod guide_doctests {
    macro_rules! page {
        ($name:ident, $path:literal) => {
            #[doc = include_str!(concat!("../../../", $path))]
            pub struct $name;
        };
    }
    page!(Readme, "README.md");
    page!(GuideIndex, "docs/README.md");
    page!(World, "docs/world.md");
    page!(Materials, "docs/materials.md");
    page!(Lights, "docs/lights.md");
    page!(Post, "docs/post.md");
    page!(MotionBlur, "docs/motion-blur.md");
    page!(Antialiasing, "docs/antialiasing.md");
    page!(App, "docs/app.md");
    page!(Testing, "docs/testing.md");
    page!(ReadingTheReport, "docs/reading-the-report.md");
    page!(Performance, "docs/performance.md");
    page!(ManyMachines, "docs/many-machines.md");
}
pub use headless::Headless;

/// Everything a game or a test usually needs: the scene model, the renderer, the effects.
pub mod prelude {
    pub use crate::headless::Headless;
    pub use glam::{DVec3, Mat4, Quat, UVec2, Vec2, Vec3, Vec4};
    pub use glint_render::{Frame, FramePlan, RenderError, Renderer};
    pub use glint_scene::lut::Lut3d;
    pub use glint_scene::post::{
        Afterimage, AutoExposure, Bloom, BloomBlend, BoxBlur, ColorCorrection, ColorGrade,
        ColorReplace, CustomEffect, DepthOfField, EdgeDetect, Exposure, FilmGrain, Fxaa,
        GaussianBlur, Greyscale, KawaseBlur, LiftGammaGain, MotionBlur, PostEffect, Sepia, Smaa,
        Taa, TaaClip, Tonemap, TonemapOperator, Vignette,
    };
    pub use glint_scene::{
        AlphaMode, AmbientLight, AmbientOcclusion, AnimationPlayer, Camera, Children,
        DirectionalLight, Environment, EnvironmentMap, EnvironmentQuality, GlobalTransform,
        HdrImage, LinearMotion, LocalMatrix, Material, Mesh, MeshData, MorphTarget, MorphWeights,
        Name, NotShadowCaster, NotShadowReceiver, Orbit, Parent, PointLight, PostStack,
        PreviousTransform, RenderScene, ShadowFilter, ShadowSettings, Sky, Spin, SpotLight,
        Teleported, Texture, TextureData, Time, Transform, WrapMode, animate, despawn_tree,
        extract, propagate_transforms, remove_parent, set_parent, step,
    };
    pub use hecs::{Entity, World};
}
