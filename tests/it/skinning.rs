//! Skinned meshes on the GPU against the CPU: the project's skinned arm (`assets/scenes/
//! skinned.gltf`, two joints, the elbow bending while the shoulder turns) drawn by the lit pass
//! against the f64 reference's own skinning, its velocity against each vertex's motion from last
//! frame's joints to this frame's, its motion blur against the sub-frame ground truth, its shadow
//! against ray-traced shadows of the posed arm, and what the plan pays for skinning.

use crate::common;

use common::{assert_hdr_sane, renderer};
use glint::assets::{LoadOptions, load_gltf};
use glint::ground_truth::{motion_blur, shadow_error};
use glint::prelude::*;
use glint::reference::{linear_to_srgb, raycast, render_reference};
use glint::render::TargetRole;
use glint::scene::skin::blend;
use glint::scene::{ShadowSettings, Skin};

const W: u32 = 128;
const H: u32 = 96;
/// A coarse step (20 Hz) so that a frame's motion spans a few pixels at this size.
const STEP: f64 = 1.0 / 20.0;

/// The arm loaded at W × H, with an ambient light; the sun casts shadows where asked.
fn arm_world(shadows: bool) -> World {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/scenes/skinned.gltf");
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
    if shadows {
        // The file's sun (a node its rig places) gives way to a low one from the left, whose
        // shadow of the arm falls long across the ground.
        let suns: Vec<Entity> = world
            .query_mut::<(Entity, &DirectionalLight)>()
            .into_iter()
            .map(|(e, _)| e)
            .collect();
        for sun in suns {
            world.despawn(sun).unwrap();
        }
        world.spawn((DirectionalLight {
            direction: Vec3::new(0.8, -0.5, -0.3).normalize(),
            intensity: 1.4,
            shadows: Some(ShadowSettings {
                resolution: 2048,
                ..Default::default()
            }),
            ..Default::default()
        },));
    }
    world
}

/// `world` stepped to `frame` on the coarse clock.
fn at_frame(world: World, frame: u64) -> Headless {
    at_frame_stepping(world, frame, STEP)
}

fn at_frame_stepping(world: World, frame: u64, step: f64) -> Headless {
    let mut app = Headless::with_renderer(world, renderer());
    app.time = Time::with_step(step);
    while app.time.frame < frame {
        app.step(animate);
    }
    app
}

/// With `GLINT_DUMP` set, writes `img` as /tmp/skin_{name}.png to look at.
fn dump(name: &str, img: &HdrImage) {
    if std::env::var_os("GLINT_DUMP").is_some() {
        let png = image::RgbaImage::from_fn(img.width, img.height, |x, y| {
            let p = img.get(x, y);
            let e = |v: f32| (linear_to_srgb(v as f64) * 255.0).round() as u8;
            image::Rgba([e(p[0]), e(p[1]), e(p[2]), 255])
        });
        png.save(format!("/tmp/skin_{name}.png")).unwrap();
    }
}

fn arm_draw(scene: &RenderScene) -> usize {
    scene
        .draws
        .iter()
        .position(|d| d.skin.is_some())
        .expect("the arm is skinned")
}

#[test]
fn the_lit_pass_skins_as_the_reference_does() {
    // Frame 6 (0.3 s): the elbow bent 42°, the shoulder turned 27°.
    let mut app = at_frame(arm_world(false), 6);
    let scene = app.snapshot();
    let frames = app.renderer.render(&scene).unwrap();
    assert_hdr_sane(&app.renderer, frames[0].camera);
    let output = app.renderer.read_output(frames[0].camera).unwrap();
    let camera = &scene.cameras[0];
    let (reference, hits) = render_reference(&scene, camera);
    let arm = arm_draw(&scene);
    let surface = |x: u32, y: u32| hits[(y * W + x) as usize].map(|h| h.draw);
    // The forearm has swung out of the bind pose's column (|x| ≤ 0.2): the test would see a
    // renderer that ignores the joints.
    let swung = hits
        .iter()
        .flatten()
        .filter(|h| h.draw == arm && h.position.x < -0.35)
        .count();
    assert!(
        swung > 30,
        "only {swung} pixels of the forearm out of the column"
    );
    let (mut worst, mut compared, mut arm_pixels) = (0i32, 0, 0);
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
            arm_pixels += usize::from(here == Some(arm));
            let (o, want) = (output.get_pixel(x, y), reference.get(x, y));
            for c in 0..3 {
                let w = (linear_to_srgb(want[c] as f64) * 255.0).round() as i32;
                worst = worst.max((o[c] as i32 - w).abs());
            }
        }
    }
    println!(
        "skinned arm: worst {worst} of 255 over {compared} interior pixels ({arm_pixels} on the arm)"
    );
    assert!(arm_pixels > 200, "{arm_pixels}");
    assert!(
        worst <= 2,
        "skinned shading differs from the reference by {worst}/255"
    );
}

