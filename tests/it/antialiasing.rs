//! Anti-aliasing: MSAA as a camera setting, FXAA as a stack effect, each against the output
//! supersampled 16× (rendered at 4× width and height, box-filtered down in linear light).

use crate::common;

use common::{f16_round, renderer};
use glint::ground_truth::{AaError, aa_error, supersampled};
use glint::prelude::*;
use glint::reference::post::run_stack;
use glint::render::{PassKind, TargetRole};

const W: u32 = 320;
const H: u32 = 180;

/// The stack's anti-aliasing effect, after the tonemap.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Filter {
    None,
    Fxaa,
    Smaa,
}

/// How a camera anti-aliases.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Mode {
    msaa: u32,
    filter: Filter,
}

const NONE: Mode = Mode {
    msaa: 1,
    filter: Filter::None,
};

const MODES: [Mode; 7] = [
    NONE,
    Mode {
        msaa: 1,
        filter: Filter::Fxaa,
    },
    Mode {
        msaa: 1,
        filter: Filter::Smaa,
    },
    Mode {
        msaa: 2,
        filter: Filter::None,
    },
    Mode {
        msaa: 4,
        filter: Filter::None,
    },
    Mode {
        msaa: 4,
        filter: Filter::Fxaa,
    },
    Mode {
        msaa: 4,
        filter: Filter::Smaa,
    },
];

impl std::fmt::Display for Mode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let filter = match self.filter {
            Filter::None => "",
            Filter::Fxaa => "FXAA",
            Filter::Smaa => "SMAA",
        };
        match (self.msaa, filter) {
            (1, "") => f.write_str("none"),
            (1, filter) => f.write_str(filter),
            (n, "") => write!(f, "MSAA {n}×"),
            (n, filter) => write!(f, "MSAA {n}× + {filter}"),
        }
    }
}

/// `scene` with its first camera anti-aliased by `mode`.
fn with_mode(scene: &RenderScene, mode: Mode) -> RenderScene {
    let mut s = scene.clone();
    let camera = &mut s.cameras[0].camera;
    camera.msaa = mode.msaa;
    match mode.filter {
        Filter::None => {}
        Filter::Fxaa => camera.post.effects.push(Fxaa::default().into()),
        Filter::Smaa => camera.post.effects.push(Smaa::default().into()),
    }
    s
}

/// A scene built by `build` at frame `frame` of its animation.
fn scene_at(build: impl Fn(&mut World) -> Entity, frame: u64) -> RenderScene {
    let mut world = World::new();
    build(&mut world);
    let mut time = Time::default();
    while time.frame < frame {
        step(&mut world, &mut time, animate);
    }
    animate(&mut world, &time);
    extract(&world, &time)
}

/// The showcase's geometry and lights with only a tonemap for its stack (a neighbourhood effect
/// would reach differently at the truth's 4× size).
fn showcase(frame: u64) -> RenderScene {
    let mut scene = scene_at(|w| glint::scenes::showcase(w, W, H), frame);
    scene.cameras[0].camera.post = PostStack::new([Tonemap::default().into()]);
    scene
}

fn wires(frame: u64) -> RenderScene {
    scene_at(|w| glint::scenes::wires(w, W, H), frame)
}

/// Each mode's error against the truth; with `GLINT_DUMP` set, a sheet of the truth and the
/// modes side by side in `target/aa-<name>.png`.
fn errors(r: &mut Renderer, scene: &RenderScene, name: &str) -> Vec<(Mode, AaError)> {
    let truth = supersampled(r, scene, 0, 4).unwrap();
    let mut sheet = image::RgbaImage::new(W * (MODES.len() as u32 + 1), H);
    for (i, p) in truth.image.pixels.iter().enumerate() {
        let e = |v: f32| (glint::reference::linear_to_srgb(v as f64) * 255.0).round() as u8;
        let px = image::Rgba([e(p[0]), e(p[1]), e(p[2]), 255]);
        sheet.put_pixel(i as u32 % W, i as u32 / W, px);
    }
    let table = MODES
        .iter()
        .enumerate()
        .map(|(k, &mode)| {
            let frames = r.render(&with_mode(scene, mode)).unwrap();
            let out = r.read_output(frames[0].camera).unwrap();
            image::imageops::replace(&mut sheet, &out, (W * (k as u32 + 1)) as i64, 0);
            (mode, aa_error(&truth, &out))
        })
        .collect();
    if std::env::var("GLINT_DUMP").is_ok() {
        let path = format!("target/aa-{}.png", name.replace([' ', ','], ""));
        sheet.save(path).unwrap();
    }
    table
}

