//! The renderer's bookkeeping: uploads happen once, despawned things free their GPU resources,
//! the frame plan is built once for a steady scene and prints as a table, winding flips for
//! mirrored models, several cameras render to their own targets, passes can be timed, and a
//! per-pixel stack closes the frame in the lit pass.

use crate::common;

use common::renderer;
use glint::prelude::*;
use glint::render::{PassKind, TargetRole};

fn scene_with_cubes(n: usize) -> (World, Entity, Vec<Entity>) {
    let mut world = World::new();
    let cam = world.spawn((
        Camera::default().with_size(64, 48),
        Transform::looking_at(Vec3::new(0.0, 3.0, 6.0), Vec3::ZERO, Vec3::Y),
    ));
    let cube = Mesh::new(MeshData::cube());
    let cubes = (0..n)
        .map(|i| {
            world.spawn((
                Transform::from_translation(Vec3::new(i as f32 - n as f32 / 2.0, 0.0, 0.0)),
                cube.clone(),
                Material::color(Vec3::new(0.2 * i as f32, 0.5, 0.5)),
            ))
        })
        .collect();
    world.spawn((DirectionalLight::default(),));
    (world, cam, cubes)
}

#[test]
fn meshes_upload_once_and_free_on_despawn() {
    let (mut world, _, cubes) = scene_with_cubes(3);
    let sphere = world.spawn((
        Transform::from_translation(Vec3::Y * 2.0),
        Mesh::new(MeshData::uv_sphere(0.5, 12, 6)),
        Material::default(),
    ));
    let mut r = renderer();
    let time = Time::default();
    r.render(&extract(&world, &time)).unwrap();
    // Three cubes share one mesh; the sphere is the second. Four distinct materials.
    assert_eq!(r.stats().meshes, 2);
    assert_eq!(r.stats().materials, 4);
    world.despawn(sphere).unwrap();
    r.render(&extract(&world, &time)).unwrap();
    assert_eq!(r.stats().meshes, 1);
    for e in cubes {
        world.despawn(e).unwrap();
    }
    r.render(&extract(&world, &time)).unwrap();
    assert_eq!(r.stats().meshes, 0);
}

#[test]
fn a_steady_scene_builds_its_plan_once() {
    let (mut world, cam, _) = scene_with_cubes(4);
    let mut r = renderer();
    let mut time = Time::default();
    for _ in 0..5 {
        step(&mut world, &mut time, animate);
        r.render(&extract(&world, &time)).unwrap();
    }
    assert_eq!(r.stats().plans_built, 1);
    assert_eq!(r.stats().lit_pipelines, 1);
    // Resizing the camera rebuilds the plan and its targets.
    world.get::<&mut Camera>(cam).unwrap().size = UVec2::new(32, 32);
    let frames = r.render(&extract(&world, &time)).unwrap();
    assert_eq!(r.stats().plans_built, 2);
    assert_eq!(frames[0].plan.size(), UVec2::new(32, 32));
    assert_eq!(r.read_output(cam).unwrap().dimensions(), (32, 32));
    // Removing the camera frees its state.
    world.despawn(cam).unwrap();
    r.render(&extract(&world, &time)).unwrap();
    assert_eq!(r.stats().cameras, 0);
}

#[test]
fn the_plan_lists_targets_and_passes_and_prints() {
    let (world, _, _) = scene_with_cubes(2);
    let mut r = renderer();
    let frames = r.render(&extract(&world, &Time::default())).unwrap();
    let plan = &frames[0].plan;
    let roles: Vec<_> = plan.targets.iter().map(|t| t.role).collect();
    assert_eq!(
        roles,
        [
            TargetRole::SceneColor,
            TargetRole::SceneDepth,
            TargetRole::Output
        ]
    );
    assert_eq!(plan.passes.len(), 2);
    assert!(matches!(plan.passes[0].kind, PassKind::Lit { .. }));
    assert!(matches!(plan.passes[1].kind, PassKind::Post(_)));
    // 64×48 × (8 + 4 + 4) bytes.
    assert_eq!(plan.total_bytes(), 64 * 48 * 16);
    let table = plan.to_string();
    println!("{table}");
    for needle in [
        "FramePlan 64×48",
        "scene colour",
        "Rgba16Float",
        "Depth32Float",
        "lit",
        "output",
        "48.0 KiB",
    ] {
        assert!(table.contains(needle), "{needle:?} missing from\n{table}");
    }
}

