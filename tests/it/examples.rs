//! Every example's headless path, run as the binary a user runs (cargo builds examples before
//! tests), at a small size: it must exit cleanly and write a picture that is not blank, and the
//! same command twice must write the same bytes. The showcase also runs in a real window under
//! Xvfb where `xvfb-run` exists, saving its last frame through the app's own capture.

use crate::common;
#[path = "examples/shards.rs"]
mod shards;

use std::path::{Path, PathBuf};

use common::{example, spread};
use std::process::Command;

fn out_dir() -> PathBuf {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/example-tests");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn run(name: &str, args: &[&str], out: &Path) -> image::RgbaImage {
    run_reading_stdout(name, args, out).0
}

/// [`run`], with what the example printed.
fn run_reading_stdout(name: &str, args: &[&str], out: &Path) -> (image::RgbaImage, String) {
    let bin = example(name);
    assert!(bin.exists(), "{} was not built", bin.display());
    // As on a fresh machine: no runtime directory, no display, the default log filter.
    let output = Command::new(&bin)
        .args(args)
        .arg("--out")
        .arg(out)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env_remove("XDG_RUNTIME_DIR")
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("RUST_LOG")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        output.status.success(),
        "{name} {args:?} failed:\n{}\n{stderr}",
        String::from_utf8_lossy(&output.stdout),
    );
    assert_clean_log(name, &stderr);
    let image = image::open(out)
        .unwrap_or_else(|e| panic!("{name} wrote no image: {e}"))
        .to_rgba8();
    (image, String::from_utf8_lossy(&output.stdout).into_owned())
}

/// A clean start prints no error or warning: a user reads one as a failure.
fn assert_clean_log(name: &str, stderr: &str) {
    let alarming: Vec<&str> = stderr
        .lines()
        .filter(|l| {
            let l = l.to_ascii_lowercase();
            l.contains("error") || l.contains("warn")
        })
        .collect();
    assert!(
        alarming.is_empty(),
        "{name} printed errors or warnings on a clean start:\n{}",
        alarming.join("\n")
    );
}

/// Runs `name` twice with `args`: a picture of `size`, not blank, the same bytes both times.
fn check(name: &str, args: &[&str], size: (u32, u32)) -> image::RgbaImage {
    // Tests run in parallel: each check writes files of its own.
    static CHECKS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let id = CHECKS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = out_dir();
    let a = run(name, args, &dir.join(format!("{name}-{id}-a.png")));
    let b = run(name, args, &dir.join(format!("{name}-{id}-b.png")));
    assert_eq!(a.dimensions(), size, "{name}");
    assert!(spread(&a) > 5.0, "{name} wrote a blank picture");
    assert!(a == b, "{name}: two runs wrote different pictures");
    a
}

#[test]
fn examples_number_frames_one_way() {
    // Frame N is the world after N steps, everywhere: `--frames N` writes frame N and says so.
    let dir = out_dir();
    for (name, args) in [
        (
            "showcase",
            &["--headless", "--frames", "3", "--size", "32x18"][..],
        ),
        (
            "game",
            &["--headless", "--frames", "3", "--size", "32x18"][..],
        ),
        (
            "gltf_viewer",
            &[
                "assets/scenes/bumps.gltf",
                "--headless",
                "--frames",
                "3",
                "--size",
                "32x18",
            ][..],
        ),
    ] {
        let (_, stdout) = run_reading_stdout(name, args, &dir.join(format!("{name}-frames.png")));
        assert!(
            stdout.contains("wrote frame 3 "),
            "{name} --frames 3 does not say it wrote frame 3:\n{stdout}"
        );
    }
}

#[test]
fn showcase_headless() {
    check(
        "showcase",
        &["--headless", "--frames", "10", "--size", "96x54"],
        (96, 54),
    );
}

#[test]
fn showcase_headless_with_the_inspector() {
    // The UI drawn into a headless frame: deterministic, and over the scene.
    let args = ["--headless", "--frames", "4", "--size", "400x300"];
    let with = check(
        "showcase",
        &[&args[..], &["--inspector"]].concat(),
        (400, 300),
    );
    let without = run("showcase", &args, &out_dir().join("showcase-no-ui.png"));
    let differing = with
        .pixels()
        .zip(without.pixels())
        .filter(|(a, b)| a != b)
        .count();
    assert!(
        differing > 20_000,
        "--inspector changed only {differing} pixels: the inspector is not in the frame"
    );
}

