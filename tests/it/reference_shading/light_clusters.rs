//! Clustered light lists are exact: a frame whose point and spot lights are culled per cluster
//! equals, on every pixel, the frame whose fragments loop over every light (to the f16 target's
//! rounding, one step), for 1 to 4,096 lights, lights at the camera, behind it, straddling the
//! screen's edges, spots pointing away, ranges from 1e-3 to 1e5 and infinite, shadow-casting
//! lights, and clusters reached by more lights than a list holds. A module of the
//! reference-shading tests (one test binary fewer to link).

use crate::common::renderer;
use glint::prelude::*;
use glint::render::lit::ClusterGrid;

const SIZE: (u32, u32) = (160, 96);

/// A small deterministic generator (the scenes must not change from run to run).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f32 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }
}

/// A floor and a sphere seen from above at a slant, lit by a dim sun.
fn stage(floor: f32) -> World {
    let mut world = World::new();
    world.spawn((
        Camera {
            clear_color: Vec3::ZERO,
            ..Camera::default().with_size(SIZE.0, SIZE.1)
        },
        Transform::looking_at(
            Vec3::new(0.0, floor * 0.55, floor * 0.5),
            Vec3::ZERO,
            Vec3::Y,
        ),
    ));
    world.spawn((
        Transform::IDENTITY,
        Mesh::new(MeshData::plane(floor, 4)),
        Material::color(Vec3::new(0.7, 0.7, 0.65)).with_specular(0.3, 32.0),
    ));
    world.spawn((
        Transform::from_translation(Vec3::new(0.5, 1.0, -0.5)),
        Mesh::new(MeshData::uv_sphere(1.0, 32, 16)),
        Material::color(Vec3::new(0.6, 0.4, 0.3)).with_specular(0.5, 64.0),
    ));
    world.spawn((DirectionalLight {
        direction: Vec3::new(0.3, -1.0, -0.4),
        intensity: 0.05,
        ..DirectionalLight::default()
    },));
    world
}

/// `n` lamps of range 1.5 scattered over the floor (a few of them spots).
fn lamps(world: &mut World, n: usize, floor: f32, seed: u64) {
    let mut rng = Lcg(seed);
    for i in 0..n {
        let p = Vec3::new(
            (rng.next() - 0.5) * floor,
            0.1 + rng.next() * 0.8,
            (rng.next() - 0.5) * floor,
        );
        let color = glint::scenes::hue_to_rgb(rng.next());
        if i % 7 == 3 {
            world.spawn((
                SpotLight {
                    color,
                    intensity: 1.5,
                    range: 1.5,
                    inner_angle: 0.3,
                    outer_angle: 0.6,
                    shadows: None,
                },
                Transform::looking_at(p, p + Vec3::new(0.3, -1.0, 0.2), Vec3::Z),
            ));
        } else {
            world.spawn((
                PointLight {
                    color,
                    intensity: 0.6,
                    range: 1.5,
                    shadows: None,
                },
                Transform::from_translation(p),
            ));
        }
    }
}

/// Renders `world` with `grid` and with every fragment looping over every light, and returns
/// the largest difference in f16 steps of the HDR scene colour, the clustered frame's stats,
/// and both plans.
fn clustered_against_every_light(
    world: &World,
    grid: ClusterGrid,
) -> (u32, glint::render::lit::ClusterStats, String, String) {
    let scene = extract(world, &Time::default());
    let render = |grid: Option<ClusterGrid>| {
        let mut r = renderer();
        r.set_light_clusters(grid);
        let frames = r.render(&scene).expect("a frame");
        let hdr = r
            .read_scene_color(frames[0].camera)
            .expect("the scene colour");
        (hdr, frames[0].clone())
    };
    let (clustered, frame) = render(Some(grid));
    let (every, every_frame) = render(None);
    let mut worst = 0u32;
    let mut lit = 0usize;
    for (a, b) in clustered.pixels.iter().zip(&every.pixels) {
        for c in 0..3 {
            assert!(a[c].is_finite(), "a non-finite texel");
            let (x, y) = (half::f16::from_f32(a[c]), half::f16::from_f32(b[c]));
            // The stored values are f16: their bit patterns, as integers, count f16 steps.
            worst = worst.max((i32::from(x.to_bits()) - i32::from(y.to_bits())).unsigned_abs());
        }
        lit += usize::from(b[0] + b[1] + b[2] > 1e-3);
    }
    assert!(
        lit > clustered.pixels.len() / 2,
        "only {lit} pixels lit: the scene does not test much"
    );
    (
        worst,
        frame.light_clusters.expect("clustered frames have stats"),
        frame.plan.to_string(),
        every_frame.plan.to_string(),
    )
}