#[test]
fn every_mode_is_nearer_the_supersampled_truth_than_none_on_edges() {
    let mut r = renderer();
    let msaa2 = r.context().msaa_samples(2) == 2;
    for (name, scene) in [
        ("showcase", showcase(30)),
        ("wires", wires(0)),
        ("wires, bar turned", wires(45)),
    ] {
        let table = errors(&mut r, &scene, name);
        let none = table[0].1;
        println!("{name}: {} edge pixels", none.edge_pixels);
        for (mode, e) in &table {
            println!(
                "  {mode:<16} RMSE {:.4}  max {:.3}  edges {:.4}",
                e.rmse, e.max, e.edge_rmse
            );
        }
        assert!(none.edge_pixels > 300, "{name}: the truth finds few edges");
        for (mode, e) in &table[1..] {
            if mode.msaa == 2 && !msaa2 {
                continue;
            }
            // Stated margins: MSAA 4× roughly halves the edge error, FXAA takes off a
            // quarter or more (measured in the table printed above).
            // SMAA takes off a seventh on the showcase: most of its edge error is the floor's far
            // edge, straight and exactly horizontal at a sub-pixel offset, which no filter of
            // the aliased image can place (FXAA's blur across it halves that by chance).
            let bound = match (mode.msaa, mode.filter) {
                (1, Filter::Smaa) => 0.88,
                (1, _) => 0.85,
                (2, _) => 0.8,
                _ => 0.65,
            };
            assert!(
                e.edge_rmse < none.edge_rmse * bound,
                "{name}, {mode}: edge RMSE {} against {} without AA",
                e.edge_rmse,
                none.edge_rmse
            );
        }
    }
}

fn plan(camera: Camera) -> FramePlan {
    let mut world = World::new();
    world.spawn((
        Transform::IDENTITY,
        Mesh::new(MeshData::cube()),
        Material::default(),
    ));
    world.spawn((DirectionalLight::default(),));
    world.spawn((
        camera,
        Transform::looking_at(Vec3::new(0.0, 1.0, 4.0), Vec3::ZERO, Vec3::Y),
    ));
    let mut r = renderer();
    let f = r.render(&extract(&world, &Time::default())).unwrap();
    let out = r.read_output(f[0].camera).unwrap();
    assert!(
        out.width() == 1 || common::spread(&out) > 1.0,
        "a blank frame"
    );
    f[0].plan.as_ref().clone()
}

fn has(plan: &FramePlan, role: TargetRole) -> bool {
    plan.target(role).is_some()
}

