//! What fusing per-pixel effects into one pass saves: five colour effects at 1280×720, fused
//! into one pass against one pass each (GPU ms by timestamp queries, the median of several runs).
//!
//!     cargo bench --bench fusion
//!
//! Error against run time for every approximate effect is the report's
//! (`cargo run --release --example report`, committed in `docs/report/report.md`).

use glint::prelude::*;
use glint::test_images::photo_like;

const RUNS: usize = 7;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let mut r = Renderer::headless().expect("a GPU adapter");
    if !r.set_gpu_timing(true) {
        println!(
            "{} offers no timestamp queries: no GPU times to report",
            r.adapter_name()
        );
    }
    println!("adapter: {}", r.adapter_name());
    let five: Vec<PostEffect> = vec![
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
    let cam = Camera {
        post: PostStack::new(five),
        ..Camera::default().with_size(1280, 720)
    };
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
        "five colour effects at 1280×720: fused {fused:.2} ms (1 pass), unfused {unfused:.2} ms (5 passes), unfused / fused = {:.2}",
        unfused / fused.max(1e-9)
    );
}
