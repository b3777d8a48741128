//! The showcase scene once per post effect, with MSAA, and once with a full stack, tiled into
//! one labelled PNG (its lamps are emissive: the bloom tiles show them glowing).
//!
//!     cargo run --release --example post_gallery -- --headless --frames 60 --size 1280x720 --out gallery.png
//!
//! `--size` is the size of the whole sheet; it holds 5 × 4 tiles.

use clap::Parser;
use glint::label::draw_label;
use glint::prelude::*;

#[derive(Parser)]
#[command(about = "Every post effect of Glint on the showcase scene, tiled")]
struct Args {
    #[arg(long)]
    headless: bool,
    #[arg(long, default_value_t = 60)]
    frames: u64,
    #[arg(long, default_value = "1280x720", value_parser = glint::parse_size)]
    size: (u32, u32),
    #[arg(long, default_value = "post_gallery.png")]
    out: std::path::PathBuf,
}

const COLUMNS: u32 = 5;
const ROWS: u32 = 4;

/// A warm, slightly crushed grade: what a LUT from a colourist might do.
fn warm_lut() -> Lut3d {
    Lut3d::from_fn(17, |[r, g, b]| {
        let lift = |v: f64, k: f64| (v * k).clamp(0.0, 1.0).powf(1.1);
        [lift(r, 1.15), lift(g, 1.0), lift(b, 0.8)]
    })
}

/// Each tile: its label, its stack and the camera's MSAA samples.
fn tiles() -> Vec<(&'static str, Vec<PostEffect>, u32)> {
    let aces = || PostEffect::from(Tonemap::default());
    let single = [
        ("no effects (clamp)", vec![]),
        ("tonemap ACES", vec![aces()]),
        ("ACES, FXAA", vec![aces(), Fxaa::default().into()]),
        (
            "exposure +1, ACES",
            vec![
                Exposure {
                    stops: 1.0,
                    ..Default::default()
                }
                .into(),
                aces(),
            ],
        ),
        (
            "colour correction",
            vec![
                ColorCorrection {
                    saturation: 1.6,
                    hue: 0.5,
                    contrast: 1.2,
                    ..Default::default()
                }
                .into(),
                aces(),
            ],
        ),
        (
            "day for night",
            vec![ColorCorrection::day_for_night().into(), aces()],
        ),
        (
            "3D LUT grade",
            vec![aces(), ColorGrade::new(warm_lut()).into()],
        ),
        ("greyscale", vec![aces(), Greyscale::default().into()]),
        ("sepia", vec![aces(), Sepia::default().into()]),
        (
            "colour replace",
            vec![
                aces(),
                ColorReplace {
                    source: Vec3::new(0.55, 0.06, 0.04),
                    tolerance: 0.25,
                    softness: 0.15,
                    replacement: Vec3::new(0.05, 0.3, 0.9),
                    ..Default::default()
                }
                .into(),
            ],
        ),
        (
            "vignette",
            vec![
                aces(),
                Vignette {
                    intensity: 0.8,
                    ..Default::default()
                }
                .into(),
            ],
        ),
        (
            "film grain",
            vec![
                aces(),
                FilmGrain {
                    intensity: 0.06,
                    ..Default::default()
                }
                .into(),
            ],
        ),
        (
            "lift gamma gain",
            vec![
                aces(),
                LiftGammaGain {
                    lift: Vec3::new(0.0, 0.01, 0.05),
                    gamma: Vec3::new(1.0, 1.0, 0.9),
                    gain: Vec3::new(1.12, 1.0, 0.85),
                    ..Default::default()
                }
                .into(),
            ],
        ),
        (
            "edge detect",
            vec![
                EdgeDetect {
                    threshold: 0.06,
                    ..Default::default()
                }
                .into(),
                aces(),
            ],
        ),
        (
            "gaussian blur",
            vec![
                GaussianBlur {
                    sigma: 3.0,
                    ..Default::default()
                }
                .into(),
                aces(),
            ],
        ),
        (
            "kawase blur",
            vec![
                KawaseBlur {
                    iterations: 2,
                    ..Default::default()
                }
                .into(),
                aces(),
            ],
        ),
        (
            "bloom (emissive lamps)",
            vec![
                Bloom {
                    threshold: 0.6,
                    intensity: 1.2,
                    levels: 5,
                    ..Default::default()
                }
                .into(),
                aces(),
            ],
        ),
        (
            "depth of field",
            vec![
                DepthOfField {
                    focus_distance: 9.5,
                    aperture: 0.5,
                    max_radius: 10.0,
                    ..Default::default()
                }
                .into(),
                aces(),
            ],
        ),
        (
            "full stack",
            vec![
                Bloom {
                    threshold: 0.7,
                    intensity: 0.6,
                    levels: 5,
                    ..Default::default()
                }
                .into(),
                DepthOfField {
                    focus_distance: 9.5,
                    aperture: 0.3,
                    max_radius: 8.0,
                    ..Default::default()
                }
                .into(),
                aces(),
                ColorGrade::new(warm_lut()).into(),
                Vignette::default().into(),
                FilmGrain {
                    intensity: 0.015,
                    ..Default::default()
                }
                .into(),
            ],
        ),
    ];
    let mut tiles: Vec<_> = single.into_iter().map(|(n, e)| (n, e, 1)).collect();
    // MSAA is the camera's, not the stack's: beside FXAA, after the plain tonemap.
    tiles.insert(3, ("ACES, MSAA 4×", vec![aces()], 4));
    tiles
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let args = Args::parse();
    if !args.headless {
        println!("glint: windows come with the app; rendering headless instead.");
    }
    let (tile_w, tile_h) = ((args.size.0 / COLUMNS).max(1), (args.size.1 / ROWS).max(1));
    let mut world = World::new();
    let camera = glint::scenes::showcase(&mut world, tile_w, tile_h);
    let mut app = Headless::new(world)?;
    println!("adapter: {}", app.renderer.adapter_name());
    let last = args.frames;
    // The sheet is the size asked for; tiles that do not divide it leave a black margin.
    let mut sheet =
        image::RgbaImage::from_pixel(args.size.0, args.size.1, image::Rgba([0, 0, 0, 255]));
    let scale = if tile_h >= 160 { 2 } else { 1 };
    for (i, (name, effects, msaa)) in tiles().into_iter().enumerate() {
        {
            let mut cam = app.world.get::<&mut Camera>(camera)?;
            cam.post = PostStack::new(effects);
            cam.msaa = msaa;
        }
        let tile = app.render_frame(last, animate)?;
        let (x, y) = ((i as u32 % COLUMNS) * tile_w, (i as u32 / COLUMNS) * tile_h);
        image::imageops::replace(&mut sheet, &tile, x as i64, y as i64);
        draw_label(&mut sheet, x as i32 + 4, y as i32 + 4, name, scale);
    }
    glint::save_png(&sheet, &args.out)?;
    println!(
        "wrote {} tiles ({}×{} each) to {}",
        COLUMNS * ROWS,
        tile_w,
        tile_h,
        args.out.display()
    );
    Ok(())
}
