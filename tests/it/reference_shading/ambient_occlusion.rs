//! Ambient occlusion (GTAO) against the truth: rays against the scene's triangles, and the
//! exact horizon integral over the same depth buffer.

use glint::ground_truth::{OcclusionTruth, gpu_occlusion};
use glint::prelude::*;
use glint::reference::render_reference_occluded;
use glint::scenes::occlusion_corner;

use crate::common::renderer;

/// Renders the corner scene with `ao` at `width × height`; returns the renderer, the scene and
/// the camera's frame.
fn render_corner(
    ao: Option<AmbientOcclusion>,
    width: u32,
    height: u32,
) -> (Renderer, RenderScene, Frame) {
    let mut world = World::new();
    occlusion_corner(&mut world, ao, width, height);
    let scene = extract(&world, &Time::default());
    let mut r = renderer();
    let frame = r.render(&scene).expect("render").remove(0);
    (r, scene, frame)
}

fn grey(v: &[f32], size: UVec2) -> image::RgbaImage {
    image::RgbaImage::from_fn(size.x, size.y, |x, y| {
        let c = (v[(y * size.x + x) as usize].clamp(0.0, 1.0) * 255.0).round() as u8;
        image::Rgba([c, c, c, 255])
    })
}

/// A plane alone, seen from `eye`, with `ao`: its occlusion as the lit pass reads it, at the
/// pixels of the plane 3 or more from its far edge.
fn plane_occlusion(ao: AmbientOcclusion, eye: Vec3, size: UVec2) -> Vec<f64> {
    let mut world = World::new();
    let camera = world.spawn((
        Camera {
            far: 500.0,
            ambient_occlusion: Some(ao),
            ..Camera::default().with_size(size.x, size.y)
        },
        Transform::looking_at(eye, Vec3::ZERO, Vec3::Y),
    ));
    world.spawn((
        Transform::IDENTITY,
        Mesh::new(MeshData::plane(400.0, 1)),
        Material::default(),
    ));
    world.spawn((AmbientLight::default(),));
    let scene = extract(&world, &Time::default());
    let mut r = renderer();
    r.render(&scene).unwrap();
    let ao = gpu_occlusion(&r, camera, size).unwrap();
    // The plane's own pixels, away from its far edge (a silhouette against the background).
    let depth = r.read_prepass_depth(camera).unwrap();
    let (w, h) = (size.x as i32, size.y as i32);
    let covered =
        |x: i32, y: i32| depth[(y.clamp(0, h - 1) * w + x.clamp(0, w - 1)) as usize] > 0.0;
    (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .filter(|&(x, y)| (-2..=2).all(|d| covered(x + d, y) && covered(x, y + d)))
        .map(|(x, y)| ao[(y * w + x) as usize])
        .collect()
}

/// The occlusion images of a failed comparison, in target/golden-failures: the GPU's, the
/// exact horizon integral's, the rays'.
fn save_occlusion(name: &str, truth: &OcclusionTruth, size: UVec2) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/golden-failures");
    std::fs::create_dir_all(&dir).unwrap();
    let f = |v: &[Option<f64>]| {
        v.iter()
            .map(|t| t.unwrap_or(1.0) as f32)
            .collect::<Vec<_>>()
    };
    let gpu: Vec<f32> = truth.gpu.iter().map(|&v| v as f32).collect();
    for (what, v) in [
        ("gpu", gpu),
        ("horizon", f(&truth.horizon)),
        ("rays", f(&truth.rays)),
    ] {
        grey(&v, size)
            .save(dir.join(format!("{name}_{what}.png")))
            .unwrap();
    }
}

/// At the default settings, on the corner (a crease, a sphere in a corner, a cube on the floor,
/// a thin pole): the GPU against the exact horizon integral over its own depth (what its
/// sampling, half resolution and denoise add) and both against the rays (what screen space
/// cannot see). Bounds: measured on lavapipe plus about a fifth.
#[test]
fn gtao_against_the_horizon_integral_and_the_rays() {
    let size = UVec2::new(192, 108);
    let (r, scene, _) = render_corner(Some(AmbientOcclusion::default()), size.x, size.y);
    let truth = OcclusionTruth::of(&r, &scene, 12).unwrap();
    let e = truth.error();
    println!("{e:?}");
    let ok = e.occluded > 2000
        && e.gpu_horizon <= GPU_HORIZON_BOUND
        && e.horizon_rays <= HORIZON_RAYS_BOUND
        && e.gpu_rays <= GPU_RAYS_BOUND;
    if !ok {
        save_occlusion("ao_corner", &truth, size);
    }
    assert!(ok, "{e:?} (images in target/golden-failures)");
}

