//! The colour of every glTF sample model as `gltf_viewer` renders it, against the glTF Sample
//! Viewer's screenshot of it: mean chroma and mean luminance over the model's pixels (the
//! background masked out: in a render by a second render without the model, in a screenshot by
//! its border's colour), under the viewer's old lighting (the sky, a sun, ACES) and its new
//! defaults (the studio alone, PBR Neutral). Prints a Markdown table and writes, per model, the
//! two renders and the screenshot side by side for looking at.
//!
//!     cargo run --release --example sample_colours -- ../shared/gltf-samples --out target/sample-colours

use std::path::{Path, PathBuf};

use clap::Parser;
use glint::assets::{LoadOptions, load_gltf};
use glint::prelude::*;
use glint::viewer::{ColorStats, ViewerEnvironment, ViewerLighting};

#[derive(Parser)]
#[command(about = "Mean chroma and luminance of each sample model: Glint against its screenshot")]
struct Args {
    /// The folder of sample models (`../shared/gltf-samples`).
    samples: PathBuf,
    /// Where the side-by-side pictures go.
    #[arg(long, default_value = "target/sample-colours")]
    out: PathBuf,
    /// The render's width (its height follows the screenshot's aspect).
    #[arg(long, default_value_t = 320)]
    width: u32,
}

/// The viewer before this change: the project's sky at intensity 1, the loader's sun, ACES.
fn old_lighting() -> ViewerLighting {
    ViewerLighting {
        environment: ViewerEnvironment::Sky,
        sun: true,
        intensity: Some(1.0),
        tonemap: TonemapOperator::AcesFilmic,
    }
}

fn render(
    path: &Path,
    size: UVec2,
    lighting: &ViewerLighting,
    with_model: bool,
) -> Result<image::RgbaImage, Box<dyn std::error::Error>> {
    let mut world = World::new();
    let options = LoadOptions {
        size,
        // As gltf_viewer: under an environment a metal reflects it.
        metal_diffuse_share: 0.0,
        ..Default::default()
    };
    let loaded = load_gltf(path, &mut world, &options)?;
    lighting.apply(&mut world, loaded.default_light);
    for camera in world.query_mut::<&mut Camera>() {
        camera.size = size;
    }
    if !with_model {
        glint::viewer::remove_meshes(&mut world);
    }
    let mut app = Headless::new(world)?;
    Ok(app.render_frame(0, animate)?)
}

fn model_file(dir: &Path) -> Option<PathBuf> {
    let name = dir.file_name()?.to_str()?;
    [
        dir.join("glTF").join(format!("{name}.gltf")),
        dir.join("glTF-Binary").join(format!("{name}.glb")),
    ]
    .into_iter()
    .find(|p| p.exists())
}

fn screenshot(dir: &Path) -> Option<image::RgbaImage> {
    ["screenshot.png", "screenshot.jpg"]
        .iter()
        .map(|f| dir.join("screenshot").join(f))
        .find(|p| p.exists())
        .and_then(|p| image::open(p).ok())
        .map(|i| i.to_rgba8())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("error")).init();
    let args = Args::parse();
    std::fs::create_dir_all(&args.out)?;
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(&args.samples)?
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.is_dir() && model_file(p).is_some())
        .collect();
    dirs.sort();
    println!(
        "| model | screenshot chroma / luminance | old viewer chroma / luminance | new viewer chroma / luminance |"
    );
    println!("|---|---|---|---|");
    for dir in dirs {
        let name = dir.file_name().unwrap().to_string_lossy().to_string();
        let file = model_file(&dir).unwrap();
        let shot = screenshot(&dir);
        let aspect = shot
            .as_ref()
            .map_or(0.75, |s| s.height() as f64 / s.width() as f64);
        let size = UVec2::new(
            args.width,
            ((args.width as f64 * aspect).round() as u32).max(1),
        );
        let mut cells = Vec::new();
        let mut pictures = Vec::new();
        for lighting in [old_lighting(), ViewerLighting::default()] {
            let with = render(&file, size, &lighting, true)?;
            let without = render(&file, size, &lighting, false)?;
            let stats = ColorStats::of_render(&with, &without);
            cells.push(format!("{:.1} / {:.1}", stats.chroma, stats.luminance));
            pictures.push(with);
        }
        let shot_cell = match &shot {
            Some(s) => {
                let (stats, spread) = ColorStats::of_screenshot(s);
                let busy = if spread > 20 { " (busy backdrop)" } else { "" };
                let small = image::imageops::resize(
                    s,
                    size.x,
                    size.y,
                    image::imageops::FilterType::Triangle,
                );
                pictures.push(small);
                format!("{:.1} / {:.1}{busy}", stats.chroma, stats.luminance)
            }
            None => "(no PNG or JPEG screenshot)".to_string(),
        };
        println!("| {name} | {shot_cell} | {} | {} |", cells[0], cells[1]);
        let mut sheet = image::RgbaImage::new(size.x * pictures.len() as u32, size.y);
        for (i, p) in pictures.iter().enumerate() {
            image::imageops::overlay(&mut sheet, p, (i as u32 * size.x) as i64, 0);
        }
        sheet.save(args.out.join(format!("{name}.png")))?;
    }
    Ok(())
}
