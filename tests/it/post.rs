//! The post-process stack: frame plans for several stacks, every effect against its f64
//! reference (`glint_reference::post`), fused against unfused, custom effects, run-time edits.
//!
//! Tolerances: effects computed the same way on both sides (colour effects, LUT, replacement,
//! Sobel, box and Gaussian blurs) within 1/255 in the 8-bit output (the GPU keeps f16 between
//! passes); bloom and depth of field compared in HDR with the bound stated at each test.

use crate::common;

use common::{f16_round, gpu_vs_reference, max_srgb_error, renderer};
use glint::prelude::*;
use glint::reference::post::run_stack;
use glint::render::post::bloom;
use glint::render::{PassKind, TargetRole};
use glint::test_images::{depth_ramp, hdr_spots, photo_like};

/// Bloom's targets: level `l` of its chain and the upsample sum into it.
fn bloom_down(l: u8) -> TargetRole {
    bloom::Target::Down(l).role()
}

fn bloom_up(l: u8) -> TargetRole {
    bloom::Target::Up(l).role()
}

const W: u32 = 64;
const H: u32 = 48;

fn camera(stack: Vec<PostEffect>) -> Camera {
    Camera {
        post: PostStack::new(stack),
        near: 0.1,
        far: 100.0,
        ..Camera::default().with_size(W, H)
    }
}

fn assert_exact(name: &str, stack: Vec<PostEffect>) {
    let mut r = renderer();
    let worst = gpu_vs_reference(&mut r, &camera(stack), &photo_like(W, H), None, 3);
    println!("{name}: max 8-bit error {worst}");
    assert!(worst <= 1, "{name}: off the reference by {worst}/255");
}

fn post_pass_count(plan: &FramePlan) -> usize {
    plan.passes
        .iter()
        .filter(|p| matches!(p.kind, PassKind::Post(_)))
        .count()
}

fn plan_for(stack: Vec<PostEffect>) -> FramePlan {
    let mut r = renderer();
    let key = World::new().spawn(());
    let f = r
        .render_image(key, &camera(stack), &photo_like(W, H), None, 0)
        .unwrap();
    (*f.plan).clone()
}

fn roles(plan: &FramePlan) -> Vec<TargetRole> {
    plan.targets.iter().map(|t| t.role).collect()
}

#[test]
fn plan_of_an_empty_stack_is_one_pass_to_the_output() {
    let plan = plan_for(vec![]);
    println!("{plan}");
    // `render_image` gives the scene colour: its plan has no lit pass, only the stack's.
    assert_eq!(plan.passes.len(), 1);
    assert_eq!(post_pass_count(&plan), 1);
    assert_eq!(
        roles(&plan),
        [
            TargetRole::SceneColor,
            TargetRole::SceneDepth,
            TargetRole::Output
        ]
    );
    assert!(!plan.targets[1].sampled, "nothing reads depth");
}

#[test]
fn plan_of_five_color_effects_is_one_fused_pass() {
    let plan = plan_for(vec![
        Exposure {
            stops: 0.5,
            ..Default::default()
        }
        .into(),
        ColorCorrection::default().into(),
        Greyscale {
            amount: 0.3,
            ..Default::default()
        }
        .into(),
        Sepia {
            amount: 0.2,
            ..Default::default()
        }
        .into(),
        Tonemap::default().into(),
    ]);
    println!("{plan}");
    assert_eq!(post_pass_count(&plan), 1);
    assert_eq!(
        plan.targets.len(),
        3,
        "no ping-pong targets for a single fused pass"
    );
    assert!(
        plan.to_string()
            .contains("exposure → colour correction → greyscale → sepia → tonemap → clamp, sRGB")
    );
}

