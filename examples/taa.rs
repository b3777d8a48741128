//! Temporal anti-aliasing on the anti-aliasing hard case: thin wires (and a spinning bar) under a
//! camera that turns a quarter of a pixel a frame, so that aliased wires break into dashes that
//! crawl. Three panels of the last frame: no anti-aliasing, TAA, and the frame supersampled 16×
//! (the truth), each labelled with its edge error against the truth.
//!
//!     cargo run --release --example taa -- --headless --size 960x180 --out taa.png

use clap::Parser;
use glint::ground_truth::{aa_error, taa_run};
use glint::label::draw_label;
use glint::prelude::*;
use glint::reference::linear_to_srgb;
use glint::scenes::{TaaScene, taa_scene, taa_step};

#[derive(Parser)]
#[command(about = "Glint's TAA on crawling wires, beside no anti-aliasing and the truth")]
struct Args {
    /// Always headless (accepted as every example's flag is).
    #[arg(long)]
    headless: bool,
    /// Frames to step: the panels show frame N, the world after N steps (as every example's
    /// `--frames` does), its history built over every frame before it.
    #[arg(long, default_value_t = 40)]
    frames: u64,
    /// Size of the whole sheet (three panels across).
    #[arg(long, default_value = "960x180", value_parser = glint::parse_size)]
    size: (u32, u32),
    #[arg(long, default_value = "taa.png")]
    out: std::path::PathBuf,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let args = Args::parse();
    if !args.headless {
        println!("glint: this example renders headless.");
    }
    let (w, h) = ((args.size.0 / 3).max(1), args.size.1.max(1));
    let mut world = World::new();
    let camera = taa_scene(&mut world, TaaScene::Wires, w, h);
    let mut time = Time::default();
    let mut renderer = Renderer::headless()?;
    let run = taa_run(
        &mut renderer,
        (&mut world, &mut time),
        camera,
        &[Taa::default()],
        args.frames + 1,
        taa_step(TaaScene::Wires),
    )?;
    let last = run.last().ok_or("no frame rendered")?;
    let truth = image::RgbaImage::from_fn(w, h, |x, y| {
        let p = last.truth.image.pixels[(y * w + x) as usize];
        let e = |v: f32| (linear_to_srgb(f64::from(v)) * 255.0).round() as u8;
        image::Rgba([e(p[0]), e(p[1]), e(p[2]), 255])
    });
    let mut sheet = image::RgbaImage::new(w * 3, h);
    let panels = [
        (&last.aliased, "no AA"),
        (&last.taa[0], "TAA"),
        (&truth, "16x supersampled"),
    ];
    for (i, (image, name)) in panels.into_iter().enumerate() {
        let x = w * i as u32;
        image::imageops::replace(&mut sheet, image, x.into(), 0);
        let text = match i {
            2 => name.to_string(),
            _ => format!(
                "{name}: edge error {:.3}",
                aa_error(&last.truth, image).edge_rmse
            ),
        };
        draw_label(&mut sheet, x as i32 + 4, 4, &text, 1);
    }
    glint::save_png(&sheet, &args.out)?;
    println!("wrote {}", args.out.display());
    Ok(())
}
