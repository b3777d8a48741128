//! Two cameras with different post stacks: the main view (bloom, ACES, vignette; drag to orbit,
//! scroll to zoom) and a greyscale top view picture-in-picture.
//!
//!     cargo run --release --example split_screen
//!     cargo run --release --example split_screen -- --headless --frames 60 --size 640x360 --out split.png

use clap::Parser;
use glint::app::{Options, demos::split};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let mut options = Options::parse();
    if options.headless && options.out.is_none() {
        options.out = Some("split_screen.png".into());
    }
    split::app(options).run()?;
    Ok(())
}
