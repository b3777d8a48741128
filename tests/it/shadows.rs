//! Directional shadows (cascaded shadow maps) against ray-traced shadows in f64
//! (`glint_reference::render_reference` casts a shadow ray per pixel), and at the extremes.
//!
//! Measures: the fraction of pixels whose lit/shadowed state differs from the ray-traced image,
//! away from shadow and silhouette edges (where filtering and rasterisation rightly differ), and
//! the RMSE of the linear colour.

use crate::common;

use common::renderer;
use glint::ground_truth::{ShadowError, shadow_error};
use glint::prelude::*;
use glint::reference::render_reference;
use glint::render::{PassKind, TargetRole};
use glint::scene::{NotShadowCaster, ShadowFilter, ShadowSettings};

const W: u32 = 160;
const H: u32 = 90;

fn shadow_scene(sun: Vec3, settings: Option<ShadowSettings>, offset: Vec3) -> World {
    let mut world = World::new();
    glint::scenes::shadow_scene(&mut world, sun, settings, offset, W, H);
    world
}

struct ShadowReport {
    error: ShadowError,
    gpu_ms: f64,
}

/// Renders `world` on the GPU (HDR, timed) and compares it with ray-traced shadows.
fn compare(world: &World) -> ShadowReport {
    let mut r = renderer();
    r.set_gpu_timing(true);
    let scene = extract(world, &Time::default());
    r.render(&scene).unwrap();
    let frames = r.render(&scene).unwrap();
    let gpu = r.read_scene_color(frames[0].camera).unwrap();
    let gpu_ms = frames[0]
        .timings
        .iter()
        .filter(|t| t.pass == "shadow" || t.pass == "lit")
        .map(|t| t.gpu_ms)
        .sum();
    ShadowReport {
        error: shadow_error(&scene, &gpu).unwrap(),
        gpu_ms,
    }
}

/// A sun 35° above the horizon: shadows long enough to have interiors at this size.
fn sun() -> Vec3 {
    Vec3::new(-1.0, -0.7, -0.6)
}

#[test]
fn shadows_match_ray_traced_shadows() {
    println!(
        "| resolution | filter | GPU ms (shadow + lit) | wrong state (of which ray-shadowed) | RMSE |"
    );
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
        let ShadowReport { error, gpu_ms } =
            compare(&shadow_scene(sun(), Some(settings), Vec3::ZERO));
        println!(
            "| {resolution} | {filter:?} | {gpu_ms:.2} | {} of {} ({}) ({:.3} %) | {:.4} |",
            error.wrong,
            error.compared,
            error.shadowed,
            error.wrong_fraction() * 100.0,
            error.rmse
        );
        assert!(
            error.compared > (W * H / 3) as usize,
            "too few pixels compared"
        );
        assert!(
            error.shadowed > 100,
            "too few shadowed pixels compared: {error:?}"
        );
        assert!(
            error.wrong_fraction() < 0.002,
            "{resolution} {filter:?}: {} of {} pixels in the wrong state",
            error.wrong,
            error.compared
        );
    }
    // The comparison can fail: a frame without the shadow map has its shadows missing.
    let settings = Some(ShadowSettings::default());
    let mut scene = extract(&shadow_scene(sun(), settings, Vec3::ZERO), &Time::default());
    let without = {
        let mut unshadowed = scene.clone();
        unshadowed.directional_lights[0].shadows = None;
        let mut r = renderer();
        let frames = r.render(&unshadowed).unwrap();
        r.read_scene_color(frames[0].camera).unwrap()
    };
    scene.directional_lights[0].shadows = settings;
    let missing = shadow_error(&scene, &without).unwrap();
    println!("without the map: {missing:?}");
    assert!(
        missing.wrong * 2 > missing.shadowed && missing.wrong_fraction() > 0.01,
        "the comparison cannot tell shadows from none: {missing:?}"
    );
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
    match &with.passes[0].kind {
        PassKind::Shadow { layout, .. } => {
            assert_eq!(
                (layout.cascades, layout.resolution, layout.points),
                (2, 512, 0)
            );
        }
        other => panic!("the first pass is {other:?}"),
    }
    assert!(with.to_string().contains("shadows: 2 cascades, PCF 3×3"));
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
    let error = compare(&world).error;
    println!("{} of {} wrong", error.wrong, error.compared);
    assert!(error.compared > 100);
    assert!(error.wrong_fraction() < 0.01);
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

