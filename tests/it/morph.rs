//! Morph targets on the GPU against the f64 reference: a sphere with two targets (its top half
//! inflated along the normals, and a shear with its normals' offsets), its weights animated.
//! The lit pass against `render_reference`'s own blend, its shadow against ray-traced shadows,
//! its velocity against each vertex's motion from last frame's weights to this frame's, its
//! motion blur against posed sub-frames, weights at the extremes, and what the plan pays.

use crate::common;

use common::{assert_hdr_sane, named, renderer};
use glint::assets::{LoadOptions, load_gltf};
use glint::ground_truth::{motion_blur_of_world, shadow_error};
use glint::prelude::*;
use glint::reference::{linear_to_srgb, render_reference};
use glint::scene::ShadowSettings;

const W: u32 = 128;
const H: u32 = 96;

/// A sphere of radius 1 with two targets: 0 pushes the upper half out along its normals by up
/// to 0.5; 1 shears it (x += 0.6 y), its normals tilting the opposite way.
fn morphed_sphere() -> MeshData {
    let mut mesh = MeshData::uv_sphere(1.0, 32, 16);
    let inflate = MorphTarget {
        positions: mesh
            .positions
            .iter()
            .map(|p| *p * 0.5 * p.y.max(0.0))
            .collect(),
        ..Default::default()
    };
    let shear = MorphTarget {
        positions: mesh
            .positions
            .iter()
            .map(|p| Vec3::new(0.6 * p.y, 0.0, 0.0))
            .collect(),
        normals: mesh
            .normals
            .iter()
            .map(|n| Vec3::new(0.0, -0.6 * n.x, 0.0))
            .collect(),
        tangents: Vec::new(),
    };
    mesh.morph_targets = vec![inflate, shear];
    mesh
}

/// The weights at `t` seconds: the inflation breathing, the shear swinging.
fn weights_at(t: f64) -> Vec<f32> {
    vec![
        (0.5 + 0.5 * (t * 6.0).sin()) as f32,
        (0.8 * (t * 4.0).cos()) as f32,
    ]
}

/// Writes every morphed entity's weights for the clock's time.
fn breathe(world: &mut World, time: &Time) {
    for m in world.query_mut::<&mut MorphWeights>() {
        m.weights = weights_at(time.seconds());
    }
}

/// The sphere over a ground plane, a sun (shadowed where asked) and an ambient light, seen
/// from the front and a little above.
fn world(shadows: bool) -> (World, Entity) {
    let mut world = World::new();
    let sphere = world.spawn((
        Transform::from_translation(Vec3::new(0.0, 1.2, 0.0)),
        Mesh::new(morphed_sphere()),
        Material::color(Vec3::new(0.8, 0.4, 0.2)).with_specular(0.5, 32.0),
        MorphWeights::new(weights_at(0.0)),
    ));
    world.spawn((
        Transform::IDENTITY,
        Mesh::new(MeshData::plane(8.0, 1)),
        Material::color(Vec3::splat(0.6)),
    ));
    world.spawn((DirectionalLight {
        direction: Vec3::new(-0.6, -1.0, -0.4).normalize(),
        intensity: 1.2,
        shadows: shadows.then(|| ShadowSettings {
            resolution: 2048,
            ..Default::default()
        }),
        ..Default::default()
    },));
    world.spawn((AmbientLight {
        color: Vec3::ONE,
        intensity: 0.25,
    },));
    world.spawn((
        Camera {
            near: 0.1,
            far: 50.0,
            ..Camera::default().with_size(W, H)
        },
        Transform::looking_at(Vec3::new(0.0, 2.0, 5.0), Vec3::new(0.0, 1.0, 0.0), Vec3::Y),
    ));
    (world, sphere)
}

fn at_frame(world: World, frame: u64) -> Headless {
    let mut app = Headless::with_renderer(world, renderer());
    while app.time.frame < frame {
        app.step(breathe);
    }
    app
}