#[test]
fn scene_a_headless() {
    check(
        "scene_a",
        &["--frames", "2", "--warmup", "1", "--size", "96x54"],
        (96, 54),
    );
    check(
        "scene_a",
        &[
            "--variant",
            "full",
            "--frames",
            "2",
            "--warmup",
            "1",
            "--size",
            "96x54",
        ],
        (96, 54),
    );
}

#[test]
fn post_gallery_headless() {
    check(
        "post_gallery",
        &["--headless", "--frames", "5", "--size", "256x144"],
        (256, 144),
    );
}

#[test]
fn auto_exposure_headless() {
    check(
        "auto_exposure",
        &["--headless", "--size", "160x36"],
        (160, 36),
    );
}

#[test]
fn taa_headless() {
    check(
        "taa",
        &["--headless", "--frames", "4", "--size", "192x36"],
        (192, 36),
    );
}

#[test]
fn motion_blur_headless() {
    check(
        "motion_blur",
        &[
            "--headless",
            "--frames",
            "4",
            "--size",
            "192x64",
            "--truth-samples",
            "8",
        ],
        (192, 64),
    );
}

#[test]
fn gltf_viewer_headless() {
    check(
        "gltf_viewer",
        &["assets/scenes/bumps.gltf", "--headless", "--size", "96x72"],
        (96, 72),
    );
}

#[test]
fn gltf_viewer_lights_and_tonemaps_as_asked() {
    // The defaults (the studio alone, PBR Neutral) against the sky with the loader's sun and
    // AgX: each runs cleanly and deterministically, and they differ.
    let boxes = "assets/scenes/vertex_colors.gltf";
    let studio = check(
        "gltf_viewer",
        &[boxes, "--headless", "--size", "96x72"],
        (96, 72),
    );
    let sky = check(
        "gltf_viewer",
        &[
            boxes,
            "--headless",
            "--size",
            "96x72",
            "--environment",
            "sky",
            "--sun",
            "--tonemap",
            "agx",
        ],
        (96, 72),
    );
    assert!(
        studio != sky,
        "--environment sky --sun --tonemap agx changed nothing"
    );
    // An unknown curve is a clear error that lists the curves.
    let output = Command::new(example("gltf_viewer"))
        .args([boxes, "--headless", "--tonemap", "filmic"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success());
    assert!(
        stderr.contains("pbr-neutral") && !stderr.contains("panicked"),
        "{stderr}"
    );
}

#[test]
fn gltf_viewer_adds_ambient_occlusion_when_asked() {
    // The two boxes stand on nothing: with occlusion each darkens where it faces the other, at
    // its own radius (a tenth of the model's size) or one given; a bad radius is a clear error.
    let boxes = "assets/scenes/vertex_colors.gltf";
    let args = |more: &[&'static str]| {
        let mut a = vec![boxes, "--headless", "--size", "96x72"];
        a.extend_from_slice(more);
        a
    };
    let plain = check("gltf_viewer", &args(&[]), (96, 72));
    let occluded = check("gltf_viewer", &args(&["--ambient-occlusion"]), (96, 72));
    let wide = check(
        "gltf_viewer",
        &args(&["--ambient-occlusion", "5"]),
        (96, 72),
    );
    assert!(
        plain != occluded && occluded != wide,
        "--ambient-occlusion changed nothing"
    );
    let output = Command::new(example("gltf_viewer"))
        .args([boxes, "--headless", "--ambient-occlusion=-1"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success());
    assert!(
        stderr.contains("radius") && !stderr.contains("panicked"),
        "{stderr}"
    );
}

#[test]
fn gltf_viewer_plays_a_files_animation() {
    // Frame N is the animation after N steps: deterministic (`check` runs it twice), and a
    // different picture from frame 0 (the file as loaded) as the cubes move.
    let args = |frames: &'static str| {
        [
            "assets/scenes/animated.gltf",
            "--headless",
            "--size",
            "96x72",
            "--frames",
            frames,
        ]
    };
    let first = check("gltf_viewer", &args("0"), (96, 72));
    let later = check("gltf_viewer", &args("44"), (96, 72));
    let moved = first
        .pixels()
        .zip(later.pixels())
        .filter(|(a, b)| a != b)
        .count();
    assert!(moved > 100, "only {moved} pixels changed in 44 frames");
}

#[test]
fn gltf_viewer_plays_a_morph_animation() {
    // assets/scenes/morph.gltf: three blobs whose morph weights one clip animates.
    let args = |frames: &'static str| {
        [
            "assets/scenes/morph.gltf",
            "--headless",
            "--size",
            "128x96",
            "--frames",
            frames,
        ]
    };
    let first = check("gltf_viewer", &args("0"), (128, 96));
    let later = check("gltf_viewer", &args("39"), (128, 96));
    let moved = first
        .pixels()
        .zip(later.pixels())
        .filter(|(a, b)| a != b)
        .count();
    assert!(
        moved > 300,
        "only {moved} pixels changed as the blobs morphed"
    );
}

