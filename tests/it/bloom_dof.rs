//! Bloom and depth of field: the GPU chains against their f64 references, their behaviour at the
//! extremes (a pixel of 65504, +Inf or NaN), and depth of field against the thin-lens ground
//! truth (many renders through a jittered aperture).

use crate::common;

use common::{f16_round, gpu_hdr, renderer};
use glint::prelude::*;
use glint::reference::post::{Image, run_stack};
use glint::test_images::{depth_ramp, hdr_spots, photo_like};

const W: u32 = 64;
const H: u32 = 48;

/// (RMSE, max abs) over RGB.
fn error(a: &HdrImage, b: &HdrImage) -> (f64, f64) {
    let e = glint::reference::image_error(a, b);
    (e.rmse, e.max)
}

fn bloom_camera(bloom: Bloom) -> Camera {
    Camera {
        post: PostStack::new([bloom.into()]),
        ..Camera::default().with_size(W, H)
    }
}

/// The f64 reference of the stack without the closing clamp (bloom only).
fn bloom_reference(bloom: &Bloom, input: &HdrImage) -> HdrImage {
    glint::reference::post::bloom(&Image::from_hdr(input), bloom).to_hdr()
}

#[test]
fn bloom_matches_its_reference() {
    let mut r = renderer();
    for bloom in [
        Bloom::default(),
        Bloom {
            levels: 1,
            threshold: 0.0,
            knee: 0.0,
            ..Default::default()
        },
        Bloom {
            levels: 6,
            blend: BloomBlend::EnergyPreserving,
            intensity: 0.5,
            ..Default::default()
        },
        // A wide σ: every level gets a make-up blur, at a spacing of 2 texels and more.
        Bloom {
            levels: 3,
            sigma: 4.0,
            ..Default::default()
        },
        Bloom {
            threshold: 1e9,
            ..Default::default()
        },
    ] {
        let input = f16_round(&hdr_spots(W, H));
        let gpu = gpu_hdr(&mut r, &bloom_camera(bloom.clone()), &input, None);
        let reference = bloom_reference(&bloom, &input);
        let (rmse, max) = error(&gpu, &reference);
        // Relative to the brightest output value (the 500-radiance spot).
        let peak = reference
            .pixels
            .iter()
            .map(|p| p[0] as f64)
            .fold(0.0, f64::max);
        println!("bloom {bloom:?}: RMSE {rmse:.2e}, max {max:.2e}, peak {peak:.1}");
        // f16 storage between the chain's passes: 2⁻¹¹ relative, a few roundings deep
        // (measured: max 0.24 against a peak of 503, i.e. 5e-4 of it).
        assert!(
            max <= peak * 1e-3 + 1e-3,
            "bloom off its reference by {max} (peak {peak})"
        );
    }
    // A threshold of 1e9 blooms nothing: the output is the input.
    let input = f16_round(&hdr_spots(W, H));
    let gpu = gpu_hdr(
        &mut r,
        &bloom_camera(Bloom {
            threshold: 1e9,
            ..Default::default()
        }),
        &input,
        None,
    );
    assert_eq!(error(&gpu, &input).1, 0.0);
}

fn dark_with(value: f32) -> HdrImage {
    let mut img = photo_like(W, H);
    for p in &mut img.pixels {
        for v in &mut p[..3] {
            *v *= 0.2;
        }
    }
    img.set(20, 20, [value, value, value, 1.0]);
    img
}

#[test]
fn one_extreme_pixel_neither_explodes_nor_blacks_out() {
    let bloom = Bloom {
        threshold: 0.5,
        intensity: 1.0,
        ..Default::default()
    };
    let cam = bloom_camera(bloom);
    let mut r = renderer();
    let zero = gpu_hdr(&mut r, &cam, &dark_with(0.0), None);
    for (name, value) in [
        ("65504", 65504.0),
        ("+Inf", f32::INFINITY),
        ("NaN", f32::NAN),
    ] {
        let out = gpu_hdr(&mut r, &cam, &dark_with(value), None);
        let mut worst_spread = 0.0f64;
        for (i, (p, q)) in out.pixels.iter().zip(&zero.pixels).enumerate() {
            for c in 0..3 {
                assert!(p[c].is_finite(), "{name}: non-finite output at {i}");
                assert!(p[c] >= 0.0, "{name}: negative output at {i}");
                if i != (20 * W + 20) as usize {
                    worst_spread = worst_spread.max((p[c] - q[c]) as f64);
                    // No black block: every pixel keeps at least what the scene had there.
                    assert!(
                        p[c] >= q[c] - 1e-3,
                        "{name}: pixel {i} darkened from {} to {}",
                        q[c],
                        p[c]
                    );
                }
            }
        }
        println!("{name}: brightest spread onto a neighbour {worst_spread:.3}");
        match value {
            // NaN is treated as black: nothing spreads.
            v if v.is_nan() => assert!(worst_spread < 1e-3, "NaN spread {worst_spread}"),
            // Karis weighting caps what one texel adds around it (×1/(1+lum) per texel).
            _ => assert!(
                worst_spread < 1.0,
                "{name}: one texel spread {worst_spread} onto its neighbours"
            ),
        }
    }
    // +Inf behaves as the f16 maximum.
    let inf = gpu_hdr(&mut r, &cam, &dark_with(f32::INFINITY), None);
    let max = gpu_hdr(&mut r, &cam, &dark_with(65504.0), None);
    assert_eq!(error(&inf, &max).1, 0.0);
}