#[test]
fn plan_of_bloom_only_has_its_chain_and_a_disabled_bloom_costs_nothing() {
    let bloom = Bloom {
        levels: 3,
        ..Default::default()
    };
    let plan = plan_for(vec![bloom.clone().into()]);
    println!("{plan}");
    let r = roles(&plan);
    for l in 0..3 {
        assert!(r.contains(&bloom_down(l)));
    }
    // The default σ asks for a make-up blur on the ¼ level only; the smallest level is summed
    // straight from its "down" texture.
    assert!(r.contains(&bloom_up(0)) && r.contains(&bloom_up(1)) && !r.contains(&bloom_up(2)));
    assert!(!r.contains(&bloom_down(3)));
    // prefilter (½), tent (¼), 2 down, 2 up, and the composite, which writes the output.
    assert_eq!(post_pass_count(&plan), 2 + 2 + 2 + 1);
    assert_eq!(
        plan.target(bloom_down(0)).unwrap().size,
        UVec2::new(W / 4, H / 4)
    );
    assert_eq!(
        plan.target(bloom_down(2)).unwrap().size,
        UVec2::new(W / 16, H / 16)
    );

    let disabled = plan_for(vec![
        Bloom {
            enabled: false,
            ..bloom
        }
        .into(),
    ]);
    // Disabled effects are not part of the plan's key: the plan is the empty stack's.
    assert_eq!(disabled, plan_for(vec![]));
    assert_eq!(roles(&disabled), roles(&plan_for(vec![])));
    assert_eq!(post_pass_count(&disabled), 1);
}

#[test]
fn neighbourhood_effects_break_fusion_and_depth_is_sampled_only_when_read() {
    let plan = plan_for(vec![
        Exposure::default().into(),
        Greyscale::default().into(),
        GaussianBlur::default().into(),
        Sepia::default().into(),
        Vignette::default().into(),
    ]);
    println!("{plan}");
    // fused(exposure, greyscale) → gaussian h, v → fused(sepia, vignette) → output.
    assert_eq!(post_pass_count(&plan), 4);
    assert!(!plan.target(TargetRole::SceneDepth).unwrap().sampled);
    let dof_target = |slot| TargetRole::Private {
        effect: glint::render::post::dof::TARGETS,
        slot,
    };
    // Half resolution (the default) works the CoC out from depth: no full-size colour + CoC.
    let dof = plan_for(vec![DepthOfField::default().into()]);
    assert!(dof.target(TargetRole::SceneDepth).unwrap().sampled);
    assert!(!roles(&dof).contains(&dof_target(0)) && roles(&dof).contains(&dof_target(3)));
    let full = plan_for(vec![
        DepthOfField {
            half_resolution: false,
            ..Default::default()
        }
        .into(),
    ]);
    assert!(full.target(TargetRole::SceneDepth).unwrap().sampled);
    assert!(roles(&full).contains(&dof_target(0)) && !roles(&full).contains(&dof_target(3)));
}

#[test]
fn color_effects_match_the_reference() {
    use glam::Vec4;
    assert_exact(
        "exposure -1",
        vec![
            Exposure {
                stops: -1.0,
                ..Default::default()
            }
            .into(),
        ],
    );
    for op in TonemapOperator::ALL {
        assert_exact(
            &format!("tonemap {op:?}"),
            vec![
                Exposure {
                    stops: 2.0,
                    ..Default::default()
                }
                .into(),
                Tonemap {
                    operator: op,
                    ..Default::default()
                }
                .into(),
            ],
        );
    }
    assert_exact(
        "colour correction",
        vec![
            ColorCorrection {
                brightness: 0.02,
                contrast: 1.3,
                saturation: 1.4,
                hue: 0.7,
                ..Default::default()
            }
            .into(),
        ],
    );
    assert_exact(
        "day for night",
        vec![ColorCorrection::day_for_night().into()],
    );
    assert_exact(
        "negative colour matrix",
        vec![
            ColorCorrection {
                matrix: [
                    Vec4::new(-1.0, 0.5, 0.0, 0.2),
                    Vec4::new(0.0, 1.0, -2.0, 0.0),
                    Vec4::new(0.3, 0.3, 0.3, -0.5),
                ],
                ..Default::default()
            }
            .into(),
            Tonemap {
                operator: TonemapOperator::Reinhard,
                ..Default::default()
            }
            .into(),
        ],
    );
    assert_exact("greyscale", vec![Greyscale::default().into()]);
    assert_exact(
        "sepia",
        vec![
            Sepia {
                amount: 0.8,
                ..Default::default()
            }
            .into(),
        ],
    );
    assert_exact(
        "colour replace",
        vec![
            ColorReplace {
                source: Vec3::new(0.9, 0.2, 0.15),
                tolerance: 0.2,
                softness: 0.1,
                replacement: Vec3::new(0.1, 0.9, 0.9),
                ..Default::default()
            }
            .into(),
        ],
    );
    assert_exact(
        "colour replace, hard edge",
        vec![
            ColorReplace {
                softness: 0.0,
                source: Vec3::new(0.15, 0.7, 0.3),
                ..Default::default()
            }
            .into(),
        ],
    );
    assert_exact(
        "vignette",
        vec![
            Vignette {
                intensity: 0.8,
                radius: 0.3,
                softness: 0.6,
                ..Default::default()
            }
            .into(),
        ],
    );
    assert_exact(
        "film grain",
        vec![
            FilmGrain {
                intensity: 0.2,
                seed: 9,
                ..Default::default()
            }
            .into(),
        ],
    );
}