/// A world point's pixel position (x right, y down) through `view_projection`.
fn to_pixel(view_projection: &glam::DMat4, p: glam::DVec3) -> glam::DVec2 {
    let clip = *view_projection * p.extend(1.0);
    let ndc = clip.truncate() / clip.w;
    glam::DVec2::new(
        (ndc.x + 1.0) * 0.5 * W as f64,
        (1.0 - ndc.y) * 0.5 * H as f64,
    )
}

#[test]
fn skinned_velocity_is_each_vertexs_motion_between_poses() {
    let mut world = arm_world(false);
    for camera in world.query_mut::<&mut Camera>() {
        camera.post = PostStack::new([MotionBlur::default().into()]);
    }
    let mut app = at_frame(world, 6);
    let scene = app.snapshot();
    let frames = app.renderer.render(&scene).unwrap();
    let velocity = app
        .renderer
        .read_target(frames[0].camera, TargetRole::Velocity)
        .unwrap()
        .pixels;
    let camera = &scene.cameras[0];
    let view_projection = camera.view_projection();
    let hits = raycast(&scene, camera);
    let arm = arm_draw(&scene);
    let draw = &scene.draws[arm];
    let data = draw.mesh.data();
    let skin = draw.skin.as_ref().unwrap();
    let (mut compared, mut moving, mut worst) = (0, 0, 0.0f64);
    for (i, p) in data.positions.iter().enumerate() {
        let p = p.as_dvec3();
        let now =
            (draw.model * blend(&skin.joints, data.joints[i], data.weights[i])).transform_point3(p);
        let before = (draw.prev_model * blend(&skin.previous, data.joints[i], data.weights[i]))
            .transform_point3(p);
        let (px_now, px_before) = (
            to_pixel(&view_projection, now),
            to_pixel(&view_projection, before),
        );
        let pixel = px_now.floor();
        if pixel.x < 0.0 || pixel.y < 0.0 || pixel.x >= W as f64 || pixel.y >= H as f64 {
            continue;
        }
        let index = (pixel.y as u32 * W + pixel.x as u32) as usize;
        // Only where the vertex itself is what the pixel sees.
        let seen = hits[index].is_some_and(|h| h.draw == arm && (h.position - now).length() < 0.05);
        if !seen {
            continue;
        }
        let want = px_now - px_before;
        let got = glam::DVec2::new(velocity[index][0] as f64, velocity[index][1] as f64);
        let error = (got - want).length();
        compared += 1;
        moving += usize::from(want.length() > 1.0);
        worst = worst.max(error / (0.25 + 0.1 * want.length()));
    }
    println!(
        "skinned velocity: {compared} vertices compared, {moving} moving over a pixel a frame; worst error {worst:.2} of its allowance"
    );
    assert!(
        compared >= 10 && moving >= 5,
        "{compared} compared, {moving} moving"
    );
    assert!(
        worst <= 1.0,
        "a vertex's velocity is off by {worst:.2}× the allowance (0.25 px + 10 %)"
    );
}