#[test]
fn gltf_viewer_plays_a_skinned_animation_with_motion_blur() {
    // The arm bends (skinning on the GPU); with `--motion-blur` its moving forearm streaks,
    // so the blurred frame differs from the sharp one only where the arm moves. (At 60 Hz the
    // forearm moves about 2 pixels a frame at this size: smaller, the streak is sub-pixel.)
    let args = |frames: &'static str, blur: bool| {
        let mut a = vec![
            "assets/scenes/skinned.gltf",
            "--headless",
            "--size",
            "480x360",
            "--frames",
            frames,
        ];
        if blur {
            a.push("--motion-blur");
        }
        a
    };
    let rest = check("gltf_viewer", &args("0", false), (480, 360));
    let bent = check("gltf_viewer", &args("15", false), (480, 360));
    let blurred = check("gltf_viewer", &args("15", true), (480, 360));
    let differ = |a: &image::RgbaImage, b: &image::RgbaImage| {
        a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count()
    };
    assert!(differ(&rest, &bent) > 500, "the arm did not bend");
    let streaked = differ(&bent, &blurred);
    println!(
        "skinned arm: {} pixels moved in 15 frames, {streaked} changed by motion blur",
        differ(&rest, &bent)
    );
    assert!(
        streaked > 20 && streaked < 4000,
        "motion blur changed {streaked} pixels"
    );
}

#[test]
fn cart_headless() {
    check(
        "cart",
        &["--headless", "--frames", "12", "--size", "96x54"],
        (96, 54),
    );
}

#[test]
fn game_and_split_screen_headless() {
    check(
        "game",
        &["--headless", "--frames", "30", "--size", "96x54"],
        (96, 54),
    );
    check(
        "split_screen",
        &["--headless", "--frames", "10", "--size", "96x54"],
        (96, 54),
    );
}

#[test]
fn lamps_headless() {
    // Far fewer lamps than the example's 2,048, so that the every-light run stays quick; it
    // draws the same picture as the clustered one.
    let args = |every: bool| {
        let mut a = vec![
            "--headless",
            "--frames",
            "20",
            "--size",
            "96x54",
            "--lamps",
            "300",
        ];
        if every {
            a.push("--every-light");
        }
        a
    };
    let clustered = check("lamps", &args(false), (96, 54));
    let every = check("lamps", &args(true), (96, 54));
    assert!(
        clustered == every,
        "the lamps through clusters and through every light differ"
    );
}

#[test]
fn a_broken_gltf_is_a_clear_error() {
    let dir = out_dir();
    let broken = dir.join("broken.gltf");
    std::fs::write(
        &broken,
        b"{ \"asset\": { \"version\": \"2.0\" }, \"meshes\": [ ",
    )
    .unwrap();
    let output = Command::new(example("gltf_viewer"))
        .arg(&broken)
        .args(["--headless", "--out"])
        .arg(dir.join("broken.png"))
        .output()
        .unwrap();
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("broken.gltf"),
        "the error does not name the file: {stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn showcase_in_a_real_window() {
    if !crate::common::window::have_window_tools(&["xvfb-run"], "the windowed showcase") {
        return;
    }
    let out = out_dir().join("showcase-window.png");
    let _ = std::fs::remove_file(&out);
    let output = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 320x240x24"])
        .arg(example("showcase"))
        .args(["--frames", "8", "--size", "160x90", "--out"])
        .arg(&out)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env_remove("XDG_RUNTIME_DIR")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("RUST_LOG")
        .output()
        .unwrap();
    let log = format!(
        "{}\n{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(output.status.success(), "windowed showcase failed:\n{log}");
    assert_clean_log(
        "showcase in a window",
        &String::from_utf8_lossy(&output.stderr),
    );
    assert!(
        !log.contains("falling back to headless")
            && !log.to_lowercase().contains("headless instead"),
        "it did not open a window:\n{log}"
    );
    let img = image::open(&out)
        .unwrap_or_else(|e| panic!("no capture ({e}):\n{log}"))
        .to_rgba8();
    assert!(spread(&img) > 5.0, "the window's capture is blank");
}