#[test]
fn luts_match_the_reference() {
    // A LUT of size 2 (trilinear is exact for affine maps) and a curved 17³ one.
    let swap = Lut3d::from_fn(2, |[r, g, b]| [g, b, 1.0 - r]);
    assert_exact("LUT size 2", vec![ColorGrade::new(swap).into()]);
    let curve = Lut3d::from_fn(17, |[r, g, b]| [r.powf(0.5), g * g, (b * 3.0).sin().abs()]);
    assert_exact(
        "LUT size 17",
        vec![
            ColorGrade {
                strength: 0.7,
                ..ColorGrade::new(curve)
            }
            .into(),
        ],
    );
    let cube = glint::assets::parse_cube(
        "TITLE \"warm\"\nLUT_3D_SIZE 2\n0 0 0\n1 0.1 0\n0 0.9 0.1\n1 1 0\n0.1 0 0.8\n1 0.1 0.8\n0 0.9 0.9\n1 0.95 0.85\n",
    )
    .unwrap();
    assert_exact(".cube LUT", vec![ColorGrade::new(cube).into()]);
}

#[test]
fn film_grain_is_seeded_by_the_frame_index() {
    let cam = camera(vec![
        FilmGrain {
            intensity: 0.3,
            ..Default::default()
        }
        .into(),
    ]);
    let mut r = renderer();
    let key = World::new().spawn(());
    let mut frame = |n| {
        let f = r
            .render_image(key, &cam, &photo_like(W, H), None, n)
            .unwrap();
        r.read_output(f.camera).unwrap()
    };
    let (a, b, a2) = (frame(5), frame(6), frame(5));
    assert!(a == a2, "same frame index, same grain");
    assert!(a != b, "another frame index, other grain");
}

#[test]
fn blurs_match_the_reference() {
    assert_exact(
        "box 4",
        vec![
            BoxBlur {
                radius: 0,
                ..Default::default()
            }
            .into(),
        ],
    );
    assert_exact(
        "box r3",
        vec![
            BoxBlur {
                radius: 3,
                ..Default::default()
            }
            .into(),
        ],
    );
    for (sigma, repeat) in [(0.0, 1), (1.5, 1), (3.0, 2), (200.0, 1)] {
        assert_exact(
            &format!("gaussian sigma {sigma} ×{repeat}"),
            vec![
                GaussianBlur {
                    sigma,
                    repeat,
                    ..Default::default()
                }
                .into(),
            ],
        );
    }
}

#[test]
fn edges_match_the_reference() {
    for threshold in [0.0, 0.15, 1e9] {
        assert_exact(
            &format!("sobel threshold {threshold}"),
            vec![
                EdgeDetect {
                    threshold,
                    ..Default::default()
                }
                .into(),
            ],
        );
    }
    // Depth edges on a depth ramp with a step in it.
    let mut depth = depth_ramp(W, H, 0.1, 100.0, 2.0, 60.0);
    for y in 10..30 {
        for x in 20..40 {
            depth[(y * W + x) as usize] = 0.05;
        }
    }
    let cam = camera(vec![
        EdgeDetect {
            threshold: 1e9,
            use_depth: true,
            depth_threshold: 0.1,
            color: Vec3::new(1.0, 0.0, 0.0),
            ..Default::default()
        }
        .into(),
    ]);
    let mut r = renderer();
    let worst = gpu_vs_reference(&mut r, &cam, &photo_like(W, H), Some(&depth), 0);
    assert!(worst <= 1, "depth edges off by {worst}");
}

