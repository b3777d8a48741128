//! Stability at the extremes: every case renders without panic, every HDR texel is finite and in
//! [0, 65504], and where the f64 reference defines the answer the GPU matches it (1/255 in the
//! output, 0.15% relative in HDR, as in `reference_shading`).

use crate::common;

use common::{ReferenceReport, assert_hdr_sane, compare, compare_with_reference, renderer};
use glint::prelude::*;
use glint::render::RenderError;

fn camera(world: &mut World, size: u32, eye: Vec3, target: Vec3) -> Entity {
    world.spawn((
        Camera {
            clear_color: Vec3::new(0.1, 0.1, 0.1),
            ..Camera::default().with_size(size, size)
        },
        Transform::looking_at(eye, target, Vec3::Y),
    ))
}

fn plane(world: &mut World, material: Material) {
    world.spawn((
        Transform::IDENTITY,
        Mesh::new(MeshData::plane(8.0, 2)),
        material,
    ));
}

/// Renders, checks HDR sanity, compares with the reference and asserts its tolerance.
fn matches_reference(name: &str, world: &World) -> ReferenceReport {
    let mut r = renderer();
    let report = compare_with_reference(&mut r, world);
    let camera = extract(world, &Time::default()).cameras[0].entity;
    assert_hdr_sane(&r, camera);
    println!("{name}: {report:?}");
    assert!(report.compared > 0, "{name}: nothing compared");
    assert!(report.max_output_error <= 1, "{name}: {report:?}");
    assert!(report.max_hdr_relative <= 0.0015, "{name}: {report:?}");
    report
}

fn point_light_scene(height: f32, intensity: f32) -> World {
    let mut world = World::new();
    camera(&mut world, 64, Vec3::new(0.0, 3.0, 0.01), Vec3::ZERO);
    plane(&mut world, Material::default());
    world.spawn((
        PointLight {
            color: Vec3::ONE,
            intensity,
            range: 5.0,
            shadows: None,
        },
        Transform::from_translation(Vec3::new(0.0, height, 0.0)),
    ));
    world
}

#[test]
fn point_light_touching_the_surface() {
    for height in [0.0, 1e-6] {
        let world = point_light_scene(height, 1.0);
        matches_reference(&format!("light at height {height}"), &world);
        // The spot under the light is bright, not a black hole.
        let mut r = renderer();
        let frames = r.render(&extract(&world, &Time::default())).unwrap();
        let out = r.read_output(frames[0].camera).unwrap();
        let centre = out.get_pixel(32, 32);
        assert!(centre[0] == 255 && centre[1] == 255, "centre {centre:?}");
    }
}

#[test]
fn huge_intensity_clamps_to_f16_range() {
    let world = point_light_scene(0.5, 1e6);
    let mut r = renderer();
    let frames = r.render(&extract(&world, &Time::default())).unwrap();
    let hdr = assert_hdr_sane(&r, frames[0].camera);
    let brightest = hdr.pixels.iter().map(|p| p[0]).fold(0.0, f32::max);
    assert_eq!(
        brightest, 65504.0,
        "the hot spot should sit at the f16 maximum"
    );
    matches_reference("intensity 1e6", &world);
}

#[test]
fn shininess_zero_one_and_a_million() {
    for shininess in [0.0, 1.0, 1e6] {
        let mut world = World::new();
        camera(&mut world, 64, Vec3::new(0.0, 2.0, 3.0), Vec3::ZERO);
        plane(
            &mut world,
            Material::default().with_specular(0.5, shininess),
        );
        world.spawn((DirectionalLight {
            direction: Vec3::new(0.0, -1.0, 1.2),
            ..Default::default()
        },));
        world.spawn((
            PointLight::default(),
            Transform::from_translation(Vec3::new(0.3, 1.0, 0.2)),
        ));
        matches_reference(&format!("shininess {shininess}"), &world);
    }
}