#[test]
fn a_cube_on_the_ground_meets_its_shadow_within_two_texels() {
    // Looking straight down at the ground beside a unit cube whose shadow falls toward −x: on
    // the middle row, the ground the rays shadow starts at the cube's face (x = −0.5); the GPU's
    // shadow must start within 2 texels of it.
    let (w, h) = (400u32, 40u32);
    let sun = Vec3::new(-1.0, -1.0, 0.0);
    let settings = ShadowSettings::default();
    let mut world = World::new();
    world.spawn((
        Camera {
            near: 0.05,
            far: 50.0,
            fov_y: 40f32.to_radians(),
            ..Camera::default().with_size(w, h)
        },
        Transform::looking_at(
            Vec3::new(-1.0, 2.5, 0.0),
            Vec3::new(-1.0, 0.0, 0.0),
            Vec3::NEG_Z,
        ),
    ));
    let grey = Material {
        specular_strength: 0.0,
        ..Material::color(Vec3::splat(0.7))
    };
    let plane = world.spawn((
        Transform::IDENTITY,
        Mesh::new(MeshData::plane(20.0, 1)),
        grey.clone(),
    ));
    world.spawn((
        Transform::from_translation(Vec3::new(0.0, 0.5, 0.0)),
        Mesh::new(MeshData::cube()),
        grey,
    ));
    world.spawn((DirectionalLight {
        direction: sun,
        shadows: Some(settings),
        ..Default::default()
    },));
    let scene = extract(&world, &Time::default());
    let gpu = {
        let mut r = renderer();
        let frames = r.render(&scene).unwrap();
        r.read_scene_color(frames[0].camera).unwrap()
    };
    let camera = &scene.cameras[0];
    let (_, hits) = render_reference(&scene, camera);
    let mut unshadowed = scene.clone();
    unshadowed.directional_lights[0].shadows = None;
    let (lit, _) = render_reference(&unshadowed, camera);
    let lum = |p: [f32; 4]| 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
    // The ground's lit and ambient-only values on this row (ambient: none, so dark is 0).
    let y = h / 2;
    let plane_draw = scene.draws.iter().position(|d| d.entity == plane).unwrap();
    let mut first_shadowed_x = None;
    let mut nearest_ground = f64::NEG_INFINITY;
    for x in (0..w).rev() {
        let i = (y * w + x) as usize;
        let Some(hit) = hits[i] else { continue };
        // Walking from the cube's −x face toward −x across the ground.
        if hit.draw != plane_draw || hit.position.x > -0.5 {
            continue;
        }
        nearest_ground = nearest_ground.max(hit.position.x);
        if lum(gpu.pixels[i]) < 0.5 * lum(lit.pixels[i]) {
            first_shadowed_x = Some(hit.position.x);
            break;
        }
    }
    let first = first_shadowed_x.expect("the GPU shadows some of the ground beside the cube");
    let cascades = glint::render::shadow::cascades::fit(camera, sun.as_dvec3(), &settings, None);
    let depth = 2.5; // the ground's view depth
    let texel = cascades
        .iter()
        .find(|c| f64::from(c.far) >= depth)
        .map(|c| f64::from(c.texel))
        .unwrap();
    let gap = (-0.5 - first).max(0.0) / texel;
    println!(
        "gap between the cube and its shadow: {gap:.2} texels ({texel:.4} m each); ground seen \
         from x = {nearest_ground:.3}"
    );
    assert!(
        nearest_ground > -0.5 - texel,
        "the view reaches the cube's face"
    );
    assert!(
        gap <= 2.0,
        "a gap of {gap:.2} texels between the cube and its shadow"
    );
}

/// A cube and a sphere on a plane under `count` (1 to 4) shadow-casting point lights (and
/// ambient).
fn point_lights_scene(settings: Option<ShadowSettings>, count: usize) -> World {
    let mut world = World::new();
    glint::scenes::shadow_scene(&mut world, sun(), None, Vec3::ZERO, W, H);
    let sun = world
        .query::<(Entity, &DirectionalLight)>()
        .iter()
        .map(|(e, _)| e)
        .next()
        .unwrap();
    world.despawn(sun).unwrap();
    for (position, color) in [
        (Vec3::new(-3.0, 2.5, 1.0), Vec3::new(1.0, 0.6, 0.4)),
        (Vec3::new(2.5, 3.0, 2.0), Vec3::new(0.4, 0.7, 1.0)),
        (Vec3::new(0.5, 1.5, -2.5), Vec3::new(0.6, 1.0, 0.5)),
        (Vec3::new(-0.5, 4.0, 2.5), Vec3::new(1.0, 1.0, 1.0)),
    ]
    .into_iter()
    .take(count)
    {
        world.spawn((
            Transform::from_translation(position),
            PointLight {
                color,
                intensity: 12.0,
                range: 15.0,
                shadows: settings,
            },
        ));
    }
    world
}

