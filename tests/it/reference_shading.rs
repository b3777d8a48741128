//! The lit pass against the f64 reference (`glint-reference`): analytic scenes, a plane and a
//! sphere under each light type, compared at every interior pixel.
//!
//! Allowed error: 1/255 in the 8-bit output (one step of rounding), and 0.15% relative in the
//! HDR target. Measured on lavapipe: at most 0.097% relative (the f16 target's rounding, 2⁻¹¹,
//! plus f32 shading) and 1/255 in the output.

#[path = "reference_shading/ambient_occlusion.rs"]
mod ambient_occlusion;
use crate::common;
#[path = "reference_shading/light_clusters.rs"]
mod light_clusters;

use common::{ReferenceReport, compare_with_reference, renderer};
use glint::prelude::*;

const MAX_OUTPUT_ERROR: u8 = 1;
const MAX_HDR_RELATIVE: f64 = 0.0015;

fn world_with_camera(eye: Vec3, target: Vec3) -> World {
    let mut world = World::new();
    world.spawn((
        Camera {
            clear_color: Vec3::ZERO,
            ..Camera::default().with_size(96, 96)
        },
        Transform::looking_at(eye, target, Vec3::Y),
    ));
    world
}

fn plane(world: &mut World, material: Material) {
    world.spawn((
        Transform::IDENTITY,
        Mesh::new(MeshData::plane(8.0, 4)),
        material,
    ));
}

fn sphere(world: &mut World, material: Material) {
    world.spawn((
        Transform::from_translation(Vec3::new(0.0, 1.0, 0.0)),
        Mesh::new(MeshData::uv_sphere(1.0, 64, 32)),
        material,
    ));
}

fn check(name: &str, world: &World) -> ReferenceReport {
    check_with(&mut renderer(), name, world)
}

fn check_with(r: &mut Renderer, name: &str, world: &World) -> ReferenceReport {
    let report = compare_with_reference(r, world);
    println!("{name}: {report:?}");
    assert!(
        report.compared > 2000,
        "{name}: only {} pixels compared",
        report.compared
    );
    assert!(
        report.max_output_error <= MAX_OUTPUT_ERROR,
        "{name}: 8-bit output off the reference by {} / 255",
        report.max_output_error
    );
    assert!(
        report.max_hdr_relative <= MAX_HDR_RELATIVE,
        "{name}: HDR off the reference by {:.4} relative",
        report.max_hdr_relative
    );
    report
}

fn material() -> Material {
    Material {
        base_color: Vec3::new(0.6, 0.4, 0.3),
        ambient: 0.1,
        specular_color: Vec3::new(1.0, 0.9, 0.8),
        specular_strength: 0.4,
        shininess: 24.0,
        ..Material::default()
    }
}

#[test]
fn plane_under_directional_light() {
    let mut world = world_with_camera(Vec3::new(0.0, 3.0, 4.0), Vec3::ZERO);
    plane(&mut world, material());
    world.spawn((DirectionalLight {
        direction: Vec3::new(0.3, -1.0, -0.6),
        color: Vec3::new(1.0, 0.9, 0.8),
        intensity: 0.8,
        shadows: None,
    },));
    check("plane / directional", &world);
}

#[test]
fn plane_under_point_light() {
    let mut world = world_with_camera(Vec3::new(0.0, 3.0, 4.0), Vec3::ZERO);
    plane(&mut world, material().with_specular(0.6, 64.0));
    world.spawn((
        PointLight {
            color: Vec3::new(0.9, 0.8, 1.0),
            intensity: 1.5,
            range: 6.0,
            shadows: None,
        },
        Transform::from_translation(Vec3::new(0.5, 0.8, 0.5)),
    ));
    check("plane / point", &world);
}

