//! Golden images: the showcase and benchmark scene A, compared with stored renders.
//!
//! Tolerance: FLIP mean ≤ 0.005, FLIP 99th percentile ≤ 0.1, and no channel more than 24/255
//! off. The goldens were made on lavapipe, where renders are byte-identical, so any drift there
//! is a real change; the slack lets another conformant driver's rasterisation (edge coverage,
//! rounding) pass. Regenerate with `GLINT_BLESS=1 cargo test --test it golden::` after checking by eye.

use crate::common;

use common::{Tolerance, assert_golden, renderer};
use glint::prelude::*;

const TOLERANCE: Tolerance = Tolerance {
    flip_mean: 0.005,
    flip_p99: 0.1,
    max_abs: 24,
};

#[test]
fn showcase_frame_30() {
    let mut world = World::new();
    glint::scenes::showcase(&mut world, 192, 108);
    let mut app = Headless::with_renderer(world, renderer());
    let image = app.render_frame(30, animate).unwrap();
    assert_golden("showcase_f30_192x108", &image, TOLERANCE);
}

#[test]
fn scene_a_frame_20() {
    let mut world = World::new();
    glint::scenes::scene_a(&mut world, 160, 90);
    let mut app = Headless::with_renderer(world, renderer());
    let image = app.render_frame(20, animate).unwrap();
    assert_golden("scene_a_f20_160x90", &image, TOLERANCE);
}

#[test]
fn the_harness_catches_a_changed_picture() {
    // The golden comparison must fail for a visibly different render: frame 90 vs frame 30's
    // golden (the cubes and lights have moved).
    if std::env::var("GLINT_BLESS").as_deref() == Ok("1") {
        return; // the golden is being rewritten concurrently
    }
    let mut world = World::new();
    glint::scenes::showcase(&mut world, 192, 108);
    let mut app = Headless::with_renderer(world, renderer());
    let moved = app.render_frame(90, animate).unwrap();
    let golden = image::open(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/golden/showcase_f30_192x108.png"
    ))
    .expect("golden present")
    .to_rgba8();
    let (report, _) = common::compare(&golden, &moved);
    assert!(
        report.flip_mean > TOLERANCE.flip_mean || report.max_abs > TOLERANCE.max_abs,
        "a moved scene passed the golden tolerance: {report:?}"
    );
}
