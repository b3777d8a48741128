//! Directional shadows (cascaded shadow maps) against ray-traced shadows in f64
//! (`glint_reference::render_reference` casts a shadow ray per pixel), and at the extremes.
//!
//! Measures: the fraction of pixels whose lit/shadowed state differs from the ray-traced image,
//! away from shadow and silhouette edges (where filtering and rasterisation rightly differ), and
//! the RMSE of the linear colour.

mod common;

use common::renderer;
use glint::prelude::*;
use glint::reference::{Hit, render_reference};
use glint::render::{PassKind, TargetRole};
use glint::scene::{NotShadowCaster, ShadowFilter, ShadowSettings};

const W: u32 = 160;
const H: u32 = 90;

/// A sphere, a cube and a thin pole over a plane, lit by a sun along `sun` casting shadows with
/// `settings` (none: no shadows), everything moved by `offset`.
fn shadow_scene(sun: Vec3, settings: Option<ShadowSettings>, offset: Vec3) -> World {
    let mut world = World::new();
    world.spawn((
        Camera {
            near: 0.1,
            far: 100.0,
            clear_color: Vec3::ZERO,
            ..Camera::default().with_size(W, H)
        },
        Transform::looking_at(
            offset + Vec3::new(0.0, 4.0, 7.0),
            offset + Vec3::new(0.0, 0.3, 0.0),
            Vec3::Y,
        ),
    ));
    let grey = Material {
        specular_strength: 0.0,
        ..Material::color(Vec3::splat(0.7))
    };
    world.spawn((
        Transform::from_translation(offset),
        Mesh::new(MeshData::plane(12.0, 1)),
        grey.clone(),
    ));
    world.spawn((
        Transform::from_translation(offset + Vec3::new(-1.5, 0.8, 0.0)),
        Mesh::new(MeshData::uv_sphere(0.8, 32, 16)),
        grey.clone(),
    ));
    world.spawn((
        Transform::from_translation(offset + Vec3::new(1.2, 0.5, 0.5)),
        Mesh::new(MeshData::cube()),
        grey.clone(),
    ));
    world.spawn((
        Transform::from_translation(offset + Vec3::new(0.2, 1.0, -1.2))
            .with_scale(Vec3::new(0.08, 2.0, 0.08)),
        Mesh::new(MeshData::cube()),
        grey,
    ));
    world.spawn((DirectionalLight {
        direction: sun,
        intensity: 2.0,
        shadows: settings,
        ..Default::default()
    },));
    world.spawn((AmbientLight {
        color: Vec3::ONE,
        intensity: 0.2,
    },));
    world
}

/// Whether every neighbour within `r` pixels has the same surface and the same state.
fn interior(hits: &[Option<Hit>], state: &[bool], x: u32, y: u32, r: i32) -> bool {
    let at = |x: i32, y: i32| (y * W as i32 + x) as usize;
    let (x, y) = (x as i32, y as i32);
    if x < r || y < r || x + r >= W as i32 || y + r >= H as i32 {
        return false;
    }
    let c = at(x, y);
    (-r..=r).all(|dy| {
        (-r..=r).all(|dx| {
            let n = at(x + dx, y + dy);
            hits[n].map(|h| h.draw) == hits[c].map(|h| h.draw) && state[n] == state[c]
        })
    })
}

struct ShadowReport {
    /// Pixels whose lit/shadowed state differs from the rays', of those compared.
    wrong: usize,
    compared: usize,
    rmse: f64,
    gpu_ms: f64,
}

