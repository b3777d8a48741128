//! Light from the sky against its truth (`glint_reference::environment`: the same terms summed
//! over the map's texels, or sampled for sharp lobes), the analytic cases, and the extremes.

use crate::common;

use common::{assert_hdr_sane, renderer};
use glint::prelude::*;
use glint::reference::render_reference;
use glint::render::LitVariant;

fn world_with(environment: Environment, eye: Vec3, target: Vec3) -> World {
    let mut world = World::new();
    world.spawn((
        Camera {
            clear_color: Vec3::ZERO,
            ..Camera::default().with_size(96, 96)
        },
        Transform::looking_at(eye, target, Vec3::Y),
    ));
    world.spawn((environment,));
    world
}

fn sphere(world: &mut World, material: Material) {
    world.spawn((
        Transform::from_translation(Vec3::new(0.0, 1.0, 0.0)),
        Mesh::new(MeshData::uv_sphere(1.0, 64, 32)),
        material,
    ));
}

fn plane(world: &mut World, material: Material) {
    world.spawn((
        Transform::IDENTITY,
        Mesh::new(MeshData::plane(8.0, 4)),
        material,
    ));
}

/// Mean, 99th percentile and largest |gpu − truth| / max(truth, 0.05) over the pixels where a
/// surface is hit (and its neighbours are the same surface); with `GLINT_DUMP` set, the GPU's
/// picture, the truth's and the error side by side in the temporary folder.
struct Compared {
    mean: f64,
    p99: f64,
    max: f64,
}

fn compare(name: &str, world: &World) -> Compared {
    let mut r = renderer();
    let scene = extract(world, &Time::default());
    let frames = r.render(&scene).expect("render");
    let hdr = assert_hdr_sane(&r, frames[0].camera);
    let (truth, hits) = render_reference(&scene, &scene.cameras[0]);
    let (w, h) = (hdr.width, hdr.height);
    let mut errors = Vec::new();
    for y in 1..h - 1 {
        for x in 1..w - 1 {
            let id = |x: u32, y: u32| hits[(y * w + x) as usize].map(|h| h.draw);
            let centre = id(x, y);
            if centre.is_none()
                || !(-1i32..=1).all(|d| {
                    id((x as i32 + d) as u32, y) == centre && id(x, (y as i32 + d) as u32) == centre
                })
            {
                continue;
            }
            let (g, t) = (hdr.get(x, y), truth.get(x, y));
            for c in 0..3 {
                errors.push((g[c] as f64 - t[c] as f64).abs() / (t[c] as f64).max(0.05));
            }
        }
    }
    assert!(
        errors.len() > 3000,
        "{name}: only {} values compared",
        errors.len()
    );
    errors.sort_by(f64::total_cmp);
    let out = Compared {
        mean: errors.iter().sum::<f64>() / errors.len() as f64,
        p99: errors[errors.len() * 99 / 100],
        max: *errors.last().unwrap(),
    };
    println!(
        "{name}: relative error mean {:.4}, 99th percentile {:.4}, max {:.4}",
        out.mean, out.p99, out.max
    );
    if std::env::var_os("GLINT_DUMP").is_some() {
        // Third: the relative error, 1 = white.
        let mut error = hdr.clone();
        for (e, (g, t)) in error
            .pixels
            .iter_mut()
            .zip(hdr.pixels.iter().zip(&truth.pixels))
        {
            let rel = (0..3)
                .map(|c| (g[c] - t[c]).abs() / t[c].max(0.05))
                .fold(0.0, f32::max);
            *e = [rel, rel, rel, 1.0];
        }
        let sheet = common::hdr_sheet(&[&hdr, &truth, &error]);
        let path = std::env::temp_dir().join(format!("glint-environment-{name}.png"));
        sheet.save(&path).unwrap();
        println!("  {}", path.display());
    }
    out
}

fn dull() -> Material {
    Material::matte(Vec3::new(0.7, 0.5, 0.4))
}

fn shiny(shininess: f32) -> Material {
    Material {
        base_color: Vec3::splat(0.05),
        ambient: 0.0,
        specular_color: Vec3::new(0.95, 0.9, 0.8),
        specular_strength: 1.0,
        shininess,
        ..Material::default()
    }
}

