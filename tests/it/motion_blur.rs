//! True motion blur: velocity only when asked for, zero velocity where the scene says so, a
//! static scene unchanged, the streak length of a translating cube, each hard case against the
//! supersampled ground truth (K = 128 sub-frames), error falling with the sample count, and the
//! afterimage effect's history.

use crate::common;

/// Afterimage's history target.
const AFTERIMAGE_HISTORY: TargetRole = TargetRole::Private {
    effect: glint::render::post::afterimage::TARGETS,
    slot: 0,
};

use common::renderer;
use glint::ground_truth::motion_blur;
use glint::prelude::*;
use glint::render::TargetRole;
use glint::scenes::{MotionScene, motion_scene};

const W: u32 = 128;
const H: u32 = 96;

fn with_stack(world: &mut World, camera: Entity, effects: Vec<PostEffect>) {
    world.get::<&mut Camera>(camera).unwrap().post = PostStack::new(effects);
}

fn blur(samples: u32) -> PostEffect {
    MotionBlur {
        shutter_angle: 1.0,
        samples,
        max_radius: 48.0,
        tile_size: 16,
        ..Default::default()
    }
    .into()
}

fn rmse(a: &HdrImage, b: &HdrImage) -> f64 {
    glint::reference::image_error(a, b).rmse
}

/// Steps `world` to `frame` and returns (motion-blurred HDR, sharp HDR, ground truth).
fn against_truth(kind: MotionScene, frame: u64, samples: u32) -> (f64, f64) {
    let mut world = World::new();
    let cam = motion_scene(&mut world, kind, W, H);
    let mut app = Headless::with_renderer(world, renderer());
    while app.time.frame < frame {
        app.step(animate);
    }
    let scene = app.snapshot();
    let truth = motion_blur(&mut app.renderer, &scene, 0, 1.0, 128).unwrap();
    let sharp = {
        let f = app.renderer.render(&scene).unwrap();
        app.renderer.read_scene_color(f[0].camera).unwrap()
    };
    with_stack(&mut app.world, cam, vec![blur(samples)]);
    let f = app.render().unwrap();
    let ours = app
        .renderer
        .read_target(cam, f[0].plan.final_hdr_target())
        .unwrap();
    if std::env::var("GLINT_DUMP").is_ok() {
        let sheet = common::hdr_sheet(&[&truth, &ours, &sharp]);
        sheet
            .save(format!("/tmp/mb_{kind:?}_{samples}.png").replace([' ', '{', '}', ':'], ""))
            .unwrap();
    }
    (rmse(&ours, &truth), rmse(&sharp, &truth))
}

#[test]
fn velocity_exists_only_with_motion_blur() {
    let mut world = World::new();
    let cam = motion_scene(
        &mut world,
        MotionScene::TranslatingCube {
            pixels_per_frame: 8,
        },
        W,
        H,
    );
    let mut app = Headless::with_renderer(world, renderer());
    let f = app.render().unwrap();
    assert!(f[0].plan.target(TargetRole::Velocity).is_none());
    assert!(!f[0].plan.target(TargetRole::SceneDepth).unwrap().sampled);
    with_stack(
        &mut app.world,
        cam,
        vec![
            MotionBlur {
                shutter_angle: 0.0,
                ..Default::default()
            }
            .into(),
        ],
    );
    let f = app.render().unwrap();
    assert!(
        f[0].plan.target(TargetRole::Velocity).is_none(),
        "a closed shutter needs no velocity"
    );
    with_stack(
        &mut app.world,
        cam,
        vec![
            MotionBlur {
                enabled: false,
                ..Default::default()
            }
            .into(),
        ],
    );
    assert!(
        app.render().unwrap()[0]
            .plan
            .target(TargetRole::Velocity)
            .is_none()
    );
    with_stack(&mut app.world, cam, vec![blur(8)]);
    let f = app.render().unwrap();
    assert!(f[0].plan.target(TargetRole::Velocity).is_some());
    println!("{}", f[0].plan);
}

fn velocity(app: &mut Headless, cam: Entity) -> Vec<[f32; 4]> {
    app.render().unwrap();
    app.renderer
        .read_target(cam, TargetRole::Velocity)
        .unwrap()
        .pixels
}

