//! The frame benchmark: every frame Glint is judged by, against floor passes measured in the
//! same process, alternating so that a machine's drift hits every row alike.
//!
//!     cargo bench --bench frame            (GLINT_BENCH_ROUNDS=N for more or fewer rounds)
//!
//! Rows: the floor (a full-screen copy; a full-screen pass of scene A's 9 lights with the light
//! data as shader constants, and the same with the light data in a uniform array), scene A
//! `plain` and `full`, the showcase (without AA, with MSAA 4×, with FXAA, with SMAA, with TAA,
//! with auto exposure), the game's arena (without AA, with MSAA 4×, with SMAA), and 100 / 1,000 / 10,000
//! moving cubes at 64×64 (CPU ms of step + extract + render submit, and GPU ms). Each
//! figure is the median over rounds; ratios are to the floor of the same run.
//!
//! Every pass is printed with its cost in copy floors, and each row's passes are checked against
//! their budgets ([`BUDGETS`]); the scene rows have goals in F and the 10,000 cubes a CPU goal
//! (≤ 4 × a CPU floor measured in this process): what is over is marked `OVER`.

use std::collections::BTreeMap;
use std::time::Instant;

use glint::prelude::*;
use glint::render::TargetRole;
use glint::render::floor::{FloorProbe, FloorTimes};

const FRAMES_PER_ROUND: usize = 4;

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// One benchmarked world with its own renderer, and what was measured on it.
struct Case {
    name: String,
    app: Headless,
    /// GPU ms per frame, and per pass (summed over passes of the same name).
    gpu: Vec<f64>,
    passes: BTreeMap<&'static str, Vec<f64>>,
    /// Wall ms of step + extract + render submit (no GPU wait).
    cpu: Vec<f64>,
    /// Wall ms of a whole frame to GPU completion.
    wall: Vec<f64>,
    order: Vec<&'static str>,
    plan: String,
    /// CPU ms of building the light clusters' lists, and the last frame's clusters.
    cluster_ms: Vec<f64>,
    clusters: Option<glint::render::lit::ClusterStats>,
}

impl Case {
    fn new(name: impl Into<String>, world: World) -> Self {
        let mut app = Headless::new(world).expect("a renderer");
        app.step(animate);
        app.render().expect("the first frame");
        app.renderer.wait_idle();
        Self {
            name: name.into(),
            app,
            gpu: Vec::new(),
            passes: BTreeMap::new(),
            cpu: Vec::new(),
            wall: Vec::new(),
            order: Vec::new(),
            plan: String::new(),
            cluster_ms: Vec::new(),
            clusters: None,
        }
    }

    /// One round: a timed frame (GPU timestamps) and an untimed one (CPU cost alone), repeated.
    fn round(&mut self) {
        for _ in 0..FRAMES_PER_ROUND {
            self.app.renderer.set_gpu_timing(true);
            let start = Instant::now();
            self.app.step(animate);
            let frames = self.app.render().expect("a frame");
            self.app.renderer.wait_idle();
            self.wall.push(start.elapsed().as_secs_f64() * 1e3);
            let frame = &frames[0];
            self.gpu.push(frame.gpu_ms());
            let mut sums: BTreeMap<&'static str, f64> = BTreeMap::new();
            for t in &frame.timings {
                *sums.entry(t.pass).or_default() += t.gpu_ms;
                if !self.order.contains(&t.pass) {
                    self.order.push(t.pass);
                }
            }
            for (pass, ms) in sums {
                self.passes.entry(pass).or_default().push(ms);
            }
            if self.plan.is_empty() {
                self.plan = frame.plan.to_string();
            }
            if let Some(stats) = frame.light_clusters {
                self.cluster_ms.push(stats.build_ms);
                self.clusters = Some(stats);
            }

            self.app.renderer.set_gpu_timing(false);
            let start = Instant::now();
            self.app.step(animate);
            self.app.render().expect("a frame");
            self.cpu.push(start.elapsed().as_secs_f64() * 1e3);
            self.app.renderer.wait_idle();
        }
    }
}

