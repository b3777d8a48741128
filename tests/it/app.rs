//! The app layer: headless runs of the arena game and the split screen through the same library
//! code the examples use, and (where `xvfb-run` exists) a real window under Xvfb.

use glint::app::demos::{arena, split};
use glint::app::{App, Options};
use image::RgbaImage;

fn mean_rgb(img: &RgbaImage, x0: u32, y0: u32, x1: u32, y1: u32) -> [f64; 3] {
    let mut sum = [0.0; 3];
    let mut n = 0.0;
    for y in y0..y1 {
        for x in x0..x1 {
            let p = img.get_pixel(x, y).0;
            for c in 0..3 {
                sum[c] += p[c] as f64;
            }
            n += 1.0;
        }
    }
    sum.map(|s| s / n)
}

/// Spread of luma over the image: 0 for a flat (blank) image.
fn luma_spread(img: &RgbaImage) -> f64 {
    let lumas: Vec<f64> = img
        .pixels()
        .map(|p| 0.2126 * p[0] as f64 + 0.7152 * p[1] as f64 + 0.0722 * p[2] as f64)
        .collect();
    let mean = lumas.iter().sum::<f64>() / lumas.len() as f64;
    (lumas.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / lumas.len() as f64).sqrt()
}

/// Largest |r − g| + |g − b| in a region: 0 where it is grey.
fn max_chroma(img: &RgbaImage, x0: u32, y0: u32, x1: u32, y1: u32) -> i32 {
    let mut m = 0;
    for y in y0..y1 {
        for x in x0..x1 {
            let p = img.get_pixel(x, y).0.map(|c| c as i32);
            m = m.max((p[0] - p[1]).abs() + (p[1] - p[2]).abs());
        }
    }
    m
}

fn run_arena(frames: u64) -> (RgbaImage, arena::Arena) {
    let mut app = arena::app(Options::headless(frames, 96, 64), true);
    let image = app.run_headless(frames).expect("arena renders headless");
    let state = arena::state(&app.world).expect("arena state");
    (image, state)
}

#[test]
fn game_scores_under_the_script_and_is_deterministic() {
    let (a, state) = run_arena(300);
    assert_eq!((a.width(), a.height()), (96, 64));
    assert!(luma_spread(&a) > 3.0, "image is blank");
    assert!(
        state.score > 0,
        "the score should advance under the scripted input: {state:?}"
    );
    assert_eq!(state.health + state.hits, arena::MAX_HEALTH);
    let (b, state_b) = run_arena(300);
    assert_eq!(state, state_b, "game state differs between two runs");
    assert!(a == b, "images differ between two identical runs");
}

#[test]
fn game_grade_turns_red_at_low_health() {
    let frames = 3;
    // The scene's grade, not the HUD (whose pips and numbers follow health too).
    let mut healthy = arena::app(Options::headless(frames, 96, 64), true);
    healthy.ui_visible = false;
    let full = healthy.run_headless(frames).unwrap();
    let mut hurt = arena::app(Options::headless(frames, 96, 64), true);
    hurt.ui_visible = false;
    for a in hurt.world.query_mut::<&mut arena::Arena>() {
        a.health = 1;
    }
    let low = hurt.run_headless(frames).unwrap();
    let [fr, fg, _] = mean_rgb(&full, 0, 0, 96, 64);
    let [lr, lg, _] = mean_rgb(&low, 0, 0, 96, 64);
    let (full_ratio, low_ratio) = (fr / fg.max(1.0), lr / lg.max(1.0));
    assert!(
        low_ratio > full_ratio * 1.2,
        "low health should push the grade to red: r/g {full_ratio:.3} → {low_ratio:.3}"
    );
}

#[test]
fn split_screen_composites_the_second_camera() {
    let (w, h) = (160, 96);
    let run = || {
        let mut app = split::app(Options::headless(3, w, h));
        app.run_headless(3).unwrap()
    };
    let img = run();
    assert_eq!((img.width(), img.height()), (w, h));
    let (origin, size) = split::PIP.pixels(glam::UVec2::new(w, h));
    // The picture-in-picture camera is greyscale: no chroma anywhere inside it.
    let inside = max_chroma(
        &img,
        origin.x,
        origin.y,
        origin.x + size.x,
        origin.y + size.y,
    );
    assert!(inside <= 3, "PIP region has colour (chroma {inside})");
    // The main camera (bottom-left, away from the PIP) shows the coloured spheres.
    let outside = max_chroma(&img, 0, h / 2, w / 2, h);
    assert!(outside > 40, "main view has no colour (chroma {outside})");
    assert!(luma_spread(&img) > 3.0);
    assert!(img == run(), "split screen is not deterministic");
}