#[test]
fn plane_under_ambient_light() {
    let mut world = world_with_camera(Vec3::new(0.0, 3.0, 4.0), Vec3::ZERO);
    plane(
        &mut world,
        Material {
            ambient: 0.8,
            ..material()
        },
    );
    world.spawn((AmbientLight {
        color: Vec3::new(0.7, 0.8, 1.0),
        intensity: 0.9,
    },));
    check("plane / ambient", &world);
}

#[test]
fn sphere_under_directional_light() {
    let mut world = world_with_camera(Vec3::new(0.0, 1.5, 3.2), Vec3::new(0.0, 1.0, 0.0));
    sphere(&mut world, material().with_specular(0.8, 96.0));
    world.spawn((DirectionalLight {
        direction: Vec3::new(-0.5, -0.6, -0.8),
        color: Vec3::ONE,
        intensity: 0.9,
        shadows: None,
    },));
    check("sphere / directional", &world);
}

#[test]
fn sphere_under_point_lights() {
    let mut world = world_with_camera(Vec3::new(0.0, 1.5, 3.2), Vec3::new(0.0, 1.0, 0.0));
    sphere(&mut world, material());
    for (p, c) in [
        (Vec3::new(2.0, 2.0, 2.0), Vec3::new(1.0, 0.4, 0.3)),
        (Vec3::new(-2.0, 1.0, 1.5), Vec3::new(0.3, 0.5, 1.0)),
    ] {
        world.spawn((
            PointLight {
                color: c,
                intensity: 3.0,
                range: f32::INFINITY,
                shadows: None,
            },
            Transform::from_translation(p),
        ));
    }
    check("sphere / points", &world);
}

#[test]
fn exposure_scales_the_output() {
    let mut world = world_with_camera(Vec3::new(0.0, 3.0, 4.0), Vec3::ZERO);
    plane(&mut world, material());
    world.spawn((DirectionalLight {
        direction: Vec3::new(0.0, -1.0, -0.2),
        intensity: 0.2,
        ..Default::default()
    },));
    for (_, camera) in world.query_mut::<(Entity, &mut Camera)>() {
        camera.exposure = 1.5;
    }
    check("plane / exposure +1.5", &world);
}

#[test]
fn many_point_lights_all_count() {
    // 300 dim lights on a ring, past the 256 the renderer must hold. The reference sums all 300;
    // a GPU that dropped any (say those past 256, ~15% of the light) would miss by far more than
    // the 0.15% allowed.
    let mut world = world_with_camera(Vec3::new(0.0, 6.0, 6.0), Vec3::ZERO);
    plane(&mut world, material().with_specular(0.2, 8.0));
    for i in 0..300 {
        let a = i as f32 / 300.0 * std::f32::consts::TAU;
        world.spawn((
            PointLight {
                color: glint::scenes::hue_to_rgb(i as f32 / 300.0),
                intensity: 0.02,
                range: 8.0,
                shadows: None,
            },
            Transform::from_translation(Vec3::new(3.0 * a.cos(), 0.5, 3.0 * a.sin())),
        ));
    }
    assert_eq!(extract(&world, &Time::default()).point_lights.len(), 300);
    check("plane / 300 point lights", &world);
}

#[test]
fn more_lights_than_a_uniform_block_holds_all_count() {
    // Past MAX_UNIFORM_LIGHTS the lit shader reads its lights from a storage array (another
    // pipeline layout and shader path): 1,100 dim lights must still all count.
    let n = glint::render::lit::MAX_UNIFORM_LIGHTS as usize + 76;
    let mut world = world_with_camera(Vec3::new(0.0, 6.0, 6.0), Vec3::ZERO);
    plane(&mut world, material().with_specular(0.2, 8.0));
    for i in 0..n {
        let a = i as f32 / n as f32 * std::f32::consts::TAU;
        world.spawn((
            PointLight {
                color: glint::scenes::hue_to_rgb(i as f32 / n as f32),
                intensity: 0.006,
                range: 8.0,
                shadows: None,
            },
            Transform::from_translation(Vec3::new(3.0 * a.cos(), 0.5, 3.0 * a.sin())),
        ));
    }
    let scene = extract(&world, &Time::default());
    let table = glint::render::FrameLights::of(&scene);
    let slots = glint::render::lit::LightSlots::of(&scene, &table, None);
    assert!(!slots.uniform(), "{slots}");
    // Through the clusters (the default), and with every fragment looping over every light.
    check("plane / 1,100 point lights (clusters)", &world);
    let mut every = renderer();
    every.set_light_clusters(None);
    check_with(&mut every, "plane / 1,100 point lights (storage)", &world);
}

