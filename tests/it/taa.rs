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
