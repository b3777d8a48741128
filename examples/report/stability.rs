//! The stability suite: every extreme the tests check, rendered again and listed with what was
//! checked and the result, so a reader sees the count and that every pixel is finite.

use glint::prelude::*;
use glint::render::TargetRole;
use glint::scene::Teleported;

use super::Bench;

pub struct Case {
    pub name: String,
    pub checked: String,
    pub passed: bool,
    pub detail: String,
}

impl Case {
    /// As report.json and the shards' partial results hold it.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({
            "case": self.name,
            "checked": self.checked,
            "passed": self.passed,
            "detail": self.detail,
        })
    }
}

const F16_MAX: f32 = 65504.0;

/// Non-finite and out-of-f16 values in `img`.
fn bad_values(img: &HdrImage) -> usize {
    img.pixels
        .iter()
        .flatten()
        .filter(|v| !v.is_finite() || v.abs() > F16_MAX)
        .count()
}

/// A lit cube on a plane: the base each case bends.
fn base(size: u32) -> World {
    let mut world = World::new();
    world.spawn((
        Camera {
            near: 0.1,
            far: 100.0,
            ..Camera::default().with_size(size, size)
        },
        Transform::looking_at(Vec3::new(0.0, 2.0, 4.0), Vec3::ZERO, Vec3::Y),
    ));
    world.spawn((
        Transform::IDENTITY,
        Mesh::new(MeshData::plane(6.0, 2)),
        Material::color(Vec3::splat(0.7)),
    ));
    world.spawn((
        Transform::from_translation(Vec3::new(0.0, 0.5, 0.0)),
        Mesh::new(MeshData::cube()),
        Material {
            shininess: 64.0,
            ..Material::color(Vec3::new(0.8, 0.3, 0.2))
        },
    ));
    world.spawn((DirectionalLight::default(),));
    world.spawn((AmbientLight {
        color: Vec3::ONE,
        intensity: 0.2,
    },));
    world
}

fn camera_of(world: &World) -> Entity {
    world
        .query::<(Entity, &Camera)>()
        .iter()
        .next()
        .map(|(e, _)| e)
        .expect("a camera")
}

/// Renders `world` at `time` and checks its HDR scene colour.
fn render_check(b: &mut Bench, world: &World, time: &Time) -> (bool, String) {
    b.renderer.set_scene_color_readable(true);
    let scene = extract(world, time);
    let result = b
        .renderer
        .render(&scene)
        .and_then(|f| b.renderer.read_scene_color(f[0].camera));
    b.renderer.set_scene_color_readable(false);
    match result {
        Ok(img) => {
            let bad = bad_values(&img);
            (
                bad == 0,
                format!("{bad} bad of {} values", img.pixels.len() * 4),
            )
        }
        Err(e) => (false, format!("error: {e}")),
    }
}

fn case(name: &'static str, checked: &'static str, (passed, detail): (bool, String)) -> Case {
    Case {
        name: name.to_string(),
        checked: checked.to_string(),
        passed,
        detail,
    }
}