#[test]
fn skinned_limbs_get_true_motion_blur() {
    let app_at = |effects: Vec<PostEffect>| {
        let mut world = arm_world(false);
        for camera in world.query_mut::<&mut Camera>() {
            camera.post = PostStack::new(effects.clone());
        }
        // 0.3 s at 10 Hz: the forearm sweeps 14° a frame.
        at_frame_stepping(world, 3, 0.1)
    };
    let mut app = app_at(vec![]);
    let scene = app.snapshot();
    let truth = motion_blur(&mut app.renderer, &scene, 0, 1.0, 128).unwrap();
    let sharp = {
        let f = app.renderer.render(&scene).unwrap();
        app.renderer.read_scene_color(f[0].camera).unwrap()
    };
    let mut blurred = app_at(vec![
        MotionBlur {
            shutter_angle: 1.0,
            samples: 32,
            ..Default::default()
        }
        .into(),
    ]);
    let f = blurred.render().unwrap();
    let ours = blurred
        .renderer
        .read_target(f[0].camera, f[0].plan.final_hdr_target())
        .unwrap();
    dump("mb_truth", &truth);
    dump("mb_ours", &ours);
    dump("mb_sharp", &sharp);
    let error = |img: &HdrImage| glint::reference::image_error(img, &truth).rmse;
    let (ours, sharp) = (error(&ours), error(&sharp));
    println!("skinned arm, RMSE against 128 sub-frames: motion blur {ours:.5}, none {sharp:.5}");
    assert!(sharp > 1e-3, "the arm must move enough to blur ({sharp})");
    assert!(
        ours < sharp * 0.75,
        "motion blur {ours} is not much closer to the truth than none {sharp}"
    );
}

#[test]
fn a_skinned_caster_casts_its_posed_shadow() {
    let mut app = at_frame(arm_world(true), 6);
    let scene = app.snapshot();
    let gpu = {
        let f = app.renderer.render(&scene).unwrap();
        app.renderer.read_scene_color(f[0].camera).unwrap()
    };
    let error = shadow_error(&scene, &gpu).unwrap();
    dump("shadow_gpu", &gpu);
    dump(
        "shadow_truth",
        &render_reference(&scene, &scene.cameras[0]).0,
    );
    println!("skinned caster: {error:?}");
    assert!(error.shadowed > 50, "{error:?}");
    assert!(error.wrong_fraction() < 0.01, "{error:?}");
    // The comparison can fail: the arm's shadow in its bind pose (the skin removed) is wrong
    // where the forearm swung away.
    let arm = scene.draws[arm_draw(&scene)].entity;
    app.world.remove_one::<Skin>(arm).unwrap();
    let unskinned = app.snapshot();
    let bind_pose = {
        let f = app.renderer.render(&unskinned).unwrap();
        app.renderer.read_scene_color(f[0].camera).unwrap()
    };
    dump("shadow_bind_pose", &bind_pose);
    let wrong = shadow_error(&scene, &bind_pose).unwrap();
    println!("bind-pose shadow against the posed arm's: {wrong:?}");
    assert!(wrong.wrong > 4 * error.wrong.max(5), "{wrong:?}");
}

#[test]
fn skinning_costs_only_the_skinned_draws() {
    let mut app = at_frame(arm_world(false), 2);
    let frames = app.render().unwrap();
    let plan = frames[0].plan.to_string();
    println!("{plan}");
    // The arm is drawn by the skinned variant, the ground without it.
    assert!(
        plan.contains("variants: plain, plain+skinned;"),
        "the plan names both variants:\n{plan}"
    );
    // A world without skins has no skinned variant.
    let mut world = World::new();
    glint::scenes::shadow_scene(&mut world, Vec3::NEG_Y, None, Vec3::ZERO, W, H);
    let mut plain = Headless::with_renderer(world, renderer());
    let frames = plain.render().unwrap();
    assert!(!frames[0].plan.to_string().contains("+skinned"));
}

#[test]
fn skinned_frames_are_byte_identical() {
    let render = || {
        let mut app = at_frame(arm_world(true), 5);
        app.render().unwrap();
        let camera = app.snapshot().cameras[0].entity;
        app.renderer.read_output(camera).unwrap()
    };
    assert!(render() == render());
}
