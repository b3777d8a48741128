//! Shared helpers for the integration tests: a renderer, the golden-image harness, and the
//! comparison of GPU frames against the f64 reference.
#![allow(dead_code)]

use std::path::PathBuf;

mod flags;
pub mod window;
pub use flags::env_flag;

use glint::prelude::*;
use glint::reference::post::run_stack;
use glint::reference::{Hit, linear_to_srgb, render_reference};
use image::RgbaImage;

/// An example's binary as cargo builds it before the tests: tests run from
/// target/<profile>/deps, examples live in target/<profile>/examples.
pub fn example(name: &str) -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    exe.parent()
        .unwrap()
        .parent()
        .unwrap()
        .join("examples")
        .join(name)
}

/// A headless renderer, or a failure that says how to get one. It keeps the scene colour
/// readable, for the HDR checks (the lit pass then never closes a frame; tests of that path turn
/// it off).
pub fn renderer() -> Renderer {
    match Renderer::headless() {
        Ok(mut r) => {
            r.set_scene_color_readable(true);
            r
        }
        Err(e) => panic!("{e}"),
    }
}

fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

fn failure_dir() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/golden-failures");
    std::fs::create_dir_all(&dir).expect("create target/golden-failures");
    dir
}

/// How far a render may stray from its golden image.
#[derive(Clone, Copy, Debug)]
pub struct Tolerance {
    /// Mean FLIP error over the image (0 = identical, 1 = maximal).
    pub flip_mean: f32,
    /// 99th percentile of the per-pixel FLIP error.
    pub flip_p99: f32,
    /// Largest difference of any channel, in 8-bit steps.
    pub max_abs: u8,
}

/// What a golden comparison measured.
#[derive(Clone, Copy, Debug)]
pub struct GoldenReport {
    pub flip_mean: f32,
    pub flip_p99: f32,
    pub max_abs: u8,
}

fn rgb8(image: &RgbaImage) -> Vec<u8> {
    image.pixels().flat_map(|p| [p[0], p[1], p[2]]).collect()
}

