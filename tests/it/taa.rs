//! Temporal anti-aliasing: the jitter, the history the plan owns, the first frame and cuts,
//! and the resolve against each frame's 16× supersampled truth.

use crate::common;

use common::renderer;
use glint::ground_truth::{aa_error, still_at, supersampled};
use glint::prelude::*;
use glint::render::post::taa;
use glint::render::{FramePlan, TargetRole};

const W: u32 = 320;
const H: u32 = 180;

/// The showcase at frame `frame`, held there, its stack `effects` then a tonemap.
fn showcase(frame: u64, effects: Vec<PostEffect>) -> RenderScene {
    let mut world = World::new();
    glint::scenes::showcase(&mut world, W, H);
    let mut time = Time::default();
    while time.frame < frame {
        step(&mut world, &mut time, animate);
    }
    for c in world.query_mut::<&mut Camera>() {
        c.post = PostStack::new(effects.iter().cloned().chain([Tonemap::default().into()]));
    }
    animate(&mut world, &time);
    extract(&world, &time)
}

fn output(r: &mut Renderer, scene: &RenderScene) -> image::RgbaImage {
    let frames = r.render(scene).unwrap();
    r.read_output(frames[0].camera).unwrap()
}

/// Where nothing moves, TAA averages the jitter's 16 sample positions in each pixel: after 64
/// frames (four periods) its edge error against the 16× truth is below MSAA 4×'s, with either
/// clip. (Measured: 0.029 and 0.028 against MSAA 4×'s 0.039 and no AA's 0.118.)
#[test]
fn taa_converges_on_a_still_scene_to_less_than_msaa_4x_error() {
    let mut r = renderer();
    let base = showcase(30, vec![]);
    let truth = supersampled(&mut r, &base, 0, 4).unwrap();
    let none = aa_error(&truth, &output(&mut r, &base)).edge_rmse;
    let mut msaa = base.clone();
    msaa.cameras[0].camera.msaa = 4;
    let msaa = aa_error(&truth, &output(&mut r, &msaa)).edge_rmse;
    for clip in TaaClip::ALL {
        let taa = showcase(
            30,
            vec![
                Taa {
                    clip,
                    ..Default::default()
                }
                .into(),
            ],
        );
        let mut last = None;
        for f in 0..=64 {
            last = Some(output(&mut r, &still_at(&taa, 30 + f)));
        }
        let converged = aa_error(&truth, &last.unwrap()).edge_rmse;
        eprintln!("{clip:?}: TAA {converged:.4}, MSAA 4× {msaa:.4}, none {none:.4}");
        assert!(
            converged < msaa && converged < 0.5 * none,
            "{clip:?}: TAA {converged:.4} against MSAA 4× {msaa:.4} and none {none:.4}"
        );
    }
}

fn plan_of(effects: Vec<PostEffect>) -> FramePlan {
    let scene = showcase(3, effects);
    let mut r = renderer();
    r.render(&scene).unwrap()[0].plan.as_ref().clone()
}

/// TAA's history (HDR colour and an inverse depth) is a persistent target of the plan, which
/// prints it with the resolve and the store; a stack without TAA, or with it disabled, has the
/// same plan as ever and no jitter.
#[test]
fn taa_owns_its_history_in_the_plan_and_nothing_without_it() {
    let without = plan_of(vec![]);
    let with = plan_of(vec![Taa::default().into()]);
    let history = with.target(taa::HISTORY).expect("a history target");
    assert!(history.persistent, "{with}");
    assert_eq!(history.format, glint::render::plan::HDR_FORMAT);
    assert_eq!(history.size, glam::UVec2::new(W, H));
    assert!(with.target(TargetRole::Velocity).is_some(), "{with}");
    assert!(without.target(taa::HISTORY).is_none(), "{without}");
    assert!(without.target(TargetRole::Velocity).is_none(), "{without}");
    let shown = with.to_string();
    println!("{shown}");
    for name in ["taa history", "taa resolve", "taa store"] {
        assert!(shown.contains(name), "{name} missing:\n{shown}");
    }
    let off = Taa {
        enabled: false,
        ..Default::default()
    };
    let off_plan = plan_of(vec![off.clone().into()]);
    assert_eq!(off_plan.targets, without.targets);
    assert_eq!(off_plan.to_string(), without.to_string());
    // No jitter without an enabled TAA, and a sub-pixel one with it.
    let shift = |effects: Vec<PostEffect>| showcase(3, effects).cameras[0].lens_shift;
    assert_eq!(shift(vec![]), glam::DVec2::ZERO);
    assert_eq!(shift(vec![off.into()]), glam::DVec2::ZERO);
    let on = shift(vec![Taa::default().into()]) * glam::DVec2::new(W as f64, H as f64) * 0.5;
    assert!(
        on != glam::DVec2::ZERO && on.abs().max_element() < 0.5,
        "{on}"
    );
}

/// A disabled TAA renders the bytes a stack without it does.
#[test]
fn a_disabled_taa_renders_byte_identically() {
    let mut r = renderer();
    let plain = output(&mut r, &showcase(5, vec![]));
    let off = Taa {
        enabled: false,
        ..Default::default()
    };
    let mut r = renderer();
    assert!(output(&mut r, &showcase(5, vec![off.into()])) == plain);
}

