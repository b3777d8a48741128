//! Determinism: a headless frame depends only on the scene, the frame index and the fixed step.
//! The same frame rendered twice, in one process or in two, is byte-identical.

use crate::common;

use common::renderer;
use glint::prelude::*;

const FRAME: u64 = 12;

fn showcase_frame(r: Renderer, frame: u64) -> image::RgbaImage {
    let mut world = World::new();
    glint::scenes::showcase(&mut world, 128, 72);
    let mut app = Headless::with_renderer(world, r);
    app.render_frame(frame, animate).unwrap()
}

#[test]
fn same_frame_twice_in_one_process_is_identical() {
    let a = showcase_frame(renderer(), FRAME);
    let b = showcase_frame(renderer(), FRAME);
    assert!(
        a.as_raw() == b.as_raw(),
        "two renders of frame {FRAME} differ"
    );
    // And rendering the same world again without stepping gives the same bytes.
    let mut world = World::new();
    glint::scenes::showcase(&mut world, 128, 72);
    let mut app = Headless::with_renderer(world, renderer());
    let first = app.render_frame(FRAME, animate).unwrap();
    let again = app.render_frame(FRAME, animate).unwrap();
    assert!(first.as_raw() == again.as_raw());
    // A different frame is a different picture (the scene moves), so the check can fail.
    let other = showcase_frame(renderer(), FRAME + 30);
    assert!(other.as_raw() != a.as_raw());
}

/// Run by the test below in a child process: writes frame FRAME's raw bytes where told.
#[test]
fn child_render_for_determinism() {
    let Ok(path) = std::env::var("GLINT_DETERMINISM_OUT") else {
        return; // Only meaningful as the child of `same_frame_in_two_processes_is_identical`.
    };
    std::fs::write(path, showcase_frame(renderer(), FRAME).as_raw()).unwrap();
}