/// Renders `world` on the GPU (HDR) and in f64 with and without shadow rays; compares the
/// states of pixels at least 2 pixels from a shadow or silhouette edge.
fn compare(world: &World) -> ShadowReport {
    let mut r = renderer();
    r.set_gpu_timing(true);
    let scene = extract(world, &Time::default());
    let frames = r.render(&scene).unwrap();
    let frames = r.render(&scene).unwrap_or(frames);
    let gpu = r.read_scene_color(frames[0].camera).unwrap();
    let gpu_ms = frames[0]
        .timings
        .iter()
        .filter(|t| t.pass == "shadow" || t.pass == "lit")
        .map(|t| t.gpu_ms)
        .sum();
    let camera = &scene.cameras[0];
    let (truth, hits) = render_reference(&scene, camera);
    let mut unshadowed = scene.clone();
    for l in &mut unshadowed.directional_lights {
        l.shadows = None;
    }
    let (lit, _) = render_reference(&unshadowed, camera);
    let mut sunless = scene.clone();
    sunless.directional_lights.clear();
    let (dark, _) = render_reference(&sunless, camera);
    let lum = |p: [f32; 4]| 0.2126 * p[0] as f64 + 0.7152 * p[1] as f64 + 0.0722 * p[2] as f64;
    let n = (W * H) as usize;
    // Shadowed: nearer the sunless value than the sunlit one.
    let shadowed = |v: f64, i: usize| v < (lum(lit.pixels[i]) + lum(dark.pixels[i])) * 0.5;
    let ref_shadowed: Vec<bool> = (0..n).map(|i| shadowed(lum(truth.pixels[i]), i)).collect();
    let (mut wrong, mut compared, mut sq) = (0, 0, 0.0);
    for y in 0..H {
        for x in 0..W {
            let i = (y * W + x) as usize;
            for c in 0..3 {
                sq += (gpu.pixels[i][c] as f64 - truth.pixels[i][c] as f64).powi(2);
            }
            // Only where the sun makes a visible difference, away from edges.
            let sun_share = lum(lit.pixels[i]) - lum(dark.pixels[i]);
            if hits[i].is_none() || sun_share < 0.02 || !interior(&hits, &ref_shadowed, x, y, 2) {
                continue;
            }
            compared += 1;
            wrong += usize::from(shadowed(lum(gpu.pixels[i]), i) != ref_shadowed[i]);
        }
    }
    ShadowReport {
        wrong,
        compared,
        rmse: (sq / (3 * n) as f64).sqrt(),
        gpu_ms,
    }
}

fn sun() -> Vec3 {
    Vec3::new(-0.6, -1.0, -0.5)
}

#[test]
fn shadows_match_ray_traced_shadows() {
    println!("| resolution | filter | GPU ms (shadow + lit) | wrong state | RMSE |");
    println!("|---:|---|---:|---:|---:|");
    for (resolution, filter) in [
        (512, ShadowFilter::Hard),
        (1024, ShadowFilter::Hard),
        (1024, ShadowFilter::Pcf3x3),
        (2048, ShadowFilter::Pcf3x3),
        (2048, ShadowFilter::Poisson16),
    ] {
        let settings = ShadowSettings {
            resolution,
            filter,
            ..Default::default()
        };
        let report = compare(&shadow_scene(sun(), Some(settings), Vec3::ZERO));
        let fraction = report.wrong as f64 / report.compared.max(1) as f64;
        println!(
            "| {resolution} | {filter:?} | {:.2} | {} of {} ({:.3} %) | {:.4} |",
            report.gpu_ms,
            report.wrong,
            report.compared,
            fraction * 100.0,
            report.rmse
        );
        assert!(
            report.compared > (W * H / 3) as usize,
            "too few pixels compared"
        );
        assert!(
            fraction < 0.005,
            "{resolution} {filter:?}: {} of {} pixels in the wrong state",
            report.wrong,
            report.compared
        );
    }
}

/// The scene colour of `world`'s first camera, with shadows as the world says.
fn hdr(world: &World) -> HdrImage {
    let mut r = renderer();
    let frames = r.render(&extract(world, &Time::default())).unwrap();
    r.read_scene_color(frames[0].camera).unwrap()
}