#[test]
fn multisampled_targets_only_with_msaa_and_depth_resolved_only_for_effects_that_read_it() {
    let tonemap = PostStack::new([Tonemap::default().into()]);
    let camera = |msaa: u32, post: PostStack| Camera {
        msaa,
        post,
        ..Camera::default().with_size(64, 48)
    };
    let plain = plan(camera(1, tonemap.clone()));
    assert!(!has(&plain, TargetRole::MultisampledColor));
    assert!(plain.targets.iter().all(|t| t.samples == 1));

    let msaa = plan(camera(4, tonemap));
    println!("{msaa}");
    let ms = msaa.target(TargetRole::MultisampledColor).unwrap();
    assert_eq!(ms.samples, 4);
    assert_eq!(
        msaa.target(TargetRole::MultisampledDepth).unwrap().samples,
        4
    );
    // Nothing reads depth: no single-sample depth, no velocity; the resolve writes the colour.
    assert!(!has(&msaa, TargetRole::SceneDepth) && !has(&msaa, TargetRole::Velocity));
    let resolve = msaa
        .passes
        .iter()
        .find(|p| matches!(p.kind, PassKind::Resolve { .. }))
        .expect("a resolve");
    let roles: Vec<TargetRole> = resolve
        .writes()
        .iter()
        .map(|&i| msaa.targets[i].role)
        .collect();
    assert_eq!(roles, [TargetRole::SceneColor]);
    assert!(msaa.to_string().contains("×4"));
    assert!(msaa.total_bytes() > plain.total_bytes());

    let dof = plan(camera(
        4,
        PostStack::new([DepthOfField::default().into(), Tonemap::default().into()]),
    ));
    let resolve = dof
        .passes
        .iter()
        .find(|p| matches!(p.kind, PassKind::Resolve { .. }))
        .expect("a resolve for depth of field");
    let roles: Vec<TargetRole> = resolve
        .writes()
        .iter()
        .map(|&i| dof.targets[i].role)
        .collect();
    assert_eq!(roles, [TargetRole::SceneColor, TargetRole::SceneDepth]);

    let motion = plan(camera(4, PostStack::new([MotionBlur::default().into()])));
    assert!(has(&motion, TargetRole::MultisampledVelocity));
    let resolve = motion
        .passes
        .iter()
        .find(|p| matches!(p.kind, PassKind::Resolve { .. }))
        .unwrap();
    let mut roles: Vec<TargetRole> = resolve
        .writes()
        .iter()
        .map(|&i| motion.targets[i].role)
        .collect();
    roles.sort_by_key(|r| format!("{r:?}"));
    // Motion blur reads each pixel's depth from the velocity target (its inverse depth rides
    // with the motion), so a stack of motion blur alone resolves no depth.
    assert_eq!(roles, [TargetRole::SceneColor, TargetRole::Velocity]);
}

#[test]
fn msaa_of_any_count_renders_and_asks_nothing_odd_of_the_adapter() {
    // 0, 3 and 64 samples round to a count the lit pass knows; a 1×1 frame works too.
    for (msaa, size) in [(0, 32), (3, 32), (64, 32), (4, 1)] {
        let p = plan(Camera {
            msaa,
            ..Camera::default().with_size(size, size)
        });
        assert!(p.key.msaa <= 4, "{msaa}: {}", p.key.msaa);
    }
}

/// The wires, rendered without AA and tonemapped (hard edges at every angle), as linear input.
fn aliased_wires(r: &mut Renderer) -> (image::RgbaImage, HdrImage) {
    let scene = wires(20);
    let frames = r.render(&scene).unwrap();
    let aliased = r.read_output(frames[0].camera).unwrap();
    let input = HdrImage {
        width: W,
        height: H,
        pixels: aliased
            .pixels()
            .map(|p| {
                let l = |c: u8| glint::reference::srgb_to_linear(c as f64 / 255.0) as f32;
                [l(p[0]), l(p[1]), l(p[2]), 1.0]
            })
            .collect(),
    };
    (aliased, input)
}

/// Each of `effects` alone, and after a per-pixel effect, on the aliased wires against its f64
/// reference: each must change many pixels, and few may differ from the reference.
fn matches_its_reference(effects: &[PostEffect]) {
    let mut r = renderer();
    let (aliased, input) = aliased_wires(&mut r);
    for effect in effects {
        // The effect first works its luma out per load; after a per-pixel effect (an exposure
        // of 0 stops, which changes nothing) it reads the luma that fused pass stored in alpha,
        // f16.
        for after_exposure in [false, true] {
            let stack: Vec<PostEffect> = if after_exposure {
                vec![Exposure::default().into(), effect.clone()]
            } else {
                vec![effect.clone()]
            };
            let camera = common::stack_camera(stack, W, H);
            let key = World::new().spawn(());
            let f = r.render_image(key, &camera, &input, None, 0).unwrap();
            assert_eq!(
                f.plan.to_string().contains("→ luma"),
                after_exposure,
                "{}",
                f.plan
            );
            let out = r.read_output(f.camera).unwrap();
            let reference =
                run_stack(&camera.post, &camera, &f16_round(&input), None, 0, None).unwrap();
            let (mut off, mut changed) = (0, 0);
            for (i, p) in out.pixels().enumerate() {
                let want: Vec<i32> = (0..3)
                    .map(|c| {
                        (glint::reference::linear_to_srgb(reference.pixels[i][c] as f64) * 255.0)
                            .round() as i32
                    })
                    .collect();
                let a = aliased.get_pixel(i as u32 % W, i as u32 / W);
                changed += usize::from((0..3).any(|c| a[c] as i32 != want[c]));
                off += usize::from((0..3).any(|c| (p[c] as i32 - want[c]).abs() > 1));
            }
            println!(
                "{effect:?}, luma stored: {after_exposure}: {changed} pixels changed, {off} \
                 differ from the reference by > 1"
            );
            assert!(changed > 300, "{effect:?} changed only {changed} pixels");
            // Decisions at a threshold may flip between f32 and f64 (and the luma stored in f16)
            // on a handful of pixels.
            assert!(off * 1000 <= (W * H) as usize, "{off} pixels off");
        }
    }
}