const GPU_HORIZON_BOUND: f64 = 0.097;
const HORIZON_RAYS_BOUND: f64 = 0.085;
const GPU_RAYS_BOUND: f64 = 0.14;

/// The lit pass darkens exactly the light from around by the occlusion it reads: the GPU frame
/// against the f64 reference shaded with the GPU's own occlusion, every interior pixel.
#[test]
fn occlusion_darkens_the_light_from_around_as_the_reference_does() {
    let size = UVec2::new(128, 72);
    let (r, scene, frame) = render_corner(Some(AmbientOcclusion::default()), size.x, size.y);
    let ao: Vec<Option<f64>> = gpu_occlusion(&r, frame.camera, size)
        .unwrap()
        .into_iter()
        .map(Some)
        .collect();
    let hdr = r.read_scene_color(frame.camera).unwrap();
    let (reference, hits) = render_reference_occluded(&scene, &scene.cameras[0], Some(&ao));
    let (mut worst, mut compared, mut darkened) = (0.0f64, 0, 0);
    for y in 1..size.y - 1 {
        for x in 1..size.x - 1 {
            let i = (y * size.x + x) as usize;
            let same = |dx: i32, dy: i32| {
                let j = ((y as i32 + dy) as u32 * size.x + (x as i32 + dx) as u32) as usize;
                hits[j].map(|h| h.draw) == hits[i].map(|h| h.draw)
            };
            if hits[i].is_none() || !(-1..=1).all(|d| same(d, 0) && same(0, d)) {
                continue;
            }
            compared += 1;
            darkened += usize::from(ao[i].unwrap() < 0.9);
            for c in 0..3 {
                let (g, want) = (hdr.get(x, y)[c] as f64, reference.get(x, y)[c] as f64);
                worst = worst.max((g - want).abs() / want.max(1e-3));
            }
        }
    }
    assert!(compared > 5000 && darkened > 300, "{compared} {darkened}");
    // f16's rounding (2⁻¹¹), the 8-bit occlusion's (1/510 of the ambient share) and the
    // sampler's bilinear weights, which lavapipe rounds to coarse steps.
    assert!(worst < 0.006, "{worst}");
}

/// Radius 0 is no occlusion: the same plan as none and the same bytes; a frame rendered twice
/// is byte-identical.
#[test]
fn radius_zero_is_off_and_frames_repeat() {
    let off = render_corner(None, 96, 54);
    let zero = render_corner(Some(AmbientOcclusion::default().with_radius(0.0)), 96, 54);
    assert_eq!(off.2.plan.key, zero.2.plan.key);
    assert!(
        off.2
            .plan
            .target(glint::render::TargetRole::Occlusion)
            .is_none()
    );
    let bytes = |(r, _, f): &(Renderer, RenderScene, Frame)| r.read_output(f.camera).unwrap();
    assert_eq!(bytes(&off), bytes(&zero));
    let (mut r, scene, frame) = render_corner(Some(AmbientOcclusion::default()), 96, 54);
    let first = r.read_output(frame.camera).unwrap();
    assert_ne!(first, bytes(&off), "occlusion changes nothing");
    r.render(&scene).unwrap();
    assert_eq!(first, r.read_output(frame.camera).unwrap());
}

/// A plane seen at grazing angles occludes nothing of itself (no banding), at either resolution.
#[test]
fn a_plane_at_grazing_angles_does_not_occlude_itself() {
    for half in [true, false] {
        for eye in [Vec3::new(0.0, 1.0, 6.0), Vec3::new(0.0, 0.15, 8.0)] {
            let ao = AmbientOcclusion::default().with_half_resolution(half);
            let mut v = plane_occlusion(ao, eye, UVec2::new(160, 90));
            v.sort_by(f64::total_cmp);
            let mean = v.iter().sum::<f64>() / v.len() as f64;
            let (least, p1) = (v[0], v[v.len() / 100]);
            // Measured: isolated texels to 0.94 at half resolution, the 1st percentile 0.996 or above.
            assert!(
                v.len() > 5000 && least > 0.9 && p1 > 0.99 && mean > 0.998,
                "half {half}, eye {eye}: least {least}, 1st percentile {p1}, mean {mean}"
            );
        }
    }
}

