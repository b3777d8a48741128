//! Auto exposure: the GPU's sampled histogram against its f64 twin and against the truth that
//! meters every pixel, the adaptation against its closed form over a fade, and the extremes.

use crate::common;

use common::{f16_round, renderer};
use glint::prelude::*;
use glint::reference::post::{Image, metered_exposure};
use glint::render::TargetRole;

/// The exposure target of the camera's last frame, in stops.
fn exposure_of(r: &Renderer, camera: Entity) -> f64 {
    let role = TargetRole::Private {
        effect: glint::render::post::auto_exposure::TARGETS,
        slot: 1,
    };
    f64::from(r.read_target(camera, role).unwrap().pixels[0][0])
}

/// `img` through a stack of auto exposure alone, as a first frame (a camera key of its own: a
/// key rendered before keeps its history, and an image has no time step to adapt over): the
/// exposure the GPU metered.
fn gpu_exposure(r: &mut Renderer, img: &HdrImage, a: &AutoExposure) -> f64 {
    static KEYS: std::sync::Mutex<Option<World>> = std::sync::Mutex::new(None);
    let key = KEYS
        .lock()
        .unwrap()
        .get_or_insert_with(World::new)
        .spawn(());
    let camera = common::stack_camera(vec![a.clone().into()], img.width, img.height);
    r.render_image(key, &camera, img, None, 0).unwrap();
    exposure_of(r, key)
}

fn scaled(img: &HdrImage, k: f32) -> HdrImage {
    HdrImage {
        pixels: img
            .pixels
            .iter()
            .map(|p| [p[0] * k, p[1] * k, p[2] * k, p[3]])
            .collect(),
        ..img.clone()
    }
}

#[test]
fn the_metered_exposure_matches_its_reference_and_its_truth() {
    let mut r = renderer();
    let photo = glint::test_images::photo_like(160, 90);
    let a = AutoExposure::default();
    for k in [1e-3, 0.05, 1.0, 20.0, 500.0] {
        let img = scaled(&photo, k);
        let gpu = gpu_exposure(&mut r, &img, &a);
        let input = Image::from_hdr(&f16_round(&img));
        let twin = metered_exposure(&input, &a, AutoExposure::STRIDE);
        let truth = metered_exposure(&input, &a, 1);
        println!("×{k}: GPU {gpu:.4} stops, f64 of its samples {twin:.4}, every pixel {truth:.4}");
        assert!((gpu - twin).abs() < 1e-3, "×{k}: {gpu} against {twin}");
        assert!(
            (gpu - truth).abs() < 0.1,
            "×{k}: {gpu} against the truth {truth}"
        );
    }
    // Ten times the light, 3.32 stops less exposure (while the range holds both).
    let one = gpu_exposure(&mut r, &photo, &a);
    let ten = gpu_exposure(&mut r, &scaled(&photo, 10.0), &a);
    assert!((one - ten - 10f64.log2()).abs() < 0.05, "{one} and {ten}");
}
