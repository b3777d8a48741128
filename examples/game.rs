//! Arena: Enter starts; dodge the glowing projectiles (WASD), score by letting them fly past;
//! 50 points win, five hits and it is over (R restarts). The HUD shows score and health.
//! F1 inspector, F2 vsync, F12 screenshot.
//!
//!     cargo run --release --example game
//!     cargo run --release --example game -- --headless --frames 300 --size 640x360 --out game.png

use clap::Parser;
use glint::app::demos::arena;

#[derive(Parser)]
#[command(about = "Glint arena: a small dodging game")]
struct Args {
    #[command(flatten)]
    options: glint::app::Options,
    /// Drive the player from the built-in input script (always on when headless).
    #[arg(long)]
    script: bool,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let args = Args::parse();
    let mut app = arena::app(args.options, args.script);
    if app.options.headless {
        let frames = app.options.frames.unwrap_or(300);
        let image = app.run_headless(frames)?;
        let out = app.options.out.clone().unwrap_or_else(|| "game.png".into());
        image.save(&out)?;
        if let Some(state) = arena::state(&app.world) {
            println!(
                "arena after {frames} frames: score {}, health {}/{}, {:?}",
                state.score,
                state.health,
                arena::MAX_HEALTH,
                state.state
            );
        }
        println!("wrote frame {} to {}", app.time.frame, out.display());
        return Ok(());
    }
    app.run()?;
    Ok(())
}