#[test]
fn depth_of_field_matches_its_reference_gather() {
    matches_reference_gather(false);
}

#[test]
fn half_resolution_depth_of_field_matches_its_reference() {
    matches_reference_gather(true);
}

fn matches_reference_gather(half_resolution: bool) {
    let mut r = renderer();
    let cam = Camera {
        post: PostStack::new([DepthOfField {
            focus_distance: 8.0,
            aperture: 0.4,
            max_radius: 6.0,
            samples: 24,
            half_resolution,
            ..Default::default()
        }
        .into()]),
        near: 0.1,
        far: 100.0,
        ..Camera::default().with_size(W, H)
    };
    let input = f16_round(&photo_like(W, H));
    let depth = depth_ramp(W, H, 0.1, 100.0, 2.0, 60.0);
    let gpu = gpu_hdr(&mut r, &cam, &input, Some(&depth));
    let reference = run_stack(
        &PostStack::new(
            cam.post
                .effects
                .clone()
                .into_iter()
                .chain([Exposure::default().into()]),
        ),
        &cam,
        &input,
        Some(&depth),
        0,
        None,
    )
    .unwrap();
    let (rmse, max) = error(&gpu, &reference);
    println!(
        "DoF (half resolution: {half_resolution}) vs f64 gather: RMSE {rmse:.2e}, max {max:.2e}"
    );
    // The CoC is stored in f16, which can move a sample across a coverage edge: small, bounded
    // (measured: RMSE 2e-4, max 7e-4).
    assert!(rmse < 2e-3 && max < 0.02, "RMSE {rmse}, max {max}");
    // And it does blur: far from the focus the image differs from the input.
    let (rmse_vs_input, _) = error(&gpu, &input);
    assert!(
        rmse_vs_input > 0.01,
        "depth of field changed nothing ({rmse_vs_input})"
    );
}

/// RMSE against the thin-lens truth (96 renders) of `dof` on the DoF test scene, of the sharp
/// image, and in two regions: the halo ring just outside the sphere and the sphere under the
/// blurred near bar.
struct ThinLens {
    all: f64,
    all_sharp: f64,
    ring: f64,
    ring_sharp: f64,
    bar: f64,
    bar_sharp: f64,
}

fn thin_lens_dof() -> DepthOfField {
    DepthOfField {
        focus_distance: 8.0,
        aperture: 0.5,
        max_radius: 10.0,
        samples: 48,
        ..Default::default()
    }
}