#[test]
fn fused_matches_unfused() {
    let stack = vec![
        Exposure {
            stops: 1.0,
            ..Default::default()
        }
        .into(),
        ColorCorrection {
            saturation: 1.3,
            hue: 0.2,
            ..Default::default()
        }
        .into(),
        Sepia {
            amount: 0.3,
            ..Default::default()
        }
        .into(),
        Vignette::default().into(),
        Tonemap::default().into(),
    ];
    let cam = camera(stack);
    let mut r = renderer();
    let key = World::new().spawn(());
    let fused = r
        .render_image(key, &cam, &hdr_spots(W, H), None, 0)
        .unwrap();
    let a = r.read_output(key).unwrap();
    r.set_post_fusion(false);
    let unfused = r
        .render_image(key, &cam, &hdr_spots(W, H), None, 0)
        .unwrap();
    let b = r.read_output(key).unwrap();
    assert_eq!(
        (post_pass_count(&fused.plan), post_pass_count(&unfused.plan)),
        (1, 5)
    );
    let (report, _) = common::compare(&a, &b);
    // f16 rounding between unfused passes is the only difference.
    assert!(report.max_abs <= 1, "fused vs unfused: {report:?}");
}

/// Bloom's and depth of field's composites lead the fused pass after them: the colour effects
/// and the tonemap cost no pass of their own, and the image is the unfused one.
#[test]
fn a_composite_fuses_with_the_color_effects_after_it() {
    let tail = || -> Vec<PostEffect> {
        vec![
            Exposure {
                stops: 0.5,
                ..Default::default()
            }
            .into(),
            Vignette::default().into(),
            Tonemap::default().into(),
        ]
    };
    let dof = DepthOfField {
        focus_distance: 6.0,
        aperture: 0.4,
        ..Default::default()
    };
    let depth = depth_ramp(W, H, 0.1, 100.0, 2.0, 40.0);
    for (name, first, depth) in [
        ("bloom", PostEffect::from(Bloom::default()), None),
        ("dof composite", dof.into(), Some(&depth[..])),
    ] {
        let mut stack = vec![first];
        stack.extend(tail());
        let cam = camera(stack);
        let mut r = renderer();
        let key = World::new().spawn(());
        let input = hdr_spots(W, H);
        let fused = r.render_image(key, &cam, &input, depth, 0).unwrap();
        let a = r.read_output(key).unwrap();
        r.set_post_fusion(false);
        let unfused = r.render_image(key, &cam, &input, depth, 0).unwrap();
        let b = r.read_output(key).unwrap();
        println!("{}", fused.plan);
        let last = fused.plan.passes.last().unwrap();
        assert!(
            last.name.starts_with(name),
            "{name}: last pass {}",
            last.name
        );
        // Unfused: the composite, exposure, vignette, and tonemap with the closing clamp.
        assert_eq!(
            post_pass_count(&unfused.plan) - post_pass_count(&fused.plan),
            3,
            "{name}"
        );
        let (report, _) = common::compare(&a, &b);
        assert!(report.max_abs <= 1, "{name}: fused vs unfused: {report:?}");
    }
}

#[test]
fn custom_effects_fuse_like_built_ins() {
    let invert = CustomEffect {
        enabled: true,
        function: "my_invert".into(),
        wgsl: "fn my_invert(c: vec4<f32>, uv: vec2<f32>, p: vec4<f32>) -> vec4<f32> { return vec4<f32>(mix(c.rgb, 1.0 - c.rgb, p.x) * vec3<f32>(1.0, 1.0, uv.x), c.a); }".into(),
        params: glam::Vec4::new(1.0, 0.0, 0.0, 0.0),
    };
    let cam = camera(vec![
        Greyscale {
            amount: 0.5,
            ..Default::default()
        }
        .into(),
        invert.into(),
        Sepia {
            amount: 0.5,
            ..Default::default()
        }
        .into(),
    ]);
    let mut r = renderer();
    let key = World::new().spawn(());
    let f = r
        .render_image(key, &cam, &photo_like(W, H), None, 0)
        .unwrap();
    assert_eq!(
        post_pass_count(&f.plan),
        1,
        "the custom effect fused with its neighbours"
    );
    let out = r.read_output(key).unwrap();
    let cpu = |_: &CustomEffect, c: [f64; 4], uv: (f64, f64)| {
        [1.0 - c[0], 1.0 - c[1], (1.0 - c[2]) * uv.0, c[3]]
    };
    let rounded = f16_round(&photo_like(W, H));
    let reference = run_stack(&cam.post, &cam, &rounded, None, 0, Some(&cpu)).unwrap();
    let worst = max_srgb_error(&out, &reference);
    assert!(
        worst <= 1,
        "the custom effect is off its CPU version by {worst}/255"
    );
}