fn max_speed(v: &[[f32; 4]]) -> f32 {
    v.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f32::max)
}

#[test]
fn new_teleported_paused_and_cut_give_zero_velocity() {
    let mut world = World::new();
    let cam = motion_scene(
        &mut world,
        MotionScene::TranslatingCube {
            pixels_per_frame: 12,
        },
        W,
        H,
    );
    with_stack(&mut world, cam, vec![blur(8)]);
    let mut app = Headless::with_renderer(world, renderer());
    // Frame 0: every entity is new.
    assert_eq!(max_speed(&velocity(&mut app, cam)), 0.0);
    app.step(animate);
    let moving = max_speed(&velocity(&mut app, cam));
    assert!((moving - 12.0).abs() < 0.5, "cube moves {moving} px/frame");
    // Teleport the cube: no streak that frame.
    let cube = app
        .world
        .query_mut::<(Entity, &LinearMotion)>()
        .into_iter()
        .map(|(e, _)| e)
        .next()
        .unwrap();
    app.step(|w, t| {
        animate(w, t);
        w.insert_one(cube, Teleported).unwrap();
    });
    assert_eq!(max_speed(&velocity(&mut app, cam)), 0.0);
    // A paused clock: nothing moves.
    app.time.set_step(0.0);
    app.step(animate);
    assert_eq!(max_speed(&velocity(&mut app, cam)), 0.0);
    // A camera cut while the camera moves: no camera-induced velocity.
    app.time.set_step(1.0 / 60.0);
    app.world.insert_one(cam, Spin::new(Vec3::Y, 3.0)).unwrap();
    app.world.remove_one::<LinearMotion>(cube).unwrap();
    app.step(animate);
    assert!(
        max_speed(&velocity(&mut app, cam)) > 1.0,
        "the camera turns"
    );
    app.step(|w, t| {
        animate(w, t);
        w.insert_one(cam, Teleported).unwrap();
    });
    assert_eq!(max_speed(&velocity(&mut app, cam)), 0.0);
}

#[test]
fn a_static_scene_is_unchanged_by_motion_blur() {
    let mut world = World::new();
    let cam = motion_scene(&mut world, MotionScene::CameraPan, W, H);
    world.remove_one::<Spin>(cam).unwrap();
    let mut app = Headless::with_renderer(world, renderer());
    app.step(animate);
    let sharp = app.render_frame(1, animate).unwrap();
    with_stack(&mut app.world, cam, vec![blur(16)]);
    let blurred = app.render_frame(1, animate).unwrap();
    assert!(sharp == blurred, "motion blur changed a still frame");
}

#[test]
fn streak_length_is_velocity_times_shutter() {
    // Streaks no longer than the cube is wide (15 px), so its two edge ramps stay apart.
    for (speed, shutter) in [(16u32, 0.5f32), (24, 0.5), (12, 1.0), (8, 1.0)] {
        let mut world = World::new();
        let cam = motion_scene(
            &mut world,
            MotionScene::TranslatingCube {
                pixels_per_frame: speed,
            },
            W,
            H,
        );
        let mut app = Headless::with_renderer(world, renderer());
        with_stack(
            &mut app.world,
            cam,
            vec![
                MotionBlur {
                    shutter_angle: shutter,
                    samples: 32,
                    max_radius: 64.0,
                    ..Default::default()
                }
                .into(),
            ],
        );
        app.step(animate);
        app.step(animate);
        let frames = app.render().unwrap();
        let hdr = app
            .renderer
            .read_target(cam, frames[0].plan.final_hdr_target())
            .unwrap();
        // Along the middle row the cube (green 0.9) over black: count pixels partly covered.
        // A box shutter turns each of the cube's two edges into a linear ramp v × shutter long.
        let y = H / 2;
        let level = (0..W).map(|x| hdr.get(x, y)[1]).fold(0.0, f32::max);
        let partial = (0..W)
            .filter(|&x| {
                let v = hdr.get(x, y)[1] / level;
                v > 0.02 && v < 0.98
            })
            .count() as f32;
        let expected = 2.0 * speed as f32 * shutter;
        println!(
            "speed {speed} px/frame, shutter {shutter}: {partial} partly covered pixels, expected {expected}"
        );
        // Stated tolerance: 2 px per edge (rasterisation of the edge and the sample spacing).
        assert!(
            (partial - expected).abs() <= 4.0,
            "streak {partial} vs {expected}"
        );
    }
}

