//! Determinism: a headless frame depends only on the scene, the frame index and the fixed step.
//! The same frame rendered twice, in one process or in two, is byte-identical.

mod common;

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
                "child_render_for_determinism",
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