#[test]
fn sky_lights_a_diffuse_sphere_and_plane_as_the_truth_does() {
    let mut world = world_with(
        Environment::sky(Sky::default()),
        Vec3::new(0.0, 2.5, 4.5),
        Vec3::new(0.0, 0.6, 0.0),
    );
    sphere(&mut world, dull());
    plane(&mut world, dull());
    // Measured on lavapipe: mean 0.0155, 99th percentile 0.025 (order-2 harmonics of a sky
    // with a sun; the f16 target).
    let c = compare("diffuse", &world);
    assert!(c.mean < 0.02 && c.p99 < 0.035, "diffuse");
}

#[test]
fn irradiance_error_falls_with_the_harmonics_order() {
    // Why order 2: on the sky with its sun, a diffuse sphere and plane are off the truth by
    // (measured on lavapipe) 0.21 mean at order 0 (a constant), 0.063 at order 1 and 0.016 at
    // order 2, for the same nine multiply-adds a pixel and no texture.
    let mut means = Vec::new();
    for order in 0..=2 {
        let mut sky = Environment::sky(Sky::default());
        sky.quality.irradiance_order = order;
        let mut world = world_with(sky, Vec3::new(0.0, 2.5, 4.5), Vec3::new(0.0, 0.6, 0.0));
        sphere(&mut world, dull());
        plane(&mut world, dull());
        means.push(compare(&format!("diffuse-order-{order}"), &world).mean);
    }
    assert!(
        means[0] > 1.5 * means[1] && means[1] > 3.0 * means[2],
        "{means:?}"
    );
}

#[test]
fn sky_reflects_in_spheres_of_each_shininess_as_the_truth_does() {
    for s in [1.0, 30.0, 400.0, 5000.0] {
        let mut world = world_with(
            Environment::sky(Sky::default()),
            Vec3::new(0.0, 1.4, 3.2),
            Vec3::new(0.0, 1.0, 0.0),
        );
        sphere(&mut world, shiny(s));
        // Measured on lavapipe: mean 0.029, 0.049, 0.020, 0.0068 and 99th percentile 0.09,
        // 0.28, 0.16, 0.066 for s = 1, 30, 400, 5000: the cube's isotropic Phong lobe for the
        // Blinn-Phong one, which narrows and clips at the horizon toward the rim.
        let c = compare(&format!("shininess-{s}"), &world);
        assert!(c.mean < 0.065 && c.p99 < 0.35, "shininess {s}");
    }
}

fn render_hdr(world: &World) -> (HdrImage, image::RgbaImage, std::sync::Arc<FramePlan>) {
    let mut r = renderer();
    let frames = r.render(&extract(world, &Time::default())).expect("render");
    let hdr = assert_hdr_sane(&r, frames[0].camera);
    let out = r.read_output(frames[0].camera).unwrap();
    (hdr, out, frames[0].plan.clone())
}

#[test]
fn a_constant_environment_gives_its_color_times_albedo_and_times_specular() {
    // Analytic: E(n) = c for every normal, and the lobe's mean of a constant sky is c.
    let c = Vec3::new(0.4, 0.7, 1.3);
    for (material, want) in [
        (dull(), c * dull().base_color),
        (
            Material {
                base_color: Vec3::ZERO,
                ..shiny(60.0)
            },
            c * shiny(60.0).specular_color,
        ),
    ] {
        let mut world = world_with(
            Environment::from_map(EnvironmentMap::constant(c)),
            Vec3::new(0.0, 1.0, 3.5),
            Vec3::new(0.0, 1.0, 0.0),
        );
        sphere(&mut world, material);
        let (hdr, _, _) = render_hdr(&world);
        // The sphere covers the middle of the frame; the f16 target rounds by 2⁻¹¹ and the
        // nine coefficients of a constant carry 10⁻³.
        let mut worst = 0.0f64;
        for y in 36..60 {
            for x in 36..60 {
                let p = hdr.get(x, y);
                for i in 0..3 {
                    let rel = (p[i] as f64 - want[i] as f64).abs() / want[i] as f64;
                    worst = worst.max(rel);
                }
            }
        }
        println!("constant environment: worst relative error {worst:.5}");
        assert!(worst < 3e-3, "{worst}");
    }
}