#[test]
fn light_opposite_the_view_and_grazing() {
    let eye = Vec3::new(0.0, 3.0, 3.0);
    let forward = (Vec3::ZERO - eye).normalize();
    for (name, direction) in [
        // The light shines back along the view ray: l = -v at the centre.
        ("opposite the view", -forward),
        // The light comes from behind the camera: l = v.
        ("along the view", forward),
        ("grazing", Vec3::X),
        ("nearly grazing", Vec3::new(1.0, -1e-4, 0.0)),
    ] {
        let mut world = World::new();
        camera(&mut world, 64, eye, Vec3::ZERO);
        plane(&mut world, Material::default().with_specular(1.0, 64.0));
        world.spawn((DirectionalLight {
            direction,
            ..Default::default()
        },));
        matches_reference(name, &world);
    }
}

#[test]
fn degenerate_triangles_and_zero_normals() {
    let mut mesh = MeshData::plane(2.0, 1);
    let base = mesh.positions.len() as u32;
    // A zero-area triangle (three equal points, zero normals) and a collinear one.
    for p in [
        Vec3::ZERO,
        Vec3::ZERO,
        Vec3::ZERO,
        Vec3::X,
        Vec3::X * 2.0,
        Vec3::X * 3.0,
    ] {
        mesh.positions.push(p + Vec3::Y * 0.1);
        mesh.normals.push(Vec3::ZERO);
        mesh.uvs.push(Vec2::ZERO);
        mesh.tangents.push(Vec4::ZERO);
    }
    mesh.indices.extend(base..base + 6);
    let mut world = World::new();
    camera(&mut world, 48, Vec3::new(0.0, 3.0, 2.0), Vec3::ZERO);
    world.spawn((Transform::IDENTITY, Mesh::new(mesh), Material::default()));
    world.spawn((DirectionalLight::default(),));
    matches_reference("degenerate triangles", &world);
}

#[test]
fn zero_scale_on_one_axis() {
    let mut world = World::new();
    camera(&mut world, 64, Vec3::new(0.0, 3.0, 4.0), Vec3::ZERO);
    plane(&mut world, Material::default());
    world.spawn((
        Transform::from_translation(Vec3::new(-1.0, 0.5, 0.0)).with_scale(Vec3::new(1.0, 0.0, 1.0)),
        Mesh::new(MeshData::cube()),
        Material::color(Vec3::X),
    ));
    world.spawn((
        Transform::from_translation(Vec3::new(1.0, 1.0, 0.0)).with_scale(Vec3::new(0.0, 1.0, 1.0)),
        Mesh::new(MeshData::uv_sphere(1.0, 16, 8)),
        Material::color(Vec3::Y),
    ));
    world.spawn((DirectionalLight::default(),));
    matches_reference("zero scale", &world);
}

fn offset_scene(offset: Vec3) -> World {
    let mut world = World::new();
    camera(&mut world, 96, offset + Vec3::new(0.0, 2.0, 4.0), offset);
    world.spawn((
        Transform::from_translation(offset),
        Mesh::new(MeshData::plane(8.0, 2)),
        Material::default(),
    ));
    world.spawn((
        Transform::from_translation(offset + Vec3::Y),
        Mesh::new(MeshData::uv_sphere(0.8, 48, 24)),
        Material::color(Vec3::new(0.8, 0.3, 0.2)).with_specular(0.8, 200.0),
    ));
    world.spawn((
        PointLight::default(),
        Transform::from_translation(offset + Vec3::new(1.0, 2.5, 1.0)),
    ));
    world
}

#[test]
fn huge_world_coordinates_render_like_the_origin() {
    let mut r = renderer();
    let mut render = |world: &World| {
        let frames = r.render(&extract(world, &Time::default())).unwrap();
        r.read_output(frames[0].camera).unwrap()
    };
    let at_origin = render(&offset_scene(Vec3::ZERO));
    let far_away = render(&offset_scene(Vec3::new(1e5, 0.0, 1e5)));
    let (report, _) = compare(&at_origin, &far_away);
    println!("1e5 vs origin: {report:?}");
    // Camera-relative rendering: the same picture up to rasterisation of f32 vertex positions.
    assert!(
        report.flip_mean < 0.001 && report.max_abs <= 2,
        "{report:?}"
    );
    // And the shifted scene still matches the reference.
    matches_reference("1e5 offset", &offset_scene(Vec3::new(1e5, 0.0, 1e5)));
}