fn point_scene(settings: Option<ShadowSettings>) -> World {
    point_lights_scene(settings, 4)
}

#[test]
fn point_light_shadows_match_ray_traced_shadows() {
    // One light casting (the lit/shadowed state is by all the casting lights together).
    for filter in [ShadowFilter::Hard, ShadowFilter::Pcf3x3] {
        let settings = ShadowSettings {
            resolution: 1024,
            filter,
            ..Default::default()
        };
        let ShadowReport { error, gpu_ms } = compare(&point_lights_scene(Some(settings), 1));
        println!(
            "a point light, {filter:?}: {} of {} wrong ({} ray-shadowed), RMSE {:.4}, {gpu_ms:.2} ms",
            error.wrong, error.compared, error.shadowed, error.rmse
        );
        assert!(error.shadowed > 100, "too few shadowed pixels: {error:?}");
        assert!(error.wrong_fraction() < 0.005, "{filter:?}: {error:?}");
    }
    // The comparison fails a frame without the cube maps.
    let settings = Some(ShadowSettings::default());
    let scene = extract(&point_lights_scene(settings, 1), &Time::default());
    let without = hdr(&point_lights_scene(None, 1));
    let missing = shadow_error(&scene, &without).unwrap();
    assert!(missing.wrong * 2 > missing.shadowed, "{missing:?}");
}

#[test]
fn point_light_shadows_are_planned_and_stay_finite_at_the_extremes() {
    let mut r = renderer();
    let world = point_scene(Some(ShadowSettings {
        resolution: 256,
        ..Default::default()
    }));
    let frames = r.render(&extract(&world, &Time::default())).unwrap();
    let plan = &frames[0].plan;
    println!("{plan}");
    let map = plan.target(TargetRole::ShadowMap).expect("a shadow map");
    assert_eq!(
        map.size,
        UVec2::new(6 * 256, 4 * 256),
        "six faces per light, a row each"
    );
    assert!(plan.to_string().contains("4 point light cube maps"));

    let finite = |world: &World, what: &str| {
        let image = hdr(world);
        assert!(
            image.pixels.iter().flatten().all(|v| v.is_finite()),
            "{what}: non-finite pixels"
        );
    };
    let with_light = |position: Vec3, range: f32| {
        let mut world = point_scene(Some(ShadowSettings::default()));
        world.spawn((
            Transform::from_translation(position),
            PointLight {
                range,
                shadows: Some(ShadowSettings::default()),
                ..Default::default()
            },
        ));
        world
    };
    // A fifth shadowed light (it lights, unshadowed), one touching the ground, one inside the
    // cube, one of infinite range, one of no range.
    finite(&with_light(Vec3::new(0.0, 3.0, 0.0), 10.0), "a fifth light");
    let mut world = point_scene(None);
    world.spawn((
        Transform::from_translation(Vec3::new(0.0, 1e-4, 1.5)),
        PointLight {
            shadows: Some(ShadowSettings::default()),
            ..Default::default()
        },
    ));
    finite(&world, "a light touching the ground");
    let mut world = point_scene(None);
    world.spawn((
        Transform::from_translation(Vec3::new(1.2, 0.5, 0.5)),
        PointLight {
            shadows: Some(ShadowSettings::default()),
            ..Default::default()
        },
    ));
    finite(&world, "a light inside the cube");
    let mut world = point_scene(None);
    world.spawn((
        Transform::from_translation(Vec3::new(0.0, 3.0, 0.0)),
        PointLight {
            range: f32::INFINITY,
            shadows: Some(ShadowSettings::default()),
            ..Default::default()
        },
    ));
    finite(&world, "infinite range");
    finite(&with_light(Vec3::new(0.0, 3.0, 0.0), 0.0), "no range");
}