/// FLIP (mean, p99) and max abs channel difference between two images of one size.
pub fn compare(reference: &RgbaImage, test: &RgbaImage) -> (GoldenReport, nv_flip::FlipImageFloat) {
    let (w, h) = reference.dimensions();
    let r = nv_flip::FlipImageRgb8::with_data(w, h, &rgb8(reference));
    let t = nv_flip::FlipImageRgb8::with_data(w, h, &rgb8(test));
    let map = nv_flip::flip(r, t, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    let mut pool = nv_flip::FlipPool::from_image(&map);
    let max_abs = reference
        .pixels()
        .zip(test.pixels())
        .flat_map(|(a, b)| (0..3).map(move |c| a[c].abs_diff(b[c])))
        .max()
        .unwrap_or(0);
    (
        GoldenReport {
            flip_mean: pool.mean(),
            flip_p99: pool.get_percentile(0.99, false),
            max_abs,
        },
        map,
    )
}

/// Compares `actual` with `tests/it/golden/NAME.png`. With `GLINT_BLESS=1` it writes the golden
/// instead. A missing golden fails. On failure the actual image, the FLIP error map and an
/// amplified difference image are written under `target/golden-failures/`.
pub fn assert_golden(name: &str, actual: &RgbaImage, tol: Tolerance) -> GoldenReport {
    let path = golden_dir().join(format!("{name}.png"));
    if std::env::var("GLINT_BLESS").as_deref() == Ok("1") {
        std::fs::create_dir_all(golden_dir()).unwrap();
        actual.save(&path).unwrap();
        eprintln!("blessed {}", path.display());
        return GoldenReport {
            flip_mean: 0.0,
            flip_p99: 0.0,
            max_abs: 0,
        };
    }
    let failures = failure_dir();
    let actual_path = failures.join(format!("{name}.actual.png"));
    let golden = match image::open(&path) {
        Ok(g) => g.to_rgba8(),
        Err(e) => {
            actual.save(&actual_path).unwrap();
            panic!(
                "golden {} is missing or unreadable ({e}); the render is at {}. \
                 Regenerate goldens with GLINT_BLESS=1 after checking it by eye.",
                path.display(),
                actual_path.display()
            );
        }
    };
    if golden.dimensions() != actual.dimensions() {
        actual.save(&actual_path).unwrap();
        panic!(
            "golden {name} is {:?} but the render is {:?}",
            golden.dimensions(),
            actual.dimensions()
        );
    }
    let (report, map) = compare(&golden, actual);
    println!("golden {name}: {report:?} (tolerance {tol:?})");
    let ok = report.flip_mean <= tol.flip_mean
        && report.flip_p99 <= tol.flip_p99
        && report.max_abs <= tol.max_abs;
    if !ok {
        actual.save(&actual_path).unwrap();
        let flip_png = map.apply_color_lut(&nv_flip::magma_lut());
        let (w, h) = actual.dimensions();
        image::RgbImage::from_raw(w, h, flip_png.to_vec())
            .unwrap()
            .save(failures.join(format!("{name}.flip.png")))
            .unwrap();
        let diff = RgbaImage::from_fn(w, h, |x, y| {
            let (a, b) = (golden.get_pixel(x, y), actual.get_pixel(x, y));
            let d = |c: usize| (a[c].abs_diff(b[c]) as u32 * 16).min(255) as u8;
            image::Rgba([d(0), d(1), d(2), 255])
        });
        diff.save(failures.join(format!("{name}.diff.png")))
            .unwrap();
        panic!(
            "{name} differs from its golden: {report:?}, allowed {tol:?}; see {}",
            failures.display()
        );
    }
    report
}

/// What a reference comparison measured.
#[derive(Clone, Copy, Debug, Default)]
pub struct ReferenceReport {
    /// Pixels compared (interior pixels: the same surface under the pixel and its 8 neighbours).
    pub compared: usize,
    /// Largest 8-bit output difference from the reference, in steps of 1/255.
    pub max_output_error: u8,
    /// Largest relative HDR difference, |gpu − ref| / max(ref, 1e-3).
    pub max_hdr_relative: f64,
}

fn same_surface(hits: &[Option<Hit>], w: u32, h: u32, x: u32, y: u32) -> bool {
    let id = |x: u32, y: u32| hits[(y * w + x) as usize].map(|h| h.draw);
    if x == 0 || y == 0 || x + 1 >= w || y + 1 >= h {
        return false;
    }
    let centre = id(x, y);
    (-1i32..=1).all(|dy| {
        (-1i32..=1).all(|dx| id((x as i32 + dx) as u32, (y as i32 + dy) as u32) == centre)
    })
}

/// Renders `world`'s first camera on the GPU and in f64 and compares every interior pixel.
pub fn compare_with_reference(renderer: &mut Renderer, world: &World) -> ReferenceReport {
    let scene = extract(world, &Time::default());
    let frames = renderer.render(&scene).expect("render");
    let camera = &scene.cameras[0];
    let output = renderer.read_output(frames[0].camera).unwrap();
    let hdr = renderer.read_scene_color(frames[0].camera).unwrap();
    let (reference, hits) = render_reference(&scene, camera);
    let exposure = 2f64.powf(camera.camera.exposure as f64);
    let (w, h) = (hdr.width, hdr.height);
    let mut report = ReferenceReport::default();
    for y in 0..h {
        for x in 0..w {
            if !same_surface(&hits, w, h, x, y) {
                continue;
            }
            report.compared += 1;
            let (g, r, o) = (hdr.get(x, y), reference.get(x, y), output.get_pixel(x, y));
            for c in 0..3 {
                // The scene colour target holds radiance × 2^exposure.
                let (gv, rv) = (g[c] as f64, (r[c] as f64 * exposure).min(65504.0));
                assert!(gv.is_finite(), "non-finite HDR at ({x}, {y})");
                let rel = (gv - rv).abs() / rv.abs().max(1e-3);
                report.max_hdr_relative = report.max_hdr_relative.max(rel);
                let want = (linear_to_srgb(rv) * 255.0).round() as i32;
                let err = (o[c] as i32 - want).unsigned_abs() as u8;
                report.max_output_error = report.max_output_error.max(err);
            }
        }
    }
    report
}

/// Every HDR texel finite and within [0, f16 max]; returns the image for further checks.
pub fn assert_hdr_sane(renderer: &Renderer, camera: Entity) -> HdrImage {
    let hdr = renderer.read_scene_color(camera).unwrap();
    for (i, p) in hdr.pixels.iter().enumerate() {
        for &v in &p[..3] {
            assert!(
                v.is_finite() && (0.0..=65504.0).contains(&v),
                "texel {i} is {p:?}"
            );
        }
    }
    hdr
}

/// Standard deviation of an image's luminance: near 0 for a blank picture.
pub fn spread(img: &RgbaImage) -> f64 {
    let lum: Vec<f64> = img
        .pixels()
        .map(|p| (p[0] as f64 + p[1] as f64 + p[2] as f64) / 3.0)
        .collect();
    let mean = lum.iter().sum::<f64>() / lum.len() as f64;
    (lum.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / lum.len() as f64).sqrt()
}

/// `img` as the GPU holds it in an f16 target: give a reference the same input.
pub fn f16_round(img: &HdrImage) -> HdrImage {
    let mut out = img.clone();
    for p in &mut out.pixels {
        *p = p.map(|v| half::f16::from_f32(v).to_f32());
    }
    out
}

/// Runs `camera`'s stack on `color` on the GPU and returns the HDR result before the output pass.
/// Fusion is off for it: fused, the last effect's pass may write the output itself (the HDR
/// result then never lands in a target); `fused_matches_unfused` checks that fusing changes
/// nothing.
pub fn gpu_hdr(
    r: &mut Renderer,
    camera: &Camera,
    color: &HdrImage,
    depth: Option<&[f32]>,
) -> HdrImage {
    let key = World::new().spawn(());
    r.set_post_fusion(false);
    let f = r.render_image(key, camera, color, depth, 0).unwrap();
    r.set_post_fusion(true);
    r.read_target(key, f.plan.final_hdr_target()).unwrap()
}

/// The largest difference, in 8-bit steps, between an sRGB output and a linear reference.
pub fn max_srgb_error(out: &RgbaImage, reference: &HdrImage) -> u8 {
    let mut worst = 0u8;
    for (i, p) in out.pixels().enumerate() {
        for c in 0..3 {
            let want = (linear_to_srgb(reference.pixels[i][c] as f64) * 255.0).round() as i32;
            worst = worst.max((p[c] as i32 - want).unsigned_abs().min(255) as u8);
        }
    }
    worst
}

/// Runs `camera`'s stack on `color` on the GPU and in f64 (on the same f16-rounded input);
/// returns the largest 8-bit difference.
pub fn gpu_vs_reference(
    r: &mut Renderer,
    camera: &Camera,
    color: &HdrImage,
    depth: Option<&[f32]>,
    frame: u64,
) -> u8 {
    let key = World::new().spawn(());
    let f = r.render_image(key, camera, color, depth, frame).unwrap();
    let out = r.read_output(f.camera).unwrap();
    let reference = run_stack(&camera.post, camera, &f16_round(color), depth, frame, None).unwrap();
    max_srgb_error(&out, &reference)
}

/// A default camera of `width × height` running `stack`.
pub fn stack_camera(stack: Vec<PostEffect>, width: u32, height: u32) -> Camera {
    Camera {
        post: PostStack::new(stack),
        ..Camera::default().with_size(width, height)
    }
}

/// Linear HDR images side by side as one sRGB-encoded picture (for looking at a test's inputs
/// and results: `GLINT_DUMP=1`).
pub fn hdr_sheet(images: &[&HdrImage]) -> RgbaImage {
    let (w, h) = (images[0].width, images[0].height);
    let mut sheet = RgbaImage::new(w * images.len() as u32, h);
    let encode = |v: f32| (linear_to_srgb(v as f64) * 255.0).round() as u8;
    for (i, img) in images.iter().enumerate() {
        for y in 0..h {
            for x in 0..w {
                let p = img.get(x, y);
                let px = image::Rgba([encode(p[0]), encode(p[1]), encode(p[2]), 255]);
                sheet.put_pixel(x + i as u32 * w, y, px);
            }
        }
    }
    sheet
}

/// The entity with this `Name` (panics, naming it, where there is none).
pub fn named(world: &World, name: &str) -> Entity {
    world
        .query::<(Entity, &Name)>()
        .iter()
        .find(|(_, n)| n.0 == name)
        .map(|(e, _)| e)
        .unwrap_or_else(|| panic!("no entity named {name}"))
}
