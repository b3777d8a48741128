//! Many lights: 2,048 moving lamps over a 40 × 40 m floor, each a point light of range 1.5 with
//! a glowing bulb, seen from above with bloom. Each fragment shades only the lamps whose range
//! reaches its cluster of the view (`docs/lights.md`), so the frame costs about what a handful
//! of lights would; `--every-light` makes every fragment loop over all of them instead, for
//! comparison (the same picture, far slower).
//!
//!     cargo run --release --example lamps
//!     cargo run --release --example lamps -- --headless --frames 60 --size 1280x720 --out lamps.png

use clap::Parser;
use glint::app::{App, Options};
use glint::prelude::*;
use glint::scene::post::{Bloom, Tonemap};
use glint::scenes::{Lamps, lamp_floor};

#[derive(Parser)]
#[command(about = "2,048 moving lamps over a floor, culled per cluster of the view")]
struct Args {
    #[command(flatten)]
    options: Options,
    /// How many lamps.
    #[arg(long, default_value_t = 2048)]
    lamps: usize,
    /// Every fragment loops over every lamp (no clusters).
    #[arg(long)]
    every_light: bool,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let mut args = Args::parse();
    if args.options.headless && args.options.out.is_none() {
        args.options.out = Some("lamps.png".into());
    }
    let (w, h) = args.options.size;
    let mut world = World::new();
    let lamps = Lamps {
        count: args.lamps,
        range: 1.5,
        moving: true,
        bulbs: true,
    };
    let camera = lamp_floor(&mut world, lamps, w, h);
    if let Ok(mut cam) = world.get::<&mut Camera>(camera) {
        cam.post = PostStack::new([Bloom::default().into(), Tonemap::default().into()]);
    }
    let every_light = args.every_light;
    App::new(world)
        .with_title("Glint: 2,048 moving lamps (F1 inspector)")
        .with_options(args.options)
        .add_system(|world, time, _| animate(world, time))
        .with_renderer_setup(move |renderer| {
            if every_light {
                renderer.set_light_clusters(None);
            }
        })
        .run()?;
    Ok(())
}
