//! The showcase as its example runs it: the scene, its post stack, the orbit camera and the
//! systems, in an [`App`]. Tests build the same app to look at the window's picture headless.

use glam::Vec3;
use glint_app::{App, Options, OrbitController, camera_controllers};
use glint_scene::post::{Bloom, DepthOfField, MotionBlur, Tonemap, TonemapOperator, Vignette};
use glint_scene::{Camera, PostStack, animate};
use hecs::{Entity, World};

/// The showcase camera's MSAA samples: its edges are smooth.
pub const MSAA: u32 = 4;

/// The showcase's post stack: bloom, motion blur, depth of field, PBR Neutral, vignette.
/// PBR Neutral over ACES and AgX: on frame 30 at 640×360 it keeps the most colour (mean
/// chroma 19.5, against ACES's 16.6 and AgX's 11.0) at the same mean luminance (132 of 255)
/// with the fewest clipped pixels (0.09 %), and the spheres show the colours they were given.
pub fn post_stack() -> PostStack {
    PostStack::new([
        Bloom {
            threshold: 0.8,
            intensity: 0.4,
            ..Default::default()
        }
        .into(),
        MotionBlur {
            shutter_angle: 0.5,
            ..Default::default()
        }
        .into(),
        DepthOfField {
            focus_distance: 10.0,
            aperture: 0.08,
            ..Default::default()
        }
        .into(),
        Tonemap {
            operator: TonemapOperator::PbrNeutral,
            ..Default::default()
        }
        .into(),
        Vignette {
            intensity: 0.35,
            ..Default::default()
        }
        .into(),
    ])
}

/// The showcase app at `options.size`, with its post stack unless `plain`. Returns the app and
/// the camera entity.
pub fn app(options: Options, plain: bool) -> (App, Entity) {
    let (w, h) = options.size;
    let mut world = World::new();
    let camera = crate::scenes::showcase(&mut world, w, h);
    if let Ok(mut cam) = world.get::<&mut Camera>(camera) {
        cam.msaa = MSAA;
        if !plain {
            cam.post = post_stack();
            // Contact shadows under the spheres and cubes, darkening only the sky's and the
            // ambient light (the sun and the lamps keep their direct light).
            cam.ambient_occlusion = Some(glint_scene::AmbientOcclusion::default());
        }
    }
    world
        .insert_one(
            camera,
            OrbitController {
                target: Vec3::new(0.0, 0.6, 0.5),
                distance: 10.5,
                pitch: 0.39,
                ..Default::default()
            },
        )
        .expect("the camera was just spawned");
    let app = App::new(world)
        .with_title("Glint showcase")
        .with_options(options)
        .add_system(|world, time, _| animate(world, time))
        .add_system(camera_controllers);
    (app, camera)
}