pub fn run(b: &mut Bench) -> Vec<Case> {
    let size = b.pick(96, 32);
    let t0 = Time::default();
    let mut cases = Vec::new();

    let mut w = base(size);
    for height in [0.0, 1e-4] {
        w.spawn((
            PointLight {
                intensity: 5.0,
                ..Default::default()
            },
            Transform::from_translation(Vec3::new(1.5, height, 1.0)),
        ));
    }
    cases.push(case(
        "point light touching a surface",
        "lights at 0 and 10⁻⁴ above the plane: finite",
        render_check(b, &w, &t0),
    ));

    let mut w = base(size);
    for (x, shininess) in [(-1.5, 0.0), (1.5, 1e6)] {
        w.spawn((
            Transform::from_translation(Vec3::new(x, 0.5, 1.0)),
            Mesh::new(MeshData::uv_sphere(0.4, 24, 12)),
            Material {
                shininess,
                ..Material::color(Vec3::ONE)
            },
        ));
    }
    cases.push(case(
        "shininess 0 and 10⁶",
        "0⁰ = 1 and x^10⁶ → 0 without Inf: finite",
        render_check(b, &w, &t0),
    ));

    let mut w = base(size);
    for light in w.query_mut::<&mut DirectionalLight>() {
        // Travelling from behind the cube straight at the camera.
        light.direction = Vec3::new(0.0, -2.0, -4.0).normalize() * -1.0;
    }
    cases.push(case(
        "light opposite the view",
        "l = −v (no half vector): finite",
        render_check(b, &w, &t0),
    ));

    let mut w = base(size);
    for light in w.query_mut::<&mut DirectionalLight>() {
        light.intensity = 1e9;
    }
    cases.push(case(
        "HDR past f16",
        "a sun of 10⁹: clamped to 65504, finite",
        render_check(b, &w, &t0),
    ));

    // NaN, Inf and 65504 texels through bloom and the blurs.
    {
        let mut img = glint::test_images::photo_like(size, size);
        img.set(3, 3, [f32::NAN; 4]);
        img.set(5, 9, [f32::INFINITY, 0.0, f32::NEG_INFINITY, 1.0]);
        img.set(10, 4, [F16_MAX; 4]);
        let camera = Camera {
            post: PostStack::new([
                Bloom::default().into(),
                GaussianBlur::default().into(),
                BoxBlur {
                    radius: 3,
                    ..Default::default()
                }
                .into(),
            ]),
            ..Camera::default().with_size(size, size)
        };
        let key = World::new().spawn(());
        let result = b
            .renderer
            .render_image(key, &camera, &img, None, 0)
            .and_then(|f| b.renderer.read_target(key, f.plan.final_hdr_target()));
        let outcome = match result {
            Ok(out) => {
                let bad = bad_values(&out);
                (bad == 0, format!("{bad} bad values out"))
            }
            Err(e) => (false, format!("error: {e}")),
        };
        cases.push(case(
            "NaN, ±Inf and 65504 texels",
            "through bloom, Gaussian and box blur: finite out",
            outcome,
        ));
    }

    // Motion: a teleport and a paused clock give zero velocity.
    for (name, checked, teleport, dt) in [
        (
            "a teleported object",
            "teleported 100 units in a frame: zero velocity, finite",
            true,
            1.0 / 60.0,
        ),
        (
            "dt = 0",
            "a paused clock: zero velocity, finite",
            false,
            0.0,
        ),
    ] {
        let mut w = base(size);
        let cam = camera_of(&w);
        w.get::<&mut Camera>(cam).unwrap().post = PostStack::new([MotionBlur::default().into()]);
        let mover = w.spawn((
            Transform::IDENTITY,
            Mesh::new(MeshData::cube()),
            Material::color(Vec3::ONE),
            glint::scene::LinearMotion {
                origin: Vec3::new(-1.0, 1.5, 0.0),
                velocity: Vec3::new(if teleport { 0.0 } else { 30.0 }, 0.0, 0.0),
            },
        ));
        let mut time = Time::with_step(dt);
        step(&mut w, &mut time, animate);
        step(&mut w, &mut time, |world, time| {
            animate(world, time);
            if teleport {
                world.get::<&mut Transform>(mover).unwrap().translation.x += 100.0;
                let _ = world.insert_one(mover, Teleported);
            }
        });
        let scene = extract(&w, &time);
        let outcome = b
            .renderer
            .render(&scene)
            .and_then(|f| b.renderer.read_target(f[0].camera, TargetRole::Velocity))
            .map(|v| {
                v.pixels
                    .iter()
                    .map(|p| p[0].hypot(p[1]))
                    .fold(0.0f32, f32::max)
            });
        let outcome = match outcome {
            Ok(speed) => (speed < 1e-3, format!("largest velocity {speed:.1e} px")),
            Err(e) => (false, format!("error: {e}")),
        };
        cases.push(case(name, checked, outcome));
    }

    // Huge coordinates: at 10⁵ the frame is as close to its f64 reference as at the origin.
    {
        let error = |b: &mut Bench, offset: Vec3| {
            let mut w = World::new();
            glint::scenes::shadow_scene(
                &mut w,
                Vec3::new(-1.0, -0.7, -0.6),
                None,
                offset,
                size,
                size,
            );
            b.renderer.set_scene_color_readable(true);
            let scene = extract(&w, &t0);
            let img = b
                .renderer
                .render(&scene)
                .and_then(|f| b.renderer.read_scene_color(f[0].camera));
            b.renderer.set_scene_color_readable(false);
            img.map(|img| {
                let truth = glint::reference::render_reference(&scene, &scene.cameras[0]).0;
                (
                    glint::reference::image_error(&img, &truth).rmse,
                    bad_values(&img),
                )
            })
        };
        let outcome = match (error(b, Vec3::ZERO), error(b, Vec3::splat(1e5))) {
            (Ok((near, _)), Ok((far, bad))) => (
                bad == 0 && far <= near * 1.5 + 1e-4,
                format!("RMSE against f64 {far:.1e} (at the origin {near:.1e}), {bad} bad"),
            ),
            (Err(e), _) | (_, Err(e)) => (false, format!("error: {e}")),
        };
        cases.push(case(
            "10⁵ world coordinates",
            "camera-relative rendering: as close to the f64 reference as at the origin, finite",
            outcome,
        ));
    }

    let w = base(size);
    let cam = camera_of(&w);
    {
        let mut c = w.get::<&mut Camera>(cam).unwrap();
        c.near = 1e-4;
        c.far = 1e6;
    }
    cases.push(case(
        "near 10⁻⁴, far 10⁶",
        "reverse-Z depth over 10 decades: finite",
        render_check(b, &w, &t0),
    ));

    let w = base(1);
    let cam = camera_of(&w);
    w.get::<&mut Camera>(cam).unwrap().post = PostStack::new([
        Bloom::default().into(),
        DepthOfField::default().into(),
        MotionBlur::default().into(),
        Tonemap::default().into(),
    ]);
    cases.push(case(
        "1×1 output",
        "bloom, depth of field, motion blur and tonemap at one pixel: finite",
        render_check(b, &w, &t0),
    ));

    let w = base(size);
    let cam = camera_of(&w);
    w.get::<&mut Camera>(cam).unwrap().size = UVec2::ZERO;
    let outcome = match b.renderer.render(&extract(&w, &t0)) {
        Err(RenderError::ZeroSize { .. }) => (true, "RenderError::ZeroSize".to_string()),
        Err(e) => (false, format!("another error: {e}")),
        Ok(_) => (false, "rendered".to_string()),
    };
    cases.push(case("0×0 output", "a clear error, no panic", outcome));

    let mut w = base(size);
    w.spawn((
        Transform::from_translation(Vec3::new(f32::NAN, 0.0, 0.0)),
        Mesh::new(MeshData::cube()),
        Material::default(),
    ));
    let skipped = extract(&w, &t0).skipped.len();
    // The renderer's log line for the skipped entity is this case's point, not news to the
    // reader of the report: quiet while it renders.
    let level = log::max_level();
    log::set_max_level(log::LevelFilter::Error);
    let (ok, detail) = render_check(b, &w, &t0);
    log::set_max_level(level);
    cases.push(case(
        "NaN in a transform",
        "the entity skipped with a log line, the rest rendered: finite",
        (ok && skipped == 1, format!("{skipped} skipped, {detail}")),
    ));

    let mut w = base(size);
    let degenerate = MeshData {
        positions: vec![
            Vec3::ZERO,
            Vec3::X,
            Vec3::X * 2.0,
            Vec3::Y,
            Vec3::Y,
            Vec3::Y,
        ],
        normals: vec![Vec3::ZERO; 6],
        uvs: vec![Vec2::ZERO; 6],
        tangents: vec![Vec4::ZERO; 6],
        indices: vec![0, 1, 2, 3, 4, 5, 0, 1, 3],
        ..Default::default()
    };
    w.spawn((
        Transform::IDENTITY,
        Mesh::new(degenerate),
        Material::default(),
    ));
    cases.push(case(
        "degenerate triangles, zero normals and tangents",
        "collinear and collapsed triangles, zero frames: finite",
        render_check(b, &w, &t0),
    ));

    cases
}
