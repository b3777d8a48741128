//! Auto exposure: a room that fades from daylight to dim (eight stops down) and back, every
//! frame rendered. Top row with auto exposure, bottom row with a fixed exposure, at five moments
//! of the fade; each panel is labelled with the time and the exposure applied.
//!
//!     cargo run --release --example auto_exposure -- --headless --size 1280x288 --out auto_exposure.png

use clap::Parser;
use glint::label::draw_label;
use glint::prelude::*;
use glint::scenes::{EXPOSURE_FADE_SECONDS, exposure_fade, exposure_fade_step};

#[derive(Parser)]
#[command(about = "Glint's auto exposure over a fade to a dim room and back, beside a fixed one")]
struct Args {
    /// Always headless (accepted as every example's flag is).
    #[arg(long)]
    headless: bool,
    /// Frames to run: the panels show the moments up to the last (480: the whole fade).
    #[arg(long, default_value_t = (EXPOSURE_FADE_SECONDS * 60.0) as u64)]
    frames: u64,
    /// Size of the whole sheet (five panels across, two rows).
    #[arg(long, default_value = "1280x288", value_parser = glint::parse_size)]
    size: (u32, u32),
    #[arg(long, default_value = "auto_exposure.png")]
    out: std::path::PathBuf,
}

/// The moments shown, in seconds: daylight, fading, dim (just dimmed, then adapted), back.
const MOMENTS: [f64; 5] = [0.9, 2.5, 3.1, 4.9, 7.9];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let args = Args::parse();
    if !args.headless {
        println!("glint: this example renders headless.");
    }
    let (w, h) = ((args.size.0 / 5).max(1), (args.size.1 / 2).max(1));
    let mut sheet = image::RgbaImage::new(w * 5, h * 2);
    for (row, auto) in [true, false].into_iter().enumerate() {
        let mut world = World::new();
        let camera = exposure_fade(&mut world, w, h);
        if !auto {
            world.get::<&mut Camera>(camera)?.post.effects[0].set_enabled(false);
        }
        let mut app = Headless::new(world)?;
        let mut shown = MOMENTS.iter().enumerate().peekable();
        while app.time.frame <= args.frames {
            let frames = app.render()?;
            if let Some((i, _)) = shown.next_if(|&(_, t)| app.time.seconds() >= *t) {
                let image = app.renderer.read_output(frames[0].camera)?;
                let stops = match auto {
                    true => {
                        let role = glint::render::post::auto_exposure::EXPOSURE;
                        app.renderer.read_target(frames[0].camera, role)?.pixels[0][0]
                    }
                    false => 0.0,
                };
                let (x, y) = (w * i as u32, h * row as u32);
                image::imageops::replace(&mut sheet, &image, x.into(), y.into());
                let text = format!("{:.1} s, {stops:+.1} stops", app.time.seconds());
                draw_label(&mut sheet, x as i32 + 4, y as i32 + 4, &text, 1);
            }
            app.step(exposure_fade_step);
        }
    }
    glint::save_png(&sheet, &args.out)?;
    println!("wrote {}", args.out.display());
    Ok(())
}