fn spot(world: &mut World, light: SpotLight) {
    // 2.5 m above the plane, aimed at (0.5, 0, 0).
    world.spawn((
        light,
        Transform::looking_at(Vec3::new(-0.3, 2.5, 0.2), Vec3::new(0.5, 0.0, 0.0), Vec3::Z),
    ));
}

#[test]
fn plane_and_sphere_under_a_spot_light() {
    let mut world = world_with_camera(Vec3::new(0.0, 3.0, 4.0), Vec3::ZERO);
    plane(&mut world, material().with_specular(0.6, 64.0));
    spot(
        &mut world,
        SpotLight {
            color: Vec3::new(1.0, 0.9, 0.7),
            intensity: 6.0,
            range: 12.0,
            inner_angle: 0.25,
            outer_angle: 0.6,
            shadows: None,
        },
    );
    check("plane / spot", &world);
    let mut world = world_with_camera(Vec3::new(0.0, 1.5, 3.2), Vec3::new(0.0, 1.0, 0.0));
    sphere(&mut world, material().with_specular(0.8, 96.0));
    world.spawn((
        SpotLight {
            intensity: 8.0,
            inner_angle: 0.1,
            outer_angle: 0.35,
            ..SpotLight::default()
        },
        Transform::looking_at(Vec3::new(1.0, 2.5, 2.0), Vec3::new(0.0, 1.0, 0.0), Vec3::Y),
    ));
    check("sphere / spot", &world);
}

#[test]
fn spot_cones_at_their_extremes_stay_finite_and_bounded() {
    // Inner = outer (a hard edge), outer 0 (nothing lit), outer 90° (a half space), NaN angles.
    let lit = |light: SpotLight| {
        let mut world = world_with_camera(Vec3::new(0.0, 3.0, 4.0), Vec3::ZERO);
        plane(&mut world, material());
        spot(&mut world, light);
        let mut r = renderer();
        let frames = r.render(&extract(&world, &Time::default())).unwrap();
        let hdr = common::assert_hdr_sane(&r, frames[0].camera);
        hdr.pixels.iter().filter(|p| p[0] > 1e-4).count()
    };
    let base = SpotLight {
        intensity: 6.0,
        ..SpotLight::default()
    };
    let none = lit(SpotLight {
        outer_angle: 0.0,
        inner_angle: 0.0,
        ..base
    });
    let hard = lit(SpotLight {
        outer_angle: 0.5,
        inner_angle: 0.5,
        ..base
    });
    let soft = lit(SpotLight {
        outer_angle: 0.5,
        inner_angle: 0.1,
        ..base
    });
    let half = lit(SpotLight {
        outer_angle: std::f32::consts::FRAC_PI_2,
        inner_angle: 1.0,
        ..base
    });
    let nan = lit(SpotLight {
        outer_angle: f32::NAN,
        inner_angle: f32::NAN,
        ..base
    });
    println!("lit pixels: outer 0 {none}, hard {hard}, soft {soft}, 90° {half}, NaN {nan}");
    assert_eq!(none, 0, "an outer angle of 0 lights nothing");
    assert_eq!(nan, 0, "NaN angles count as 0");
    assert!(hard > 200 && (hard as f64 - soft as f64).abs() < 0.2 * soft as f64);
    assert!(
        half > 3 * soft,
        "a 90° cone lights the whole half space below it"
    );
}