#[test]
fn same_frame_in_two_processes_is_identical() {
    let dir = std::env::temp_dir().join(format!("glint-determinism-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut outputs = Vec::new();
    for run in 0..2 {
        let path = dir.join(format!("run{run}.raw"));
        let status = std::process::Command::new(std::env::current_exe().unwrap())
            .args([
                "--exact",
                "determinism::child_render_for_determinism",
                "--test-threads=1",
            ])
            .env("GLINT_DETERMINISM_OUT", &path)
            .stdout(std::process::Stdio::null())
            .status()
            .unwrap();
        assert!(status.success(), "child render {run} failed");
        outputs.push(std::fs::read(&path).expect("child wrote its frame"));
    }
    let here = showcase_frame(renderer(), FRAME);
    assert_eq!(outputs[0].len(), here.as_raw().len());
    assert!(
        outputs[0] == outputs[1],
        "two processes rendered different bytes"
    );
    assert!(
        outputs[0] == *here.as_raw(),
        "the child and this process differ"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Headless runs render only what the written image depends on ([`RenderSchedule`]): the
/// showcase with its full stack, stepped 24 times and rendered once, writes the bytes a run that
/// renders all 24 frames writes.
#[test]
fn rendering_only_the_written_frame_changes_no_byte() {
    use glint::app::{Options, RenderSchedule};
    const STEPS: u64 = 24;
    let run = |every: bool| {
        let (mut app, _) = glint::showcase::app(Options::headless(STEPS, 160, 90), false);
        let mut r = renderer();
        let image = if every {
            app.run_schedule(&mut r, RenderSchedule::every(STEPS))
        } else {
            app.run_headless_on(&mut r, STEPS)
        };
        (image.unwrap(), app.frames_rendered(), app.time.frame)
    };
    let (every, every_count, every_clock) = run(true);
    let (last, last_count, last_clock) = run(false);
    assert_eq!((every_count, last_count), (STEPS, 1));
    assert_eq!(every_clock, last_clock);
    assert!(
        every.as_raw() == last.as_raw(),
        "rendering only the last frame changed the picture"
    );
}

/// A world whose camera trails a moving cube with an afterimage of `persistence`.
fn trail_world(persistence: f32) -> World {
    let mut world = World::new();
    world.spawn((
        Transform::default(),
        Mesh::new(MeshData::cube()),
        Material::color(Vec3::new(0.9, 0.5, 0.2)),
        LinearMotion {
            origin: Vec3::new(-1.5, 0.0, 0.0),
            velocity: Vec3::new(3.0, 0.0, 0.0),
        },
    ));
    world.spawn((DirectionalLight::default(),));
    let mut camera = Camera::default().with_size(96, 64);
    camera.post = PostStack::new([
        Afterimage {
            persistence,
            ..Default::default()
        }
        .into(),
        Tonemap::default().into(),
    ]);
    world.spawn((
        camera,
        Transform::looking_at(Vec3::new(0.0, 1.0, 4.0), Vec3::ZERO, Vec3::Y),
    ));
    world
}

/// The largest difference of two images in 8-bit steps, and how many channels differ.
fn difference(a: &image::RgbaImage, b: &image::RgbaImage) -> (u8, usize) {
    let diffs = a
        .as_raw()
        .iter()
        .zip(b.as_raw())
        .map(|(x, y)| x.abs_diff(*y));
    diffs.fold((0, 0), |(max, n), d| (max.max(d), n + usize::from(d > 0)))
}

/// An afterimage reads earlier frames: both headless paths render its warm-up
/// (`PostStack::history_frames`: the fewest k with persistence^k < 2^-20) before the written
/// frame, and the frame is byte-identical to the every-frame render. The warm-up is needed (no
/// warm-up: the trail is missing) and the shorter one of p^k < 1/255 is not enough (a few
/// channels a step or two off), so the check can fail.
#[test]
fn a_history_effect_renders_its_warm_up_before_the_written_frame() {
    use glint::app::{App, Options, RenderSchedule};
    const STEPS: u64 = 40;
    let run = |schedule: RenderSchedule| {
        let mut app = App::new(trail_world(0.6))
            .with_options(Options::headless(STEPS, 96, 64))
            .add_system(|world, time, _| animate(world, time));
        let image = app.run_schedule(&mut renderer(), schedule).unwrap();
        (image, app.frames_rendered())
    };
    let (every, _) = run(RenderSchedule::every(STEPS));
    let (warm, warm_count) = run(RenderSchedule::last_of(
        &trail_world(0.6),
        1.0 / 60.0,
        STEPS,
    ));
    assert_eq!(
        warm_count, 29,
        "0.6^28 < 2^-20: 28 warm-up frames and the written one"
    );
    let (max, channels) = difference(&every, &warm);
    assert!(
        max == 0,
        "the warm-up left {channels} channels up to {max} steps off"
    );
    // 0.6^11 < 1/255.
    let (short_max, short_channels) = difference(&every, &run(RenderSchedule::last(STEPS, 11)).0);
    eprintln!("a warm-up of 11 frames: {short_channels} channels up to {short_max} steps off");
    assert!(short_max > 0);
    let (cold_max, _) = difference(&every, &run(RenderSchedule::last(STEPS, 0)).0);
    assert!(
        cold_max > 8,
        "the trail should need the warm-up ({cold_max})"
    );

    // The facade's Headless follows the same rule.
    let mut each = Headless::with_renderer(trail_world(0.6), renderer());
    let mut camera = None;
    for _ in 0..STEPS {
        each.step(animate);
        camera = Some(each.render().unwrap()[0].camera);
    }
    let each = each.renderer.read_output(camera.unwrap()).unwrap();
    let mut once = Headless::with_renderer(trail_world(0.6), renderer());
    let once = once.render_frame(STEPS, animate).unwrap();
    assert!(
        each.as_raw() == once.as_raw(),
        "Headless: the warm-up differs from the every-frame render"
    );
}

/// Only the cameras whose output is written or shown render: of three full-screen cameras the
/// app shows the one on top and renders only it, and `Headless::render_frame` renders only the
/// first camera, whose image it returns.
#[test]
fn only_written_cameras_render() {
    use glint::app::{App, Options};
    let world = || {
        let mut world = trail_world(0.0);
        for (i, x) in [-2.0f32, 2.0].into_iter().enumerate() {
            let mut camera = Camera::default().with_size(96, 64);
            camera.order = i as i32 + 1;
            world.spawn((
                camera,
                Transform::looking_at(Vec3::new(x, 1.0, 4.0), Vec3::ZERO, Vec3::Y),
            ));
        }
        world
    };
    let mut all = Headless::with_renderer(world(), renderer());
    all.step(animate);
    let frames = all.render().unwrap();
    assert_eq!((frames.len(), all.renderer.stats().cameras), (3, 3));
    let (first, top) = (frames[0].camera, frames[2].camera);
    let first_image = all.renderer.read_output(first).unwrap();
    let top_image = all.renderer.read_output(top).unwrap();
    assert!(first_image.as_raw() != top_image.as_raw());

    let mut app = App::new(world())
        .with_options(Options::headless(1, 96, 64))
        .add_system(|world, time, _| animate(world, time));
    let mut r = renderer();
    let shown = app.run_headless_on(&mut r, 1).unwrap();
    assert_eq!(r.stats().cameras, 1, "the covered cameras rendered");
    assert!(shown.as_raw() == top_image.as_raw());

    let mut headless = Headless::with_renderer(world(), renderer());
    let image = headless.render_frame(1, animate).unwrap();
    assert_eq!(headless.renderer.stats().cameras, 1);
    assert!(image.as_raw() == first_image.as_raw());
}

/// The renderer keeps its draw table (batches, material table) while the draws only move, and
/// re-derives it when a material or mesh changes or a draw goes: each frame is byte-identical to
/// the same frame from a renderer that never saw the frames before it.
#[test]
fn the_draw_table_is_kept_through_motion_and_rebuilt_on_change() {
    let world = || {
        let mut world = World::new();
        glint::scenes::moving_cubes(&mut world, 36, 96, 96);
        world
    };
    let cubes = |world: &World| -> Vec<Entity> {
        let mut cubes: Vec<Entity> = world
            .query::<(Entity, &Spin)>()
            .iter()
            .map(|(e, _)| e)
            .collect();
        cubes.sort();
        cubes
    };
    let red = Material::color(Vec3::new(1.0, 0.05, 0.05)).with_specular(0.4, 32.0);
    // The same change, made on a world of the same spawns.
    let change = |world: &mut World, step: u32| {
        let cubes = cubes(world);
        match step {
            0 => {}
            1 => *world.get::<&mut Material>(cubes[3]).unwrap() = red.clone(),
            _ => world.despawn(cubes[5]).unwrap(),
        }
    };
    let mut app = Headless::with_renderer(world(), renderer());
    let mut frame = 0;
    let mut kept = Vec::new();
    for _ in 0..3 {
        frame += 1;
        kept.push(app.render_frame(frame, animate).unwrap());
    }
    assert_eq!(
        app.renderer.stats().draw_tables_built,
        1,
        "frames where the cubes only moved re-derived the draw table"
    );
    for step in 1..3 {
        change(&mut app.world, step);
        frame += 1;
        kept.push(app.render_frame(frame, animate).unwrap());
        assert_eq!(app.renderer.stats().draw_tables_built, 1 + u64::from(step));
    }
    let mut unchanged = Headless::with_renderer(world(), renderer());
    let unchanged = unchanged.render_frame(4, animate).unwrap();
    assert!(
        kept[3].as_raw() != unchanged.as_raw(),
        "the changed material does not show"
    );
    // Motion is a function of absolute time, so a fresh world with the changes made up front
    // renders the same frame.
    for (i, image) in kept.iter().enumerate() {
        let frame = i as u64 + 1;
        let mut fresh = Headless::with_renderer(world(), renderer());
        for step in 1..frame.saturating_sub(2) {
            change(&mut fresh.world, step as u32);
        }
        let expected = fresh.render_frame(frame, animate).unwrap();
        assert!(
            image.as_raw() == expected.as_raw(),
            "frame {frame} differs from a fresh renderer's"
        );
    }
}

/// A snapshot whose draws were edited by hand is not trusted to be the one the draw table was
/// built from: the renderer compares it, sees the new material and rebuilds; an untouched
/// snapshot of the same revision is trusted (no rebuild) and renders the same bytes.
#[test]
fn edited_draws_are_compared_not_trusted() {
    let mut world = World::new();
    glint::scenes::moving_cubes(&mut world, 16, 64, 64);
    let scene = glint::scene::extract(&world, &Time::default());
    let mut r = renderer();
    let image = |r: &mut Renderer, scene: &RenderScene| {
        let frames = r.render(scene).unwrap();
        r.read_output(frames[0].camera).unwrap()
    };
    let first = image(&mut r, &scene);
    let again = image(&mut r, &scene.clone());
    assert_eq!(
        r.stats().draw_tables_built,
        1,
        "the same revision was re-derived"
    );
    assert_eq!(
        r.stats().draw_tables_compared,
        0,
        "the same revision was compared, not trusted"
    );
    assert!(first.as_raw() == again.as_raw());

    // The same revision's draws, edited: every cube red.
    let mut edited = scene.clone();
    for d in &mut edited.draws {
        d.material = Material::color(Vec3::new(1.0, 0.0, 0.0));
    }
    let red = image(&mut r, &edited);
    assert_eq!(
        r.stats().draw_tables_built,
        2,
        "the edited draws were trusted"
    );
    assert_eq!(r.stats().draw_tables_compared, 1);
    let fresh = image(&mut renderer(), &edited);
    assert!(
        red.as_raw() == fresh.as_raw(),
        "differs from a fresh renderer's"
    );
    assert!(
        red.as_raw() != first.as_raw(),
        "the red material does not show"
    );
}

/// What a history effect's run of `steps` gives: the written frame rendered every frame
/// (`every`), after the warm-up `schedule` renders (`warm`, with how many frames it rendered)
/// and cold (`cold`, the written frame alone), each run on an app from `app`.
struct WarmUp {
    every: image::RgbaImage,
    warm: image::RgbaImage,
    warm_frames: u64,
    cold: image::RgbaImage,
}

impl WarmUp {
    /// Asserts that the warm-up run rendered `frames` (warm-up and the written one) and wrote
    /// the every-frame bytes; returns how far the cold run is off (largest step, channels).
    fn check(&self, frames: u64) -> (u8, usize) {
        assert_eq!(
            self.warm_frames, frames,
            "warm-up frames and the written one"
        );
        let (max, channels) = difference(&self.every, &self.warm);
        assert!(
            max == 0,
            "the warm-up left {channels} channels up to {max} steps off"
        );
        let (cold_max, cold_channels) = difference(&self.every, &self.cold);
        eprintln!("no warm-up: {cold_channels} channels up to {cold_max} steps off");
        (cold_max, cold_channels)
    }
}

fn warm_up_runs(
    app: impl Fn() -> glint::app::App,
    steps: u64,
    schedule: glint::app::RenderSchedule,
) -> WarmUp {
    use glint::app::RenderSchedule;
    let run = |schedule: RenderSchedule| {
        let mut app = app();
        let image = app.run_schedule(&mut renderer(), schedule).unwrap();
        (image, app.frames_rendered())
    };
    let (warm, warm_frames) = run(schedule);
    WarmUp {
        every: run(RenderSchedule::every(steps)).0,
        warm,
        warm_frames,
        cold: run(RenderSchedule::last(steps, 0)).0,
    }
}

/// Auto exposure adapts from frame to frame: the headless run renders its warm-up
/// (`AutoExposure::warm_up_frames`: e^(−k · speed · dt) < 2^-20 at the slower speed) before the
/// written frame, which then equals the every-frame render; without the warm-up it does not.
#[test]
fn auto_exposure_renders_its_warm_up_before_the_written_frame() {
    use glint::app::{App, Options, RenderSchedule};
    const STEPS: u64 = 200;
    let exposure = AutoExposure {
        speed_up: 6.0,
        speed_down: 9.0,
        ..Default::default()
    };
    let world = || {
        let mut world = World::new();
        let camera = glint::scenes::exposure_fade(&mut world, 96, 54);
        world.get::<&mut Camera>(camera).unwrap().post.effects[0] = exposure.clone().into();
        world
    };
    assert_eq!(exposure.warm_up_frames(1.0 / 60.0), 139);
    let app = || {
        App::new(world())
            .with_options(Options::headless(STEPS, 96, 54))
            .add_system(|world, time, _| glint::scenes::exposure_fade_step(world, time))
    };
    let runs = warm_up_runs(
        app,
        STEPS,
        RenderSchedule::last_of(&world(), 1.0 / 60.0, STEPS),
    );
    let (cold_max, cold_channels) = runs.check(140);
    // Frame 200 is in the dim hold, the exposure still catching up with what it meters: cold, it
    // is exposed as metered (about 15,500 channels up to 4 steps off).
    assert!(
        cold_channels > 1000 && cold_max > 1,
        "the exposure should need the warm-up ({cold_channels} channels, {cold_max} steps)"
    );
}

/// TAA's history holds the frames before: the headless run renders its warm-up
/// (`Taa::warm_up_frames`: (1 − blend)^k < 2^-20, 132 frames at the default 0.1) before the
/// written frame, which then equals the every-frame render; without the warm-up it does not. The
/// scene is the panning wires (every pixel's history moves) with the spinning bar.
#[test]
fn taa_renders_its_warm_up_before_the_written_frame() {
    use glint::app::{App, Options, RenderSchedule};
    use glint::scenes::{TaaScene, taa_scene, taa_step};
    const STEPS: u64 = 180;
    let world = || {
        let mut world = World::new();
        let camera = taa_scene(&mut world, TaaScene::Wires, 96, 54);
        world
            .get::<&mut Camera>(camera)
            .unwrap()
            .post
            .effects
            .insert(0, Taa::default().into());
        world
    };
    assert_eq!(Taa::default().warm_up_frames(), 132);
    let app = || {
        let mut update = taa_step(TaaScene::Wires);
        App::new(world())
            .with_options(Options::headless(STEPS, 96, 54))
            .add_system(move |world, time, _| update(world, time))
    };
    let runs = warm_up_runs(
        app,
        STEPS,
        RenderSchedule::last_of(&world(), 1.0 / 60.0, STEPS),
    );
    let (cold_max, cold_channels) = runs.check(133);
    assert!(
        cold_channels > 100 && cold_max > 1,
        "TAA should need the warm-up ({cold_channels} channels, {cold_max} steps)"
    );
}