#[test]
fn an_unoccluded_plane_has_no_acne_from_overhead_to_a_low_sun() {
    for (name, sun) in [
        ("overhead", Vec3::NEG_Y),
        (
            "5° above the horizon",
            Vec3::new(-1.0, -(5f32.to_radians().tan()), 0.0),
        ),
        (
            "grazing 1°",
            Vec3::new(0.0, -(1f32.to_radians().tan()), -1.0),
        ),
    ] {
        let plane_only = |settings| {
            let mut world = shadow_scene(sun, settings, Vec3::ZERO);
            let casters: Vec<Entity> = world
                .query::<(Entity, &Mesh)>()
                .iter()
                .skip(1)
                .map(|(e, _)| e)
                .collect();
            for e in casters {
                world.despawn(e).unwrap();
            }
            world
        };
        for filter in [
            ShadowFilter::Hard,
            ShadowFilter::Pcf3x3,
            ShadowFilter::Poisson16,
        ] {
            let settings = ShadowSettings {
                filter,
                ..Default::default()
            };
            let with = hdr(&plane_only(Some(settings)));
            let without = hdr(&plane_only(None));
            let darker = with
                .pixels
                .iter()
                .zip(&without.pixels)
                .filter(|(a, b)| (0..3).any(|c| a[c] < b[c] * 0.999 - 1e-6))
                .count();
            assert_eq!(
                darker, 0,
                "{name}, {filter:?}: {darker} pixels shadowed on a bare plane"
            );
        }
    }
}

#[test]
fn shadows_cost_nothing_where_no_light_casts_them() {
    let mut r = renderer();
    let plan = |r: &mut Renderer, world: &World| {
        r.render(&extract(world, &Time::default())).unwrap()[0]
            .plan
            .clone()
    };
    let without = plan(&mut r, &shadow_scene(sun(), None, Vec3::ZERO));
    assert!(without.target(TargetRole::ShadowMap).is_none());
    assert!(
        !without
            .passes
            .iter()
            .any(|p| matches!(p.kind, PassKind::Shadow { .. }))
    );
    assert!(!without.to_string().contains("shadow"), "{without}");

    let settings = ShadowSettings {
        resolution: 512,
        cascades: 2,
        ..Default::default()
    };
    let with = plan(&mut r, &shadow_scene(sun(), Some(settings), Vec3::ZERO));
    println!("{with}");
    let map = with.target(TargetRole::ShadowMap).expect("a shadow map");
    assert_eq!(map.size, UVec2::new(1024, 512), "two cascades side by side");
    assert_eq!(map.bytes(), 512 * 512 * 4 * 2);
    assert!(matches!(
        with.passes[0].kind,
        PassKind::Shadow {
            cascades: 2,
            resolution: 512,
            ..
        }
    ));
    assert!(
        with.to_string()
            .contains("light 0 shadowed: 2 cascades, PCF 3×3")
    );
}

#[test]
fn shadows_far_from_the_origin_look_as_they_do_at_it() {
    let settings = Some(ShadowSettings::default());
    let at_origin = hdr(&shadow_scene(sun(), settings, Vec3::ZERO));
    let far = hdr(&shadow_scene(sun(), settings, Vec3::new(1e5, 0.0, -1e5)));
    let lum = |p: &[f32; 4]| 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
    let differ = at_origin
        .pixels
        .iter()
        .zip(&far.pixels)
        .filter(|(a, b)| (lum(a) - lum(b)).abs() > 0.05 * lum(a).max(0.05))
        .count();
    // f32 positions at 1e5 are 1/128 apart, so silhouettes shift by a pixel here and there.
    assert!(
        differ < (W * H / 100) as usize,
        "{differ} pixels differ at 1e5 from the origin"
    );
}

