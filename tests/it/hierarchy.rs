//! The scene graph on the GPU path: a rolling wheel on a moving cart blurs as the sum of both
//! motions (against a truth that evaluates the world at sub-frame instants), a teleported parent
//! takes its subtree with it, a broken parent hides its subtree without NaN, and frames repeat.
//! (Propagation itself, cycles, deep chains and despawning: `glint-scene`'s hierarchy tests.)

use crate::common;

use common::{assert_hdr_sane, named, renderer};
use glint::ground_truth::{motion_blur, motion_blur_of_world};
use glint::prelude::*;
use glint::scene::{Children, GlobalTransform, Parent};

const W: u32 = 192;
const H: u32 = 108;

fn cart_world() -> (World, Entity) {
    let mut world = World::new();
    let camera = glint::scenes::cart(&mut world, W, H);
    (world, camera)
}

fn rmse(a: &HdrImage, b: &HdrImage) -> f64 {
    glint::reference::image_error(a, b).rmse
}

#[test]
fn a_rolling_wheel_blurs_as_the_sum_of_both_motions() {
    let (world, camera) = cart_world();
    let mut app = Headless::with_renderer(world, renderer());
    for _ in 0..8 {
        app.step(animate);
    }
    let time = app.time;
    let truth = motion_blur_of_world(
        &mut app.renderer,
        &mut app.world,
        &time,
        animate,
        0,
        1.0,
        96,
    )
    .unwrap();
    let scene = app.snapshot();
    // The engine's own velocities agree with the world's motion: interpolating each draw's
    // previous and current matrices gives the same picture as evaluating the world between.
    let interpolated = motion_blur(&mut app.renderer, &scene, 0, 1.0, 96).unwrap();
    let sharp = {
        let f = app.renderer.render(&scene).unwrap();
        app.renderer.read_scene_color(f[0].camera).unwrap()
    };
    app.world.get::<&mut Camera>(camera).unwrap().post = PostStack::new([MotionBlur {
        shutter_angle: 1.0,
        samples: 32,
        max_radius: 48.0,
        tile_size: 16,
        ..Default::default()
    }
    .into()]);
    let f = app.render().unwrap();
    let blurred = app
        .renderer
        .read_target(camera, f[0].plan.final_hdr_target())
        .unwrap();
    if std::env::var("GLINT_DUMP").is_ok() {
        let sheet = common::hdr_sheet(&[&truth, &blurred, &sharp]);
        sheet.save("/tmp/cart_truth_blur_sharp.png").unwrap();
    }
    let (blur_err, sharp_err) = (rmse(&blurred, &truth), rmse(&sharp, &truth));
    let interpolation_err = rmse(&interpolated, &truth);
    println!(
        "against the sub-frame truth: motion blur {blur_err:.4}, sharp {sharp_err:.4}, \
         interpolated sub-frames {interpolation_err:.4}"
    );
    assert!(
        sharp_err > 0.01,
        "the wheels must visibly move: {sharp_err}"
    );
    assert!(
        interpolation_err < 0.25 * sharp_err,
        "the tree's previous transforms disagree with its motion: {interpolation_err} vs {sharp_err}"
    );
    assert!(
        blur_err < 0.6 * sharp_err,
        "motion blur {blur_err} against sharp {sharp_err}"
    );
}

