//! Brute-force ground truths that need the renderer itself: many renders averaged in f64.
//! They take the same inputs as the GPU effects (a `RenderScene`) and return linear HDR.

use glam::{DVec2, DVec3};
use glint_render::{RenderError, Renderer};
use glint_scene::post::DepthOfField;
use glint_scene::{HdrImage, PostStack, RenderScene};

/// Points on the unit disc (Vogel's golden-angle spiral): an even, deterministic spread.
pub fn disc_samples(n: u32) -> Vec<DVec2> {
    (0..n.max(1))
        .map(|i| {
            let r = ((i as f64 + 0.5) / n.max(1) as f64).sqrt();
            let a = i as f64 * 2.399_963_229_728_653;
            DVec2::new(a.cos(), a.sin()) * r
        })
        .collect()
}

/// Averages `samples` renders of `scene` through camera `camera_index` seen from points spread
/// over a thin lens of diameter `dof.aperture` focused at `dof.focus_distance`: each render moves
/// the camera across the lens and shears the frustum so the focus plane stays fixed. This is what
/// depth of field approximates. Returns linear HDR (× the camera's exposure, before its stack).
pub fn thin_lens(
    renderer: &mut Renderer,
    scene: &RenderScene,
    camera_index: usize,
    dof: &DepthOfField,
    samples: u32,
) -> Result<HdrImage, RenderError> {
    let base = scene
        .cameras
        .get(camera_index)
        .ok_or(RenderError::NoCamera)?
        .clone();
    let (w, h) = (base.camera.size.x, base.camera.size.y);
    let tan = (base.camera.fov_y as f64 * 0.5).tan();
    let aspect = base.camera.aspect();
    let focus = dof.focus_distance.max(1e-4) as f64;
    let mut sum = vec![[0.0f64; 4]; (w * h) as usize];
    let points = disc_samples(samples);
    for p in &points {
        let offset = *p * (dof.aperture as f64 * 0.5);
        let mut view = base.clone();
        view.camera.post = PostStack::default();
        view.position = base.position + base.rotation * DVec3::new(offset.x, offset.y, 0.0);
        view.prev_position = view.position;
        // A point on the focus plane keeps its image position: shift NDC by offset / (F tan).
        view.lens_shift = DVec2::new(offset.x / (focus * tan * aspect), offset.y / (focus * tan));
        let single = RenderScene {
            cameras: vec![view],
            ..scene.clone()
        };
        let frames = renderer.render(&single)?;
        let hdr = renderer.read_scene_color(frames[0].camera)?;
        for (acc, px) in sum.iter_mut().zip(&hdr.pixels) {
            for c in 0..4 {
                acc[c] += px[c] as f64;
            }
        }
    }
    let n = points.len() as f64;
    Ok(HdrImage {
        width: w,
        height: h,
        pixels: sum.iter().map(|p| p.map(|v| (v / n) as f32)).collect(),
    })
}