#[test]
fn hard_cases_against_supersampled_truth() {
    // Bounds: measured on lavapipe (cube 0.0067, wheel 0.035, pan 0.061, toward 0.013, thin
    // 0.012) with margin; the no-blur frame is 0.092, 0.094, 0.21, 0.019, 0.047 off. (Before
    // the gather followed a second direction, the wheel was 0.059 and the thin bar 0.015.)
    for (kind, frame, bound) in [
        (
            MotionScene::TranslatingCube {
                pixels_per_frame: 16,
            },
            3,
            0.012,
        ),
        (MotionScene::SpinningWheel, 3, 0.045),
        (MotionScene::CameraPan, 3, 0.08),
        (MotionScene::TowardCamera, 5, 0.02),
        (MotionScene::ThinFastObject, 2, 0.02),
    ] {
        let (ours, sharp) = against_truth(kind, frame, 32);
        println!("{kind:?}: RMSE vs 128 sub-frames {ours:.4} (no blur: {sharp:.4})");
        assert!(ours < bound, "{kind:?}: RMSE {ours} over {bound}");
        assert!(
            ours < sharp * 0.75,
            "{kind:?}: no better than no blur ({ours} vs {sharp})"
        );
    }
}

/// RMSE over the pixels where the motion shows: those the truth changes by over 0.01 from the
/// sharp frame (the report's "where it matters").
fn rmse_where_it_moves(img: &HdrImage, truth: &HdrImage, sharp: &HdrImage) -> f64 {
    let (sum, n) = squares_where_it_moves(img, truth, sharp);
    assert!(n > 300, "only {} pixels move", n / 3);
    (sum / n as f64).sqrt()
}

/// The sum of squared errors against `truth` over the pixels where the motion shows, and how
/// many channel values it sums.
fn squares_where_it_moves(img: &HdrImage, truth: &HdrImage, sharp: &HdrImage) -> (f64, usize) {
    let (mut sum, mut n) = (0.0, 0usize);
    for ((o, t), s) in img.pixels.iter().zip(&truth.pixels).zip(&sharp.pixels) {
        if (0..3).any(|c| (t[c] - s[c]).abs() > 0.01) {
            sum += (0..3).map(|c| ((o[c] - t[c]) as f64).powi(2)).sum::<f64>();
            n += 3;
        }
    }
    (sum, n)
}

/// At `app`'s frame, with `cam`'s stack emptied: the truth of the animated world (64 posed
/// sub-frames over an open shutter), the sharp frame, and the frame through `blur(16)`.
fn posed_truth_sharp_blurred(app: &mut Headless, cam: Entity) -> (HdrImage, HdrImage, HdrImage) {
    with_stack(&mut app.world, cam, vec![]);
    let time = app.time;
    let truth = glint::ground_truth::motion_blur_of_world(
        &mut app.renderer,
        &mut app.world,
        &time,
        animate,
        0,
        1.0,
        64,
    )
    .unwrap();
    let scene = app.snapshot();
    let sharp = {
        let f = app.renderer.render(&scene).unwrap();
        app.renderer.read_scene_color(f[0].camera).unwrap()
    };
    with_stack(&mut app.world, cam, vec![blur(16)]);
    let f = app.render().unwrap();
    let ours = app
        .renderer
        .read_target(cam, f[0].plan.final_hdr_target())
        .unwrap();
    (truth, sharp, ours)
}

#[test]
fn limbs_crossing_each_other_blur_toward_their_truth() {
    // Two skinned legs swinging opposite ways across each other: one tile holds two
    // directions, which a gather along the tile's one dominant velocity cannot follow (it was
    // 0.80 × the sharp frame's error; now 0.48 at 256 × 192). Bound: the 0.6.
    let (w, h) = (256, 192);
    let mut world = World::new();
    let cam = motion_scene(&mut world, MotionScene::CrossingLimbs, w, h);
    let mut app = Headless::with_renderer(world, renderer());
    while app.time.frame < 3 {
        app.step(animate);
    }
    let (truth, sharp, ours) = posed_truth_sharp_blurred(&mut app, cam);
    let (e_ours, e_sharp) = (
        rmse_where_it_moves(&ours, &truth, &sharp),
        rmse_where_it_moves(&sharp, &truth, &sharp),
    );
    println!("crossing limbs, RMSE where they move: blurred {e_ours:.4}, sharp {e_sharp:.4}");
    if std::env::var("GLINT_DUMP").is_ok() {
        common::hdr_sheet(&[&truth, &ours, &sharp])
            .save("/tmp/mb_crossing_limbs.png")
            .unwrap();
    }
    assert!(
        e_ours <= 0.6 * e_sharp,
        "blurred {e_ours} is over 0.6 × the sharp frame's {e_sharp}"
    );
}

