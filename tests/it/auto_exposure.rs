//! Auto exposure: the GPU's sampled histogram against its f64 twin and against the truth that
//! meters every pixel, the adaptation against its closed form over a fade, and the extremes.

use crate::common;

use common::{f16_round, renderer};
use glint::prelude::*;
use glint::reference::post::{Image, metered_exposure, run_stack};

/// The exposure target of the camera's last frame, in stops.
fn exposure_of(r: &Renderer, camera: Entity) -> f64 {
    let role = glint::render::post::auto_exposure::EXPOSURE;
    f64::from(r.read_target(camera, role).unwrap().pixels[0][0])
}

/// A camera key no render of this process used before: a key rendered before keeps its history
/// (and an image has no time step to adapt over).
fn fresh_key() -> Entity {
    static KEYS: std::sync::Mutex<Option<World>> = std::sync::Mutex::new(None);
    let mut keys = KEYS.lock().unwrap();
    let world = keys.get_or_insert_with(|| {
        // Past the ids a fresh World hands out, which other helpers use as keys.
        let mut w = World::new();
        for _ in 0..64 {
            w.spawn(());
        }
        w
    });
    world.spawn(())
}

/// `img` through a stack of auto exposure alone, as a first frame: the exposure the GPU metered.
fn gpu_exposure(r: &mut Renderer, img: &HdrImage, a: &AutoExposure) -> f64 {
    let key = fresh_key();
    let camera = common::stack_camera(vec![a.clone().into()], img.width, img.height);
    r.render_image(key, &camera, img, None, 0).unwrap();
    exposure_of(r, key)
}

fn scaled(img: &HdrImage, k: f32) -> HdrImage {
    HdrImage {
        pixels: img
            .pixels
            .iter()
            .map(|p| [p[0] * k, p[1] * k, p[2] * k, p[3]])
            .collect(),
        ..img.clone()
    }
}

#[test]
fn the_metered_exposure_matches_its_reference_and_its_truth() {
    let mut r = renderer();
    // At 320 × 180 the GPU meters every second pixel each way.
    let photo = glint::test_images::photo_like(320, 180);
    let a = AutoExposure::default();
    for k in [1e-3, 0.05, 1.0, 20.0, 500.0] {
        let img = scaled(&photo, k);
        let gpu = gpu_exposure(&mut r, &img, &a);
        let input = Image::from_hdr(&f16_round(&img));
        let twin = metered_exposure(&input, &a, AutoExposure::stride(img.width, img.height));
        let truth = metered_exposure(&input, &a, 1);
        println!("×{k}: GPU {gpu:.4} stops, f64 of its samples {twin:.4}, every pixel {truth:.4}");
        assert!((gpu - twin).abs() < 1e-3, "×{k}: {gpu} against {twin}");
        assert!(
            (gpu - truth).abs() < 0.1,
            "×{k}: {gpu} against the truth {truth}"
        );
    }
    // At 1280 × 720 it meters every 8th pixel each way.
    let wide = glint::test_images::photo_like(1280, 720);
    let gpu = gpu_exposure(&mut r, &wide, &a);
    let truth = metered_exposure(&Image::from_hdr(&f16_round(&wide)), &a, 1);
    println!("1280×720: GPU {gpu:.4} stops, every pixel {truth:.4}");
    assert!(
        (gpu - truth).abs() < 0.1,
        "1280×720: {gpu} against the truth {truth}"
    );
    // Ten times the light, 3.32 stops less exposure (while the range holds both).
    let one = gpu_exposure(&mut r, &photo, &a);
    let ten = gpu_exposure(&mut r, &scaled(&photo, 10.0), &a);
    assert!((one - ten - 10f64.log2()).abs() < 0.05, "{one} and {ten}");
}

