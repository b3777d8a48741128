//! Lift, gamma, gain: the GPU's fused function against its f64 version, what each control does
//! to known colours, its clamps at the extremes, and that it fuses with its neighbours.

use crate::common;

use common::{gpu_vs_reference, renderer, stack_camera};
use glint::prelude::*;
use glint::reference::linear_to_srgb;
use glint::render::PassKind;
use glint::test_images::photo_like;

const W: u32 = 64;
const H: u32 = 48;

fn camera(stack: Vec<PostEffect>) -> Camera {
    stack_camera(stack, W, H)
}

fn grade(lift: Vec3, gamma: Vec3, gain: Vec3) -> PostEffect {
    LiftGammaGain {
        lift,
        gamma,
        gain,
        ..Default::default()
    }
    .into()
}

#[test]
fn matches_its_f64_version_within_one_level() {
    let mut r = renderer();
    let image = photo_like(W, H);
    let cases = [
        ("neutral", grade(Vec3::ZERO, Vec3::ONE, Vec3::ONE)),
        (
            "warm",
            grade(
                Vec3::new(0.0, 0.0, 0.03),
                Vec3::ONE,
                Vec3::new(1.06, 1.0, 0.94),
            ),
        ),
        (
            "per-channel gamma",
            grade(
                Vec3::splat(0.05),
                Vec3::new(0.5, 1.0, 2.2),
                Vec3::splat(0.9),
            ),
        ),
        // Extremes: a gamma of 0, a NaN gamma, negative lift, a huge gain.
        (
            "extremes",
            grade(
                Vec3::new(-0.5, 0.0, 0.2),
                Vec3::new(0.0, f32::NAN, 100.0),
                Vec3::new(1e6, 0.0, 1.0),
            ),
        ),
    ];
    for (name, effect) in cases {
        let cam = camera(vec![Tonemap::default().into(), effect]);
        let worst = gpu_vs_reference(&mut r, &cam, &image, None, 0);
        println!("{name}: max 8-bit error {worst}");
        assert!(worst <= 1, "{name}: off its f64 version by {worst}/255");
    }
}

/// The 8-bit output of `stack` on a flat image of linear colour `c`.
fn flat(r: &mut Renderer, stack: Vec<PostEffect>, c: f32) -> [u8; 3] {
    let image = HdrImage {
        width: W,
        height: H,
        pixels: vec![[c, c, c, 1.0]; (W * H) as usize],
    };
    let key = World::new().spawn(());
    let f = r
        .render_image(key, &camera(stack), &image, None, 0)
        .unwrap();
    let out = r.read_output(f.camera).unwrap();
    let p = out.get_pixel(W / 2, H / 2).0;
    [p[0], p[1], p[2]]
}

fn srgb8(linear: f64) -> u8 {
    (linear_to_srgb(linear) * 255.0).round() as u8
}

/// Within one 8-bit level of the expected linear colour (the GPU holds its input in f16).
fn assert_near(got: [u8; 3], linear: [f64; 3], what: &str) {
    let want = linear.map(srgb8);
    let off = (0..3).map(|c| got[c].abs_diff(want[c])).max().unwrap();
    assert!(off <= 1, "{what}: {got:?}, expected {want:?}");
}

#[test]
fn lift_raises_black_gain_scales_white_gamma_bends_the_middle() {
    let mut r = renderer();
    // Lift moves black to the lift value and leaves white at 1.
    let lifted = || grade(Vec3::new(0.1, 0.2, 0.0), Vec3::ONE, Vec3::ONE);
    let black = flat(&mut r, vec![lifted()], 0.0);
    assert_near(black, [0.1, 0.2, 0.0], "lifted black");
    assert_near(flat(&mut r, vec![lifted()], 1.0), [1.0; 3], "lifted white");
    // Gain scales.
    let gained = grade(Vec3::ZERO, Vec3::ONE, Vec3::new(0.5, 0.25, 1.0));
    assert_near(flat(&mut r, vec![gained], 0.8), [0.4, 0.2, 0.8], "gain");
    // Gamma 2 on 0.25 gives 0.5; black and white stay put.
    let bent = || grade(Vec3::ZERO, Vec3::splat(2.0), Vec3::ONE);
    assert_near(
        flat(&mut r, vec![bent()], 0.25),
        [0.5; 3],
        "gamma 2 on 0.25",
    );
    assert_near(flat(&mut r, vec![bent()], 0.0), [0.0; 3], "gamma on black");
    assert_near(flat(&mut r, vec![bent()], 1.0), [1.0; 3], "gamma on white");
}

#[test]
fn it_fuses_with_its_neighbours() {
    let mut r = renderer();
    let cam = camera(vec![
        Tonemap::default().into(),
        LiftGammaGain::default().into(),
        Vignette::default().into(),
    ]);
    let key = World::new().spawn(());
    let f = r
        .render_image(key, &cam, &photo_like(W, H), None, 0)
        .unwrap();
    println!("{}", f.plan);
    let post: Vec<_> = f
        .plan
        .passes
        .iter()
        .filter(|p| matches!(p.kind, PassKind::Post(_)))
        .collect();
    assert_eq!(post.len(), 1, "three per-pixel effects are one pass");
    assert!(
        f.plan
            .to_string()
            .contains("tonemap → lift gamma gain → vignette")
    );
}
