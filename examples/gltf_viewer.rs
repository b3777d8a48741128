//! Loads any .gltf / .glb file into a world and renders it headless (a camera and a light are
//! added where the file has none).
//!
//!     cargo run --release --example gltf_viewer -- assets/scenes/bumps.gltf --headless --frames 1 --size 800x600 --out bumps.png
//!
//! Models are lit by the project's sky (`--environment sky`, the default), by an `.hdr` file
//! (`--environment FILE.hdr`), or by a constant ambient light (`--environment none`).
//!
//! A file's animation plays on the fixed 60 Hz step: `--frames N` renders frame N, which is
//! exactly 1/60 × (N − 1) s into the clip (`--clip` picks another clip of the file).

use clap::Parser;
use glint::assets::{LoadOptions, load_gltf};
use glint::prelude::*;

#[derive(Parser)]
#[command(about = "Render a glTF 2.0 file with Glint")]
struct Args {
    /// The .gltf or .glb file.
    path: std::path::PathBuf,
    #[arg(long)]
    headless: bool,
    /// Render frame N (1: the first); the file's animation is at (N − 1) / 60 s.
    #[arg(long, default_value_t = 1)]
    frames: u64,
    /// Which of the file's animation clips plays (0: the first).
    #[arg(long, default_value_t = 0)]
    clip: usize,
    #[arg(long, default_value = "800x600", value_parser = glint::parse_size)]
    size: (u32, u32),
    #[arg(long, default_value = "gltf_viewer.png")]
    out: std::path::PathBuf,
    /// Exposure in stops, for files whose lights are much brighter or dimmer than 1.
    #[arg(long, default_value_t = 0.0)]
    exposure: f32,
    /// True motion blur (from each object's and each skinned vertex's motion) before
    /// tonemapping.
    #[arg(long)]
    motion_blur: bool,
    /// Light from the sky: `sky` (the project's own, the default), `none` (a constant ambient
    /// instead), or an equirectangular Radiance `.hdr` file.
    #[arg(long, default_value = "sky")]
    environment: String,
    /// The environment's intensity.
    #[arg(long, default_value_t = 1.0)]
    environment_intensity: f32,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let args = Args::parse();
    if !args.headless {
        println!("glint: rendering headless (the windowed viewer is the app's showcase).");
    }
    let mut world = World::new();
    let options = LoadOptions {
        size: UVec2::new(args.size.0, args.size.1),
        // Under a sky a metal reflects it: it needs no diffuse share to stand in for that.
        metal_diffuse_share: if args.environment == "none" {
            glint::assets::gltf_loader::pbr::METAL_DIFFUSE_SHARE
        } else {
            0.0
        },
        ..Default::default()
    };
    // Wall-clock time is printed, never rendered: frames stay deterministic.
    let started = std::time::Instant::now();
    let loaded = match load_gltf(&args.path, &mut world, &options) {
        Ok(loaded) => loaded,
        Err(e) => {
            eprintln!("glint: {e}");
            std::process::exit(1);
        }
    };
    println!(
        "loaded {} in {:.0} ms: {:?}",
        args.path.display(),
        started.elapsed().as_secs_f64() * 1e3,
        loaded.counts
    );
    for w in &loaded.warnings {
        println!("  warning: {w}");
    }
    match args.environment.as_str() {
        "none" => {
            world.spawn((AmbientLight {
                color: Vec3::ONE,
                intensity: 0.3,
            },));
        }
        "sky" => {
            world.spawn((
                Environment::sky(Sky::default()).with_intensity(args.environment_intensity),
            ));
        }
        file => match glint::assets::load_environment(file) {
            Ok(map) => {
                world.spawn((
                    Environment::from_map(map).with_intensity(args.environment_intensity),
                ));
            }
            Err(e) => {
                eprintln!("glint: {e}");
                std::process::exit(1);
            }
        },
    }
    for player in world.query_mut::<&mut AnimationPlayer>() {
        if args.clip >= player.rig.clips.len() {
            eprintln!(
                "glint: the file has {} animation clips; --clip {} is not one",
                player.rig.clips.len(),
                args.clip
            );
            std::process::exit(1);
        }
        player.clip = args.clip;
        let clip = &player.rig.clips[args.clip];
        println!("playing \"{}\" ({:.2} s)", clip.name, clip.duration);
    }
    for camera in world.query_mut::<&mut Camera>() {
        camera.exposure = args.exposure;
        camera.size = UVec2::new(args.size.0, args.size.1);
        camera.post = if args.motion_blur {
            PostStack::new([MotionBlur::default().into(), Tonemap::default().into()])
        } else {
            PostStack::new([Tonemap::default().into()])
        };
    }
    let mut app = Headless::new(world)?;
    let image = app.render_frame(args.frames.saturating_sub(1), animate)?;
    image.save(&args.out)?;
    println!(
        "wrote {} ({}×{}) on {}",
        args.out.display(),
        image.width(),
        image.height(),
        app.renderer.adapter_name()
    );
    Ok(())
}