#[test]
fn a_caster_behind_the_camera_shadows_what_it_sees() {
    // Camera looks down at the ground; a slab behind and above it blocks a low sun coming from
    // behind the camera.
    let mut world = World::new();
    world.spawn((
        Camera {
            near: 0.1,
            far: 100.0,
            ..Camera::default().with_size(W, H)
        },
        Transform::looking_at(Vec3::new(0.0, 3.0, 0.0), Vec3::new(0.0, 0.0, -3.0), Vec3::Y),
    ));
    world.spawn((
        Transform::IDENTITY,
        Mesh::new(MeshData::plane(40.0, 1)),
        Material::color(Vec3::splat(0.7)),
    ));
    world.spawn((
        Transform::from_translation(Vec3::new(0.0, 4.0, 4.0)).with_scale(Vec3::new(6.0, 0.2, 2.0)),
        Mesh::new(MeshData::cube()),
        Material::default(),
    ));
    world.spawn((DirectionalLight {
        direction: Vec3::new(0.0, -1.0, -1.2),
        shadows: Some(ShadowSettings::default()),
        ..Default::default()
    },));
    let report = compare(&world);
    println!("{} of {} wrong", report.wrong, report.compared);
    assert!(report.compared > 100);
    assert!(report.wrong as f64 / (report.compared as f64) < 0.01);
    // And the slab really shadows part of the view: some of the ground is dark.
    let image = hdr(&world);
    let mut unlit = world;
    for l in unlit.query_mut::<&mut DirectionalLight>() {
        l.shadows = None;
    }
    let without = hdr(&unlit);
    let darker = image
        .pixels
        .iter()
        .zip(&without.pixels)
        .filter(|(a, b)| a[1] < b[1] * 0.8)
        .count();
    assert!(
        darker > (W * H / 20) as usize,
        "only {darker} pixels shadowed"
    );
}

#[test]
fn extreme_shadow_settings_and_scenes_stay_finite() {
    let finite = |world: &World, what: &str| {
        let image = hdr(world);
        assert!(
            image.pixels.iter().flatten().all(|v| v.is_finite()),
            "{what}: non-finite pixels"
        );
    };
    for settings in [
        ShadowSettings {
            resolution: 0,
            cascades: 0,
            depth_bias: f32::NAN,
            normal_offset: -3.0,
            max_distance: f32::INFINITY,
            split_lambda: 7.0,
            ..Default::default()
        },
        ShadowSettings {
            resolution: 100_000,
            cascades: 9,
            max_distance: 1e-6,
            ..Default::default()
        },
    ] {
        finite(
            &shadow_scene(sun(), Some(settings), Vec3::ZERO),
            &format!("{settings:?}"),
        );
    }
    // Near 1e-4, far 1e6.
    let mut world = shadow_scene(sun(), Some(ShadowSettings::default()), Vec3::ZERO);
    for c in world.query_mut::<&mut Camera>() {
        c.near = 1e-4;
        c.far = 1e6;
    }
    finite(&world, "near 1e-4, far 1e6");
    // A zero-scale caster, a zero-area triangle, a caster that is no caster.
    let mut world = shadow_scene(sun(), Some(ShadowSettings::default()), Vec3::ZERO);
    world.spawn((
        Transform::from_translation(Vec3::Y).with_scale(Vec3::ZERO),
        Mesh::new(MeshData::cube()),
        Material::default(),
    ));
    let mut flat = MeshData::cube();
    flat.positions
        .iter_mut()
        .for_each(|p| *p = Vec3::splat(0.5));
    world.spawn((Transform::IDENTITY, Mesh::new(flat), Material::default()));
    world.spawn((
        Transform::from_translation(Vec3::new(0.0, 2.0, 2.0)),
        Mesh::new(MeshData::cube()),
        Material::default(),
        NotShadowCaster,
    ));
    finite(&world, "degenerate casters");
    // Straight down and straight up (the light below the plane).
    finite(
        &shadow_scene(Vec3::NEG_Y, Some(ShadowSettings::default()), Vec3::ZERO),
        "down",
    );
    finite(
        &shadow_scene(Vec3::Y, Some(ShadowSettings::default()), Vec3::ZERO),
        "up",
    );
}

#[test]
fn shadowed_frames_are_byte_identical() {
    let world = shadow_scene(
        sun(),
        Some(ShadowSettings {
            filter: ShadowFilter::Poisson16,
            ..Default::default()
        }),
        Vec3::ZERO,
    );
    let frame = || {
        let mut r = renderer();
        let frames = r.render(&extract(&world, &Time::default())).unwrap();
        r.read_output(frames[0].camera).unwrap()
    };
    assert!(frame() == frame());
}