#[test]
fn editing_the_stack_takes_effect_next_frame_without_reallocating() {
    let mut world = World::new();
    let cam = glint::scenes::showcase(&mut world, 64, 36);
    world.get::<&mut Camera>(cam).unwrap().post = PostStack::new([
        Bloom::default().into(),
        Tonemap::default().into(),
        Vignette::default().into(),
    ]);
    let mut app = Headless::with_renderer(world, renderer());
    let first = app.render_frame(0, animate).unwrap();
    let textures = app.renderer.stats().textures_created;
    // A parameter edit: same plan, nothing rebuilt, a different picture.
    if let PostEffect::Vignette(v) = &mut app.world.get::<&mut Camera>(cam).unwrap().post.effects[2]
    {
        v.intensity = 1.0;
    }
    let edited = app.render_frame(0, animate).unwrap();
    assert_eq!(app.renderer.stats().plans_built, 1);
    assert!(first != edited);
    // Disabling bloom and swapping the two colour effects: a new plan, no new textures.
    {
        let mut c = app.world.get::<&mut Camera>(cam).unwrap();
        c.post.effects[0].set_enabled(false);
        c.post.effects.swap(1, 2);
    }
    let frames = app.render().unwrap();
    assert_eq!(app.renderer.stats().plans_built, 2);
    assert_eq!(
        app.renderer.stats().textures_created,
        textures,
        "targets were reallocated"
    );
    assert!(!frames[0].plan.targets.iter().any(|t| matches!(
        t.role,
        TargetRole::Private {
            effect: "bloom",
            ..
        }
    )));
}

#[test]
fn every_tonemap_curve_matches_its_reference_at_the_extremes() {
    // Black, the f16 ceiling, NaN, negatives and infinities (which the stack reads as 0 and
    // ±65504), a grey card, saturated base colours and highlights: each curve within 1/255 of
    // its f64 reference on every one, so none of them leaks a NaN or a wrapped value.
    let nan = f32::NAN;
    let values: [[f32; 3]; 16] = [
        [0.0, 0.0, 0.0],
        [65504.0, 65504.0, 65504.0],
        [nan, 0.5, 0.2],
        [-1.0, 0.3, 2.0],
        [-65504.0, -1.0, 0.0],
        [f32::INFINITY, 1.0, 1.0],
        [1e-8, 1e-6, 1e-4],
        [0.18, 0.18, 0.18],
        [0.8, 0.1, 0.1],
        [0.1, 0.6, 0.3],
        [0.05, 0.02, 0.5],
        [1.0, 1.0, 1.0],
        [10.0, 0.5, 0.1],
        [100.0, 100.0, 100.0],
        [0.76, 0.5, 0.2],
        [65504.0, 0.0, 0.0],
    ];
    let mut input = HdrImage::new(16, 4);
    for y in 0..4 {
        for (x, v) in values.iter().enumerate() {
            // Rows: as given, then ×0.5, ×4 and ×64, so the curves' knees are crossed.
            let k = [1.0, 0.5, 4.0, 64.0][y as usize];
            input.set(x as u32, y, [v[0] * k, v[1] * k, v[2] * k, 1.0]);
        }
    }
    for operator in TonemapOperator::ALL {
        let mut r = renderer();
        let cam = Camera {
            post: PostStack::new([Tonemap {
                operator,
                ..Default::default()
            }
            .into()]),
            ..Camera::default().with_size(16, 4)
        };
        let worst = gpu_vs_reference(&mut r, &cam, &input, None, 0);
        println!("{operator:?} at the extremes: max 8-bit error {worst}");
        assert!(worst <= 1, "{operator:?}: off its reference by {worst}/255");
    }
}

