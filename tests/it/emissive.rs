//! Emissive materials: emission against the f64 reference, with and without an emissive map;
//! bloom spreading a bright emitter; extreme strengths; the map's shader path only where used.

use crate::common;

use common::{assert_hdr_sane, compare_with_reference, renderer};
use glint::prelude::*;

const SIZE: u32 = 96;

/// Three spheres glowing at strengths under 1, about 1 and over 1 (clamped by the output), lit
/// by a dim sun, on a dark ground; `material` replaces the middle one's.
fn glowing_world(middle: Material) -> (World, Entity) {
    let mut world = World::new();
    let sphere = Mesh::new(MeshData::uv_sphere(0.7, 32, 16));
    world.spawn((
        Transform::from_translation(Vec3::new(0.0, -0.8, 0.0)),
        Mesh::new(MeshData::plane(8.0, 1)),
        Material::color(Vec3::splat(0.2)),
    ));
    let spheres = [
        Material::color(Vec3::splat(0.3)).with_emission(Vec3::new(0.2, 0.05, 0.02), 1.0),
        middle,
        Material::color(Vec3::splat(0.3)).with_emission(Vec3::new(0.1, 0.3, 1.0), 0.5),
    ];
    for (i, m) in spheres.into_iter().enumerate() {
        world.spawn((
            Transform::from_translation(Vec3::new(-1.6 + 1.6 * i as f32, 0.0, 0.0)),
            sphere.clone(),
            m,
        ));
    }
    world.spawn((DirectionalLight {
        direction: Vec3::new(-0.3, -1.0, -0.4),
        intensity: 0.3,
        ..Default::default()
    },));
    let cam = world.spawn((
        Camera {
            clear_color: Vec3::ZERO,
            ..Camera::default().with_size(SIZE * 2, SIZE)
        },
        Transform::looking_at(Vec3::new(0.0, 1.0, 4.5), Vec3::ZERO, Vec3::Y),
    ));
    (world, cam)
}

/// An 8×8 sRGB texture of one colour: the map's path (binding, sRGB decode, product) with no
/// filtering in play.
fn uniform_map() -> Texture {
    Texture::new(TextureData::new(8, 8, [200, 120, 60, 255].repeat(64), true).unwrap())
}

/// A smooth 8×8 sRGB tent (rising to the middle, falling back, so that it also wraps
/// smoothly), magnified on screen, so that GPU and reference filter alike.
fn gradient() -> Texture {
    let tent = |i: u32| (i.min(7 - i) * 60) as u8;
    let mut rgba = Vec::new();
    for y in 0..8u32 {
        for x in 0..8u32 {
            rgba.extend([tent(x), tent(y), 200, 255]);
        }
    }
    Texture::new(TextureData::new(8, 8, rgba, true).unwrap())
}

/// A plane seen head-on, its 8×8 emissive map magnified to about 12 pixels a texel (so the GPU
/// samples mip 0, as the reference's bilinear lookup does), under a dim light.
fn mapped_plane_world(material: Material) -> World {
    let mut world = World::new();
    world.spawn((
        Transform::IDENTITY,
        Mesh::new(MeshData::plane(2.0, 1)),
        material,
    ));
    world.spawn((DirectionalLight {
        direction: Vec3::new(-0.3, -1.0, -0.4),
        intensity: 0.3,
        ..Default::default()
    },));
    world.spawn((
        Camera {
            clear_color: Vec3::ZERO,
            fov_y: 40f32.to_radians(),
            ..Camera::default().with_size(SIZE, SIZE)
        },
        Transform::looking_at(Vec3::new(0.0, 3.0, 0.001), Vec3::ZERO, Vec3::Y),
    ));
    world
}

#[test]
fn emission_matches_the_reference() {
    let mut r = renderer();
    let constant = Material::color(Vec3::splat(0.3)).with_emission(Vec3::new(1.0, 0.8, 0.3), 0.6);
    let mapped = |map: Texture| Material {
        emissive_texture: Some(map),
        ..Material::color(Vec3::splat(0.1)).with_emission(Vec3::ONE, 0.9)
    };
    // Bounds: 1/255 for the emission itself, as the issue asks, with a constant and with a
    // uniform map; the tent adds lavapipe's bilinear filtering, whose weights come in coarse
    // steps (at 11 pixels a texel, two neighbouring pixels often get the same weight: up to 6
    // steps off an exact bilinear on the tent's 60-step slopes, measured).
    for (name, world, bound) in [
        ("constant", glowing_world(constant).0, 1),
        ("uniform map", mapped_plane_world(mapped(uniform_map())), 1),
        ("tent map", mapped_plane_world(mapped(gradient())), 8),
    ] {
        let report = compare_with_reference(&mut r, &world);
        println!("{name}: {report:?}");
        assert!(report.compared > 2000, "{name}: {report:?}");
        assert!(
            report.max_output_error <= bound,
            "{name}: {} steps off the reference",
            report.max_output_error
        );
    }
}