#[test]
fn mirrored_models_keep_outward_normals_and_winding() {
    // A cube mirrored in X is the same cube: same picture, drawn through the mirrored variant.
    let render = |scale: Vec3| {
        let mut world = World::new();
        let cam = world.spawn((
            Camera::default().with_size(64, 64),
            Transform::looking_at(Vec3::new(2.0, 2.0, 3.0), Vec3::ZERO, Vec3::Y),
        ));
        world.spawn((
            Transform::IDENTITY.with_scale(scale),
            Mesh::new(MeshData::cube()),
            Material::default(),
        ));
        world.spawn((DirectionalLight {
            direction: Vec3::new(-1.0, -2.0, -0.5),
            ..Default::default()
        },));
        let mut r = renderer();
        let frames = r.render(&extract(&world, &Time::default())).unwrap();
        let variants = match &frames[0].plan.passes[0].kind {
            PassKind::Lit { variants, .. } => {
                variants.iter().map(|v| v.mirrored).collect::<Vec<_>>()
            }
            _ => unreachable!(),
        };
        (r.read_output(cam).unwrap(), variants)
    };
    let (plain, v1) = render(Vec3::ONE);
    let (mirrored, v2) = render(Vec3::new(-1.0, 1.0, 1.0));
    assert_eq!((v1, v2), (vec![false], vec![true]));
    let (report, _) = common::compare(&plain, &mirrored);
    assert!(report.max_abs <= 1, "mirrored cube differs: {report:?}");
    // Both show the cube, not only the clear colour (the corner pixel is clear).
    let clear = *plain.get_pixel(0, 0);
    let covered = plain.pixels().filter(|p| **p != clear).count();
    assert!(covered > 300, "only {covered} pixels show the cube");
}

#[test]
fn each_camera_renders_to_its_own_target() {
    let (mut world, cam_a, _) = scene_with_cubes(3);
    let cam_b = world.spawn((
        Camera {
            order: 1,
            clear_color: Vec3::new(0.5, 0.0, 0.0),
            ..Camera::default().with_size(20, 10)
        },
        Transform::looking_at(Vec3::new(0.0, 8.0, 0.1), Vec3::ZERO, Vec3::Y),
    ));
    let mut r = renderer();
    let frames = r.render(&extract(&world, &Time::default())).unwrap();
    assert_eq!(
        frames.iter().map(|f| f.camera).collect::<Vec<_>>(),
        vec![cam_a, cam_b]
    );
    let a = r.read_output(cam_a).unwrap();
    let b = r.read_output(cam_b).unwrap();
    assert_eq!((a.dimensions(), b.dimensions()), ((64, 48), (20, 10)));
    // Camera B's red clear shows in its corner; A's corner is its own clear colour.
    assert!(b.get_pixel(0, 0)[0] > 150 && a.get_pixel(0, 0)[0] < 60);
}

#[test]
fn passes_are_timed_on_the_gpu_where_offered() {
    let (world, _, _) = scene_with_cubes(3);
    let mut r = renderer();
    if !r.set_gpu_timing(true) {
        eprintln!(
            "adapter {} has no timestamp queries; nothing to time",
            r.adapter_name()
        );
        return;
    }
    let frames = r.render(&extract(&world, &Time::default())).unwrap();
    let names: Vec<_> = frames[0].timings.iter().map(|t| t.pass).collect();
    assert_eq!(names, ["lit", "fused"]);
    assert!(
        frames[0]
            .timings
            .iter()
            .all(|t| t.gpu_ms.is_finite() && t.gpu_ms < 10_000.0),
        "a pass time is garbage (no pass of a 3-cube frame takes 10 s): {:?}",
        frames[0].timings
    );
    assert!(frames[0].gpu_ms() > 0.0);
}

/// Three cubes in view, a big plane whose centre is behind the camera but which reaches into
/// view, and, with `unseen`, a cube behind the camera and one far off to the side. Renders one
/// frame and returns (drawn, culled) and the picture.
fn culling_scene(unseen: bool) -> ((u32, u32), image::RgbaImage) {
    let (mut world, cam, _) = scene_with_cubes(3);
    world.spawn((
        Transform::from_translation(Vec3::new(0.0, -0.5, 10.0)),
        Mesh::new(MeshData::plane(40.0, 1)),
        Material::default(),
    ));
    if unseen {
        let cube = Mesh::new(MeshData::cube());
        for at in [Vec3::new(0.0, 3.0, 12.0), Vec3::new(60.0, 0.0, 0.0)] {
            world.spawn((
                Transform::from_translation(at),
                cube.clone(),
                Material::default(),
            ));
        }
    }
    let mut app = Headless::with_renderer(world, renderer());
    let frames = app.render().unwrap();
    let counts = (frames[0].drawn, frames[0].culled);
    (counts, app.renderer.read_output(cam).unwrap())
}

#[test]
fn frustum_culling_leaves_out_only_what_the_camera_cannot_see() {
    let (counts, with_unseen) = culling_scene(true);
    assert_eq!(counts, (4, 2));
    // The same picture without the two unseen cubes: culling changed no pixel.
    let (counts, without) = culling_scene(false);
    assert_eq!(counts, (4, 0));
    assert!(with_unseen == without, "culling changed the picture");
}

