//! The dual-filter Kawase blur: the GPU's passes against their f64 version at several settings,
//! its private targets in the plan, NaN and Inf in the input, and a blur that widens with each
//! iteration.

use crate::common;

use common::{f16_round, gpu_hdr, gpu_vs_reference, renderer, stack_camera};
use glint::prelude::*;
use glint::reference::post::run_stack;
use glint::render::TargetRole;
use glint::render::post::kawase;
use glint::test_images::photo_like;

const W: u32 = 64;
const H: u32 = 48;

fn camera(stack: Vec<PostEffect>) -> Camera {
    stack_camera(stack, W, H)
}

fn kawase(iterations: u32, offset: f32) -> PostEffect {
    KawaseBlur {
        iterations,
        offset,
        ..Default::default()
    }
    .into()
}

/// Texel noise in [0, 1]: every tap's weight and position shows in a blur of it.
fn noise(width: u32, height: u32) -> HdrImage {
    let pixels = (0..width * height)
        .map(|i| {
            let h = |k: u32| {
                let v = (i * 3 + k).wrapping_mul(2654435761).rotate_left(13) ^ 0x9e37_79b9;
                (v.wrapping_mul(2246822519) >> 8) as f32 / 16_777_216.0
            };
            [h(0), h(1), h(2), 1.0]
        })
        .collect();
    HdrImage {
        width,
        height,
        pixels,
    }
}

/// Largest difference between the GPU's HDR result (before the output pass) and the f64
/// version's, on the same f16-rounded input.
fn hdr_error(r: &mut Renderer, cam: &Camera, image: &HdrImage) -> f64 {
    let gpu = gpu_hdr(r, cam, image, None);
    let reference = run_stack(&cam.post, cam, &f16_round(image), None, 0, None).unwrap();
    glint::reference::image_error(&gpu, &reference).max
}

#[test]
fn matches_its_f64_version() {
    // Noise in [0, 1], so that every tap's weight and position shows. Bound: the GPU keeps f16
    // between passes: up to a unit in the last place (4.9e-4 just below 1) at each of its 2n
    // passes (measured 7.8e-4 after two passes, more than two half-units). A centre weight of
    // 3.5 instead of 4 is off by 3.3e-3 after one iteration, against a bound of 1e-3. Every pass
    // but the first downsample taps through the hardware sampler, whose sub-texel weights have
    // 8 bits: exact at the half and quarter texel offsets these taps take on even sizes, and
    // within the bound on odd ones (the figures are those of four loads and a lerp per tap).
    let mut r = renderer();
    let image = noise(W, H);
    for (iterations, offset) in [(1, 1.0), (2, 0.0), (3, 1.0), (3, 2.5), (6, 1.0), (0, 99.0)] {
        let cam = camera(vec![kawase(iterations, offset)]);
        let worst = gpu_vs_reference(&mut r, &cam, &image, None, 0);
        let hdr = hdr_error(&mut r, &cam, &image);
        println!(
            "iterations {iterations}, offset {offset}: max 8-bit error {worst}, HDR {hdr:.2e}"
        );
        assert!(worst <= 1, "off its f64 version by {worst}/255");
        let bound = 5e-4 * 2.0 * iterations.clamp(1, 6) as f64;
        assert!(
            hdr <= bound,
            "off its f64 version by {hdr:.2e} in HDR (bound {bound:.1e})"
        );
    }
}

#[test]
fn its_targets_are_its_own_and_only_while_enabled() {
    let mut r = renderer();
    let key = World::new().spawn(());
    let image = photo_like(W, H);
    let f = r
        .render_image(key, &camera(vec![kawase(3, 1.0)]), &image, None, 0)
        .unwrap();
    println!("{}", f.plan);
    let own: Vec<_> = f
        .plan
        .targets
        .iter()
        .filter(
            |t| matches!(t.role, TargetRole::Private { effect, .. } if effect == kawase::TARGETS),
        )
        .map(|t| (t.name, t.size))
        .collect();
    // Three downsamples (½, ¼, ⅛) and the upsamples to ¼ and ½; the last one writes a ping target.
    assert_eq!(
        own,
        [
            ("kawase ½", UVec2::new(32, 24)),
            ("kawase ¼", UVec2::new(16, 12)),
            ("kawase ⅛", UVec2::new(8, 6)),
            ("kawase up ¼", UVec2::new(16, 12)),
            ("kawase up ½", UVec2::new(32, 24)),
        ]
    );
    let off = KawaseBlur {
        enabled: false,
        ..Default::default()
    };
    let f = r
        .render_image(key, &camera(vec![off.into()]), &image, None, 0)
        .unwrap();
    assert!(
        f.plan
            .targets
            .iter()
            .all(|t| !matches!(t.role, TargetRole::Private { .. })),
        "a disabled blur keeps targets:\n{}",
        f.plan
    );
}

#[test]
fn nan_and_inf_texels_neither_spread_nor_blacken() {
    let mut r = renderer();
    let mut image = photo_like(W, H);
    image.pixels[(20 * W + 30) as usize] = [f32::NAN; 4];
    image.pixels[(10 * W + 10) as usize] = [f32::INFINITY, 0.0, f32::NEG_INFINITY, 1.0];
    // The reference sanitises as the GPU does (NaN → 0, ±Inf → ±65504): within one level of it
    // means no black square around the NaN and the Inf spread exactly as a bright texel would.
    let cam = camera(vec![kawase(2, 1.0), Tonemap::default().into()]);
    let worst = gpu_vs_reference(&mut r, &cam, &image, None, 0);
    assert!(worst <= 1, "off its f64 version by {worst}/255");
}

/// Second moment (in pixels²) of a single bright texel after the GPU's blur (its HDR result).
fn spread_of_a_dot(r: &mut Renderer, iterations: u32) -> f64 {
    let (w, h) = (128u32, 128u32);
    let mut pixels = vec![[0.0f32, 0.0, 0.0, 1.0]; (w * h) as usize];
    pixels[(64 * w + 64) as usize] = [1.0, 1.0, 1.0, 1.0];
    let image = HdrImage {
        width: w,
        height: h,
        pixels,
    };
    let cam = stack_camera(vec![kawase(iterations, 1.0)], w, h);
    let key = World::new().spawn(());
    let f = r.render_image(key, &cam, &image, None, 0).unwrap();
    let out = r.read_target(f.camera, f.plan.final_hdr_target()).unwrap();
    let (mut sum, mut m2) = (0.0, 0.0);
    for y in 0..h {
        for x in 0..w {
            let v = out.pixels[(y * w + x) as usize][1] as f64;
            let d2 = (x as f64 + 0.5 - 64.5).powi(2) + (y as f64 + 0.5 - 64.5).powi(2);
            sum += v;
            m2 += v * d2;
        }
    }
    m2 / sum
}

#[test]
fn the_blur_widens_with_each_iteration() {
    let mut r = renderer();
    let spreads: Vec<f64> = (1..=4).map(|n| spread_of_a_dot(&mut r, n)).collect();
    println!("second moments: {spreads:?}");
    for pair in spreads.windows(2) {
        assert!(pair[1] > 2.5 * pair[0], "not widening: {spreads:?}");
    }
}