fn check_exact(name: &str, world: &World, grid: ClusterGrid) -> glint::render::lit::ClusterStats {
    let (worst, stats, plan, every) = clustered_against_every_light(world, grid);
    println!(
        "{name}: at most {worst} f16 steps apart; {:.2} lights per cluster, at most {}, {} overflowed; {:.3} ms to build",
        stats.mean_lights(),
        stats.max_lights,
        stats.overflowed,
        stats.build_ms
    );
    assert!(
        worst <= 1,
        "{name}: clustered and every-light frames differ by {worst} f16 steps"
    );
    assert!(plan.contains("per cluster"), "{name}: {plan}");
    assert!(!every.contains("per cluster"), "{name}: {every}");
    stats
}

#[test]
fn clusters_equal_every_light_from_1_to_4096_lamps() {
    for (n, floor, tile) in [
        (1, 6.0, 64),
        (16, 10.0, 64),
        (256, 24.0, 32),
        (4096, 48.0, 16),
    ] {
        let mut world = stage(floor);
        lamps(&mut world, n, floor, 7 + n as u64);
        let grid = ClusterGrid {
            tile,
            slices: 16,
            always: true,
        };
        let stats = check_exact(&format!("{n} lamps"), &world, grid);
        assert!(stats.entries > 0, "{n} lamps: no cluster lists a light");
        assert_eq!(stats.overflowed, 0, "{n} lamps: {stats:?}");
        if n >= 256 {
            // Culling works: a cluster lists a small share of the scene's lights.
            assert!(
                stats.mean_lights() < n as f64 / 20.0,
                "{n} lamps: {:.1} lights per cluster",
                stats.mean_lights()
            );
        }
    }
}

#[test]
fn clusters_are_exact_at_the_extremes() {
    let mut world = stage(10.0);
    lamps(&mut world, 40, 10.0, 99);
    let eye = Vec3::new(0.0, 5.5, 5.0);
    let point = |range: f32, intensity: f32| PointLight {
        color: Vec3::new(1.0, 0.8, 0.6),
        intensity,
        range,
        shadows: None,
    };
    // At the camera, behind it, touching the floor with a range of 1 mm, reaching 100 km, and
    // without a range.
    world.spawn((point(4.0, 0.5), Transform::from_translation(eye)));
    world.spawn((
        point(3.0, 2.0),
        Transform::from_translation(eye + Vec3::new(0.0, 0.5, 2.0)),
    ));
    world.spawn((
        point(1e-3, 1.0),
        Transform::from_translation(Vec3::new(1.0, 0.0005, 1.0)),
    ));
    world.spawn((
        point(1e5, 0.02),
        Transform::from_translation(Vec3::new(-3.0, 2.0, -2.0)),
    ));
    world.spawn((
        point(f32::INFINITY, 0.01),
        Transform::from_translation(Vec3::new(3.0, 3.0, 0.0)),
    ));
    // Across the frame's left and bottom edges.
    world.spawn((
        point(2.5, 1.0),
        Transform::from_translation(Vec3::new(-7.5, 0.3, 0.0)),
    ));
    world.spawn((
        point(2.0, 1.0),
        Transform::from_translation(Vec3::new(0.0, 0.3, 4.5)),
    ));
    // A spot pointing away from everything, one straight down, one wide.
    let spot = |outer: f32| SpotLight {
        color: Vec3::new(0.6, 0.8, 1.0),
        intensity: 3.0,
        range: 5.0,
        inner_angle: outer * 0.5,
        outer_angle: outer,
        shadows: None,
    };
    world.spawn((
        spot(0.4),
        Transform::looking_at(Vec3::new(2.0, 1.0, 2.0), Vec3::new(2.0, 5.0, 2.0), Vec3::Z),
    ));
    world.spawn((
        spot(0.3),
        Transform::looking_at(
            Vec3::new(-2.0, 2.5, 1.0),
            Vec3::new(-2.0, 0.0, 1.0),
            Vec3::Z,
        ),
    ));
    world.spawn((
        spot(1.5),
        Transform::looking_at(
            Vec3::new(2.5, 2.0, -2.0),
            Vec3::new(2.5, 0.0, -2.0),
            Vec3::Z,
        ),
    ));
    // Shadow-casting lamps and a spot, whose lookups the clusters gate.
    for (i, x) in [-2.5f32, 0.0, 2.5].into_iter().enumerate() {
        world.spawn((
            PointLight {
                shadows: Some(ShadowSettings::default()),
                ..point(3.0, 1.5)
            },
            Transform::from_translation(Vec3::new(x, 1.5 + i as f32 * 0.3, 2.0)),
        ));
    }
    world.spawn((
        SpotLight {
            shadows: Some(ShadowSettings::default()),
            ..spot(0.7)
        },
        Transform::looking_at(
            Vec3::new(0.0, 4.0, -3.0),
            Vec3::new(0.5, 0.0, -0.5),
            Vec3::Z,
        ),
    ));
    // Refused at extract with a reason: NaN and infinite positions.
    let nan = world.spawn((point(2.0, 1.0), Transform::from_translation(Vec3::NAN)));
    let inf = world.spawn((
        point(2.0, 1.0),
        Transform::from_translation(Vec3::new(f32::INFINITY, 0.0, 0.0)),
    ));
    let scene = extract(&world, &Time::default());
    for entity in [nan, inf] {
        assert!(
            scene.skipped.iter().any(|s| s.entity == entity),
            "a light at a non-finite position is refused with a reason"
        );
    }
    for tile in [4, 64] {
        let stats = check_exact(
            &format!("extremes, {tile} px tiles"),
            &world,
            ClusterGrid {
                tile,
                slices: 24,
                always: true,
            },
        );
        // The light without a range (and the 100 km one) reach every cluster.
        assert!(stats.entries >= 2 * stats.clusters(), "{stats:?}");
    }
}