#[test]
fn error_falls_as_samples_rise() {
    let errors: Vec<f64> = [2, 8, 32]
        .iter()
        .map(|&n| against_truth(MotionScene::SpinningWheel, 3, n).0)
        .collect();
    println!("spinning wheel RMSE at 2, 8, 32 samples: {errors:?}");
    assert!(errors[2] < errors[0], "{errors:?}");
    assert!(errors[2] <= errors[1] * 1.05, "{errors:?}");
}

#[test]
fn afterimage_history_exists_only_with_it_and_resets_on_cuts_and_resize() {
    // Two copies of one scene stepped in lockstep: one with the afterimage, one without.
    let make = || {
        let mut world = World::new();
        let cam = motion_scene(
            &mut world,
            MotionScene::TranslatingCube {
                pixels_per_frame: 8,
            },
            64,
            48,
        );
        (Headless::with_renderer(world, renderer()), cam)
    };
    let (mut trail, cam) = make();
    let (mut plain, plain_cam) = make();
    let f = trail.render().unwrap();
    assert!(
        f[0].plan.target(AFTERIMAGE_HISTORY).is_none(),
        "no history without the effect"
    );
    with_stack(
        &mut trail.world,
        cam,
        vec![
            Afterimage {
                persistence: 0.7,
                ..Default::default()
            }
            .into(),
        ],
    );
    let frame = |trail: &mut Headless, plain: &mut Headless, cut: bool, size: Option<UVec2>| {
        for (app, cam) in [(&mut *trail, cam), (&mut *plain, plain_cam)] {
            app.step(|w, t| {
                animate(w, t);
                if cut {
                    w.insert_one(cam, Teleported).unwrap();
                }
            });
            if let Some(size) = size {
                app.world.get::<&mut Camera>(cam).unwrap().size = size;
            }
        }
        let f = trail.render().unwrap();
        assert!(f[0].plan.target(AFTERIMAGE_HISTORY).is_some());
        plain.render().unwrap();
        (
            trail.renderer.read_output(cam).unwrap(),
            plain.renderer.read_output(plain_cam).unwrap(),
        )
    };
    // First frame with the effect: no history yet, so the picture is the plain frame.
    let (a, b) = frame(&mut trail, &mut plain, false, None);
    assert!(a == b, "a fresh history must not blend");
    let (a, b) = frame(&mut trail, &mut plain, false, None);
    assert!(a != b, "the trail shows once there is history");
    let (a, b) = frame(&mut trail, &mut plain, true, None);
    assert!(a == b, "history survived a camera cut");
    let (a, b) = frame(&mut trail, &mut plain, false, None);
    assert!(a != b);
    let (a, b) = frame(&mut trail, &mut plain, false, Some(UVec2::new(48, 36)));
    assert!(a == b, "history survived a resize");
}