#[test]
fn fxaa_matches_its_reference() {
    matches_its_reference(&[
        Fxaa::default().into(),
        Fxaa {
            subpixel: 0.0,
            search_steps: 3,
            ..Default::default()
        }
        .into(),
        Fxaa {
            edge_threshold: 0.3,
            search_steps: 16,
            ..Default::default()
        }
        .into(),
    ]);
}

#[test]
fn smaa_matches_its_reference() {
    matches_its_reference(&[
        Smaa::default().into(),
        Smaa {
            search_steps: 3,
            local_contrast: 1.0,
            ..Default::default()
        }
        .into(),
        Smaa {
            threshold: 0.3,
            search_steps: 64,
            ..Default::default()
        }
        .into(),
    ]);
}

/// `effect` on an image with NaN, infinite and past-f16 texels keeps every output finite, and
/// leaves a flat image as it is.
fn keeps_extreme_texels_finite_and_leaves_flat_images_alone(effect: PostEffect) {
    let mut r = renderer();
    let mut img = glint::test_images::photo_like(64, 48);
    let flat = HdrImage {
        width: 64,
        height: 48,
        pixels: vec![[0.3, 0.4, 0.5, 1.0]; 64 * 48],
    };
    for (i, v) in [f32::NAN, f32::INFINITY, 65504.0, -1e9, f32::NEG_INFINITY]
        .into_iter()
        .enumerate()
    {
        img.pixels[100 + 500 * i] = [v; 4];
    }
    let camera = common::stack_camera(vec![effect], 64, 48);
    let key = World::new().spawn(());
    r.render_image(key, &camera, &img, None, 0).unwrap();
    let hdr = common::gpu_hdr(&mut r, &camera, &img, None);
    assert!(hdr.pixels.iter().flatten().all(|v| v.is_finite()));
    let f = r.render_image(key, &camera, &flat, None, 0).unwrap();
    let out = r.read_output(f.camera).unwrap();
    let first = *out.get_pixel(0, 0);
    assert!(out.pixels().all(|p| *p == first), "a flat image changed");
}

#[test]
fn fxaa_keeps_extreme_texels_finite_and_leaves_flat_images_alone() {
    keeps_extreme_texels_finite_and_leaves_flat_images_alone(Fxaa::default().into());
}

#[test]
fn smaa_keeps_extreme_texels_finite_and_leaves_flat_images_alone() {
    keeps_extreme_texels_finite_and_leaves_flat_images_alone(Smaa::default().into());
}