#[test]
fn app_systems_see_one_step_per_headless_frame() {
    use std::cell::Cell;
    use std::rc::Rc;
    let mut world = hecs::World::new();
    split::build(&mut world);
    let steps = Rc::new(Cell::new(0u64));
    let seen = steps.clone();
    let mut app = App::new(world)
        .with_options(Options::headless(4, 32, 32))
        .add_system(move |_, time, _| {
            seen.set(seen.get() + 1);
            assert_eq!(time.frame, seen.get());
        });
    let last = app.run_headless(4).unwrap();
    assert_eq!(steps.get(), 4);
    assert_eq!(app.time.frame, 4);
    // Only the written frame is rendered.
    assert_eq!(app.frames_rendered(), 1);

    // With a sequence every frame is rendered and written, the last as the run returns it.
    let dir = std::env::temp_dir().join(format!("glint-sequence-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut world = hecs::World::new();
    split::build(&mut world);
    let mut options = Options::headless(4, 32, 32);
    options.sequence = Some(dir.clone());
    let mut app = App::new(world).with_options(options);
    let image = app.run_headless(4).unwrap();
    assert_eq!(app.frames_rendered(), 4);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    files.sort();
    assert_eq!(
        files,
        [
            "frame_00001.png",
            "frame_00002.png",
            "frame_00003.png",
            "frame_00004.png",
            // A whole run is its own one shard: its manifest, which glint-merge checks.
            "shard-0000-of-0001.json"
        ]
    );
    let written = image::open(dir.join("frame_00004.png")).unwrap().to_rgba8();
    assert!(written == image && image == last);
    let merged = glint::app::shard::check_manifests(&dir).unwrap();
    assert_eq!((merged.shards, merged.frames), (1, 4));
    let _ = std::fs::remove_dir_all(&dir);
}

const CHILD_ENV: &str = "GLINT_WINDOW_TEST_OUT";

#[test]
fn windowed_under_xvfb() {
    if !crate::common::window::have_window_tools(&["xvfb-run"], "the windowed test") {
        return;
    }
    let out = std::env::temp_dir().join(format!("glint-window-{}.png", std::process::id()));
    let _ = std::fs::remove_file(&out);
    crate::common::window::run_child_under_xvfb(
        "app::windowed_child",
        "640x480",
        &[(CHILD_ENV, out.as_os_str())],
    );
    let img = image::open(&out)
        .expect("the window run saved its final frame")
        .to_rgba8();
    // The hook resized the window to 200×150 on frame 10; the camera followed.
    assert_eq!((img.width(), img.height()), (200, 150));
    assert!(luma_spread(&img) > 3.0, "windowed frame is blank");
}

/// Runs in the child process under Xvfb: a real window for 40 frames, resized on frame 10,
/// minimised on frame 20 and restored, the final frame saved by the app's own capture.
#[test]
#[ignore = "run by windowed_under_xvfb in a child process"]
fn windowed_child() {
    let Some(out) = std::env::var_os(CHILD_ENV) else {
        return;
    };
    let options = Options {
        frames: Some(40),
        size: (160, 120),
        out: Some(out.into()),
        ..Options::default()
    };
    let mut resized = false;
    let mut minimised = false;
    let mut restored = false;
    let mut app = arena::app(options, true).with_window_hook(move |window, frames| {
        if frames >= 10 && !resized {
            let _ =
                window.request_inner_size(glint::app::winit::dpi::PhysicalSize::new(200u32, 150));
            resized = true;
        }
        if frames >= 20 && !minimised {
            window.set_minimized(true);
            minimised = true;
        } else if minimised && !restored {
            window.set_minimized(false);
            restored = true;
        }
    });
    // The inspector draws over the frame (egui on the surface) but not into the capture.
    app.inspector.visible = true;
    app.run().expect("windowed run");
}