/// The worst difference (of 255, sRGB) between the output and the reference over pixels whose
/// 3×3 neighbourhood is one surface, the number compared, and how many are on a morphed draw.
fn worst_against_reference(app: &mut Headless) -> (i32, usize, usize) {
    let scene = app.snapshot();
    let frames = app.renderer.render(&scene).unwrap();
    assert_hdr_sane(&app.renderer, frames[0].camera);
    let output = app.renderer.read_output(frames[0].camera).unwrap();
    let (reference, hits) = render_reference(&scene, &scene.cameras[0]);
    let morphed = |draw: Option<usize>| draw.is_some_and(|d| scene.draws[d].morph.is_some());
    let surface = |x: u32, y: u32| hits[(y * W + x) as usize].map(|h| h.draw);
    let (mut worst, mut compared, mut on_sphere) = (0i32, 0, 0);
    for y in 1..H - 1 {
        for x in 1..W - 1 {
            let here = surface(x, y);
            let interior = (-1i32..=1).all(|dy| {
                (-1i32..=1)
                    .all(|dx| surface((x as i32 + dx) as u32, (y as i32 + dy) as u32) == here)
            });
            if !interior {
                continue;
            }
            compared += 1;
            on_sphere += usize::from(morphed(here));
            let (o, want) = (output.get_pixel(x, y), reference.get(x, y));
            for c in 0..3 {
                let w = (linear_to_srgb(want[c] as f64) * 255.0).round() as i32;
                worst = worst.max((o[c] as i32 - w).abs());
            }
        }
    }
    (worst, compared, on_sphere)
}

#[test]
fn the_lit_pass_morphs_as_the_reference_does() {
    for frame in [0, 7, 19] {
        let mut app = at_frame(world(false).0, frame);
        let (worst, compared, on_sphere) = worst_against_reference(&mut app);
        println!(
            "frame {frame}: worst {worst} of 255 over {compared} pixels ({on_sphere} on the sphere)"
        );
        assert!(on_sphere > 400, "{on_sphere}");
        assert!(
            worst <= 2,
            "frame {frame}: morphed shading off by {worst}/255"
        );
    }
    // The comparison can fail: the same frame with its weights dropped is far off where the
    // targets moved the surface.
    let mut app = at_frame(world(false).0, 7);
    let scene = app.snapshot();
    let (reference, _) = render_reference(&scene, &scene.cameras[0]);
    for m in app.world.query_mut::<&mut MorphWeights>() {
        m.weights = vec![0.0, 0.0];
    }
    let frames = app.render().unwrap();
    let base = app.renderer.read_output(frames[0].camera).unwrap();
    let off = base
        .enumerate_pixels()
        .filter(|(x, y, p)| {
            let want = reference.get(*x, *y);
            (p[0] as i32 - (linear_to_srgb(want[0] as f64) * 255.0).round() as i32).abs() > 8
        })
        .count();
    assert!(
        off > 200,
        "only {off} pixels tell the base mesh from the morphed one"
    );
}

#[test]
fn a_morphed_caster_casts_its_morphed_shadow() {
    let mut app = at_frame(world(true).0, 7);
    let scene = app.snapshot();
    let gpu = {
        let f = app.renderer.render(&scene).unwrap();
        app.renderer.read_scene_color(f[0].camera).unwrap()
    };
    let error = shadow_error(&scene, &gpu).unwrap();
    println!("morphed caster: {error:?}");
    assert!(error.shadowed > 50, "{error:?}");
    assert!(error.wrong_fraction() < 0.01, "{error:?}");
    // The comparison can fail: the base mesh's shadow against the morphed one's.
    let sphere = scene.draws.iter().position(|d| d.morph.is_some()).unwrap();
    let mut base = scene.clone();
    base.draws[sphere].morph = None;
    base.draws[sphere].mesh = Mesh::new(MeshData::uv_sphere(1.0, 32, 16));
    let unmorphed = {
        let f = app.renderer.render(&base).unwrap();
        app.renderer.read_scene_color(f[0].camera).unwrap()
    };
    let wrong = shadow_error(&scene, &unmorphed).unwrap();
    println!("the base mesh's shadow against the morphed one's: {wrong:?}");
    assert!(wrong.wrong > 4 * error.wrong.max(5), "{wrong:?}");
}

/// The velocity target's pixels (x, y in pixels a frame) where something moved.
fn velocities(app: &mut Headless, camera: Entity) -> Vec<[f32; 4]> {
    let f = app.render().unwrap();
    let role = glint::render::TargetRole::Velocity;
    assert!(f[0].plan.target(role).is_some(), "no velocity target");
    app.renderer.read_target(camera, role).unwrap().pixels
}