#[test]
fn the_exposure_follows_a_fade_to_a_dim_room_and_back_as_its_truth() {
    let mut r = renderer();
    // Faster than the defaults, so that the test's shorter holds settle.
    let a = AutoExposure {
        speed_up: 4.0,
        speed_down: 8.0,
        ..Default::default()
    };
    let frames = (glint::scenes::EXPOSURE_FADE_SECONDS * 60.0) as u64;
    let run = glint::ground_truth::exposure_fade_run(&mut r, &a, frames, (96, 54)).unwrap();
    let worst = run.iter().map(|f| f.error()).fold(0.0, f64::max);
    let settled: Vec<_> = run.iter().filter(|f| f.settled()).collect();
    let worst_settled = settled.iter().map(|f| f.error()).fold(0.0, f64::max);
    println!(
        "{} frames: worst error {worst:.4} stops, settled ({} frames) {worst_settled:.4}",
        run.len(),
        settled.len()
    );
    for f in run.iter().step_by(60) {
        println!(
            "  GPU {:+.3}  truth {:+.3}  target {:+.3}",
            f.gpu, f.truth, f.target
        );
    }
    // It went dim and came back: eight stops down and up, the exposure following.
    let (lo, hi) = run.iter().fold((f64::MAX, f64::MIN), |(lo, hi), f| {
        (lo.min(f.gpu), hi.max(f.gpu))
    });
    assert!(hi - lo > 7.0, "the exposure moved {lo}..{hi}");
    assert!(settled.len() > 120, "{} settled frames", settled.len());
    assert!(worst_settled < 0.1, "settled: {worst_settled} stops off");
    assert!(worst < 0.15, "{worst} stops off");
}

#[test]
fn extreme_frames_meter_finite_exposures() {
    let mut r = renderer();
    let a = AutoExposure::default();
    let (lo, _) = a.range();
    let (w, h) = (64, 48);
    let flat = |v: f32| HdrImage {
        width: w,
        height: h,
        pixels: vec![[v, v, v, 1.0]; (w * h) as usize],
    };
    // All black: every pixel in the darkest bin, the exposure that brings its centre to grey.
    let black = gpu_exposure(&mut r, &flat(0.0), &a);
    let darkest = f64::from(lo) + 0.5 * f64::from(a.range().1 - lo) / AutoExposure::BINS as f64;
    assert!((black - a.target(darkest)).abs() < 1e-4, "{black}");
    // NaN, infinities and 65504 count as black or as the brightest bin; nothing else moves.
    let mut wild = glint::test_images::photo_like(w, h);
    let calm = gpu_exposure(&mut r, &wild, &a);
    for (i, v) in [f32::NAN, f32::INFINITY, 65504.0, -1e9, f32::NEG_INFINITY]
        .into_iter()
        .enumerate()
    {
        wild.pixels[100 + 300 * i] = [v; 4];
    }
    let exposed = gpu_exposure(&mut r, &wild, &a);
    assert!(
        exposed.is_finite() && (exposed - calm).abs() < 0.05,
        "{exposed} against {calm}"
    );
    // A single bright pixel, a thousand times the rest, lies past the high percentile.
    let mut spot = glint::test_images::photo_like(w, h);
    spot.pixels[(h / 2 * w + w / 2) as usize] = [1000.0, 1000.0, 1000.0, 1.0];
    let with_spot = gpu_exposure(&mut r, &spot, &a);
    assert!(
        (with_spot - calm).abs() < 0.05,
        "{with_spot} against {calm}"
    );
    // The output stays finite: a 65504 texel scaled up is clamped, not infinite, where the
    // scale is stored (fusion off: in an HDR target).
    let dark = scaled(&wild, 1e-3);
    let camera = common::stack_camera(vec![a.clone().into()], w, h);
    let key = fresh_key();
    r.set_post_fusion(false);
    let f = r.render_image(key, &camera, &dark, None, 0).unwrap();
    r.set_post_fusion(true);
    assert!(exposure_of(&r, key) > 5.0);
    let hdr = r.read_target(key, f.plan.final_hdr_target()).unwrap();
    assert!(hdr.pixels.iter().flatten().all(|v| v.is_finite()));
}