fn against_thin_lens(dof: &DepthOfField, label: &str) -> ThinLens {
    let (world, cam) = glint::scenes::dof_test_scene(96);
    let mut r = renderer();
    let scene = extract(&world, &Time::default());
    let truth = glint::ground_truth::thin_lens(&mut r, &scene, 0, dof, 96).unwrap();
    let sharp = {
        let f = r.render(&scene).unwrap();
        r.read_scene_color(f[0].camera).unwrap()
    };
    world.get::<&mut Camera>(cam).unwrap().post = PostStack::new([dof.clone().into()]);
    let scene = extract(&world, &Time::default());
    // Unfused, so the HDR result lands in a target (see `common::gpu_hdr`).
    r.set_post_fusion(false);
    let f = r.render(&scene).unwrap();
    let ours = r.read_target(cam, f[0].plan.final_hdr_target()).unwrap();

    // Regions: the background ring just outside the sphere (where a naive blur would smear the
    // sharp sphere into a halo) and the sphere under the blurred near bar.
    let (w, h) = (truth.width as f64, truth.height as f64);
    let centre = (w / 2.0, h / 2.0);
    let sphere_px = 1.6 / (8.0 * (30f64.to_radians()).tan()) * h / 2.0;
    let mut ring = Vec::new();
    let mut bar = Vec::new();
    for y in 0..truth.height {
        for x in 0..truth.width {
            let d =
                ((x as f64 + 0.5 - centre.0).powi(2) + (y as f64 + 0.5 - centre.1).powi(2)).sqrt();
            if d > sphere_px + 2.0 && d < sphere_px + 6.0 {
                ring.push((y * truth.width + x) as usize);
            }
            if d < sphere_px - 3.0
                && (x as f64 - (centre.0 - 0.5 / (3.0 * 30f64.to_radians().tan()) * h / 2.0)).abs()
                    < 8.0
            {
                bar.push((y * truth.width + x) as usize);
            }
        }
    }
    let region_rmse = |a: &HdrImage, idx: &[usize]| {
        let s: f64 = idx
            .iter()
            .map(|&i| {
                (0..3)
                    .map(|c| (a.pixels[i][c] as f64 - truth.pixels[i][c] as f64).powi(2))
                    .sum::<f64>()
            })
            .sum();
        (s / (idx.len() * 3) as f64).sqrt()
    };
    if std::env::var("GLINT_DUMP").is_ok() {
        for (name, img) in [("truth", &truth), ("ours", &ours), ("sharp", &sharp)] {
            let rgba = image::RgbaImage::from_fn(img.width, img.height, |x, y| {
                let p = img.get(x, y);
                let e = |v: f32| (glint::reference::linear_to_srgb(v as f64) * 255.0).round() as u8;
                image::Rgba([e(p[0]), e(p[1]), e(p[2]), 255])
            });
            rgba.save(format!("/tmp/dof_{name}.png")).unwrap();
        }
    }
    let (all, _) = error(&ours, &truth);
    let (all_sharp, _) = error(&sharp, &truth);
    let (ring_ours, ring_sharp) = (region_rmse(&ours, &ring), region_rmse(&sharp, &ring));
    let (bar_ours, bar_sharp) = (region_rmse(&ours, &bar), region_rmse(&sharp, &bar));
    println!(
        "DoF ({label}) vs thin lens: whole RMSE {all:.4} (sharp {all_sharp:.4}); halo ring {ring_ours:.4} (sharp {ring_sharp:.4}, {} px); \
         near bar over sphere {bar_ours:.4} (sharp {bar_sharp:.4}, {} px)",
        ring.len(),
        bar.len()
    );
    assert!(ring.len() > 50 && bar.len() > 20);
    ThinLens {
        all,
        all_sharp,
        ring: ring_ours,
        ring_sharp,
        bar: bar_ours,
        bar_sharp,
    }
}

#[test]
fn depth_of_field_against_the_thin_lens_ground_truth() {
    for (half_resolution, label) in [(false, "full resolution"), (true, "half resolution")] {
        let t = against_thin_lens(
            &DepthOfField {
                half_resolution,
                ..thin_lens_dof()
            },
            label,
        );
        // Stated bounds (measured on lavapipe, full / half resolution: whole 0.055 / 0.059,
        // ring 0.093 / 0.092, bar 0.050 / 0.036 against 0.118, 0.194, 0.077 for the sharp
        // image), and in each region clearly better than no blur at all.
        assert!(t.all < 0.065, "{label}: whole-image RMSE {}", t.all);
        assert!(
            t.all < t.all_sharp * 0.6,
            "{label}: no better than the sharp image overall: {} vs {}",
            t.all,
            t.all_sharp
        );
        assert!(
            t.ring < 0.11 && t.ring < t.ring_sharp * 0.6,
            "{label}: halo ring {} vs sharp {}",
            t.ring,
            t.ring_sharp
        );
        assert!(
            t.bar < 0.06 && t.bar < t.bar_sharp * 0.8,
            "{label}: near bar {} vs sharp {}",
            t.bar,
            t.bar_sharp
        );
    }
}

#[test]
fn half_resolution_depth_of_field_keeps_within_a_tenth_of_full_resolution() {
    // Same samples, a quarter of the pixels gathered: the error against the thin-lens truth may
    // grow by at most 10 % overall and in each region (measured in this run, both ways).
    let full = against_thin_lens(
        &DepthOfField {
            half_resolution: false,
            ..thin_lens_dof()
        },
        "full resolution",
    );
    let half = against_thin_lens(
        &DepthOfField {
            half_resolution: true,
            ..thin_lens_dof()
        },
        "half resolution",
    );
    for (name, h, f, sharp) in [
        ("whole", half.all, full.all, full.all_sharp),
        ("halo ring", half.ring, full.ring, full.ring_sharp),
        ("near bar", half.bar, full.bar, full.bar_sharp),
    ] {
        assert!(h <= f * 1.1, "{name}: half {h:.4} against full {f:.4}");
        assert!(
            h < sharp * 0.8,
            "{name}: half {h:.4} no better than sharp {sharp:.4}"
        );
    }
}
