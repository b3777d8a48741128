//! The showcase scene: lit spheres of rising shininess, moving cubes, coloured point lights.
//!
//!     cargo run --release --example showcase -- --headless --frames 60 --size 1280x720 --out showcase.png

use clap::Parser;
use glint::prelude::*;

#[derive(Parser)]
#[command(about = "Glint's showcase scene")]
struct Args {
    /// Render offscreen and write a PNG (windows arrive with the app work).
    #[arg(long)]
    headless: bool,
    /// Frames to simulate at the fixed 1/60 s step; the last one is written.
    #[arg(long, default_value_t = 60)]
    frames: u64,
    /// Output size, WIDTHxHEIGHT.
    #[arg(long, default_value = "1280x720", value_parser = glint::parse_size)]
    size: (u32, u32),
    /// Where to write the last frame.
    #[arg(long, default_value = "showcase.png")]
    out: std::path::PathBuf,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("info")).init();
    let args = Args::parse();
    if !args.headless {
        println!("glint: windows come with the app; rendering headless instead.");
    }
    let mut world = World::new();
    glint::scenes::showcase(&mut world, args.size.0, args.size.1);
    let mut app = Headless::new(world)?;
    println!("adapter: {}", app.renderer.adapter_name());
    let last = args.frames.saturating_sub(1);
    let image = app.render_frame(last, animate)?;
    image.save(&args.out)?;
    if let Some(frame) = app.render()?.first() {
        println!("{}", frame.plan);
    }
    println!(
        "wrote frame {last} ({}×{}) to {}",
        image.width(),
        image.height(),
        args.out.display()
    );
    Ok(())
}
