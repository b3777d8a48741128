//! Split screen: a main camera (orbit controller, bloom + ACES + vignette) and a
//! picture-in-picture camera from above (greyscale + ACES + vignette) in the top-right corner.

use glam::Vec3;
use glint_scene::post::{Bloom, Greyscale, Tonemap, Vignette};
use glint_scene::{
    Camera, DirectionalLight, Material, Mesh, MeshData, Orbit, PointLight, PostStack, Spin,
    Transform, animate,
};
use hecs::{Entity, World};

use crate::app::App;
use crate::controllers::{OrbitController, camera_controllers};
use crate::options::Options;
use crate::screen::ScreenRect;

/// The picture-in-picture rectangle.
pub const PIP: ScreenRect = ScreenRect {
    x: 0.62,
    y: 0.04,
    w: 0.34,
    h: 0.34,
};

/// Builds the scene; returns (main camera, picture-in-picture camera).
pub fn build(world: &mut World) -> (Entity, Entity) {
    world.spawn((
        Transform::IDENTITY,
        Mesh::new(MeshData::plane(14.0, 1)),
        Material::color(Vec3::new(0.5, 0.5, 0.55)),
    ));
    let colors = [
        Vec3::new(0.9, 0.15, 0.1),
        Vec3::new(0.1, 0.8, 0.2),
        Vec3::new(0.15, 0.3, 0.95),
        Vec3::new(0.95, 0.8, 0.1),
    ];
    for (i, c) in colors.iter().enumerate() {
        let x = -3.0 + 2.0 * i as f32;
        world.spawn((
            Transform::from_translation(Vec3::new(x, 0.7, 0.0)),
            Mesh::new(MeshData::uv_sphere(0.7, 32, 16)),
            Material::color(*c).with_specular(0.8, 64.0),
        ));
    }
    world.spawn((
        Transform::from_translation(Vec3::new(0.0, 0.6, 2.5)),
        Mesh::new(MeshData::cube()),
        Material::color(Vec3::new(0.9, 0.9, 0.9)),
        Spin::new(Vec3::Y, 1.0),
    ));
    world.spawn((
        Transform::from_translation(Vec3::new(3.0, 1.5, 0.0)),
        PointLight {
            color: Vec3::new(1.0, 0.6, 0.3),
            intensity: 4.0,
            range: 12.0,
            shadows: None,
        },
        Mesh::new(MeshData::uv_sphere(0.15, 12, 6)),
        Material {
            ambient: 4.0,
            ..Material::color(Vec3::new(1.0, 0.6, 0.3))
        },
        Orbit {
            center: Vec3::new(0.0, 1.5, 0.0),
            radius: 3.0,
            speed: 0.8,
            phase: 0.0,
        },
    ));
    world.spawn((DirectionalLight::default(),));
    let orbit = OrbitController {
        target: Vec3::new(0.0, 0.5, 0.0),
        distance: 9.0,
        yaw: 0.3,
        pitch: 0.35,
        ..Default::default()
    };
    let main = world.spawn((
        Camera {
            post: PostStack::new([
                Bloom::default().into(),
                Tonemap::default().into(),
                Vignette::default().into(),
            ]),
            ..Camera::default()
        },
        orbit.transform(),
        orbit,
    ));
    let pip = world.spawn((
        Camera {
            order: 1,
            clear_color: Vec3::new(0.2, 0.2, 0.2),
            post: PostStack::new([
                Greyscale::default().into(),
                Tonemap::default().into(),
                Vignette::default().into(),
            ]),
            ..Camera::default()
        },
        Transform::looking_at(Vec3::new(0.0, 12.0, 0.01), Vec3::ZERO, Vec3::Y),
        PIP,
    ));
    (main, pip)
}

/// The split-screen [`App`].
pub fn app(options: Options) -> App {
    let mut world = World::new();
    build(&mut world);
    App::new(world)
        .with_title("Glint split screen (drag to orbit, scroll to zoom, F1 inspector)")
        .with_options(options)
        .add_system(|world, time, _| animate(world, time))
        .add_system(camera_controllers)
}