#[test]
fn morphed_velocity_is_each_vertexs_motion_between_weights() {
    // Only the weights change: the sphere's transform is still. A shear from 0 to 0.5 moves the
    // top (y = 1 in the mesh, 2.2 in the world) by 0.3 units along +x.
    let (mut world, sphere) = world(false);
    for camera in world.query_mut::<&mut Camera>() {
        camera.post = PostStack::new([MotionBlur {
            shutter_angle: 1.0,
            ..Default::default()
        }
        .into()]);
    }
    let camera = world
        .query_mut::<(Entity, &Camera)>()
        .into_iter()
        .next()
        .unwrap()
        .0;
    let mut app = Headless::with_renderer(world, renderer());
    let set = |app: &mut Headless, w: Vec<f32>| {
        app.world.get::<&mut MorphWeights>(sphere).unwrap().weights = w;
    };
    set(&mut app, vec![0.0, 0.0]);
    app.step(|_, _| {});
    set(&mut app, vec![0.0, 0.0]);
    let still = velocities(&mut app, camera);
    let fastest = |v: &[[f32; 4]]| v.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f32::max);
    // (Rounding of the two projections' f32 paths, far below a pixel.)
    assert!(fastest(&still) < 1e-3, "unchanged weights must not move");
    app.step(|_, _| {});
    set(&mut app, vec![0.0, 0.5]);
    let moved = velocities(&mut app, camera);
    // Through the camera: 0.3 units at the sphere's top, about 4.3 units away.
    let scene = app.snapshot();
    let view = &scene.cameras[0];
    let project = |p: glam::DVec3| {
        let clip = view.view_projection() * p.extend(1.0);
        glam::DVec2::new(
            (clip.x / clip.w + 1.0) * 0.5 * W as f64,
            (1.0 - clip.y / clip.w) * 0.5 * H as f64,
        )
    };
    let top = glam::DVec3::new(0.0, 2.2, 0.0);
    let expected = (project(top + glam::DVec3::X * 0.3) - project(top)).length() as f32;
    let fast = fastest(&moved);
    println!("sheared top moves {fast:.2} px; its vertex's projected motion {expected:.2} px");
    assert!(
        (fast - expected).abs() <= 0.25 + 0.1 * expected,
        "velocity {fast} px against {expected} px"
    );
    // A cut (a teleport) zeroes it, weights included.
    app.step(|_, _| {});
    set(&mut app, vec![0.0, -0.5]);
    app.world.insert_one(sphere, Teleported).unwrap();
    let cut = velocities(&mut app, camera);
    assert!(fastest(&cut) < 1e-3, "a cut must zero the weights' motion");
}

#[test]
fn morphing_surfaces_blur_toward_their_truth() {
    let (mut world, _) = world(false);
    for camera in world.query_mut::<&mut Camera>() {
        camera.post = PostStack::new([MotionBlur {
            shutter_angle: 1.0,
            samples: 32,
            ..Default::default()
        }
        .into()]);
    }
    // A coarse step, so that a frame's morph moves the surface several pixels.
    let mut app = Headless::with_renderer(world, renderer());
    app.time = Time::with_step(1.0 / 10.0);
    while app.time.frame < 4 {
        app.step(breathe);
    }
    let time = app.time;
    let truth = motion_blur_of_world(
        &mut app.renderer,
        &mut app.world,
        &time,
        breathe,
        0,
        1.0,
        64,
    )
    .unwrap();
    let frames = app.render().unwrap();
    let camera = frames[0].camera;
    let ours = app
        .renderer
        .read_target(camera, frames[0].plan.final_hdr_target())
        .unwrap();
    let sharp = app.renderer.read_scene_color(camera).unwrap();
    let (mut e_ours, mut e_sharp, mut n) = (0.0, 0.0, 0usize);
    for ((o, t), s) in ours.pixels.iter().zip(&truth.pixels).zip(&sharp.pixels) {
        if (0..3).any(|c| (t[c] - s[c]).abs() > 0.01) {
            for c in 0..3 {
                e_ours += ((o[c] - t[c]) as f64).powi(2);
                e_sharp += ((s[c] - t[c]) as f64).powi(2);
            }
            n += 3;
        }
    }
    assert!(n > 300, "only {} pixels move", n / 3);
    let (e_ours, e_sharp) = ((e_ours / n as f64).sqrt(), (e_sharp / n as f64).sqrt());
    println!("morphing sphere, RMSE where it moves: blurred {e_ours:.4}, sharp {e_sharp:.4}");
    assert!(
        e_ours < 0.75 * e_sharp,
        "blurred {e_ours} is not much closer to the truth than sharp {e_sharp}"
    );
}

