//! Loads any .gltf / .glb file into a world and renders it headless, lit as glTF viewers light
//! a model (a camera is added where the file has none).
//!
//!     cargo run --release --example gltf_viewer -- assets/scenes/bumps.gltf --headless --size 800x600 --out bumps.png
//!
//! Models are lit by a neutral studio (`--environment studio`, the default), the project's sky
//! (`--environment sky`), an `.hdr` file (`--environment FILE.hdr`), or a sun and a constant
//! ambient light (`--environment none`). Under an environment nothing else lights the model
//! unless `--sun` adds the loader's default sun; the environment's intensity makes a white
//! surface facing up reflect 0.8 (`glint::viewer`), and the curve is PBR Neutral, as in the
//! Khronos glTF Sample Viewer (`--tonemap` picks another). `--ambient-occlusion [R]` adds
//! screen-space ambient occlusion.
//!
//! A file's animation plays on the fixed 60 Hz step: `--frames N` renders frame N, the world
//! after N steps, exactly N/60 s into the clip (frame 0, the default: the file as loaded;
//! `--clip` picks another clip of the file).

use clap::Parser;
use glint::assets::{LoadOptions, load_gltf};
use glint::prelude::*;
use glint::viewer::{ViewerEnvironment, ViewerLighting};

#[derive(Parser)]
#[command(about = "Render a glTF 2.0 file with Glint")]
struct Args {
    /// The .gltf or .glb file.
    path: std::path::PathBuf,
    #[arg(long)]
    headless: bool,
    /// Render frame N, after N fixed steps: the file's animation at N / 60 s (0: as loaded).
    #[arg(long, default_value_t = 0)]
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
    /// Light from around: `studio` (a neutral grey studio, the default), `sky` (the project's
    /// own), `none` (a sun and a constant ambient instead), or an equirectangular Radiance
    /// `.hdr` file.
    #[arg(long, default_value = "studio")]
    environment: String,
    /// The environment's intensity (default: a white surface facing up reflects 0.8).
    #[arg(long)]
    environment_intensity: Option<f32>,
    /// Keep the loader's sun under an environment too (where the file has no light).
    #[arg(long)]
    sun: bool,
    /// The tonemapping curve: none, reinhard, reinhard-extended, aces, pbr-neutral, agx.
    #[arg(long, default_value = "pbr-neutral", value_parser = tonemap_curve)]
    tonemap: TonemapOperator,
    /// Screen-space ambient occlusion (GTAO) of the light from around, of radius R in the
    /// model's units (without R: a tenth of the model's bounding radius).
    #[arg(long, value_name = "R", num_args = 0..=1, default_missing_value = "auto")]
    ambient_occlusion: Option<String>,
}

fn tonemap_curve(name: &str) -> Result<TonemapOperator, String> {
    TonemapOperator::from_name(name).ok_or_else(|| {
        let names: Vec<&str> = TonemapOperator::ALL.iter().map(|op| op.name()).collect();
        format!("no curve \"{name}\"; one of {}", names.join(", "))
    })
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
    let environment = match args.environment.as_str() {
        "none" => ViewerEnvironment::Ambient,
        "studio" => ViewerEnvironment::Studio,
        "sky" => ViewerEnvironment::Sky,
        file => match glint::assets::load_environment(file) {
            Ok(map) => ViewerEnvironment::Map(map),
            Err(e) => {
                eprintln!("glint: {e}");
                std::process::exit(1);
            }
        },
    };
    let lighting = ViewerLighting {
        environment,
        sun: args.sun,
        intensity: args.environment_intensity,
        tonemap: args.tonemap,
    };
    if let Some(intensity) = lighting.apply(&mut world, loaded.default_light) {
        println!(
            "environment {} at intensity {intensity:.3}",
            args.environment
        );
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
    let occlusion = match args.ambient_occlusion.as_deref() {
        None => None,
        Some("auto") => {
            let radius = loaded
                .bounds
                .map_or(1.0, |(lo, hi)| 0.05 * (hi - lo).length());
            Some(AmbientOcclusion::default().with_radius(radius))
        }
        Some(r) => match r.parse::<f32>() {
            Ok(radius) if radius.is_finite() && radius >= 0.0 => {
                Some(AmbientOcclusion::default().with_radius(radius))
            }
            _ => {
                eprintln!("glint: --ambient-occlusion takes a radius of 0 or more, not {r:?}");
                std::process::exit(2);
            }
        },
    };
    if let Some(ao) = occlusion {
        println!("ambient occlusion of radius {:.3}", ao.radius());
    }
    for camera in world.query_mut::<&mut Camera>() {
        camera.ambient_occlusion = occlusion;
        camera.exposure = args.exposure;
        camera.size = UVec2::new(args.size.0, args.size.1);
        if args.motion_blur {
            camera.post.effects.insert(0, MotionBlur::default().into());
        }
    }
    let mut app = Headless::new(world)?;
    let image = app.render_frame(args.frames, animate)?;
    image.save(&args.out)?;
    println!(
        "wrote frame {} to {} ({}×{}) on {}",
        app.time.frame,
        args.out.display(),
        image.width(),
        image.height(),
        app.renderer.adapter_name()
    );
    Ok(())
}