/// SMAA's targets (its edges, weights and edge tiles, 8 bits) and passes exist only while it is in the
/// stack, and its blend leads the closing pass.
#[test]
fn smaa_plans_its_targets_only_when_on() {
    let mut camera = common::stack_camera(vec![Tonemap::default().into()], W, H);
    let without = plan(camera.clone());
    camera.post.effects.push(Smaa::default().into());
    let with = plan(camera.clone());
    let names = |p: &FramePlan| p.targets.iter().map(|t| t.name).collect::<Vec<_>>();
    assert!(!names(&without).contains(&"smaa edges"), "{without}");
    assert!(names(&with).contains(&"smaa edges"), "{with}");
    assert!(names(&with).contains(&"smaa weights"), "{with}");
    // Two bytes of edges and four of weights a pixel, two bytes per 8 × 8 tile.
    let smaa_bytes: u64 = with
        .targets
        .iter()
        .filter(|t| t.name.starts_with("smaa"))
        .map(|t| t.bytes())
        .sum();
    let tiles = u64::from(W.div_ceil(8) * H.div_ceil(8));
    assert_eq!(smaa_bytes, 6 * u64::from(W * H) + 2 * tiles, "{with}");
    let shown = with.to_string();
    println!("{shown}");
    assert!(shown.contains("smaa blend → clamp, sRGB"), "{shown}");
    camera.post.effects[1].set_enabled(false);
    assert_eq!(plan(camera), without);
}

/// SMAA's weights read back (8-bit data targets): in [0, 1], some set on the aliased wires, and
/// zero on the tiles without an edge.
#[test]
fn smaa_weights_read_back_where_edges_are() {
    let mut r = renderer();
    let (_, input) = aliased_wires(&mut r);
    let camera = common::stack_camera(vec![Smaa::default().into()], W, H);
    let key = World::new().spawn(());
    r.render_image(key, &camera, &input, None, 0).unwrap();
    let weights = r
        .read_target(key, glint::render::post::smaa::WEIGHTS)
        .unwrap();
    let edges = r
        .read_target(key, glint::render::post::smaa::EDGES)
        .unwrap();
    assert_eq!((weights.width, weights.height), (W, H));
    let flat = weights.pixels.iter().flatten();
    assert!(flat.clone().all(|v| (0.0..=1.0).contains(v)));
    let set = weights
        .pixels
        .iter()
        .filter(|p| p.iter().any(|v| *v > 0.0))
        .count();
    assert!(set > 300, "{set} pixels with weights");
    // A pixel has weights only where it has an edge flag.
    for (w, e) in weights.pixels.iter().zip(&edges.pixels) {
        if w.iter().any(|v| *v > 0.0) {
            assert!(e[0] > 0.5 || e[1] > 0.5, "weights {w:?} without an edge");
        }
    }
}

/// Pixels within a pixel of a contrast edge of `img` (luminance steps over 0.05).
fn edge_pixels(img: &HdrImage) -> Vec<usize> {
    let (w, h) = (img.width as i64, img.height as i64);
    let lum = |x: i64, y: i64| {
        let p = img.get(x.clamp(0, w - 1) as u32, y.clamp(0, h - 1) as u32);
        0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]
    };
    let mut out = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let c = lum(x, y);
            let step = [(1, 0), (-1, 0), (0, 1), (0, -1)]
                .iter()
                .map(|(dx, dy)| (lum(x + dx, y + dy) - c).abs())
                .fold(0.0f32, f32::max);
            if step > 0.05 {
                out.push((y * w + x) as usize);
            }
        }
    }
    out
}

/// RMSE of `a` against `b` over the pixels `at` (all where empty).
fn rmse_at(a: &HdrImage, b: &HdrImage, at: &[usize]) -> f64 {
    let all: Vec<usize>;
    let at = if at.is_empty() {
        all = (0..a.pixels.len()).collect();
        &all
    } else {
        at
    };
    let s: f64 = at
        .iter()
        .map(|&i| {
            (0..3)
                .map(|c| (a.pixels[i][c] as f64 - b.pixels[i][c] as f64).powi(2))
                .sum::<f64>()
        })
        .sum();
    (s / (at.len() * 3) as f64).sqrt()
}

/// Renders `scene` (its first camera) and reads the stack's HDR result, unfused so that it
/// lands in a target.
fn stack_hdr(r: &mut Renderer, scene: &RenderScene) -> HdrImage {
    r.set_post_fusion(false);
    let f = r.render(scene).unwrap();
    r.set_post_fusion(true);
    r.read_target(f[0].camera, f[0].plan.final_hdr_target())
        .unwrap()
}