/// A grille: a plane above the ground whose base map is cut by its alpha (`mode`) into 4 bars,
/// under a shadow-casting sun.
fn grille(mode: AlphaMode) -> World {
    let mut world = World::new();
    world.spawn((
        Camera {
            near: 0.1,
            far: 100.0,
            clear_color: Vec3::ZERO,
            fov_y: 50f32.to_radians(),
            ..Camera::default().with_size(W, H)
        },
        Transform::looking_at(Vec3::new(0.0, 4.5, 3.0), Vec3::ZERO, Vec3::Y),
    ));
    world.spawn((
        Transform::IDENTITY,
        Mesh::new(MeshData::plane(10.0, 1)),
        Material::color(Vec3::splat(0.7)),
    ));
    let mut rgba = Vec::new();
    for _ in 0..16u32 {
        for x in 0..16u32 {
            rgba.extend([200, 200, 200, if (x / 4) % 2 == 0 { 255 } else { 0 }]);
        }
    }
    let texture = Texture::new(TextureData::new(16, 16, rgba, true).unwrap());
    world.spawn((
        Transform::from_translation(Vec3::new(0.5, 0.8, 0.5)),
        Mesh::new(MeshData::plane(3.0, 1)),
        Material {
            base_color_texture: Some(texture),
            alpha_mode: mode,
            ..Material::color(Vec3::ONE)
        },
    ));
    world.spawn((DirectionalLight {
        direction: sun(),
        intensity: 1.5,
        shadows: Some(ShadowSettings {
            resolution: 2048,
            ..Default::default()
        }),
        ..Default::default()
    },));
    world
}

#[test]
fn masked_casters_cast_only_what_their_mask_keeps() {
    // A grille: a plane above the ground whose base map is cut by its alpha into 4 bars. Its
    // shadow must be barred too, as the ray-traced one is (through the same mask); drawn
    // opaque, the shadow is one block and the comparison says so.
    let masked = grille(AlphaMode::Mask { cutoff: 0.5 });
    let ShadowReport { error, .. } = compare(&masked);
    println!("masked caster: {error:?}");
    assert!(error.shadowed > 100, "{error:?}");
    assert!(
        error.wrong_fraction() < 0.01,
        "{} of {} pixels in the wrong state",
        error.wrong,
        error.compared
    );
    // Opaque, the textured grille is drawn (nearest first) before the plain ground: the
    // ground's shadows must not suffer for it (they once did: pipelines with and without maps
    // had different group layouts, and the plain draw after a textured one read a disturbed
    // shadow group, fully shadowed).
    let ShadowReport { error, .. } = compare(&grille(AlphaMode::Opaque));
    println!("opaque grille: {error:?}");
    assert!(error.wrong_fraction() < 0.01, "{error:?}");

    // The comparison can fail: the same grille casting as an opaque plane.
    let mut scene = extract(&masked, &Time::default());
    let opaque = {
        let mut r = renderer();
        let frames = r
            .render(&extract(&grille(AlphaMode::Opaque), &Time::default()))
            .unwrap();
        r.read_scene_color(frames[0].camera).unwrap()
    };
    // The gaps between the bars are shadowed then: a large share of the shadow is wrong.
    scene.cameras[0].camera.size = UVec2::new(W, H);
    let wrong = shadow_error(&scene, &opaque).unwrap();
    println!("drawn opaque: {wrong:?}");
    assert!(wrong.wrong * 5 > wrong.shadowed, "{wrong:?}");
}

/// The cube and sphere on their plane under `count` (1 to 4) shadow-casting spot lights aimed
/// at them (and ambient), no sun.
fn spot_lights_scene(settings: Option<ShadowSettings>, count: usize) -> World {
    let mut world = point_lights_scene(None, 0);
    for (position, color, outer) in [
        (Vec3::new(-3.0, 4.0, 2.0), Vec3::new(1.0, 0.8, 0.6), 0.55),
        (Vec3::new(3.5, 3.5, 1.5), Vec3::new(0.5, 0.7, 1.0), 0.4),
        (Vec3::new(0.0, 5.0, -3.0), Vec3::new(0.6, 1.0, 0.5), 0.7),
        (Vec3::new(0.5, 6.0, 3.5), Vec3::new(1.0, 1.0, 1.0), 1.2),
    ]
    .into_iter()
    .take(count)
    {
        world.spawn((
            Transform::looking_at(position, Vec3::new(0.3, 0.0, 0.3), Vec3::Y),
            SpotLight {
                color,
                intensity: 25.0,
                range: 20.0,
                inner_angle: outer * 0.6,
                outer_angle: outer,
                shadows: settings,
            },
        ));
    }
    world
}