#[test]
fn switching_the_tonemap_curve_rebuilds_the_pass_that_calls_it() {
    // Each curve is a function of its own, chosen when the pass is built: a change of operator
    // on one camera must rebuild its plan, and each frame must match its own curve's reference.
    let mut r = renderer();
    let key = World::new().spawn(());
    let input = photo_like(W, H);
    let mut outputs = Vec::new();
    for (i, operator) in [
        TonemapOperator::AcesFilmic,
        TonemapOperator::Reinhard,
        TonemapOperator::AcesFilmic,
    ]
    .into_iter()
    .enumerate()
    {
        let cam = camera(vec![
            Exposure {
                stops: 2.0,
                ..Default::default()
            }
            .into(),
            Tonemap {
                operator,
                ..Default::default()
            }
            .into(),
        ]);
        let f = r.render_image(key, &cam, &input, None, 0).unwrap();
        assert_eq!(
            r.stats().plans_built,
            i as u64 + 1,
            "{operator:?}: no new plan"
        );
        let out = r.read_output(f.camera).unwrap();
        let reference = run_stack(&cam.post, &cam, &f16_round(&input), None, 0, None).unwrap();
        let worst = max_srgb_error(&out, &reference);
        assert!(worst <= 1, "{operator:?}: off its reference by {worst}/255");
        outputs.push(out);
    }
    assert!(outputs[0] != outputs[1], "Reinhard drew what ACES drew");
    assert!(outputs[0] == outputs[2]);
}

#[test]
fn switching_the_tonemap_curve_rebuilds_a_lit_pass_that_closes_the_frame() {
    // Scene A plain: the tonemap is the whole stack, so the lit pass runs it (its shader holds
    // the curve's function). A change of curve must rebuild that shader: the frame after the
    // switch has the bytes a renderer given the new curve from the start makes.
    let scene_a = |operator| {
        let mut world = World::new();
        let camera = glint::scenes::scene_a(&mut world, 96, 54);
        glint::scenes::apply_scene_a_variant(&mut world, camera, false);
        set_tonemap(&mut world, operator);
        world
    };
    // The tests' renderer keeps the scene colour readable, which keeps the two passes.
    let closing = || {
        let mut r = renderer();
        r.set_scene_color_readable(false);
        r
    };
    let mut app = Headless::with_renderer(scene_a(TonemapOperator::AcesFilmic), closing());
    let frames = app.render().unwrap();
    assert!(
        frames[0].plan.lit_closing().is_some(),
        "the lit pass does not close"
    );
    let aces = app.renderer.read_output(frames[0].camera).unwrap();
    set_tonemap(&mut app.world, TonemapOperator::Reinhard);
    let frames = app.render().unwrap();
    let switched = app.renderer.read_output(frames[0].camera).unwrap();
    assert_eq!(app.renderer.stats().plans_built, 2);
    let mut fresh = Headless::with_renderer(scene_a(TonemapOperator::Reinhard), closing());
    let frames = fresh.render().unwrap();
    let reinhard = fresh.renderer.read_output(frames[0].camera).unwrap();
    assert!(switched != aces, "the switched frame is still ACES");
    assert!(switched == reinhard, "the switched frame is not Reinhard's");
}

fn set_tonemap(world: &mut World, operator: TonemapOperator) {
    for camera in world.query_mut::<&mut Camera>() {
        for effect in &mut camera.post.effects {
            if let PostEffect::Tonemap(t) = effect {
                t.operator = operator;
            }
        }
    }
}

#[test]
fn a_fused_pass_holds_exactly_the_parameter_budget() {
    // Colour correction takes 4 vec4s: 15 of them fill the 60 a pass holds, 16 split into two
    // passes. Both must match the f64 stack, so every parameter reached its shader.
    let corrections = |n: usize| -> Vec<PostEffect> {
        (0..n)
            .map(|i| {
                ColorCorrection {
                    brightness: 0.004 * i as f32,
                    saturation: 1.0 - 0.01 * i as f32,
                    ..Default::default()
                }
                .into()
            })
            .collect()
    };
    assert_eq!(glint::render::post::PARAM_VEC4S, 60);
    let mut r = renderer();
    for (n, passes) in [(15, 1), (16, 2)] {
        let cam = camera(corrections(n));
        let key = World::new().spawn(());
        let f = r
            .render_image(key, &cam, &photo_like(W, H), None, 0)
            .unwrap();
        assert_eq!(post_pass_count(&f.plan), passes, "{n} corrections");
        let worst = gpu_vs_reference(&mut r, &cam, &photo_like(W, H), None, 0);
        assert!(
            worst <= 1,
            "{n} corrections: off the reference by {worst}/255"
        );
    }
}
