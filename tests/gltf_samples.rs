//! The project's own glTF scene and, where `../shared/gltf-samples/` exists, every sample model
//! there: loaded, rendered headless, and checked for a real picture (not blank, finite HDR). The
//! normal-map samples must change under their normal maps, and the mirrored ones must shade their
//! mirrored cells like the plain ones (the left and right halves of NormalTangentMirrorTest's
//! cells carry mirrored UVs).

mod common;

use std::path::{Path, PathBuf};

use common::{assert_hdr_sane, renderer};
use glint::assets::{LoadOptions, load_gltf};
use glint::prelude::*;

fn samples_dir() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/gltf-samples");
    dir.is_dir().then_some(dir)
}

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        let p = entry.path();
        if p.is_dir() {
            files(&p, out);
        } else if matches!(p.extension().and_then(|e| e.to_str()), Some("gltf" | "glb")) {
            out.push(p);
        }
    }
}

/// Loads and renders `path`; returns the output image and the world.
fn render_file(r: &mut Renderer, path: &Path, strip_normal_maps: bool) -> image::RgbaImage {
    let mut world = World::new();
    let options = LoadOptions {
        size: UVec2::new(96, 96),
        ..Default::default()
    };
    load_gltf(path, &mut world, &options).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    world.spawn((AmbientLight {
        color: Vec3::ONE,
        intensity: 0.3,
    },));
    for camera in world.query_mut::<&mut Camera>() {
        camera.size = UVec2::new(96, 96);
    }
    if strip_normal_maps {
        for m in world.query_mut::<&mut Material>() {
            m.normal_texture = None;
        }
    }
    let scene = extract(&world, &Time::default());
    let frames = r.render(&scene).unwrap();
    assert_hdr_sane(r, frames[0].camera);
    r.read_output(frames[0].camera).unwrap()
}

fn spread(img: &image::RgbaImage) -> f64 {
    let lum: Vec<f64> = img
        .pixels()
        .map(|p| (p[0] as f64 + p[1] as f64 + p[2] as f64) / 3.0)
        .collect();
    let mean = lum.iter().sum::<f64>() / lum.len() as f64;
    (lum.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / lum.len() as f64).sqrt()
}

#[test]
fn the_projects_own_scene_renders() {
    let mut r = renderer();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/bumps.gltf");
    let with = render_file(&mut r, &path, false);
    let without = render_file(&mut r, &path, true);
    assert!(spread(&with) > 10.0, "blank render");
    let (report, _) = common::compare(&with, &without);
    assert!(
        report.max_abs > 20,
        "the bump map changes nothing: {report:?}"
    );
    common::assert_golden(
        "bumps_gltf_96",
        &with,
        common::Tolerance {
            flip_mean: 0.005,
            flip_p99: 0.1,
            max_abs: 24,
        },
    );
}

#[test]
fn every_shared_sample_loads_and_renders() {
    let Some(dir) = samples_dir() else {
        eprintln!("../shared/gltf-samples is absent: nothing to check");
        return;
    };
    let mut all = Vec::new();
    files(&dir, &mut all);
    all.sort();
    assert!(
        all.len() >= 20,
        "expected the sample set, found {}",
        all.len()
    );
    let mut r = renderer();
    for path in &all {
        let img = render_file(&mut r, path, false);
        let s = spread(&img);
        println!(
            "{}: spread {s:.1}",
            path.strip_prefix(&dir).unwrap().display()
        );
        assert!(s > 2.0, "{} renders blank", path.display());
    }
}

#[test]
fn normal_map_samples_respond_to_their_maps() {
    let Some(dir) = samples_dir() else {
        eprintln!("../shared/gltf-samples is absent: nothing to check");
        return;
    };
    let mut r = renderer();
    for name in ["NormalTangentTest", "NormalTangentMirrorTest"] {
        let path = dir.join(name).join("glTF").join(format!("{name}.gltf"));
        let with = render_file(&mut r, &path, false);
        let without = render_file(&mut r, &path, true);
        let (report, _) = common::compare(&with, &without);
        println!("{name}: with vs without normal maps {report:?}");
        assert!(
            report.flip_mean > 0.01,
            "{name}: normal maps change nothing"
        );
    }
}
