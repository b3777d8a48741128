//! Benchmark scene A (see `glint::scenes::scene_a`): renders warm-up frames, then times each
//! frame to GPU completion and prints the adapter, mean and median ms per frame, and the GPU time
//! of each pass from timestamp queries where the adapter offers them.
//!
//!     cargo run --release --example scene_a -- --variant plain

use std::time::Instant;

use clap::{Parser, ValueEnum};
use glint::prelude::*;

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Variant {
    /// The lit pass and the output pass (tonemap only).
    Plain,
    /// Bloom + motion blur + depth of field (focus 14) + tonemap, as far as those effects exist.
    Full,
}

#[derive(Parser)]
#[command(about = "Benchmark scene A: 100 spinning cubes, 8 point lights, 1280×720")]
struct Args {
    #[arg(long, value_enum, default_value_t = Variant::Plain)]
    variant: Variant,
    #[arg(long, default_value_t = 20)]
    warmup: u64,
    #[arg(long, default_value_t = 200)]
    frames: u64,
    /// Output size (the benchmark is defined at 1280x720).
    #[arg(long, default_value = "1280x720", value_parser = glint::parse_size)]
    size: (u32, u32),
    /// Also write the last frame here.
    #[arg(long)]
    out: Option<std::path::PathBuf>,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let args = Args::parse();
    let mut world = World::new();
    let camera = glint::scenes::scene_a(&mut world, args.size.0, args.size.1);
    glint::scenes::apply_scene_a_variant(&mut world, camera, args.variant == Variant::Full);
    let mut app = Headless::new(world)?;
    let timed = app.renderer.set_gpu_timing(true);
    println!("adapter: {}", app.renderer.adapter_name());
    println!(
        "variant: {:?}, {}×{}, warm-up {}, frames {}",
        args.variant, args.size.0, args.size.1, args.warmup, args.frames
    );

    let mut cpu_ms = Vec::new();
    let mut pass_ms: Vec<(&'static str, f64)> = Vec::new();
    for i in 0..args.warmup + args.frames {
        app.step(animate);
        let start = Instant::now();
        let frames = app.render()?;
        app.renderer.wait_idle();
        let elapsed = start.elapsed().as_secs_f64() * 1e3;
        if i >= args.warmup {
            cpu_ms.push(elapsed);
            for t in &frames[0].timings {
                match pass_ms.iter_mut().find(|(name, _)| *name == t.pass) {
                    Some((_, sum)) => *sum += t.gpu_ms,
                    None => pass_ms.push((t.pass, t.gpu_ms)),
                }
            }
        }
        if i == 0 {
            println!("{}", frames[0].plan);
        }
    }
    let n = cpu_ms.len().max(1) as f64;
    let mean = cpu_ms.iter().sum::<f64>() / n;
    let mut sorted = cpu_ms.clone();
    sorted.sort_by(f64::total_cmp);
    let median = sorted.get(sorted.len() / 2).copied().unwrap_or(0.0);
    println!("frame (submit → GPU done): mean {mean:.2} ms, median {median:.2} ms");
    if timed {
        for (pass, sum) in &pass_ms {
            println!("  GPU {pass:<10} mean {:.2} ms", sum / n);
        }
    }
    if let Some(out) = &args.out {
        let frames = app.render()?;
        app.renderer.read_output(frames[0].camera)?.save(out)?;
        println!("wrote {}", out.display());
    }
    Ok(())
}
