//! The showcase: lit spheres of rising shininess, moving cubes, coloured point lights, ambient
//! occlusion and the full post stack (bloom, motion blur, depth of field, PBR Neutral,
//! vignette). In a window: drag to orbit, scroll to zoom, F1 inspector (lights, materials,
//! camera, the post stack), F2 vsync, F12 screenshot. Headless with the usual flags (`--inspector` draws the inspector into the frame):
//!
//!     cargo run --release --example showcase -- --headless --frames 60 --size 1280x720 --out showcase.png

use clap::Parser;
use glint::app::Options;

#[derive(Parser)]
#[command(about = "Glint's showcase scene")]
struct Args {
    #[command(flatten)]
    options: Options,
    /// Render the scene without its post stack (the lit pass clamped to the output).
    #[arg(long)]
    plain: bool,
    /// The tonemapping curve: none, reinhard, reinhard-extended, aces, pbr-neutral (the
    /// default), agx.
    #[arg(long, value_parser = tonemap_curve)]
    tonemap: Option<glint::prelude::TonemapOperator>,
    /// Add an afterimage (a history effect: each frame keeps this share of the last) at the
    /// head of the stack.
    #[arg(long, value_name = "PERSISTENCE")]
    afterimage: Option<f32>,
    /// Leave out the ambient occlusion (on by default, with the post stack).
    #[arg(long)]
    no_ambient_occlusion: bool,
}

fn tonemap_curve(name: &str) -> Result<glint::prelude::TonemapOperator, String> {
    glint::prelude::TonemapOperator::from_name(name).ok_or_else(|| format!("no curve \"{name}\""))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let args = Args::parse();
    let (mut app, camera) = glint::showcase::app(args.options, args.plain);
    if let Ok(mut camera) = app.world.get::<&mut glint::prelude::Camera>(camera) {
        if let Some(operator) = args.tonemap {
            for effect in &mut camera.post.effects {
                if let glint::prelude::PostEffect::Tonemap(tonemap) = effect {
                    tonemap.operator = operator;
                }
            }
        }
        if args.no_ambient_occlusion {
            camera.ambient_occlusion = None;
        }
        if let Some(persistence) = args.afterimage {
            let afterimage = glint::prelude::Afterimage {
                persistence,
                ..Default::default()
            };
            camera.post.effects.insert(0, afterimage.into());
        }
    }
    if app.options.headless {
        let frames = app.options.frames.unwrap_or(60);
        let image = app.run_headless(frames)?;
        let out = app
            .options
            .out
            .clone()
            .unwrap_or_else(|| "showcase.png".into());
        image.save(&out)?;
        match &app.options.sequence {
            // A shard's last frame is its range's, not the run's.
            Some(dir) => println!(
                "wrote the sequence into {} and its last frame to {}",
                dir.display(),
                out.display()
            ),
            None => println!(
                "wrote frame {} ({}×{}) to {}",
                app.time.frame,
                image.width(),
                image.height(),
                out.display()
            ),
        }
        return Ok(());
    }
    app.run()?;
    Ok(())
}