#[test]
fn depth_of_field_and_motion_blur_stay_correct_at_edges_with_msaa() {
    let mut r = renderer();
    let dof = DepthOfField {
        focus_distance: 8.0,
        aperture: 0.5,
        max_radius: 10.0,
        samples: 48,
        ..Default::default()
    };
    let motion = MotionBlur {
        shutter_angle: 1.0,
        samples: 32,
        max_radius: 48.0,
        tile_size: 16,
        ..Default::default()
    };
    let (dof_world, _) = glint::scenes::dof_test_scene(96);
    let dof_scene = extract(&dof_world, &Time::default());
    let mut world = World::new();
    glint::scenes::motion_scene(
        &mut world,
        glint::scenes::MotionScene::TranslatingCube {
            pixels_per_frame: 16,
        },
        128,
        96,
    );
    let mut time = Time::default();
    while time.frame < 3 {
        step(&mut world, &mut time, animate);
    }
    animate(&mut world, &time);
    let motion_scene = extract(&world, &time);

    for (name, scene, effect) in [
        ("depth of field", dof_scene, PostEffect::from(dof.clone())),
        ("motion blur", motion_scene, PostEffect::from(motion)),
    ] {
        let sharp = {
            let f = r.render(&scene).unwrap();
            r.read_scene_color(f[0].camera).unwrap()
        };
        let edges = edge_pixels(&sharp);
        let mut results = Vec::new();
        for msaa in [1, 4] {
            let mut s = scene.clone();
            s.cameras[0].camera.msaa = msaa;
            let truth = match &effect {
                PostEffect::DepthOfField(d) => {
                    glint::ground_truth::thin_lens(&mut r, &s, 0, d, 64).unwrap()
                }
                _ => glint::ground_truth::motion_blur(&mut r, &s, 0, 1.0, 64).unwrap(),
            };
            s.cameras[0].camera.post = PostStack::new([effect.clone()]);
            let ours = stack_hdr(&mut r, &s);
            for v in ours.pixels.iter().flatten() {
                assert!(v.is_finite(), "{name}, {msaa}×: a non-finite texel");
            }
            let (all, at_edges) = (rmse_at(&ours, &truth, &[]), rmse_at(&ours, &truth, &edges));
            println!(
                "{name}, MSAA {msaa}×: RMSE {all:.4}, at {} edge pixels {at_edges:.4}",
                edges.len()
            );
            results.push((all, at_edges));
        }
        assert!(edges.len() > 100, "{name}: few edges");
        let ((all1, edge1), (all4, edge4)) = (results[0], results[1]);
        // With MSAA the depth and velocity at an edge are its nearest sample's: the effect
        // must stay as near its truth (which is multisampled too) as without.
        assert!(
            all4 <= all1 * 1.15 + 1e-3 && edge4 <= edge1 * 1.15 + 1e-3,
            "{name}: with MSAA {all4} / edges {edge4}, without {all1} / {edge1}"
        );
    }
}

/// FXAA gathers a stored luma only where the pass right before it stored one: after edge
/// detection writes the ping target that the luma-storing tonemap pass wrote earlier, the second
/// FXAA works the luma out again (that target's alpha is no luma any more).
#[test]
fn fxaa_reads_a_stored_luma_only_from_the_pass_that_stored_it() {
    use glint::render::post::Program;
    let stack = PostStack::new([
        Tonemap::default().into(),
        Fxaa::default().into(),
        EdgeDetect::default().into(),
        Fxaa::default().into(),
    ]);
    let plan = plan(common::stack_camera(stack.effects, 64, 48));
    let heads: Vec<&str> = plan
        .passes
        .iter()
        .filter_map(|p| match &p.kind {
            PassKind::Post(post) => match &post.program {
                Program::Fused(f) => f.head.as_ref().map(|h| h.function),
                Program::Static { .. } => None,
            },
            _ => None,
        })
        .filter(|f| f.starts_with("fxaa"))
        .collect();
    assert_eq!(heads, ["fxaa_at_stored_luma", "fxaa_at"], "{plan}");
}