#[test]
fn near_and_far_extremes_keep_depth_order() {
    let mut world = World::new();
    world.spawn((
        Camera {
            near: 1e-4,
            far: 1e6,
            ..Camera::default().with_size(64, 64)
        },
        Transform::IDENTITY,
    ));
    // A tiny quad 1 mm away, a big one at 1000 and two layers 1 unit apart at 5e5.
    let quad = |world: &mut World, z: f32, size: f32, color: Vec3| {
        world.spawn((
            Transform::from_translation(Vec3::new(0.0, 0.0, -z))
                .with_rotation(Quat::from_rotation_x(std::f32::consts::FRAC_PI_2))
                .with_scale(Vec3::splat(size)),
            Mesh::new(MeshData::plane(1.0, 1)),
            Material {
                ambient: 1.0,
                ..Material::color(color)
            },
        ));
    };
    quad(&mut world, 1e-3, 5e-4, Vec3::new(1.0, 0.0, 0.0));
    quad(&mut world, 1e3, 600.0, Vec3::new(0.0, 1.0, 0.0));
    quad(&mut world, 5e5 - 1.0, 9e5, Vec3::new(0.0, 0.0, 1.0));
    quad(&mut world, 5e5, 1.2e6, Vec3::new(1.0, 1.0, 0.0));
    world.spawn((AmbientLight::default(),));
    let report = matches_reference("near 1e-4, far 1e6", &world);
    assert!(report.compared > 1000);
}

#[test]
fn one_by_one_output() {
    let mut world = World::new();
    camera(&mut world, 1, Vec3::new(0.0, 2.0, 0.01), Vec3::ZERO);
    plane(&mut world, Material::default());
    world.spawn((DirectionalLight::default(),));
    let mut r = renderer();
    let frames = r.render(&extract(&world, &Time::default())).unwrap();
    let out = r.read_output(frames[0].camera).unwrap();
    assert_eq!(out.dimensions(), (1, 1));
    let hdr = assert_hdr_sane(&r, frames[0].camera);
    let scene = extract(&world, &Time::default());
    let (reference, _) = glint::reference::render_reference(&scene, &scene.cameras[0]);
    for c in 0..3 {
        let want = (glint::reference::linear_to_srgb(reference.pixels[0][c] as f64) * 255.0).round()
            as i32;
        assert!(
            (out.get_pixel(0, 0)[c] as i32 - want).abs() <= 1,
            "{:?} vs {want}",
            hdr.pixels[0]
        );
    }
}

#[test]
fn zero_size_is_a_clear_error() {
    let mut world = World::new();
    camera(&mut world, 0, Vec3::new(0.0, 2.0, 2.0), Vec3::ZERO);
    plane(&mut world, Material::default());
    let mut r = renderer();
    let err = r.render(&extract(&world, &Time::default())).unwrap_err();
    assert!(
        matches!(
            err,
            RenderError::ZeroSize {
                width: 0,
                height: 0
            }
        ),
        "{err}"
    );
    assert!(err.to_string().contains("0×0"), "{err}");
}

#[test]
fn nan_transform_skips_the_entity_and_renders_the_rest() {
    let mut world = World::new();
    let cam = camera(&mut world, 48, Vec3::new(0.0, 3.0, 3.0), Vec3::ZERO);
    plane(&mut world, Material::default());
    let bad = world.spawn((
        Transform::from_translation(Vec3::new(0.0, f32::NAN, 0.0)),
        Mesh::new(MeshData::cube()),
        Material::default(),
    ));
    let bad_light = world.spawn((
        PointLight {
            intensity: f32::NAN,
            ..Default::default()
        },
        Transform::IDENTITY,
    ));
    world.spawn((DirectionalLight::default(),));
    let scene = extract(&world, &Time::default());
    let skipped: Vec<_> = scene.skipped.iter().map(|s| s.entity).collect();
    assert_eq!(skipped, vec![bad, bad_light]);
    let mut r = renderer();
    r.render(&scene).unwrap();
    assert_hdr_sane(&r, cam);
    matches_reference("NaN entities skipped", &world);
}
