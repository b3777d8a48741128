//! Temporal anti-aliasing: the jitter, the history the plan owns, and the resolve against each
//! frame's 16× supersampled truth.

use crate::common;

use common::renderer;
use glint::ground_truth::{aa_error, still_at, supersampled};
use glint::prelude::*;
use glint::render::post::taa;

const W: u32 = 320;
const H: u32 = 180;

/// The showcase's geometry and lights at frame `frame`, its stack `effects` then a tonemap.
fn showcase(frame: u64, effects: Vec<PostEffect>) -> RenderScene {
    let mut world = World::new();
    glint::scenes::showcase(&mut world, W, H);
    let mut time = Time::default();
    while time.frame < frame {
        step(&mut world, &mut time, animate);
    }
    world
        .query_mut::<&mut Camera>()
        .into_iter()
        .for_each(|c| {
            c.post = PostStack::new(effects.iter().cloned().chain([Tonemap::default().into()]))
        });
    animate(&mut world, &time);
    extract(&world, &time)
}

#[test]
fn taa_converges_on_a_still_scene_to_msaa_4x_or_better() {
    let mut r = renderer();
    let base = showcase(30, vec![]);
    let truth = supersampled(&mut r, &base, 0, 4).unwrap();
    let mut output = |scene: &RenderScene| {
        let frames = r.render(scene).unwrap();
        r.read_output(frames[0].camera).unwrap()
    };
    let none = aa_error(&truth, &output(&base));
    let mut msaa = base.clone();
    msaa.cameras[0].camera.msaa = 4;
    let msaa = aa_error(&truth, &output(&msaa));
    {
        let one = showcase(30, vec![Taa { blend: 1.0, ..Default::default()}.into()]);
        let mut sum = vec![0f64; (W * H * 4) as usize];
        for f in 0..16u64 {
            let out = output(&still_at(&one, 30 + f));
            for (s, v) in sum.iter_mut().zip(out.as_raw()) { *s += glint::reference::srgb_to_linear(*v as f64 / 255.0) / 16.0; }
        }
        let img = image::RgbaImage::from_fn(W, H, |x, y| { let i = ((y * W + x) * 4) as usize; image::Rgba([0,1,2,3].map(|c| (glint::reference::linear_to_srgb(sum[i + c]) * 255.0).round() as u8)) });
        let e = aa_error(&truth, &img);
        eprintln!("mean of 16 jittered: edge {:.4} all {:.4}", e.edge_rmse, e.rmse);
    }
    let mut errors = Vec::new();
    for (blend, clip) in [(0.1, TaaClip::Variance), (0.1, TaaClip::MinMax)] {
    let with_taa = showcase(30, vec![Taa { blend, clip, ..Default::default()}.into()]);
    for f in 0..=96u64 {
        let out = output(&still_at(&with_taa, 30 + f));
        if f >= 64 && f % 8 == 0 {
            errors.push((blend, clip, f, aa_error(&truth, &out).edge_rmse, aa_error(&truth, &out).rmse));
        }
    }
    }
    eprintln!("none {:.4} {:.4}, MSAA 4× {:.4} {:.4}, TAA {errors:#?}", none.edge_rmse, none.rmse, msaa.edge_rmse, msaa.rmse);
    let converged = errors.last().unwrap().3;
    assert!(converged <= msaa.edge_rmse, "TAA {converged:.4} vs MSAA 4× {:.4}", msaa.edge_rmse);
    let _ = taa::HISTORY;
}

#[test]
#[ignore]
fn dump_taa_runs() {
    use glint::scenes::{TaaScene, taa_scene, taa_step};
    let mut r = renderer();
    let kind = match std::env::var("KIND").as_deref() { Ok("bar") => TaaScene::ThinBar, Ok("limb") => TaaScene::SkinnedLimb, Ok("still") => TaaScene::Still, Ok("pan") => TaaScene::Pan, Ok("wires") => TaaScene::Wires, _ => TaaScene::Rotation };
    let blend: f32 = std::env::var("BLEND").ok().and_then(|b| b.parse().ok()).unwrap_or(0.1);
    let mut world = World::new();
    let camera = taa_scene(&mut world, kind, W, H);
    let mut time = Time::default();
    let run = glint::ground_truth::taa_run(&mut r, (&mut world, &mut time), camera, &[Taa { blend, clip: if std::env::var("MINMAX").is_ok() { TaaClip::MinMax } else { TaaClip::Variance }, depth_tolerance: std::env::var("TOL").ok().and_then(|b| b.parse().ok()).unwrap_or(0.05), ..Default::default()}], 41, taa_step(kind)).unwrap();
    let mut sheet = image::RgbaImage::new(W * 3, H * 2);
    for (row, f) in run[39..41].iter().enumerate() {
        let y = (row as u32 * H) as i64;
        image::imageops::replace(&mut sheet, &f.aliased, 0, y);
        image::imageops::replace(&mut sheet, &f.taa[0], W as i64, y);
        for (i, p) in f.truth.image.pixels.iter().enumerate() {
            let e = |v: f32| (glint::reference::linear_to_srgb(v as f64) * 255.0).round() as u8;
            sheet.put_pixel(2 * W + i as u32 % W, row as u32 * H + i as u32 / W, image::Rgba([e(p[0]), e(p[1]), e(p[2]), 255]));
        }
    }
    sheet.save("/tmp/taa-pair.png").unwrap();
    let f = glint::ground_truth::flicker(run[16..].iter().map(|f| (&f.taa[0], &f.truth)));
    let n = glint::ground_truth::flicker(run[16..].iter().map(|f| (&f.aliased, &f.truth)));
    eprintln!("flicker taa {f:.2e} none {n:.2e}");
    let blurred: Vec<image::RgbaImage> = run.iter().map(|f| {
        let t = &f.truth.image;
        image::RgbaImage::from_fn(W, H, |x, y| {
            let mut c = [0f64; 3]; let mut ws = 0.0;
            for dy in -1i32..=1 { for dx in -1i32..=1 {
                let (xx, yy) = ((x as i32 + dx).clamp(0, W as i32 - 1) as u32, (y as i32 + dy).clamp(0, H as i32 - 1) as u32);
                let w = [1.0, 2.0, 1.0][(dx + 1) as usize] * [1.0, 2.0, 1.0][(dy + 1) as usize] * if std::env::var("SOFT").is_ok() { 1.0 } else { 0.0 } + if dx == 0 && dy == 0 { 16.0 } else { 0.0 };
                let p = t.pixels[(yy * W + xx) as usize];
                for k in 0..3 { c[k] += w * p[k] as f64; } ws += w;
            }}
            let e = |v: f64| (glint::reference::linear_to_srgb(v / ws) * 255.0).round() as u8;
            image::Rgba([e(c[0]), e(c[1]), e(c[2]), 255])
        })
    }).collect();
    let b = glint::ground_truth::flicker(blurred[16..].iter().zip(run[16..].iter().map(|f| &f.truth)));
    let lagged = glint::ground_truth::flicker(blurred[15..40].iter().zip(run[16..].iter().map(|f| &f.truth)));
    eprintln!("truth quantised {b:.2e}, lagged one frame {lagged:.2e}");
    for lag in 0..4 {
        let e: f64 = (20..40).map(|f| aa_error(&run[f - lag].truth, &run[f].taa[0]).rmse).sum::<f64>() / 20.0;
        let n: f64 = (20..40).map(|f| aa_error(&run[f - lag].truth, &run[f].aliased).rmse).sum::<f64>() / 20.0;
        eprintln!("lag {lag}: taa {e:.4} none {n:.4}");
    }
}
