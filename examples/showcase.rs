//! The showcase: lit spheres of rising shininess, moving cubes, coloured point lights, and the
//! full post stack (bloom, motion blur, depth of field, ACES, vignette). In a window: drag to
//! orbit, scroll to zoom, F1 inspector (lights, materials, camera, the post stack), F2 vsync,
//! F12 screenshot. Headless with the usual flags:
//!
//!     cargo run --release --example showcase -- --headless --frames 60 --size 1280x720 --out showcase.png

use clap::Parser;
use glint::app::{App, Options, OrbitController, camera_controllers};
use glint::prelude::*;

#[derive(Parser)]
#[command(about = "Glint's showcase scene")]
struct Args {
    #[command(flatten)]
    options: Options,
    /// Render the scene without its post stack (the lit pass clamped to the output).
    #[arg(long)]
    plain: bool,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let args = Args::parse();
    let (w, h) = args.options.size;
    let mut world = World::new();
    let camera = glint::scenes::showcase(&mut world, w, h);
    if !args.plain {
        world.get::<&mut Camera>(camera)?.post = PostStack::new([
            Bloom {
                threshold: 0.8,
                intensity: 0.4,
                ..Default::default()
            }
            .into(),
            MotionBlur {
                shutter_angle: 0.5,
                ..Default::default()
            }
            .into(),
            DepthOfField {
                focus_distance: 10.0,
                aperture: 0.08,
                ..Default::default()
            }
            .into(),
            Tonemap::default().into(),
            Vignette {
                intensity: 0.35,
                ..Default::default()
            }
            .into(),
        ]);
    }
    world.insert_one(
        camera,
        OrbitController {
            target: Vec3::new(0.0, 0.6, 0.5),
            distance: 10.5,
            pitch: 0.39,
            ..Default::default()
        },
    )?;
    let mut app = App::new(world)
        .with_title("Glint showcase")
        .with_options(args.options)
        .add_system(|world, time, _| animate(world, time))
        .add_system(camera_controllers);
    if app.options.headless {
        let frames = app.options.frames.unwrap_or(60);
        let image = app.run_headless(frames)?;
        let out = app
            .options
            .out
            .clone()
            .unwrap_or_else(|| "showcase.png".into());
        image.save(&out)?;
        println!(
            "wrote frame {} ({}×{}) to {}",
            frames.saturating_sub(1),
            image.width(),
            image.height(),
            out.display()
        );
        return Ok(());
    }
    app.run()?;
    Ok(())
}