/// `scene_with_cubes` with a visible background, a point light's highlights and `stack`, at
/// frame 3 (film grain reads the frame index and the pixel).
fn closing_scene(stack: Vec<PostEffect>) -> (World, Entity, Time) {
    let (mut world, cam, _) = scene_with_cubes(4);
    world.spawn((
        PointLight {
            color: Vec3::new(1.0, 0.8, 0.6),
            intensity: 40.0,
            range: 10.0,
            shadows: None,
        },
        Transform::from_translation(Vec3::new(0.5, 1.5, 1.5)),
    ));
    {
        let mut camera = world.get::<&mut Camera>(cam).unwrap();
        camera.clear_color = Vec3::new(0.3, 0.1, 0.05);
        camera.exposure = 0.5;
        camera.post = PostStack::new(stack);
    }
    let mut time = Time::default();
    time.frame = 3;
    (world, cam, time)
}

#[test]
fn a_per_pixel_stack_closes_the_frame_in_the_lit_pass() {
    let stack = vec![
        ColorCorrection {
            saturation: 1.3,
            contrast: 1.1,
            ..Default::default()
        }
        .into(),
        FilmGrain {
            intensity: 0.2,
            ..Default::default()
        }
        .into(),
        Tonemap {
            operator: TonemapOperator::AcesFilmic,
            ..Default::default()
        }
        .into(),
    ];
    let (world, cam, time) = closing_scene(stack);
    let scene = extract(&world, &time);
    let mut closing = renderer();
    closing.set_scene_color_readable(false);
    let plan = closing.render(&scene).unwrap()[0].plan.clone();
    println!("{plan}");
    assert_eq!(plan.passes.len(), 1, "the lit pass is the frame");
    assert!(plan.lit_closing().is_some());
    assert!(
        plan.target(TargetRole::SceneColor).is_none(),
        "no HDR target"
    );
    assert!(
        plan.to_string()
            .contains("then colour correction → film grain → tonemap → clamp, sRGB")
    );
    let err = closing.read_scene_color(cam).unwrap_err().to_string();
    // The error says how to keep it.
    assert!(
        err.contains("set_scene_color_readable(true)"),
        "a clear error: {err}"
    );
    let closed = closing.read_output(cam).unwrap();

    // The same frame as lit pass + fused pass: the same bytes (the lit pass rounds to f16 as
    // lavapipe's scene-colour target would; another driver may round the other way).
    let mut two = renderer();
    two.set_scene_color_readable(true);
    let plan = two.render(&scene).unwrap()[0].plan.clone();
    assert_eq!(plan.passes.len(), 2);
    let passes = two.read_output(cam).unwrap();
    let differ = closed
        .pixels()
        .zip(passes.pixels())
        .filter(|(a, b)| a != b)
        .count();
    let worst = closed
        .pixels()
        .zip(passes.pixels())
        .flat_map(|(a, b)| (0..3).map(|c| a.0[c].abs_diff(b.0[c])))
        .max()
        .unwrap();
    assert_eq!(
        differ, 0,
        "{differ} pixels differ from lit + fused pass (by up to {worst})"
    );
    // Both the geometry and the background were drawn.
    let corner = *closed.get_pixel(0, 0);
    assert!(corner.0[0] > 40, "background shaded: {corner:?}");
    assert!(closed.pixels().any(|p| *p != corner), "geometry drawn");
}

#[test]
fn a_stack_with_a_neighbourhood_effect_or_a_lut_keeps_its_passes() {
    let lut = glint::scene::lut::Lut3d::from_fn(2, |[r, g, b]| [g, b, r]);
    for stack in [
        vec![Bloom::default().into(), Tonemap::default().into()],
        vec![ColorGrade::new(lut).into(), Tonemap::default().into()],
    ] {
        let (world, _, time) = closing_scene(stack);
        let mut r = renderer();
        r.set_scene_color_readable(false);
        let plan = r.render(&extract(&world, &time)).unwrap()[0].plan.clone();
        assert!(plan.lit_closing().is_none(), "{plan}");
        assert!(plan.target(TargetRole::SceneColor).is_some());
    }
}

#[test]
fn a_renderer_and_a_headless_run_can_move_to_and_be_shared_between_threads() {
    fn send_and_sync<T: Send + Sync>() {}
    send_and_sync::<Renderer>();
    send_and_sync::<glint::Headless>();
    // And one renders on another thread than the one that made it.
    let mut r = renderer();
    let (world, _, time) = closing_scene(vec![]);
    let scene = extract(&world, &time);
    let frames = std::thread::spawn(move || r.render(&scene).map(|f| f.len()))
        .join()
        .expect("the render thread does not panic");
    assert_eq!(frames.unwrap(), 1);
}