#[test]
fn a_static_object_in_front_of_a_moving_one_stays_sharp_and_frames_repeat() {
    let mut world = World::new();
    let cam = motion_scene(
        &mut world,
        MotionScene::TranslatingCube {
            pixels_per_frame: 20,
        },
        W,
        H,
    );
    // A still, dark-blue block in front of the cube's path.
    let front = world.spawn((
        Transform::from_translation(Vec3::new(-0.15, 0.0, -3.0))
            .with_scale(Vec3::new(0.3, 1.2, 0.2)),
        Mesh::new(MeshData::cube()),
        Material {
            ambient: 1.0,
            specular_strength: 0.0,
            ..Material::color(Vec3::new(0.1, 0.2, 0.8))
        },
    ));
    let mut app = Headless::with_renderer(world, renderer());
    app.step(animate);
    app.step(animate);
    app.step(animate);
    let sharp = app.render_frame(3, animate).unwrap();
    with_stack(&mut app.world, cam, vec![blur(32)]);
    let blurred = app.render_frame(3, animate).unwrap();
    let again = app.render_frame(3, animate).unwrap();
    assert!(
        blurred == again,
        "the same frame through motion blur differs between renders"
    );
    assert!(blurred != sharp, "the moving cube must blur");
    // The block covers the image centre; its interior must be untouched by the streak behind it.
    let blue = |p: &image::Rgba<u8>| p[2] > 120 && p[0] < 90;
    let mut inside = 0;
    for y in 0..H {
        for x in 0..W {
            let s = sharp.get_pixel(x, y);
            let neighbours_blue =
                [(0i32, 0i32), (2, 0), (-2, 0), (0, 2), (0, -2)]
                    .iter()
                    .all(|(dx, dy)| {
                        let (nx, ny) = (x as i32 + dx, y as i32 + dy);
                        nx >= 0
                            && ny >= 0
                            && (nx as u32) < W
                            && (ny as u32) < H
                            && blue(sharp.get_pixel(nx as u32, ny as u32))
                    });
            if neighbours_blue {
                inside += 1;
                let b = blurred.get_pixel(x, y);
                let d = (0..3).map(|c| s[c].abs_diff(b[c])).max().unwrap();
                assert!(d <= 1, "the static block at ({x}, {y}) changed by {d}");
            }
        }
    }
    assert!(inside > 100, "only {inside} interior block pixels");
    let _ = front;
}

#[test]
fn a_walking_character_blurs_toward_its_truth() {
    // CesiumMan (a glTF sample by others) walking, seen from the side: real skinned limbs and a
    // textured body. Over a stretch of its walk (every 4th frame from 4 to 64) the error where it
    // moves, pooled, is 0.59 × the sharp frame's; single frames range 0.47–0.82 (the slow phases,
    // where most of what moves moves under half a pixel a frame and the truth's trailing edges
    // depend on where in its pixel an edge lies, which one frame does not hold). Bounds: the
    // issue's 0.6 pooled, and 0.85 for any frame.
    let path = glint::scenes::shared_sample("CesiumMan");
    assert!(
        path.is_some() || !common::env_flag("GLINT_REQUIRE_SAMPLES"),
        "../shared/gltf-samples/CesiumMan is absent, and GLINT_REQUIRE_SAMPLES is on"
    );
    let Some(path) = path else { return };
    let (w, h) = (256, 192);
    let mut world = World::new();
    let cam = glint::scenes::walker_from_side(&mut world, &path, w, h).unwrap();
    let mut app = Headless::with_renderer(world, renderer());
    let (mut ours_sum, mut sharp_sum, mut values) = (0.0, 0.0, 0);
    for frame in (4..=64).step_by(4) {
        while app.time.frame < frame {
            app.step(animate);
        }
        let (truth, sharp, ours) = posed_truth_sharp_blurred(&mut app, cam);
        let (o, n) = squares_where_it_moves(&ours, &truth, &sharp);
        let (s, _) = squares_where_it_moves(&sharp, &truth, &sharp);
        assert!(n > 300, "frame {frame}: only {} pixels move", n / 3);
        let ratio = (o / s).sqrt();
        println!("walker, frame {frame}: blurred {ratio:.3} × the sharp frame's error");
        if std::env::var("GLINT_DUMP").is_ok() {
            common::hdr_sheet(&[&truth, &ours, &sharp])
                .save(format!("/tmp/mb_walker_{frame}.png"))
                .unwrap();
        }
        assert!(
            ratio <= 0.85,
            "frame {frame}: blurred {ratio} × the sharp frame's error"
        );
        (ours_sum, sharp_sum, values) = (ours_sum + o, sharp_sum + s, values + n);
    }
    let pooled = (ours_sum / sharp_sum).sqrt();
    println!(
        "walker, pooled over {} moving pixel-frames: blurred {pooled:.3} × the sharp frame's error",
        values / 3
    );
    assert!(
        pooled <= 0.6,
        "blurred {pooled} × the sharp frame's error, pooled"
    );
}