/// A thin pole 3 radii in front of a wall: nothing of the wall is within the radius, so the
/// truth is no occlusion there; the GPU's may darken the wall only within 2 pixels of the
/// pole's silhouette (half resolution's bilinear read and the denoise's block).
#[test]
fn a_pole_in_front_of_a_wall_leaves_no_wide_halo() {
    let size = UVec2::new(160, 90);
    let mut world = World::new();
    let camera = world.spawn((
        Camera {
            ambient_occlusion: Some(AmbientOcclusion::default()),
            ..Camera::default().with_size(size.x, size.y)
        },
        Transform::looking_at(Vec3::new(0.0, 0.0, 6.0), Vec3::ZERO, Vec3::Y),
    ));
    world.spawn((
        Transform::from_translation(Vec3::new(0.0, 0.0, -3.0))
            .with_rotation(Quat::from_rotation_x(std::f32::consts::FRAC_PI_2)),
        Mesh::new(MeshData::plane(40.0, 1)),
        Material::default(),
    ));
    world.spawn((
        Transform::IDENTITY.with_scale(Vec3::new(0.05, 10.0, 0.05)),
        Mesh::new(MeshData::cube()),
        Material::default(),
    ));
    world.spawn((AmbientLight::default(),));
    let scene = extract(&world, &Time::default());
    let mut r = renderer();
    r.render(&scene).unwrap();
    let ao = gpu_occlusion(&r, camera, size).unwrap();
    let depth = r.read_prepass_depth(camera).unwrap();
    // The pole's pixels are the nearer ones (reverse-Z: larger).
    let pole = |x: i32, y: u32| {
        x >= 0 && x < size.x as i32 && depth[(y * size.x + x as u32) as usize] > 0.05
    };
    let mut worst = (0.0f64, 0);
    for y in 0..size.y {
        for x in 0..size.x as i32 {
            let distance = (0..=size.x as i32).find(|d| pole(x - d, y) || pole(x + d, y));
            if pole(x, y) || distance.is_some_and(|d| d <= 2) {
                continue;
            }
            let dark = 1.0 - ao[(y * size.x + x as u32) as usize];
            if dark > worst.0 {
                worst = (dark, distance.unwrap_or(0));
            }
        }
    }
    assert!(
        worst.0 < 0.02,
        "the wall darkens by {} at {} px from the pole",
        worst.0,
        worst.1
    );
}

/// Extremes: a radius of 10⁴, a scene 10⁵ from the origin, geometry at the near plane, a far
/// plane of f32::MAX, a 1 × 1 camera: finite frames, occlusion in [0, 1]; 0 × 0 is refused.
#[test]
fn occlusion_extremes_stay_finite() {
    let check = |world: &World, what: &str| {
        let scene = extract(world, &Time::default());
        let mut r = renderer();
        let frame = r.render(&scene).unwrap().remove(0);
        let size = scene.cameras[0].camera.size;
        let ao = gpu_occlusion(&r, frame.camera, size).unwrap();
        assert!(ao.iter().all(|v| (0.0..=1.0).contains(v)), "{what}: {ao:?}");
        let hdr = r.read_scene_color(frame.camera).unwrap();
        assert!(
            hdr.pixels.iter().flatten().all(|v| v.is_finite()),
            "{what}: a non-finite pixel"
        );
        ao
    };
    let corner = |ao: AmbientOcclusion, offset: Vec3, camera: Option<Camera>| {
        let mut world = World::new();
        let cam = occlusion_corner(&mut world, Some(ao), 64, 36);
        for t in world.query_mut::<&mut Transform>() {
            t.translation += offset;
        }
        if let Some(c) = camera {
            *world.get::<&mut Camera>(cam).unwrap() = c;
        }
        world
    };
    let base = AmbientOcclusion::default();
    let near = check(&corner(base, Vec3::ZERO, None), "the corner");
    check(
        &corner(base.with_radius(1e4), Vec3::ZERO, None),
        "a radius of 10⁴",
    );
    // At 10⁵ the snapshot is camera-relative: the occlusion is the one at the origin.
    let far = check(&corner(base, Vec3::splat(1e5), None), "10⁵ from the origin");
    let apart = near
        .iter()
        .zip(&far)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(apart < 0.05, "at 10⁵ the occlusion moves by {apart}");
    let camera = |near: f32, far: f32, size: u32| Camera {
        near,
        far,
        ambient_occlusion: Some(base),
        ..Camera::default().with_size(size, size)
    };
    check(
        &corner(base, Vec3::ZERO, Some(camera(2.0, 100.0, 48))),
        "geometry cut by the near plane",
    );
    check(
        &corner(base, Vec3::ZERO, Some(camera(0.1, f32::MAX, 48))),
        "a far plane of f32::MAX",
    );
    check(
        &corner(base, Vec3::ZERO, Some(camera(0.1, 100.0, 1))),
        "a 1 × 1 camera",
    );
    let zero = corner(base, Vec3::ZERO, Some(camera(0.1, 100.0, 0)));
    let mut r = renderer();
    assert!(matches!(
        r.render(&extract(&zero, &Time::default())),
        Err(RenderError::ZeroSize { .. })
    ));
}