#[test]
fn the_exposed_and_tonemapped_output_matches_its_reference() {
    let mut r = renderer();
    let img = scaled(&glint::test_images::photo_like(160, 90), 6.0);
    for a in [
        AutoExposure::default(),
        AutoExposure {
            compensation: 1.5,
            low_percentile: 0.5,
            high_percentile: 0.6,
            ..Default::default()
        },
    ] {
        let camera = common::stack_camera(vec![a.into(), Tonemap::default().into()], 160, 90);
        let key = fresh_key();
        let f = r.render_image(key, &camera, &img, None, 0).unwrap();
        let out = r.read_output(f.camera).unwrap();
        let reference = run_stack(&camera.post, &camera, &f16_round(&img), None, 0, None).unwrap();
        let worst = common::max_srgb_error(&out, &reference);
        assert!(worst <= 1, "{worst} steps off the reference");
        assert!(common::spread(&out) > 5.0, "a blank frame");
    }
}

/// Scales the sun's and the ambient light's intensities by `k`.
fn dim(world: &mut World, k: f32) {
    for l in world.query_mut::<&mut DirectionalLight>() {
        l.intensity *= k;
    }
    for l in world.query_mut::<&mut AmbientLight>() {
        l.intensity *= k;
    }
}

#[test]
fn a_step_of_zero_keeps_the_exposure_and_a_cut_meters_anew() {
    let mut r = renderer();
    let a = AutoExposure::default();
    let mut world = World::new();
    let camera = glint::scenes::exposure_fade(&mut world, 64, 36);
    let still = Time::with_step(0.0);
    glint::scenes::exposure_fade_step(&mut world, &still);
    let frames = r.render(&extract(&world, &still)).unwrap();
    let first = exposure_of(&r, frames[0].camera);
    // Dim the room: with no time passing the exposure stays where it was.
    dim(&mut world, 0.01);
    r.render(&extract(&world, &still)).unwrap();
    assert_eq!(exposure_of(&r, camera), first);
    // Time passing adapts it over the steps taken since the last frame, however many.
    let mut time = Time::default();
    let mut world2 = World::new();
    let camera2 = glint::scenes::exposure_fade(&mut world2, 64, 36);
    glint::scenes::exposure_fade_step(&mut world2, &time);
    r.render(&extract(&world2, &time)).unwrap();
    let start = exposure_of(&r, camera2);
    dim(&mut world2, 0.01);
    for _ in 0..3 {
        step(&mut world2, &mut time, |_, _| {});
    }
    let frames = r.render(&extract(&world2, &time)).unwrap();
    let target = metered_exposure(
        &Image::from_hdr(&r.read_scene_color(frames[0].camera).unwrap()),
        &a,
        1,
    );
    let three = exposure_of(&r, camera2);
    let want = a.adapt(start, target, 3.0 * time.dt());
    assert!(
        (three - want).abs() < 1e-4,
        "three steps: {three} against {want}"
    );
    // Rendering the same frame again moves nothing.
    r.render(&extract(&world2, &time)).unwrap();
    assert_eq!(exposure_of(&r, camera2), three);
    // A cut forgets it: the next frame is exposed as metered, brighter by about 6.6 stops.
    world.insert_one(camera, Teleported).unwrap();
    r.render(&extract(&world, &still)).unwrap();
    let cut = exposure_of(&r, camera);
    assert!(cut - first > 5.0, "{first} → {cut}");
}

#[test]
fn the_plan_has_auto_exposure_targets_only_while_it_is_on() {
    let mut r = renderer();
    let mut world = World::new();
    let camera = glint::scenes::exposure_fade(&mut world, 64, 36);
    let frames = r.render(&extract(&world, &Time::default())).unwrap();
    let plan = frames[0].plan.to_string();
    println!("{plan}");
    for name in [
        "exposure histogram",
        "exposure history",
        "exposure adapt",
        "auto exposure → tonemap",
    ] {
        assert!(plan.contains(name), "{name}: {plan}");
    }
    world.get::<&mut Camera>(camera).unwrap().post.effects[0].set_enabled(false);
    let frames = r.render(&extract(&world, &Time::default())).unwrap();
    let plan = frames[0].plan.to_string();
    assert!(!plan.contains("exposure"), "{plan}");
}