#[test]
fn a_child_inherits_its_parents_motion_and_teleport() {
    let (world, _) = cart_world();
    let mut app = Headless::with_renderer(world, renderer());
    for _ in 0..3 {
        app.step(animate);
    }
    let (cart, wheel, spoke) = (
        named(&app.world, "cart"),
        named(&app.world, "wheel 0"),
        named(&app.world, "wheel 0 spoke 1"),
    );
    assert_eq!(app.world.get::<&Parent>(spoke).unwrap().0, wheel);
    assert!(
        app.world
            .get::<&Children>(cart)
            .unwrap()
            .as_slice()
            .contains(&wheel)
    );
    // Last frame's global matrix of the spoke, from last frame's local transforms alone.
    let local_at = |world: &World, e: Entity, t: f64| {
        let mut at = Time::with_step(t);
        at.frame = 1;
        let mut w = World::new();
        let copy = w.spawn((*world.get::<&Transform>(e).unwrap(),));
        if let Ok(spin) = world.get::<&Spin>(e) {
            w.insert_one(copy, *spin).unwrap();
        }
        if let Ok(motion) = world.get::<&LinearMotion>(e) {
            w.insert_one(copy, *motion).unwrap();
        }
        animate(&mut w, &at);
        w.get::<&Transform>(copy).unwrap().matrix_f64()
    };
    let before = app.time.seconds_at(-1.0);
    let expected = local_at(&app.world, cart, before)
        * local_at(&app.world, wheel, before)
        * local_at(&app.world, spoke, before);
    let scene = app.snapshot();
    let draw = scene.draws.iter().find(|d| d.entity == spoke).unwrap();
    let err = (draw.prev_model - expected)
        .to_cols_array()
        .iter()
        .fold(0f64, |m, v| m.max(v.abs()));
    assert!(err < 1e-5, "the spoke's previous matrix is off by {err}");
    assert_ne!(draw.prev_model, draw.model, "it moves");

    // A teleported root: nothing below it streaks this frame.
    app.step(|world, time| {
        animate(world, time);
        world.insert_one(cart, Teleported).unwrap();
    });
    let scene = app.snapshot();
    let subtree: Vec<Entity> = scene
        .draws
        .iter()
        .map(|d| d.entity)
        .filter(|&e| app.world.get::<&Parent>(e).is_ok())
        .collect();
    assert_eq!(
        subtree.len(),
        1 + 4 * (1 + 1 + 3),
        "body, hubs, tyres, spokes"
    );
    for d in scene.draws.iter().filter(|d| subtree.contains(&d.entity)) {
        assert_eq!(
            d.prev_model, d.model,
            "{:?} streaks after its root teleported",
            d.entity
        );
    }
    let g = app.world.get::<&GlobalTransform>(spoke).unwrap();
    assert_eq!(g.previous(), g.matrix());
}

#[test]
fn a_parent_with_zero_or_nan_scale_hides_its_subtree_without_nan() {
    for bad in [Vec3::ZERO, Vec3::splat(f32::NAN)] {
        let (world, camera) = cart_world();
        let mut app = Headless::with_renderer(world, renderer());
        let cart = named(&app.world, "cart");
        app.step(|world, time| {
            animate(world, time);
            world.get::<&mut Transform>(cart).unwrap().scale = bad;
        });
        let scene = app.snapshot();
        let hidden = scene
            .skipped
            .iter()
            .filter(|s| app.world.get::<&Parent>(s.entity).is_ok())
            .count();
        assert_eq!(
            hidden, 21,
            "every drawable below the cart is skipped ({bad})"
        );
        app.render().unwrap();
        assert_hdr_sane(&app.renderer, camera);
    }
}

#[test]
fn frames_of_a_tree_are_byte_identical() {
    let render = || {
        let (world, _) = cart_world();
        let mut app = Headless::with_renderer(world, renderer());
        app.render_frame(12, animate).unwrap()
    };
    let first = render();
    assert_eq!(first, render());
    if std::env::var("GLINT_DUMP").is_ok() {
        first.save("/tmp/cart_f12.png").unwrap();
    }
}

#[test]
fn a_world_posed_by_hand_carries_a_parents_move_to_its_children() {
    let mut world = World::new();
    world.spawn((
        Camera::default().with_size(16, 16),
        Transform::from_translation(Vec3::new(0.0, 0.0, 10.0)),
    ));
    let parent = world.spawn((Transform::IDENTITY,));
    let child = world.spawn((
        Transform::from_translation(Vec3::X),
        Mesh::new(MeshData::cube()),
        Material::default(),
    ));
    set_parent(&mut world, child, parent).unwrap();
    let mut app = Headless::with_renderer(world, renderer());
    let child_at = |app: &Headless| {
        app.world
            .get::<&GlobalTransform>(child)
            .map(|g| g.matrix().w_axis.truncate().as_vec3())
            .unwrap()
    };
    assert_eq!(child_at(&app), Vec3::X);
    // Posed: the snapshot sees the child where the moved parent took it, with no step.
    app.pose(|world| world.get::<&mut Transform>(parent).unwrap().translation = Vec3::Y);
    assert_eq!(child_at(&app), Vec3::new(1.0, 1.0, 0.0));
    assert_eq!(app.time.frame, 0);
    // Edited directly and rendered: the render propagates before its snapshot.
    app.world.get::<&mut Transform>(parent).unwrap().translation = Vec3::Z;
    app.render().unwrap();
    assert_eq!(child_at(&app), Vec3::new(1.0, 0.0, 1.0));
}