#[test]
fn emission_does_not_depend_on_lights_and_a_dark_scene_shows_it() {
    let mut world = World::new();
    world.spawn((
        Transform::IDENTITY,
        Mesh::new(MeshData::uv_sphere(1.0, 24, 12)),
        Material::color(Vec3::ZERO).with_emission(Vec3::new(0.5, 0.25, 0.0), 1.0),
    ));
    let cam = world.spawn((
        Camera {
            clear_color: Vec3::ZERO,
            ..Camera::default().with_size(32, 32)
        },
        Transform::looking_at(Vec3::new(0.0, 0.0, 4.0), Vec3::ZERO, Vec3::Y),
    ));
    let mut r = renderer();
    r.render(&extract(&world, &Time::default())).unwrap();
    let hdr = assert_hdr_sane(&r, cam);
    let centre = hdr.get(16, 16);
    assert!(
        (centre[0] - 0.5).abs() < 1e-3 && (centre[1] - 0.25).abs() < 1e-3,
        "{centre:?}"
    );
    assert_eq!(hdr.get(0, 0)[0], 0.0);
}

#[test]
fn bloom_spreads_a_strong_emitter_and_stays_finite() {
    let mut world = World::new();
    world.spawn((
        Transform::IDENTITY,
        Mesh::new(MeshData::uv_sphere(0.5, 32, 16)),
        Material::color(Vec3::splat(0.2)).with_emission(Vec3::ONE, 50.0),
    ));
    let cam = world.spawn((
        Camera {
            clear_color: Vec3::ZERO,
            ..Camera::default().with_size(SIZE, SIZE)
        },
        Transform::looking_at(Vec3::new(0.0, 0.0, 6.0), Vec3::ZERO, Vec3::Y),
    ));
    let mut r = renderer();
    let render = |r: &mut Renderer, world: &mut World, post: PostStack| {
        world.get::<&mut Camera>(cam).unwrap().post = post;
        let f = r.render(&extract(world, &Time::default())).unwrap();
        r.read_output(f[0].camera).unwrap()
    };
    let tonemap = PostStack::new([Tonemap::default().into()]);
    let bloom = PostStack::new([Bloom::default().into(), Tonemap::default().into()]);
    let sharp = render(&mut r, &mut world, tonemap);
    assert_hdr_sane(&r, cam);
    let bloomed = render(&mut r, &mut world, bloom);
    assert_hdr_sane(&r, cam);
    // The sphere spans about 14 pixels; 20 pixels off its centre the frame is black without
    // bloom and glows with it, and the glow falls off with distance.
    let c = SIZE / 2;
    let at = |img: &image::RgbaImage, d: u32| img.get_pixel(c + d, c)[0];
    assert_eq!(at(&sharp, 20), 0);
    let (near, far) = (at(&bloomed, 12), at(&bloomed, 30));
    println!("bloom at 12 px: {near}, at 30 px: {far}");
    assert!(near > 20 && far > 0 && near > far, "{near} {far}");
    assert_eq!(at(&bloomed, 0), 255);
}

#[test]
fn extreme_strengths_stay_finite_and_nan_counts_as_none() {
    let mut r = renderer();
    let mut outputs = Vec::new();
    for strength in [0.0, 1e4, 1e30, f32::INFINITY, f32::NAN, -5.0] {
        let (world, cam) = glowing_world(
            Material::color(Vec3::splat(0.3)).with_emission(Vec3::new(1.0, 0.5, 0.25), strength),
        );
        r.render(&extract(&world, &Time::default())).unwrap();
        let hdr = assert_hdr_sane(&r, cam);
        let peak = hdr.pixels.iter().map(|p| p[0]).fold(0.0f32, f32::max);
        println!("strength {strength}: brightest red {peak}");
        if strength >= 1e30 {
            assert_eq!(peak, 65504.0, "{strength}: not clamped to the f16 range");
        }
        outputs.push(r.read_output(cam).unwrap());
    }
    // NaN and a negative strength give no emission: the frame of strength 0.
    assert_eq!(outputs[4], outputs[0]);
    assert_eq!(outputs[5], outputs[0]);
}

#[test]
fn the_emissive_map_path_exists_only_where_a_material_has_one() {
    let mut r = renderer();
    let constant = Material::color(Vec3::ONE).with_emission(Vec3::ONE, 2.0);
    let (world, _) = glowing_world(constant.clone());
    let f = r.render(&extract(&world, &Time::default())).unwrap();
    let text = f[0].plan.to_string();
    assert!(!text.contains("emissive map"), "{text}");
    let (world, _) = glowing_world(Material {
        emissive_texture: Some(gradient()),
        ..constant
    });
    let f = r.render(&extract(&world, &Time::default())).unwrap();
    assert!(f[0].plan.to_string().contains("+emissive map"));
}