#[test]
fn a_black_environment_renders_as_none_and_a_scene_without_one_has_no_environment() {
    let build = |environment: Option<Environment>| {
        let mut world = World::new();
        world.spawn((
            Camera {
                clear_color: Vec3::ZERO,
                ..Camera::default().with_size(64, 48)
            },
            Transform::looking_at(Vec3::new(0.0, 2.0, 4.0), Vec3::ZERO, Vec3::Y),
        ));
        world.spawn((DirectionalLight::default(),));
        world.spawn((AmbientLight {
            color: Vec3::ONE,
            intensity: 0.2,
        },));
        sphere(&mut world, shiny(40.0));
        plane(&mut world, dull());
        if let Some(e) = environment {
            world.spawn((e,));
        }
        world
    };
    let (_, none, plan) = render_hdr(&build(None));
    let black = Environment::from_map(EnvironmentMap::new(8, 4, vec![Vec3::ZERO; 32]).unwrap());
    let (_, with_black, black_plan) = render_hdr(&build(Some(black)));
    assert_eq!(
        none.as_raw(),
        with_black.as_raw(),
        "a black sky changed the frame"
    );
    // The plan and the shaders of a scene without an environment name none.
    let text = plan.to_string();
    assert!(!text.contains("environment"), "{text}");
    assert!(black_plan.to_string().contains("environment with a skybox"));
    let lights = match &plan.passes[0].kind {
        glint::render::PassKind::Lit { lights, .. } => *lights,
        _ => unreachable!("the lit pass is first"),
    };
    assert!(lights.environment.is_none());
    let source = LitVariant::default().source(lights);
    assert!(
        !source.contains("var<uniform> environment") && !source.contains("environment_cube"),
        "the plain shader reads an environment"
    );
}

#[test]
fn a_sun_of_1e5_in_one_texel_makes_no_fireflies_and_bad_texels_no_nan() {
    // A dark map with one texel of 10⁵ behind the camera (the sphere reflects it head-on), one
    // NaN and one infinite (both become 0, logged).
    let (w, h) = (128, 64);
    let mut texels = vec![Vec3::splat(0.02); w * h];
    texels[28 * w] = Vec3::splat(1e5);
    texels[40 * w + 10] = Vec3::splat(f32::NAN);
    texels[41 * w + 11] = Vec3::splat(f32::INFINITY);
    let map = EnvironmentMap::new(w as u32, h as u32, texels).unwrap();
    for s in [0.0, 50.0, 1e6] {
        let mut world = world_with(
            Environment::from_map(map.clone()),
            Vec3::new(0.0, 1.0, 3.5),
            Vec3::new(0.0, 1.0, 0.0),
        );
        sphere(&mut world, shiny(s));
        let (hdr, _, _) = render_hdr(&world);
        let scene = extract(&world, &Time::default());
        let (truth, _) = render_reference(&scene, &scene.cameras[0]);
        let brightest = |img: &HdrImage| {
            let mut m = 0.0f32;
            for y in 30..66 {
                for x in 30..66 {
                    m = m.max(img.get(x, y)[0]);
                }
            }
            m
        };
        let (gpu, want) = (brightest(&hdr), brightest(&truth));
        println!("sun texel, shininess {s}: brightest sphere pixel {gpu} (truth {want})");
        // Filtered importance sampling spreads the sun as the lobe does: no pixel far brighter
        // than the truth's brightest (a firefly would be a sample that caught the sun whole).
        assert!(gpu <= want * 2.0 + 0.05, "shininess {s}: {gpu} vs {want}");
    }
}

#[test]
fn the_environment_is_prefiltered_once_not_per_frame() {
    let mut world = world_with(
        Environment::sky(Sky::default()),
        Vec3::new(0.0, 1.0, 3.5),
        Vec3::ZERO,
    );
    sphere(&mut world, shiny(50.0));
    let mut r = renderer();
    for frame in 0..3 {
        let time = Time::default();
        let _ = frame;
        r.render(&extract(&world, &time)).unwrap();
    }
    assert_eq!(r.environment_prefilters(), 1);
    // Turning or dimming it reuses the prefiltered copy; a new map makes a new one.
    for e in world.query_mut::<&mut Environment>() {
        e.rotation = 1.0;
        e.intensity = 0.5;
    }
    r.render(&extract(&world, &Time::default())).unwrap();
    assert_eq!(r.environment_prefilters(), 1);
    for e in world.query_mut::<&mut Environment>() {
        e.map = Sky {
            sun_radius: 0.1,
            ..Sky::default()
        }
        // Sides that are not powers of two: its mips round down as the GPU's do.
        .to_map(100);
    }
    r.render(&extract(&world, &Time::default())).unwrap();
    assert_eq!(r.environment_prefilters(), 2);
}