impl Case {
    /// One frame with the lit pass's fragment invocations counted: (fragments, pixels covered
    /// by geometry, from the depth target), with the scene colour kept in its target.
    fn overdraw(&mut self) -> Option<(u64, u64)> {
        if !self.app.renderer.set_lit_statistics(true) {
            return None;
        }
        // The geometry's fragments only: a lit pass that closes the frame also shades the
        // background, which is no overdraw.
        let readable = self.app.renderer.scene_color_readable();
        self.app.renderer.set_scene_color_readable(true);
        self.app.step(animate);
        let frames = self.app.render().expect("a frame");
        self.app.renderer.set_lit_statistics(false);
        self.app.renderer.set_scene_color_readable(readable);
        let frame = &frames[0];
        let depth = self.app.renderer.read_depth(frame.camera).ok()?;
        // Reverse-Z: the depth target is cleared to 0 (the far plane).
        let covered = depth.iter().filter(|&&d| d > 0.0).count() as u64;
        Some((frame.lit_fragments?, covered))
    }
}

/// A row's name and the world it renders.
type Row = (&'static str, fn() -> World);

/// What a budget is measured in: copy floors, or 9-light floors (the lit pass).
#[derive(Clone, Copy, PartialEq)]
enum Unit {
    Copies,
    Lights,
}

/// A pass budget at 1280×720: the passes whose names start with `prefix`, summed, cost at most
/// `fixed` + `per_gather` × (the share of tiles whose motion-blur gather runs) of `unit`.
struct Budget {
    what: &'static str,
    prefix: &'static str,
    unit: Unit,
    fixed: f64,
    per_gather: f64,
}

/// The budgets of issue 23. Motion blur's tile passes and the copy its still tiles make are
/// allowed half a copy; a tile that gathers may cost up to 8 copies' worth (16 samples, about 16
/// sampler taps a pixel: 8.9 copies on lavapipe by the floor probe), in proportion to its share.
const BUDGETS: [Budget; 11] = [
    Budget {
        what: "lit pass",
        prefix: "lit",
        unit: Unit::Lights,
        fixed: 1.3,
        per_gather: 0.0,
    },
    Budget {
        what: "bloom, all passes",
        prefix: "bloom",
        unit: Unit::Copies,
        fixed: 1.5,
        per_gather: 0.0,
    },
    Budget {
        what: "motion blur, all passes",
        prefix: "motion",
        unit: Unit::Copies,
        fixed: 0.5,
        per_gather: 8.0,
    },
    Budget {
        what: "depth of field, all passes",
        prefix: "dof",
        unit: Unit::Copies,
        fixed: 2.5,
        per_gather: 0.0,
    },
    Budget {
        what: "FXAA",
        prefix: "fxaa",
        unit: Unit::Copies,
        fixed: 1.5,
        per_gather: 0.0,
    },
    Budget {
        what: "SMAA, all passes",
        prefix: "smaa",
        unit: Unit::Copies,
        fixed: 2.0,
        per_gather: 0.0,
    },
    Budget {
        what: "TAA resolve",
        prefix: "taa resolve",
        unit: Unit::Copies,
        fixed: 1.5,
        per_gather: 0.0,
    },
    Budget {
        what: "auto exposure's histogram",
        prefix: "exposure histogram",
        unit: Unit::Copies,
        fixed: 0.5,
        per_gather: 0.0,
    },
    Budget {
        what: "MSAA resolve",
        prefix: "msaa resolve",
        unit: Unit::Copies,
        fixed: 1.5,
        per_gather: 0.0,
    },
    Budget {
        what: "ambient occlusion, all passes",
        prefix: "ao ",
        unit: Unit::Copies,
        fixed: 3.0,
        per_gather: 0.0,
    },
    Budget {
        what: "closing pass (fused, alone)",
        prefix: "fused",
        unit: Unit::Copies,
        fixed: 1.0,
        per_gather: 0.0,
    },
];

fn scene_a(full: bool) -> World {
    let mut world = World::new();
    let camera = glint::scenes::scene_a(&mut world, 1280, 720);
    glint::scenes::apply_scene_a_variant(&mut world, camera, full);
    world
}

/// The showcase with `msaa` samples and `filter` (FXAA, SMAA) at the end of its stack.
fn showcase(msaa: u32, filter: Option<glint::scene::post::PostEffect>) -> World {
    let mut world = World::new();
    let camera = glint::scenes::showcase(&mut world, 1280, 720);
    if let Ok(mut cam) = world.get::<&mut Camera>(camera) {
        cam.post = glint::showcase::post_stack();
        cam.msaa = msaa;
        cam.post.effects.extend(filter);
    }
    world
}

/// The showcase with TAA leading its stack (on the HDR colour, before motion blur, bloom and
/// depth of field).
fn showcase_taa() -> World {
    let mut world = showcase(1, None);
    for cam in world.query_mut::<&mut Camera>() {
        cam.post
            .effects
            .insert(0, glint::scene::post::Taa::default().into());
    }
    world
}

/// The showcase with auto exposure before its tonemap (metering what bloom, motion blur and
/// depth of field leave).
fn showcase_auto_exposure() -> World {
    let world = showcase(1, None);
    let mut cams = world.query::<&mut Camera>();
    for cam in cams.iter() {
        let at = cam
            .post
            .effects
            .iter()
            .position(|e| matches!(e, PostEffect::Tonemap(_)));
        let at = at.unwrap_or(cam.post.effects.len());
        cam.post
            .effects
            .insert(at, glint::scene::post::AutoExposure::default().into());
    }
    drop(cams);
    world
}

/// The game's arena as it plays, with `msaa` samples and `filter` at the end of its stack.
fn arena(msaa: u32, filter: Option<glint::scene::post::PostEffect>) -> World {
    let mut world = World::new();
    let camera = glint::app::demos::arena::build(&mut world, 1280, 720);
    if let Ok(mut cam) = world.get::<&mut Camera>(camera) {
        cam.msaa = msaa;
        cam.post.effects.extend(filter);
    }
    world
}

/// A row's goal in floors F (issue 23), where it has one.
fn row_goal(name: &str) -> Option<f64> {
    match name {
        "scene A plain" => Some(1.3),
        "scene A full" => Some(2.3),
        "showcase" => Some(3.0),
        _ => None,
    }
}

/// The CPU floor of a frame of `n` moving objects, in ms: per object a spin (a rotation from
/// the time), the f64 model and normal matrices, and a 128-byte copy into an instance array,
/// in one flat loop. The median of `frames` frames.
fn cpu_floor(n: usize, frames: usize) -> f64 {
    use glint::scene::normal_matrix;
    let placed: Vec<(Vec3, f32)> = (0..n)
        .map(|i| {
            (
                Vec3::new(i as f32 % 100.0, 0.5, (i / 100) as f32),
                1.0 + (i % 7) as f32 * 0.1,
            )
        })
        .collect();
    let mut instances = vec![[0.0f32; 32]; n];
    let mut times = Vec::with_capacity(frames);
    for frame in 0..frames {
        let t = frame as f64 / 60.0;
        let start = Instant::now();
        for ((at, speed), out) in placed.iter().zip(&mut instances) {
            let rotation = Quat::from_axis_angle(Vec3::Y, (*speed as f64 * t) as f32);
            let model = Transform::from_translation(*at)
                .with_scale(Vec3::splat(0.5))
                .with_rotation(rotation)
                .matrix_f64();
            let normal = glam::DMat4::from_mat3(normal_matrix(&model));
            out[..16].copy_from_slice(&model.as_mat4().to_cols_array());
            out[16..].copy_from_slice(&normal.as_mat4().to_cols_array());
        }
        std::hint::black_box(&instances);
        times.push(start.elapsed().as_secs_f64() * 1e3);
    }
    median(&mut times)
}

/// The many-lights rows: lamps of range 1.5 over the 40 × 40 floor, then lamps at a fixed
/// density (about 2 reaching each point of the floor: their range shrinks as their number grows).
fn lamp_rows() -> Vec<(String, usize, f32)> {
    let mut rows: Vec<(String, usize, f32)> = [16, 256, 1_024, 4_096]
        .into_iter()
        .map(|n| (format!("{n} lamps of range 1.5"), n, 1.5))
        .collect();
    let side = glint::scenes::LAMP_FLOOR_SIDE;
    for n in [256usize, 1_024, 4_096, 16_384, 65_536] {
        // n π r² / side² = 2 (the lamps hang 0.15 r up: their discs are 0.99 r across).
        let range = (2.0 * side * side / (std::f32::consts::PI * n as f32)).sqrt() / 0.989;
        rows.push((format!("{n} lamps at density 2"), n, range));
    }
    rows
}

fn lamps(count: usize, range: f32) -> World {
    let mut world = World::new();
    let lamps = glint::scenes::Lamps {
        count,
        range,
        moving: false,
        bulbs: false,
    };
    glint::scenes::lamp_floor(&mut world, lamps, 1280, 720);
    world
}

fn cubes(n: usize) -> World {
    let mut world = World::new();
    glint::scenes::moving_cubes(&mut world, n, 64, 64);
    world
}

fn main() {
    let rounds: usize = std::env::var("GLINT_BENCH_ROUNDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(5);
    // GLINT_BENCH_ONLY=name,name keeps the rows whose names contain one of them (scene A plain
    // always runs: its scene and camera feed the floor pass).
    let only: Option<Vec<String>> = std::env::var("GLINT_BENCH_ONLY")
        .ok()
        .map(|s| s.split(',').map(str::to_owned).collect());
    let wanted = |name: &str| {
        only.as_ref()
            .is_none_or(|o| o.iter().any(|w| name.contains(w.as_str())))
    };
    let builders: [Row; 13] = [
        ("scene A full", || scene_a(true)),
        ("showcase", || showcase(1, None)),
        ("showcase, MSAA 4×", || showcase(4, None)),
        ("showcase, FXAA", || {
            showcase(1, Some(glint::scene::post::Fxaa::default().into()))
        }),
        ("showcase, SMAA", || {
            showcase(1, Some(glint::scene::post::Smaa::default().into()))
        }),
        ("showcase, TAA", showcase_taa),
        ("showcase, auto exposure", showcase_auto_exposure),
        ("arena", || arena(1, None)),
        ("arena, MSAA 4×", || arena(4, None)),
        ("arena, SMAA", || {
            arena(1, Some(glint::scene::post::Smaa::default().into()))
        }),
        ("100 cubes (64×64)", || cubes(100)),
        ("1,000 cubes (64×64)", || cubes(1_000)),
        ("10,000 cubes (64×64)", || cubes(10_000)),
    ];
    let mut cases = vec![Case::new("scene A plain", scene_a(false))];
    if wanted("ambient occlusion") {
        // Ambient occlusion at its default, and at the report's other settings.
        for (name, ao) in [
            (
                "scene A plain, ambient occlusion",
                AmbientOcclusion::default(),
            ),
            (
                "scene A plain, ambient occlusion 2×2 half",
                AmbientOcclusion::default().with_quality(2, 2),
            ),
            (
                "scene A plain, ambient occlusion 4×8 full",
                AmbientOcclusion::default()
                    .with_quality(4, 8)
                    .with_half_resolution(false),
            ),
        ] {
            let mut world = scene_a(false);
            for camera in world.query_mut::<&mut Camera>() {
                camera.ambient_occlusion = Some(ao);
            }
            cases.push(Case::new(name, world));
        }
    }
    if wanted("back to front") {
        // What the front-to-back order buys: the same frame drawn back to front.
        let mut case = Case::new("scene A plain, back to front", scene_a(false));
        case.app.renderer.set_front_to_back(false);
        cases.push(case);
    }
    if wanted("two passes") {
        // What closing the frame in the lit pass buys: the same frame as lit pass + fused pass.
        let mut case = Case::new("scene A plain, two passes", scene_a(false));
        case.app.renderer.set_scene_color_readable(true);
        cases.push(case);
    }
    if wanted("no shadows") {
        // What the showcase's shadows cost its lit pass: the same frame with no light casting.
        let mut world = showcase(1, None);
        for light in world.query_mut::<&mut DirectionalLight>() {
            light.shadows = None;
        }
        for light in world.query_mut::<&mut PointLight>() {
            light.shadows = None;
        }
        for light in world.query_mut::<&mut SpotLight>() {
            light.shadows = None;
        }
        cases.push(Case::new("showcase, no shadows", world));
    }
    if wanted("no sky") {
        // What the showcase's sky and spot light cost: the same frame without either.
        let mut world = showcase(1, None);
        let extra: Vec<Entity> = world
            .query::<(Entity, Option<&Environment>, Option<&SpotLight>)>()
            .iter()
            .filter(|(_, e, s)| e.is_some() || s.is_some())
            .map(|(entity, _, _)| entity)
            .collect();
        for entity in extra {
            world.despawn(entity).unwrap();
        }
        cases.push(Case::new("showcase, no sky or spot", world));
        // The sky alone: without the spot light (and its shadow map).
        let spots_of = |world: &World| -> Vec<Entity> {
            world
                .query::<(Entity, &SpotLight)>()
                .iter()
                .map(|(entity, _)| entity)
                .collect()
        };
        let mut world = showcase(1, None);
        for entity in spots_of(&world) {
            world.despawn(entity).unwrap();
        }
        // The sky's light without its skybox: what lighting by it costs the geometry.
        let mut lit_only = showcase(1, None);
        for entity in spots_of(&lit_only) {
            lit_only.despawn(entity).unwrap();
        }
        for environment in lit_only.query_mut::<&mut Environment>() {
            environment.skybox = false;
        }
        cases.push(Case::new("showcase, no spot", world));
        cases.push(Case::new("showcase, no spot, sky not drawn", lit_only));
    }
    for (name, build) in builders {
        if wanted(name) {
            cases.push(Case::new(name, build()));
        }
    }
    if wanted("every light") {
        // What the clusters cost or buy a scene of few lights: every fragment looping over
        // every light, as before the clusters.
        for (name, world) in [
            ("scene A plain, every light", scene_a(false)),
            ("showcase, every light", showcase(1, None)),
        ] {
            let mut case = Case::new(name, world);
            case.app.renderer.set_light_clusters(None);
            cases.push(case);
        }
    }
    for (name, count, range) in lamp_rows() {
        if wanted(&name) {
            cases.push(Case::new(name, lamps(count, range)));
        }
    }
    // The grid's choice: 1,024 lamps on other tile sizes and slice counts (only when asked for
    // by name: GLINT_BENCH_ONLY=grid).
    if only.as_ref().is_some_and(|o| o.iter().any(|w| w == "grid")) {
        for (tile, slices) in [(32, 16), (64, 8), (64, 32), (128, 16)] {
            let grid = glint::render::lit::ClusterGrid {
                tile,
                slices,
                always: true,
            };
            for (count, range) in [(1_024, 1.5), (65_536, 0.126)] {
                let name = format!("{count} lamps, grid {tile} px × {slices}");
                let mut case = Case::new(name, lamps(count, range));
                case.app.renderer.set_light_clusters(Some(grid));
                cases.push(case);
            }
        }
    }
    // What the clusters buy: the same lamps with every fragment looping over every light (slow:
    // only when asked for by name).
    if only
        .as_ref()
        .is_some_and(|o| o.iter().any(|w| w == "every light"))
    {
        for count in [16, 256, 1_024] {
            let mut case = Case::new(format!("{count} lamps, every light"), lamps(count, 1.5));
            case.app.renderer.set_light_clusters(None);
            cases.push(case);
        }
    }
    let probe_scene = cases[0].app.snapshot();
    let ctx = cases[0].app.renderer.context();
    println!("adapter: {}", cases[0].app.renderer.adapter_name());
    // Scene A spawns its ground plane first; the floor pass shades that plane's material.
    let plane = probe_scene.draws[0].material.clone();
    let Some(mut floor) = FloorProbe::new(ctx, &probe_scene, &probe_scene.cameras[0], &plane)
    else {
        println!("this adapter has no timestamp queries: nothing to measure");
        return;
    };
    floor.measure(ctx);

    let mut floors: Vec<FloorTimes> = Vec::new();
    for round in 0..rounds {
        eprint!("\rround {}/{rounds}", round + 1);
        for case in &mut cases {
            case.round();
        }
        let ctx = cases[0].app.renderer.context();
        for _ in 0..3 {
            floors.push(floor.measure(ctx));
        }
    }
    eprintln!();
    let copy = median(&mut floors.iter().map(|f| f.copy_ms).collect::<Vec<_>>());
    let lights = median(&mut floors.iter().map(|f| f.lights_ms).collect::<Vec<_>>());
    let lights_uniform = median(
        &mut floors
            .iter()
            .map(|f| f.lights_uniform_ms)
            .collect::<Vec<_>>(),
    );
    let copy_output = median(&mut floors.iter().map(|f| f.copy_output_ms).collect::<Vec<_>>());
    let floor_ms = copy + lights;
    println!(
        "rounds {rounds} × {FRAMES_PER_ROUND} frames per row; medians; floor F = copy + 9-light = {floor_ms:.2} ms\n"
    );
    println!("| row | GPU ms | × F | goal | CPU ms | frame ms (to GPU done) |");
    println!("|---|---:|---:|---:|---:|---:|");
    println!(
        "| floor: full-screen copy (1280×720, Rgba16Float) | {copy:.2} | {:.2} | | | |",
        copy / floor_ms
    );
    println!(
        "| (the same copy into the 8-bit sRGB output: {:.2} × the HDR copy) | {copy_output:.2} | {:.2} | | | |",
        copy_output / copy,
        copy_output / floor_ms
    );
    println!(
        "| floor: full-screen 9-light pass, lights as constants | {lights:.2} | {:.2} | | | |",
        lights / floor_ms
    );
    println!(
        "| (the same, lights from a uniform array in loops: {:.2} × the constants) | {lights_uniform:.2} | {:.2} | | | |",
        lights_uniform / lights,
        lights_uniform / floor_ms
    );
    let mut cpu_rows = Vec::new();
    for case in &mut cases {
        let gpu = median(&mut case.gpu);
        let cpu = median(&mut case.cpu);
        let wall = median(&mut case.wall);
        let goal = row_goal(&case.name).map_or(String::new(), |g| {
            let verdict = if gpu / floor_ms <= g { "ok" } else { "OVER" };
            format!("≤ {g} {verdict}")
        });
        println!(
            "| {} | {gpu:.2} | {:.2} | {goal} | {cpu:.2} | {wall:.2} |",
            case.name,
            gpu / floor_ms
        );
        if case.name.contains("cubes") {
            cpu_rows.push((case.name.clone(), case.app.snapshot().draws.len(), cpu));
        }
    }
    if !cpu_rows.is_empty() {
        println!(
            "\nCPU per frame (step + extract + render submit) against a CPU floor in this process \
             (per object: spin, f64 model + normal matrix, 128-byte copy; goal ≤ 4 × at 10,000):"
        );
    }
    for (name, objects, cpu) in cpu_rows {
        let floor = cpu_floor(objects, 41);
        let goal = if objects >= 10_000 {
            if cpu <= 4.0 * floor { "  ok" } else { "  OVER" }
        } else {
            ""
        };
        println!(
            "  {name:<22} {cpu:8.3} ms   floor {floor:7.3} ms   {:6.1} × floor{goal}",
            cpu / floor
        );
    }
    println!("\nTiles that run a gather (the others copy their pixels):");
    let mut motion_shares = Vec::new();
    for case in &cases {
        let camera = case.app.snapshot().cameras[0].entity;
        let renderer = &case.app.renderer;
        let share = |effect, slot, costly: &dyn Fn([f32; 4]) -> bool| {
            let role = TargetRole::Private { effect, slot };
            renderer.read_target(camera, role).ok().map(|t| {
                let n = t.pixels.iter().filter(|&&p| costly(p)).count();
                (n as f64 / t.pixels.len() as f64, t.pixels.len())
            })
        };
        let motion = share(glint::render::post::motion::TARGETS, 1, &|p| {
            p[0] * p[0] + p[1] * p[1] >= 0.25
        });
        let dof = share(glint::render::post::dof::TARGETS, 2, &|p| p[0] >= 0.5);
        let show = |s: Option<(f64, usize)>| {
            s.map_or("-".into(), |(f, n)| format!("{:.0} % of {n}", 100.0 * f))
        };
        if motion.is_some() || dof.is_some() {
            println!(
                "  {:<22} motion blur: {:<16} depth of field: {}",
                case.name,
                show(motion),
                show(dof)
            );
        }
        motion_shares.push(motion.map_or(0.0, |m| m.0));
    }
    lamp_table(&mut cases, lights);
    let mut over = 0;
    for (case, motion_share) in cases.iter_mut().zip(&motion_shares) {
        println!(
            "\n{}: GPU ms per pass (× copy floor, × 9-light floor)",
            case.name
        );
        let mut spent = BTreeMap::new();
        for pass in &case.order {
            let ms = median(case.passes.get_mut(pass).expect("timed"));
            println!(
                "  {pass:<22} {ms:8.2}   {:6.2} × copy   {:5.2} × lights",
                ms / copy,
                ms / lights
            );
            if let Some(i) = BUDGETS.iter().position(|b| pass.starts_with(b.prefix)) {
                *spent.entry(i).or_insert(0.0) += ms;
            }
        }
        // Budgets hold at 1280×720; the cube rows are 64×64.
        if case.name.contains("64×64") {
            continue;
        }
        for (i, ms) in spent {
            let budget = &BUDGETS[i];
            let (cost, unit) = match budget.unit {
                Unit::Copies => (ms / copy, "copies"),
                Unit::Lights => (ms / lights, "× 9-light floor"),
            };
            let allowed = budget.fixed + budget.per_gather * motion_share;
            let verdict = if cost <= allowed { "ok" } else { "OVER" };
            over += usize::from(cost > allowed);
            println!(
                "    budget: {:<28} {cost:6.2} of {allowed:5.2} {unit:<16} {verdict}",
                budget.what
            );
            if budget.unit == Unit::Lights {
                // The floor a lit pass whose lights move can reach: their data in a buffer.
                println!(
                    "            {:<28} {:6.2} × the 9-light floor with lights from uniforms",
                    "",
                    ms / lights_uniform
                );
            }
            if budget.prefix == "fused" {
                // A pass that writes the camera's image also pays the target's sRGB encode.
                println!(
                    "            {:<28} {:6.2} × the copy into the sRGB output",
                    "",
                    ms / copy_output
                );
            }
        }
    }
    println!("\n{over} budgets over.");
    println!(
        "\nDepth complexity: lit-pass fragment shader invocations (pipeline statistics) per pixel \
         the frame covers. Lavapipe counts fragments before the depth test (the back-to-front row \
         counts the same), so this is what early depth testing has to reject, not what is shaded:"
    );
    for case in &mut cases {
        match case.overdraw() {
            Some((fragments, covered)) => println!(
                "  {:<22} {fragments:>9} fragments / {covered:>8} covered pixels = {:.2}",
                case.name,
                fragments as f64 / covered.max(1) as f64
            ),
            None => println!(
                "  {:<22} (no pipeline statistics on this adapter)",
                case.name
            ),
        }
    }
    if std::env::var_os("GLINT_BENCH_PLANS").is_some() {
        for case in &cases {
            println!("\n{}\n{}", case.name, case.plan);
        }
    }
    if wanted("propagation") {
        propagation_rows();
    }
}

/// The many-lights rows: the lit pass against the 9-light floor, the CPU cost of the cluster
/// lists, and the lists' lengths, with the goals of issue 35.
fn lamp_table(cases: &mut [Case], lights: f64) {
    let lamp_cases: Vec<&mut Case> = cases
        .iter_mut()
        .filter(|c| c.name.contains("lamps"))
        .collect();
    if lamp_cases.is_empty() {
        return;
    }
    println!(
        "\nMany lights: the 40 × 40 m floor from above at 1280×720 (goals: 1,024 lamps of range 1.5 \
         ≤ 1.5 × the 9-light floor; at density 2 the lit pass grows ≤ 1.5 × from 256 to 65,536 \
         lamps; building the lists at 65,536 < 1/3 of the frame's GPU time)"
    );
    println!(
        "| row | lit GPU ms | × 9-light floor | frame GPU ms | lists CPU ms | lights per cluster (mean, occupied mean, max) | overflowed |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|");
    let mut density = Vec::new();
    for case in lamp_cases {
        let lit = median(
            case.passes
                .get_mut("lit")
                .map_or(&mut [][..], |v| &mut v[..]),
        );
        let gpu = median(&mut case.gpu);
        let build = median(&mut case.cluster_ms);
        let (mean, max, overflowed) = case.clusters.map_or(("-".to_owned(), 0, 0), |s| {
            let occupied = f64::from(s.entries) / f64::from(s.occupied.max(1));
            (
                format!("{:.2}, {occupied:.2}", s.mean_lights()),
                s.max_lights,
                s.overflowed,
            )
        });
        let mut verdict = String::new();
        if case.name == "1024 lamps of range 1.5" {
            verdict = if lit / lights <= 1.5 { " ok" } else { " OVER" }.into();
        }
        if case.name == "65536 lamps at density 2" {
            verdict = if build < gpu / 3.0 {
                " (lists ok)"
            } else {
                " (lists OVER)"
            }
            .into();
        }
        if case.name.contains("density") {
            density.push(lit);
        }
        println!(
            "| {}{verdict} | {lit:.2} | {:.2} | {gpu:.2} | {build:.3} | {mean}, {max} | {overflowed} |",
            case.name,
            lit / lights
        );
    }
    if let (Some(first), Some(last)) = (density.first(), density.last()) {
        let growth = last / first;
        let verdict = if growth <= 1.5 { "ok" } else { "OVER" };
        println!(
            "  at density 2 the lit pass grows {growth:.2} × from the fewest lamps to the most: {verdict}"
        );
    }
}

/// A tree of 100,000 entities: 1,000 roots, each with 9 children, each with 10 leaves. Returns
/// the world and its leaves.
fn forest() -> (World, Vec<Entity>) {
    use glint::scene::Parent;
    let mut world = World::new();
    let mut leaves = Vec::new();
    let local = |i: usize| {
        Transform::from_translation(Vec3::new((i % 10) as f32, 0.5, (i / 10 % 10) as f32))
            .with_rotation(Quat::from_rotation_y(i as f32 * 0.1))
    };
    for r in 0..1_000 {
        let root = world.spawn((local(r).with_scale(Vec3::splat(0.5)),));
        for c in 0..9 {
            let child = world.spawn((local(c), Parent(root)));
            for l in 0..10 {
                leaves.push(world.spawn((local(l), Parent(child))));
            }
        }
    }
    (world, leaves)
}

/// The floor of propagation: the same 100,000 global matrices built in one flat loop over an
/// array in tree order (parent × local, f64). The median of `frames` frames, in ms.
fn propagation_floor(frames: usize) -> f64 {
    let local = |i: usize| {
        Transform::from_translation(Vec3::new((i % 10) as f32, 0.5, (i / 10 % 10) as f32))
            .with_rotation(Quat::from_rotation_y(i as f32 * 0.1))
    };
    // (parent index or none, local) in an order where parents come first.
    let mut nodes: Vec<(Option<usize>, Transform)> = Vec::with_capacity(100_000);
    for r in 0..1_000 {
        let root = nodes.len();
        nodes.push((None, local(r).with_scale(Vec3::splat(0.5))));
        for c in 0..9 {
            let child = nodes.len();
            nodes.push((Some(root), local(c)));
            for l in 0..10 {
                nodes.push((Some(child), local(l)));
            }
        }
    }
    let mut globals = vec![glam::DMat4::IDENTITY; nodes.len()];
    let mut times = Vec::with_capacity(frames);
    for _ in 0..frames {
        let start = Instant::now();
        for (i, (parent, local)) in nodes.iter().enumerate() {
            let parent = parent.map_or(glam::DMat4::IDENTITY, |p| globals[p]);
            globals[i] = parent * local.matrix_f64();
        }
        std::hint::black_box(&globals);
        times.push(start.elapsed().as_secs_f64() * 1e3);
    }
    median(&mut times)
}

/// Scene-graph propagation of 100,000 entities against its flat floor: a tree that does not
/// move (only the check), 1 % of the leaves moving each frame, and every root moving (all of it
/// recomputed).
fn propagation_rows() {
    use glint::scene::propagate_transforms;
    const FRAMES: usize = 31;
    let floor = propagation_floor(FRAMES);
    println!(
        "
Scene graph: propagating 100,000 entities (1,000 trees of 1 + 9 + 90) against a flat \
         loop building the same global matrices ({floor:.3} ms):"
    );
    let (mut world, leaves) = forest();
    propagate_transforms(&mut world); // builds the children lists and globals once
    let roots: Vec<Entity> = world
        .query::<Entity>()
        .without::<&glint::scene::Parent>()
        .iter()
        .collect();
    for (name, moving) in [
        ("static tree", Vec::new()),
        (
            "1 % of the entities moving",
            leaves.iter().step_by(90).copied().collect(),
        ),
        ("every root moving", roots),
    ] {
        let mut times = Vec::with_capacity(FRAMES);
        for frame in 0..FRAMES {
            for &e in &moving {
                if let Ok(mut t) = world.get::<&mut Transform>(e) {
                    t.rotation = Quat::from_rotation_y(frame as f32 * 0.01);
                }
            }
            let start = Instant::now();
            propagate_transforms(&mut world);
            times.push(start.elapsed().as_secs_f64() * 1e3);
        }
        let ms = median(&mut times);
        println!(
            "  {name:<28} {ms:8.3} ms   {:6.2} × floor   ({} moved)",
            ms / floor,
            moving.len()
        );
    }
    // A game's churn: each frame one new leaf joins a tree and the one before it leaves.
    let mut times = Vec::with_capacity(FRAMES);
    let mut last: Option<Entity> = None;
    for frame in 0..FRAMES {
        let parent = leaves[frame * 997 % leaves.len()];
        let leaf = world.spawn((Transform::IDENTITY, glint::scene::Parent(parent)));
        if let Some(old) = last.replace(leaf) {
            let _ = world.despawn(old);
        }
        let start = Instant::now();
        propagate_transforms(&mut world);
        times.push(start.elapsed().as_secs_f64() * 1e3);
    }
    let ms = median(&mut times);
    println!(
        "  {:<28} {ms:8.3} ms   {:6.2} × floor",
        "a leaf joins, one leaves",
        ms / floor
    );
}
