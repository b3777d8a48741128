//! A scene graph under motion blur: a cart whose wheels roll (each wheel a child of the cart,
//! each spoke a child of its wheel). Only the cart moves in world space by itself; the wheels'
//! blur is the sum of its motion and their spin, so their tops streak twice as far as the body
//! and their lowest points stay sharp against the ground. It drives round: leaving on the
//! right, it is teleported back to the left. Drag to orbit in the window; F1 opens the inspector.
//!
//!     cargo run --release --example cart
//!     cargo run --release --example cart -- --headless --frames 30 --size 640x360 --out cart.png

use clap::Parser;
use glint::app::{App, Options, OrbitController, camera_controllers};
use glint::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let mut options = Options::parse();
    if options.headless && options.out.is_none() {
        options.out = Some("cart.png".into());
    }
    let mut world = World::new();
    let camera = glint::scenes::cart(&mut world, options.size.0, options.size.1);
    if let Ok(mut cam) = world.get::<&mut Camera>(camera) {
        cam.msaa = 4;
        cam.post = PostStack::new([
            MotionBlur {
                shutter_angle: 1.0,
                samples: 24,
                ..Default::default()
            }
            .into(),
            Tonemap {
                operator: TonemapOperator::AcesFilmic,
                ..Default::default()
            }
            .into(),
        ]);
    }
    if !options.headless {
        // The scene's own view, as an orbit: 3.66 units from the cart's height, 0.18 rad up.
        let orbit = OrbitController {
            target: Vec3::new(0.0, 0.25, 0.0),
            distance: 3.66,
            pitch: 0.18,
            ..Default::default()
        };
        world.insert_one(camera, orbit)?;
    }
    App::new(world)
        .with_title("Glint: cart")
        .with_options(options)
        .add_system(|world, time, _input| {
            animate(world, time);
            drive_round(world);
        })
        .add_system(camera_controllers)
        .run()?;
    Ok(())
}

/// Once the cart has left the picture on the right, it comes back in on the left: its root
/// jumps back 8 units, marked `Teleported`, so neither it nor its wheels streak across the frame
/// (the marker teleports the whole subtree).
fn drive_round(world: &mut World) {
    let mut wrapped = Vec::new();
    for (entity, transform, motion) in
        world.query_mut::<(Entity, &mut Transform, &mut LinearMotion)>()
    {
        if transform.translation.x > 4.0 {
            motion.origin.x -= 8.0;
            transform.translation.x -= 8.0;
            wrapped.push(entity);
        }
    }
    for entity in wrapped {
        let _ = world.insert_one(entity, Teleported);
    }
}