#[test]
fn spot_light_shadows_match_ray_traced_shadows() {
    for filter in [ShadowFilter::Hard, ShadowFilter::Pcf3x3] {
        let settings = ShadowSettings {
            resolution: 1024,
            filter,
            ..Default::default()
        };
        let ShadowReport { error, gpu_ms } = compare(&spot_lights_scene(Some(settings), 1));
        println!(
            "a spot light, {filter:?}: {} of {} wrong ({} ray-shadowed), RMSE {:.4}, {gpu_ms:.2} ms",
            error.wrong, error.compared, error.shadowed, error.rmse
        );
        assert!(error.shadowed > 100, "too few shadowed pixels: {error:?}");
        assert!(error.wrong_fraction() < 0.005, "{filter:?}: {error:?}");
    }
    // Four at once, each in its own square of the map.
    let ShadowReport { error, .. } =
        compare(&spot_lights_scene(Some(ShadowSettings::default()), 4));
    println!(
        "four spot lights: {} of {} wrong",
        error.wrong, error.compared
    );
    assert!(error.wrong_fraction() < 0.01, "four spots: {error:?}");
    // The comparison fails a frame without the spot maps.
    let settings = Some(ShadowSettings::default());
    let scene = extract(&spot_lights_scene(settings, 1), &Time::default());
    let without = hdr(&spot_lights_scene(None, 1));
    let missing = shadow_error(&scene, &without).unwrap();
    assert!(missing.wrong * 2 > missing.shadowed, "{missing:?}");
}

#[test]
fn spot_light_shadows_are_planned_and_stay_finite_at_the_extremes() {
    let mut r = renderer();
    let world = spot_lights_scene(
        Some(ShadowSettings {
            resolution: 256,
            ..Default::default()
        }),
        4,
    );
    let frames = r.render(&extract(&world, &Time::default())).unwrap();
    let plan = &frames[0].plan;
    println!("{plan}");
    let map = plan.target(TargetRole::ShadowMap).expect("a shadow map");
    assert_eq!(
        map.size,
        UVec2::new(4 * 256, 256),
        "one square per spot light, in a row"
    );
    assert!(plan.to_string().contains("4 spot light maps"));

    let finite = |world: &World, what: &str| {
        let image = hdr(world);
        assert!(
            image.pixels.iter().flatten().all(|v| v.is_finite()),
            "{what}: non-finite pixels"
        );
        image
    };
    let with_spot = |position: Vec3, light: SpotLight| {
        let mut world = spot_lights_scene(None, 0);
        world.spawn((
            Transform::looking_at(position, Vec3::new(0.3, 0.0, 0.3), Vec3::Y),
            SpotLight {
                shadows: Some(ShadowSettings::default()),
                ..light
            },
        ));
        world
    };
    let base = SpotLight {
        intensity: 25.0,
        ..SpotLight::default()
    };
    // A fifth shadowed spot (it lights, unshadowed), inner = outer, outer 0, outer 90°, one
    // touching the ground, one of no range.
    let mut five = spot_lights_scene(Some(ShadowSettings::default()), 4);
    five.spawn((
        Transform::looking_at(Vec3::new(0.0, 3.0, 0.0), Vec3::ZERO, Vec3::Z),
        SpotLight {
            shadows: Some(ShadowSettings::default()),
            ..base
        },
    ));
    finite(&five, "a fifth spot");
    let up = Vec3::new(0.0, 4.0, 1.0);
    finite(
        &with_spot(
            up,
            SpotLight {
                inner_angle: 0.5,
                outer_angle: 0.5,
                ..base
            },
        ),
        "inner = outer",
    );
    finite(
        &with_spot(
            up,
            SpotLight {
                inner_angle: 0.0,
                outer_angle: 0.0,
                ..base
            },
        ),
        "outer 0",
    );
    let wide = SpotLight {
        inner_angle: 1.0,
        outer_angle: std::f32::consts::FRAC_PI_2,
        ..base
    };
    finite(&with_spot(up, wide), "outer 90°");
    finite(
        &with_spot(Vec3::new(0.0, 1e-4, 1.5), base),
        "touching the ground",
    );
    finite(&with_spot(up, SpotLight { range: 0.0, ..base }), "no range");
    // A spot inside the cube lights nothing outside it: the plane stays as dark as without it.
    let inside = finite(
        &with_spot(
            Vec3::new(1.2, 0.5, 0.5),
            SpotLight {
                outer_angle: 1.4,
                ..base
            },
        ),
        "inside",
    );
    let none = finite(&spot_lights_scene(None, 0), "no spot");
    let brighter = inside
        .pixels
        .iter()
        .zip(&none.pixels)
        .filter(|(a, b)| a[0] > b[0] * 1.05 + 1e-3)
        .count();
    assert!(
        brighter < 20,
        "{brighter} pixels lit by a spot shut inside a cube"
    );
}