#[test]
fn a_crowded_cluster_shades_every_light_and_says_so() {
    let mut world = stage(8.0);
    // 300 lamps around one spot: more than a cluster lists.
    let mut rng = Lcg(3);
    for _ in 0..300 {
        world.spawn((
            PointLight {
                color: glint::scenes::hue_to_rgb(rng.next()),
                intensity: 0.02,
                range: 2.0,
                shadows: None,
            },
            Transform::from_translation(Vec3::new(
                rng.next() * 0.5,
                0.3 + rng.next() * 0.2,
                rng.next() * 0.5,
            )),
        ));
    }
    let grid = ClusterGrid {
        always: true,
        ..ClusterGrid::default()
    };
    let stats = check_exact("300 lamps in one place", &world, grid);
    assert!(stats.overflowed > 0, "{stats:?}");
    assert!(stats.max_lights >= 300, "{stats:?}");
}

#[test]
fn a_scene_without_point_or_spot_lights_is_untouched() {
    let world = stage(10.0);
    let scene = extract(&world, &Time::default());
    let render = |grid: Option<ClusterGrid>| {
        let mut r = renderer();
        r.set_light_clusters(grid);
        let frames = r.render(&scene).expect("a frame");
        let hdr = r.read_scene_color(frames[0].camera).unwrap();
        assert!(frames[0].light_clusters.is_none());
        (hdr.pixels, frames[0].plan.clone())
    };
    let (with, with_plan) = render(Some(ClusterGrid::default()));
    let (without, without_plan) = render(None);
    assert_eq!(with_plan, without_plan);
    assert!(with == without, "the frames differ");
}

#[test]
fn clusters_are_used_where_they_pay() {
    // Three lamps that each reach the whole frame: a loop over every light costs less.
    let mut large = stage(10.0);
    for x in [-2.0f32, 0.0, 2.0] {
        large.spawn((
            PointLight {
                color: Vec3::ONE,
                intensity: 2.0,
                range: 40.0,
                shadows: None,
            },
            Transform::from_translation(Vec3::new(x, 2.0, 0.0)),
        ));
    }
    // 256 small lamps: each fragment shades the few of its cluster.
    let mut small = stage(24.0);
    lamps(&mut small, 256, 24.0, 5);
    for (name, world, clustered) in [
        ("3 large lamps", large, false),
        ("256 small lamps", small, true),
    ] {
        let mut r = renderer();
        let frames = r
            .render(&extract(&world, &Time::default()))
            .expect("a frame");
        assert_eq!(
            frames[0].light_clusters.is_some(),
            clustered,
            "{name}: {}",
            frames[0].plan
        );
    }
}

#[test]
fn lamps_that_come_and_go_are_all_shaded() {
    // One renderer, frame after frame: 10 lamps, then 15, then 12 and 2 more spots. Each frame
    // must equal a fresh renderer's (the light arrays are bound at the new length).
    let mut world = stage(12.0);
    lamps(&mut world, 10, 12.0, 21);
    let mut kept = renderer();
    for (points, seed) in [(0, 0), (5, 22), (2, 23)] {
        lamps(&mut world, points, 12.0, seed);
        let scene = extract(&world, &Time::default());
        let frames = kept.render(&scene).expect("a frame");
        assert!(frames[0].light_clusters.is_some(), "{}", frames[0].plan);
        let again = kept.read_scene_color(frames[0].camera).unwrap();
        let mut fresh = renderer();
        let fresh_frames = fresh.render(&scene).expect("a frame");
        let want = fresh.read_scene_color(fresh_frames[0].camera).unwrap();
        assert!(
            again.pixels == want.pixels,
            "{} point and spot lights: the kept renderer's frame differs from a fresh one's",
            scene.point_lights.len() + scene.spot_lights.len()
        );
    }
}

#[test]
fn clusters_are_exact_with_msaa() {
    // Four samples per pixel: the fragment still finds its cluster from its pixel.
    let mut world = stage(16.0);
    lamps(&mut world, 200, 16.0, 31);
    for camera in world.query_mut::<&mut Camera>() {
        camera.msaa = 4;
    }
    let grid = ClusterGrid {
        always: true,
        ..ClusterGrid::default()
    };
    let stats = check_exact("200 lamps, MSAA 4×", &world, grid);
    assert!(stats.entries > 0);
}
