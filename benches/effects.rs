//! Error against run time for every approximate effect, and what fusion saves.
//!
//!     cargo bench --bench effects
//!
//! For each effect at several quality levels: the GPU time of its passes (timestamp queries, the
//! median of several runs) and its error against the ground truth (RMSE and max over linear RGB,
//! and PSNR with a peak of 1). Ground truths: the Gaussian with taps to 8σ in f64; bloom computed
//! at full resolution in f64 (`bloom_ideal`); depth of field as the average of 128 thin-lens
//! renders; shadows against ray-traced shadows; anti-aliasing against the output supersampled
//! 16× (`glint::ground_truth::supersampled`). Times are for this adapter only; compare rows with
//! each other, not across machines.

use glint::prelude::*;
use glint::reference::post::{Image, bloom_ideal, gaussian_blur};
use glint::render::Frame;
use glint::scene::{ShadowFilter, ShadowSettings};
use glint::test_images::{hdr_spots, photo_like};

const RUNS: usize = 7;

struct Row {
    effect: String,
    quality: String,
    gpu_ms: f64,
    rmse: f64,
    max: f64,
}

/// (RMSE, max abs) over RGB.
fn error(a: &HdrImage, b: &HdrImage) -> (f64, f64) {
    let e = glint::reference::image_error(a, b);
    (e.rmse, e.max)
}

