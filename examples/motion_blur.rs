//! True motion blur: a spinning wheel, a fast cube and a panning camera, shown without motion
//! blur, with it, and beside the supersampled ground truth (128 sub-frames), left to right.
//!
//!     cargo run --release --example motion_blur -- --headless --frames 8 --size 1280x360 --out motion_blur.png

use clap::Parser;
use glint::label::draw_label;
use glint::prelude::*;
use glint::scenes::{MotionScene, motion_scene};

#[derive(Parser)]
#[command(about = "Glint's motion blur beside no blur and the supersampled ground truth")]
struct Args {
    #[arg(long)]
    headless: bool,
    #[arg(long, default_value_t = 8)]
    frames: u64,
    /// Size of the whole sheet (three panels side by side).
    #[arg(long, default_value = "1281x360", value_parser = glint::parse_size)]
    size: (u32, u32),
    #[arg(long, default_value = "motion_blur.png")]
    out: std::path::PathBuf,
    /// Sub-frames of the ground truth.
    #[arg(long, default_value_t = 128)]
    truth_samples: u32,
}

fn to_rgba(hdr: &HdrImage) -> image::RgbaImage {
    let tonemap = |v: f32| {
        let c = glint::reference::post::tonemap(
            TonemapOperator::AcesFilmic,
            1.0,
            glam::DVec3::splat(v as f64),
        )
        .x;
        (glint::reference::linear_to_srgb(c) * 255.0).round() as u8
    };
    image::RgbaImage::from_fn(hdr.width, hdr.height, |x, y| {
        let p = hdr.get(x, y);
        image::Rgba([tonemap(p[0]), tonemap(p[1]), tonemap(p[2]), 255])
    })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let args = Args::parse();
    if !args.headless {
        println!("glint: windows come with the app; rendering headless instead.");
    }
    let (w, h) = ((args.size.0 / 3).max(1), args.size.1.max(1));
    let mut world = World::new();
    let camera = motion_scene(&mut world, MotionScene::SpinningWheel, w, h);
    // A fast cube crossing in front, and the camera panning slowly.
    world.spawn((
        Transform::from_translation(Vec3::new(-3.0, -1.2, -4.0)),
        Mesh::new(MeshData::cube()),
        Material {
            ambient: 1.0,
            specular_strength: 0.0,
            ..Material::color(Vec3::new(1.0, 0.85, 0.2))
        },
        LinearMotion {
            origin: Vec3::new(-3.0, -1.2, -4.0),
            velocity: Vec3::new(18.0, 0.0, 0.0),
        },
    ));
    world.insert_one(camera, Spin::new(Vec3::Y, 0.8))?;
    let mut app = Headless::new(world)?;
    // The sharp frame is read as HDR scene colour.
    app.renderer.set_scene_color_readable(true);
    println!("adapter: {}", app.renderer.adapter_name());
    let last = args.frames.max(1);
    while app.time.frame < last {
        app.step(animate);
    }
    let scene = app.snapshot();
    let sharp = {
        let f = app.renderer.render(&scene)?;
        app.renderer.read_scene_color(f[0].camera)?
    };
    let truth =
        glint::ground_truth::motion_blur(&mut app.renderer, &scene, 0, 1.0, args.truth_samples)?;
    app.world.get::<&mut Camera>(camera)?.post = PostStack::new([MotionBlur {
        shutter_angle: 1.0,
        samples: 24,
        max_radius: 64.0,
        ..Default::default()
    }
    .into()]);
    let f = app.render()?;
    let blurred = app
        .renderer
        .read_target(camera, f[0].plan.final_hdr_target())?;
    let mut sheet = image::RgbaImage::new(w * 3, h);
    let scale = if h >= 240 { 2 } else { 1 };
    for (i, (name, img)) in [
        ("no motion blur", &sharp),
        ("motion blur, 24 samples", &blurred),
        ("ground truth, sub-frames", &truth),
    ]
    .into_iter()
    .enumerate()
    {
        image::imageops::replace(&mut sheet, &to_rgba(img), (i as u32 * w) as i64, 0);
        draw_label(&mut sheet, (i as u32 * w) as i32 + 4, 4, name, scale);
    }
    sheet.save(&args.out)?;
    println!("{}", f[0].plan);
    println!("wrote frame {last} to {}", args.out.display());
    Ok(())
}