#[test]
fn extreme_weights_never_make_nan_pixels() {
    for (weights, drawn) in [
        (vec![0.0, 0.0], true),
        (vec![1.0, 1.0], true),
        (vec![-1.0, -1.0], true),
        (vec![1e6, 0.0], false),
        (vec![f32::NAN, 0.5], false),
        (vec![f32::INFINITY, 0.0], false),
        (vec![0.5], true),
        (vec![0.5, 0.5, 9.0, 9.0], true),
    ] {
        let (world, sphere) = world(true);
        world.get::<&mut MorphWeights>(sphere).unwrap().weights = weights.clone();
        let mut app = Headless::with_renderer(world, renderer());
        let scene = app.snapshot();
        assert_eq!(
            scene.draws.iter().any(|d| d.morph.is_some()),
            drawn,
            "{weights:?}"
        );
        assert_eq!(
            scene.skipped.iter().any(|s| s.entity == sphere),
            !drawn,
            "{weights:?}"
        );
        let frames = app.render().unwrap();
        assert_hdr_sane(&app.renderer, frames[0].camera);
    }
}

#[test]
fn too_many_targets_are_refused_and_morphing_costs_only_the_morphed_draws() {
    let mut mesh = morphed_sphere();
    mesh.morph_targets = vec![mesh.morph_targets[0].clone(); glint::scene::MAX_MORPH_TARGETS + 1];
    assert!(matches!(
        mesh.validate(),
        Err(glint::scene::MeshError::TooManyMorphTargets(65))
    ));
    let mut bad = morphed_sphere();
    bad.morph_targets[1].normals.pop();
    assert!(bad.validate().is_err());
    // Refused at upload, with a log line, and the frame still renders.
    let (mut refused, sphere) = world(false);
    refused.insert_one(sphere, Mesh::new(mesh)).unwrap();
    let mut app = Headless::with_renderer(refused, renderer());
    let frames = app.render().unwrap();
    assert_hdr_sane(&app.renderer, frames[0].camera);

    let mut app = at_frame(world(false).0, 2);
    let frames = app.render().unwrap();
    let plan = frames[0].plan.to_string();
    assert!(plan.contains("plain+morphed"), "{plan}");
    let mut plain = World::new();
    glint::scenes::shadow_scene(&mut plain, Vec3::NEG_Y, None, Vec3::ZERO, W, H);
    let mut plain = Headless::with_renderer(plain, renderer());
    let frames = plain.render().unwrap();
    assert!(!frames[0].plan.to_string().contains("+morphed"));
}

#[test]
fn morphed_frames_are_byte_identical() {
    let render = || {
        let mut app = at_frame(world(true).0, 5);
        let frames = app.render().unwrap();
        app.renderer.read_output(frames[0].camera).unwrap()
    };
    assert!(render() == render());
}

/// `assets/scenes/morph.gltf` loaded at W × H, with an ambient light.
fn morph_asset() -> World {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/scenes/morph.gltf");
    let mut world = World::new();
    let options = LoadOptions {
        size: UVec2::new(W, H),
        ..Default::default()
    };
    let loaded = load_gltf(std::path::Path::new(path), &mut world, &options).unwrap();
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    world.spawn((AmbientLight {
        color: Vec3::ONE,
        intensity: 0.3,
    },));
    world
}