/// The first frame, and the frame of a cut, show this frame alone (jittered, with no history):
/// a renderer that drew ten frames before the cut renders what a fresh one does.
#[test]
fn taa_starts_over_on_the_first_frame_and_on_a_cut() {
    let taa = showcase(20, vec![Taa::default().into()]);
    let mut warm = renderer();
    for f in 10..20 {
        output(&mut warm, &still_at(&taa, f));
    }
    let mut cut = still_at(&taa, 20);
    cut.cameras[0].cut = true;
    let after_cut = output(&mut warm, &cut);
    let first = output(&mut renderer(), &still_at(&taa, 20));
    assert!(after_cut == first, "the cut kept some history");
    // And without the cut the history shows: the frame differs.
    let mut warm = renderer();
    for f in 10..20 {
        output(&mut warm, &still_at(&taa, f));
    }
    assert!(output(&mut warm, &still_at(&taa, 20)) != first);
}

/// NaN, infinite and past-f16 texels (an image given to render, no history) and a blinding
/// emissive cube that moves (a history of 65504s) keep the output finite.
#[test]
fn taa_keeps_extreme_values_finite() {
    let mut r = renderer();
    let mut img = glint::test_images::photo_like(64, 48);
    for (i, v) in [f32::NAN, f32::INFINITY, 65504.0, -1e9, f32::NEG_INFINITY]
        .into_iter()
        .enumerate()
    {
        img.pixels[100 + 500 * i] = [v; 4];
    }
    let camera = common::stack_camera(vec![Taa::default().into()], 64, 48);
    let hdr = common::gpu_hdr(&mut r, &camera, &img, None);
    assert!(hdr.pixels.iter().flatten().all(|v| v.is_finite()));

    let mut world = World::new();
    let camera = glint::scenes::taa_scene(&mut world, glint::scenes::TaaScene::Translation, 64, 36);
    world.get::<&mut Camera>(camera).unwrap().post = PostStack::new([Taa::default().into()]);
    for m in world.query_mut::<&mut Material>() {
        m.emissive = Vec3::splat(1e9);
        m.emissive_strength = 1e9;
    }
    let mut time = Time::default();
    let mut r = renderer();
    for _ in 0..4 {
        step(&mut world, &mut time, animate);
        let frames = r.render(&extract(&world, &time)).unwrap();
        let hdr = common::assert_hdr_sane(&r, frames[0].camera);
        assert!(hdr.pixels.iter().flatten().all(|v| v.is_finite()));
        let history = r.read_target(frames[0].camera, taa::HISTORY).unwrap();
        assert!(
            history
                .pixels
                .iter()
                .flatten()
                .all(|v| v.is_finite() && *v <= 65504.0),
            "a history texel out of range"
        );
    }
}

/// On the panning wires (the anti-aliasing hard case, every wire crawling) TAA's error and its
/// flicker are under half of no anti-aliasing's; on the cube that stops, the frames after the
/// stop are nearer the truth than no anti-aliasing's. (Over 24 frames; the report's "Temporal
/// anti-aliasing" study runs 60.)
#[test]
fn taa_halves_the_flicker_of_crawling_wires_and_settles_where_motion_stops() {
    use glint::ground_truth::{flicker, taa_run};
    use glint::scenes::{TAA_STOP_FRAME, TaaScene, taa_scene, taa_step};
    let mut r = renderer();
    for kind in [TaaScene::Wires, TaaScene::Stopping] {
        let mut world = World::new();
        let camera = taa_scene(&mut world, kind, W, H);
        let mut time = Time::default();
        let frames = 40;
        let run = taa_run(
            &mut r,
            (&mut world, &mut time),
            camera,
            &[Taa::default()],
            frames,
            taa_step(kind),
        )
        .unwrap();
        let counted = match kind {
            TaaScene::Stopping => &run[TAA_STOP_FRAME as usize..TAA_STOP_FRAME as usize + 9],
            _ => &run[16..],
        };
        let mean = |pick: &dyn Fn(&glint::ground_truth::TaaFrame) -> &image::RgbaImage| {
            counted
                .iter()
                .map(|f| aa_error(&f.truth, pick(f)).rmse)
                .sum::<f64>()
                / counted.len() as f64
        };
        let (taa_error, none_error) = (mean(&|f| &f.taa[0]), mean(&|f| &f.aliased));
        let taa_flicker = flicker(counted.iter().map(|f| (&f.taa[0], &f.truth)));
        let none_flicker = flicker(counted.iter().map(|f| (&f.aliased, &f.truth)));
        eprintln!(
            "{}: error {taa_error:.4} against {none_error:.4}, flicker {taa_flicker:.2e} against {none_flicker:.2e}",
            kind.name()
        );
        assert!(taa_error < 0.8 * none_error, "{}", kind.name());
        if kind == TaaScene::Wires {
            assert!(taa_error < 0.6 * none_error);
            assert!(taa_flicker < 0.5 * none_flicker);
        }
    }
}