fn psnr(rmse: f64) -> f64 {
    glint::reference::ImageError { rmse, max: 0.0 }.psnr()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// GPU ms of the passes whose name starts with `prefix`.
fn pass_ms(frame: &Frame, prefix: &str) -> f64 {
    frame
        .timings
        .iter()
        .filter(|t| t.pass.starts_with(prefix))
        .map(|t| t.gpu_ms)
        .sum()
}

fn run_image(r: &mut Renderer, camera: &Camera, input: &HdrImage, prefix: &str) -> (f64, HdrImage) {
    let key = World::new().spawn(());
    let mut times = Vec::new();
    let mut last = None;
    r.render_image(key, camera, input, None, 0).unwrap(); // warm-up: pipelines, first upload
    for _ in 0..RUNS {
        let f = r.render_image(key, camera, input, None, 0).unwrap();
        times.push(pass_ms(&f, prefix));
        last = Some(f);
    }
    let hdr = r
        .read_target(key, last.unwrap().plan.final_hdr_target())
        .unwrap();
    (median(times), hdr)
}

fn camera(size: (u32, u32), effects: Vec<PostEffect>) -> Camera {
    Camera {
        post: PostStack::new(effects),
        ..Camera::default().with_size(size.0, size.1)
    }
}

fn main() {
    let mut r = Renderer::headless().expect("a GPU adapter");
    // Unfused, every effect's HDR result lands in a target (fused, a composite may write the
    // output directly); the fusion row at the end turns it on for itself.
    r.set_post_fusion(false);
    if !r.set_gpu_timing(true) {
        println!(
            "{} offers no timestamp queries: no GPU times to report",
            r.adapter_name()
        );
    }
    println!("adapter: {}", r.adapter_name());
    let mut rows = Vec::new();

    // Gaussian blur, sigma 6 px, 256×256.
    let photo = photo_like(256, 256);
    let truth = gaussian_blur(&Image::from_hdr(&photo), 6.0, 48).to_hdr();
    for extent in [1.0, 1.5, 2.0, 3.0, 4.0] {
        let cam = camera(
            (256, 256),
            vec![
                GaussianBlur {
                    sigma: 6.0,
                    extent,
                    ..Default::default()
                }
                .into(),
            ],
        );
        let (ms, out) = run_image(&mut r, &cam, &photo, "gaussian");
        let (rmse, max) = error(&out, &truth);
        let taps = 2 * (6.0f32 * extent).ceil() as u32 + 1;
        rows.push(Row {
            effect: "gaussian σ=6".into(),
            quality: format!("{extent}σ ({taps} taps)"),
            gpu_ms: ms,
            rmse,
            max,
        });
    }

    // Bloom at 256×256 on the HDR-spots image.
    let spots = hdr_spots(256, 256);
    for levels in [1, 2, 3, 4, 6] {
        let bloom = Bloom {
            levels,
            threshold: 1.0,
            intensity: 0.3,
            ..Default::default()
        };
        let truth = bloom_ideal(&Image::from_hdr(&spots), &bloom).to_hdr();
        let cam = camera((256, 256), vec![bloom.into()]);
        let (ms, out) = run_image(&mut r, &cam, &spots, "bloom");
        let (rmse, max) = error(&out, &truth);
        rows.push(Row {
            effect: "bloom".into(),
            quality: format!("{levels} levels"),
            gpu_ms: ms,
            rmse,
            max,
        });
    }

    // Depth of field on a rendered scene, against 128 thin-lens renders.
    let dof = DepthOfField {
        focus_distance: 8.0,
        aperture: 0.5,
        max_radius: 12.0,
        samples: 8,
        ..Default::default()
    };
    let (world, cam) = glint::scenes::dof_test_scene(192);
    let scene = extract(&world, &Time::default());
    let truth = glint::ground_truth::thin_lens(&mut r, &scene, 0, &dof, 128).unwrap();
    for samples in [4, 8, 16, 32, 64] {
        world.get::<&mut Camera>(cam).unwrap().post = PostStack::new([DepthOfField {
            samples,
            ..dof.clone()
        }
        .into()]);
        let scene = extract(&world, &Time::default());
        let mut times = Vec::new();
        let mut plan = None;
        r.render(&scene).unwrap(); // warm-up
        for _ in 0..RUNS {
            let f = r.render(&scene).unwrap();
            times.push(pass_ms(&f[0], "dof"));
            plan = Some(f[0].plan.clone());
        }
        let out = r
            .read_target(cam, plan.unwrap().final_hdr_target())
            .unwrap();
        let (rmse, max) = error(&out, &truth);
        rows.push(Row {
            effect: "depth of field".into(),
            quality: format!("{samples} samples"),
            gpu_ms: median(times),
            rmse,
            max,
        });
    }

    // Motion blur on the spinning wheel, against 256 sub-frames.
    {
        use glint::scenes::{MotionScene, motion_scene};
        let mut world = World::new();
        let cam = motion_scene(&mut world, MotionScene::SpinningWheel, 256, 192);
        let mut app = Headless::with_renderer(world, r);
        for _ in 0..3 {
            app.step(animate);
        }
        let scene = app.snapshot();
        let start = std::time::Instant::now();
        let truth =
            glint::ground_truth::motion_blur(&mut app.renderer, &scene, 0, 1.0, 256).unwrap();
        let truth_ms = start.elapsed().as_secs_f64() * 1e3;
        for samples in [4, 8, 16, 32] {
            app.world.get::<&mut Camera>(cam).unwrap().post = PostStack::new([MotionBlur {
                shutter_angle: 1.0,
                samples,
                max_radius: 48.0,
                ..Default::default()
            }
            .into()]);
            app.render().unwrap(); // warm-up
            let mut times = Vec::new();
            let mut plan = None;
            for _ in 0..RUNS {
                let f = app.render().unwrap();
                times.push(pass_ms(&f[0], "motion"));
                plan = Some(f[0].plan.clone());
            }
            let out = app
                .renderer
                .read_target(cam, plan.unwrap().final_hdr_target())
                .unwrap();
            let (rmse, max) = error(&out, &truth);
            rows.push(Row {
                effect: "motion blur (wheel)".into(),
                quality: format!("{samples} samples"),
                gpu_ms: median(times),
                rmse,
                max,
            });
        }
        println!(
            "motion blur ground truth: 256 sub-frames in {truth_ms:.0} ms of wall time (render + readback each)"
        );
        r = app.renderer;
    }

    println!("\n| effect | quality | GPU ms | RMSE | max | PSNR dB |");
    println!("|---|---|---:|---:|---:|---:|");
    for row in &rows {
        println!(
            "| {} | {} | {:.3} | {:.2e} | {:.2e} | {:.1} |",
            row.effect,
            row.quality,
            row.gpu_ms,
            row.rmse,
            row.max,
            psnr(row.rmse)
        );
    }

    // Directional shadows against ray-traced shadows (a sphere, a cube and a thin pole over a
    // plane, 640×360): GPU ms of the shadow pass + lit pass, pixels in the wrong lit/shadowed
    // state away from edges, RMSE of the linear colour.
    r.set_scene_color_readable(true);
    println!(
        "\n| shadows (640×360) | GPU ms (shadow + lit) | wrong state | ray-shadowed pixels compared | RMSE |"
    );
    println!("|---|---:|---:|---:|---:|");
    for (resolution, filter) in [
        (512, ShadowFilter::Hard),
        (1024, ShadowFilter::Hard),
        (1024, ShadowFilter::Pcf3x3),
        (2048, ShadowFilter::Hard),
        (2048, ShadowFilter::Pcf3x3),
        (2048, ShadowFilter::Poisson16),
        (4096, ShadowFilter::Pcf3x3),
    ] {
        let settings = ShadowSettings {
            resolution,
            filter,
            ..Default::default()
        };
        let mut world = World::new();
        let sun = Vec3::new(-1.0, -0.7, -0.6);
        glint::scenes::shadow_scene(&mut world, sun, Some(settings), Vec3::ZERO, 640, 360);
        let scene = extract(&world, &Time::default());
        let mut last = None;
        let times: Vec<f64> = (0..RUNS)
            .map(|_| {
                let frame = r.render(&scene).unwrap().remove(0);
                let ms = pass_ms(&frame, "shadow") + pass_ms(&frame, "lit");
                last = Some(frame);
                ms
            })
            .collect();
        let gpu = r.read_scene_color(last.unwrap().camera).unwrap();
        let e = glint::ground_truth::shadow_error(&scene, &gpu).unwrap();
        println!(
            "| {resolution}², {filter:?} | {:.2} | {:.3} % | {} | {:.4} |",
            median(times),
            e.wrong_fraction() * 100.0,
            e.shadowed,
            e.rmse
        );
    }
    r.set_scene_color_readable(false);

    antialiasing_table(&mut r);

    // Five colour effects, fused into one pass against one pass each, 1280×720.
    let five = vec![
        Exposure {
            stops: 0.5,
            ..Default::default()
        }
        .into(),
        ColorCorrection {
            saturation: 1.2,
            ..Default::default()
        }
        .into(),
        Sepia {
            amount: 0.3,
            ..Default::default()
        }
        .into(),
        Vignette::default().into(),
        Tonemap::default().into(),
    ];
    let big = photo_like(1280, 720);
    let cam = camera((1280, 720), five);
    let mut cost = |fuse: bool| {
        r.set_post_fusion(fuse);
        let key = World::new().spawn(());
        r.render_image(key, &cam, &big, None, 0).unwrap(); // warm-up
        let times: Vec<f64> = (0..RUNS)
            .map(|_| r.render_image(key, &cam, &big, None, 0).unwrap().gpu_ms())
            .collect();
        median(times)
    };
    let (fused, unfused) = (cost(true), cost(false));
    println!(
        "\nfive colour effects at 1280×720: fused {fused:.2} ms (1 pass), unfused {unfused:.2} ms (5 passes), unfused / fused = {:.2}",
        unfused / fused.max(1e-9)
    );
}

/// The scene built by `build` at frame `frame`, with a tonemap for its stack (the truth renders
/// it at 4× the size, where a neighbourhood effect would reach differently).
fn aa_scene(build: impl Fn(&mut World) -> Entity, frame: u64) -> RenderScene {
    let mut world = World::new();
    let cam = build(&mut world);
    world.get::<&mut Camera>(cam).unwrap().post = PostStack::new([Tonemap::default().into()]);
    let mut time = Time::default();
    while time.frame < frame {
        step(&mut world, &mut time, animate);
    }
    animate(&mut world, &time);
    extract(&world, &time)
}

/// Anti-aliasing modes against 16 samples per pixel, at 640×360: GPU ms of the whole frame
/// (every pass), RMSE and max over the frame and RMSE on the edge pixels, in sRGB-encoded units.
fn antialiasing_table(r: &mut Renderer) {
    let (w, h) = (640, 360);
    for (name, scene) in [
        (
            "showcase",
            aa_scene(|world| glint::scenes::showcase(world, w, h), 30),
        ),
        (
            "wires and a turning bar",
            aa_scene(|world| glint::scenes::wires(world, w, h), 40),
        ),
    ] {
        let truth = glint::ground_truth::supersampled(r, &scene, 0, 4).unwrap();
        println!(
            "\n| AA, {name} (640×360, {} edge pixels) | GPU ms (frame) | RMSE | max | edge RMSE |",
            truth.edges.iter().filter(|&&e| e).count()
        );
        println!("|---|---:|---:|---:|---:|");
        for (label, msaa, fxaa) in [
            ("none", 1, false),
            ("FXAA", 1, true),
            ("MSAA 2×", 2, false),
            ("MSAA 4×", 4, false),
            ("MSAA 4× + FXAA", 4, true),
        ] {
            if r.context().msaa_samples(msaa) != msaa {
                println!("| {label} | this adapter has no {msaa}× | | | |");
                continue;
            }
            let mut s = scene.clone();
            s.cameras[0].camera.msaa = msaa;
            if fxaa {
                s.cameras[0]
                    .camera
                    .post
                    .effects
                    .push(Fxaa::default().into());
            }
            r.render(&s).unwrap(); // warm-up: pipelines
            let mut last = None;
            let times: Vec<f64> = (0..RUNS)
                .map(|_| {
                    let frame = r.render(&s).unwrap().remove(0);
                    let ms = frame.gpu_ms();
                    last = Some(frame);
                    ms
                })
                .collect();
            let out = r.read_output(last.unwrap().camera).unwrap();
            let e = glint::ground_truth::aa_error(&truth, &out);
            println!(
                "| {label} | {:.2} | {:.4} | {:.3} | {:.4} |",
                median(times),
                e.rmse,
                e.max,
                e.edge_rmse
            );
        }
    }
}