#[test]
fn the_morph_asset_loads_its_targets_defaults_and_each_interpolation() {
    let mut world = morph_asset();
    let weights = |world: &World, name: &str| {
        world
            .get::<&MorphWeights>(named(world, name))
            .unwrap()
            .weights
            .clone()
    };
    let blob: Mesh = (*world
        .get::<&Mesh>(named(&world, "linear primitive 0"))
        .unwrap())
    .clone();
    assert_eq!(blob.data().morph_targets.len(), 2);
    assert_eq!(blob.data().morph_targets[0].normals.len(), 0);
    assert_eq!(
        blob.data().morph_targets[1].normals.len(),
        blob.data().vertex_count()
    );
    // Defaults: the mesh's, and the cubic node's own.
    assert_eq!(weights(&world, "step primitive 0"), vec![0.25, 0.0]);
    assert_eq!(weights(&world, "cubic primitive 0"), vec![0.0, 0.5]);
    // Keys (0, 0) (1, 0) (1, 1) (0, 1) (0, 0) every 0.5 s.
    let at = |world: &mut World, t: f64| {
        let mut time = Time::with_step(t);
        time.frame = 1;
        animate(world, &time);
    };
    at(&mut world, 0.125);
    let close = |a: Vec<f32>, b: [f32; 2]| (a[0] - b[0]).abs() < 1e-5 && (a[1] - b[1]).abs() < 1e-5;
    assert!(close(weights(&world, "step primitive 0"), [0.0, 0.0]));
    assert!(close(weights(&world, "linear primitive 0"), [0.25, 0.0]));
    // Hermite with zero tangents at a quarter: 3s² − 2s³.
    assert!(close(weights(&world, "cubic primitive 0"), [0.15625, 0.0]));
    at(&mut world, 0.75);
    assert!(close(weights(&world, "step primitive 0"), [1.0, 0.0]));
    assert!(close(weights(&world, "linear primitive 0"), [1.0, 0.5]));
    assert!(close(weights(&world, "cubic primitive 0"), [1.0, 0.5]));
}

#[test]
fn the_morph_asset_renders_as_the_reference_does() {
    let mut app = Headless::with_renderer(morph_asset(), renderer());
    while app.time.frame < 45 {
        app.step(animate);
    }
    let (worst, compared, on_blobs) = worst_against_reference(&mut app);
    println!(
        "morph.gltf at frame 45: worst {worst} of 255 over {compared} pixels ({on_blobs} on a blob)"
    );
    assert!(on_blobs > 100, "{on_blobs}");
    assert!(worst <= 2, "the loaded morph is off by {worst}/255");
}

#[test]
fn a_skinned_and_morphed_mesh_morphs_then_skins_as_the_reference_does() {
    // The sphere bound to two joints (the upper half follows joint 1, which turns 35° about z
    // and lifts), its targets weighted: glTF's order, targets before the joints.
    let mut mesh = morphed_sphere();
    mesh.joints = vec![[0, 1, 0, 0]; mesh.vertex_count()];
    mesh.weights = mesh
        .positions
        .iter()
        .map(|p| {
            let up = ((p.y + 0.3) / 0.6).clamp(0.0, 1.0);
            Vec4::new(1.0 - up, up, 0.0, 0.0)
        })
        .collect();
    let (mut world, sphere) = world(false);
    let joint = Mat4::from_translation(Vec3::new(0.0, 0.2, 0.0))
        * Mat4::from_rotation_z(35f32.to_radians());
    world
        .insert(
            sphere,
            (
                Mesh::new(mesh),
                glint::scene::Skin::new(vec![Mat4::IDENTITY, joint]),
                MorphWeights::new(vec![0.6, -0.5]),
            ),
        )
        .unwrap();
    let mut app = Headless::with_renderer(world, renderer());
    let scene = app.snapshot();
    let draw = scene.draws.iter().find(|d| d.entity == sphere).unwrap();
    assert!(draw.skin.is_some() && draw.morph.is_some());
    let frames = app.renderer.render(&scene).unwrap();
    assert!(frames[0].plan.to_string().contains("+skinned+morphed"));
    let (worst, compared, on_sphere) = worst_against_reference(&mut app);
    println!(
        "skinned and morphed: worst {worst} of 255 over {compared} pixels ({on_sphere} on it)"
    );
    assert!(on_sphere > 400, "{on_sphere}");
    assert!(worst <= 2, "skinned and morphed shading off by {worst}/255");
}