#[test]
fn each_shadow_square_draws_only_the_casters_its_frustum_reaches() {
    // A point light at the centre of six cubes, one along each axis: each cube lies in one face's
    // 90° frustum only, so the six faces draw six cubes, not six each. The ground plane below
    // goes into every face: the test is by bounding sphere, and the plane's (radius 28, about
    // the light) reaches into all six.
    let mut world = World::new();
    world.spawn((
        Camera {
            near: 0.1,
            far: 100.0,
            ..Camera::default().with_size(W, H)
        },
        Transform::looking_at(Vec3::new(0.0, 9.0, 9.0), Vec3::ZERO, Vec3::Y),
    ));
    let light = Vec3::new(0.0, 3.0, 0.0);
    world.spawn((
        Transform::from_translation(light),
        PointLight {
            intensity: 20.0,
            range: 20.0,
            shadows: Some(ShadowSettings::default()),
            ..Default::default()
        },
    ));
    // The four beside the light hang a little below it, so that their shadows fall on the
    // ground within view (each still well inside its own face's frustum).
    for axis in [Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z] {
        let below = if axis.y == 0.0 { -1.2 } else { 0.0 };
        world.spawn((
            Transform::from_translation(light + axis * 2.0 + Vec3::Y * below)
                .with_scale(Vec3::splat(0.5)),
            Mesh::new(MeshData::cube()),
            Material::default(),
        ));
    }
    world.spawn((
        Transform::IDENTITY,
        Mesh::new(MeshData::plane(40.0, 1)),
        Material::color(Vec3::splat(0.7)),
    ));
    let mut r = renderer();
    let scene = extract(&world, &Time::default());
    let frames = r.render(&scene).unwrap();
    // 7 casters into 6 faces: the cubes once each, the plane six times.
    assert_eq!(
        (frames[0].shadow_casters, frames[0].shadow_casters_unculled),
        (6 + 6, 7 * 6)
    );
    // And what they cast is still what a ray tracer sees.
    let error = shadow_error(&scene, &r.read_scene_color(frames[0].camera).unwrap()).unwrap();
    println!("{error:?}");
    assert!(error.shadowed > 100, "too few shadowed pixels: {error:?}");
    assert!(error.wrong_fraction() < 0.005, "{error:?}");
}

#[test]
fn masked_casters_stay_right_after_frames_without_them() {
    // The masked shadow groups bind the casters' buffers. A frame with no masked caster that
    // grows those buffers must not leave the next masked frame reading the old ones.
    let mut world = grille(AlphaMode::Mask { cutoff: 0.5 });
    let mut r = renderer();
    let set_mode = |world: &mut World, mode: AlphaMode| {
        for m in world.query_mut::<&mut Material>() {
            if m.base_color_texture.is_some() {
                m.alpha_mode = mode;
            }
        }
    };
    let mut error_of = |world: &World| {
        let scene = extract(world, &Time::default());
        let frames = r.render(&scene).unwrap();
        shadow_error(&scene, &r.read_scene_color(frames[0].camera).unwrap()).unwrap()
    };
    let first = error_of(&world);
    // Opaque, and 200 more casters far off to the side: the buffers grow in a frame without
    // masked casters.
    set_mode(&mut world, AlphaMode::Opaque);
    for i in 0..200 {
        world.spawn((
            Transform::from_translation(Vec3::new(-30.0 - (i % 20) as f32, 0.2, (i / 20) as f32))
                .with_scale(Vec3::splat(0.2)),
            Mesh::new(MeshData::cube()),
            Material::default(),
        ));
    }
    error_of(&world);
    set_mode(&mut world, AlphaMode::Mask { cutoff: 0.5 });
    let again = error_of(&world);
    println!("masked: {first:?}, masked again: {again:?}");
    assert!(again.shadowed > 100, "{again:?}");
    assert!(again.wrong_fraction() < 0.01, "{again:?}");
}
