//! Material maps: a normal-mapped plane lit from four directions (checked against the f64
//! reference and against shading with the bump geometry's true normal, so the bumps must light
//! from the correct side), a specular-masked surface whose masked areas have no highlight, the
//! shader variants a scene pays for, and a golden image.

use crate::common;

use common::{Tolerance, assert_golden, renderer};
use glint::prelude::*;
use glint::reference::{SurfacePoint, linear_to_srgb, render_reference, shade};
use glint::render::PassKind;

const SIZE: u32 = 128;
/// Plane side in world units; the maps cover it once.
const PLANE: f32 = 4.0;
const MAP: u32 = 64;
const BUMPS: u32 = 4;
const BUMP_RADIUS: f64 = 0.4; // in cells
const BUMP_HEIGHT: f64 = 0.12; // world units

/// Height of the bump field at (u, v) in world units, and its gradient in world units per unit
/// of x and z (the plane maps u → x, v → z).
fn height(u: f64, v: f64) -> (f64, f64, f64) {
    let cell = 1.0 / BUMPS as f64;
    let (cu, cv) = ((u / cell).floor() + 0.5, (v / cell).floor() + 0.5);
    let (du, dv) = (u / cell - cu, v / cell - cv);
    let r = (du * du + dv * dv).sqrt();
    if r >= BUMP_RADIUS {
        return (0.0, 0.0, 0.0);
    }
    let k = std::f64::consts::PI / (2.0 * BUMP_RADIUS);
    let h = BUMP_HEIGHT * (k * r).cos().powi(2);
    // dh/dr, then to du, dv (in cells) and to world x, z.
    let dh_dr = -BUMP_HEIGHT * 2.0 * (k * r).cos() * (k * r).sin() * k;
    let to_world = 1.0 / (cell * PLANE as f64);
    let (gx, gz) = if r > 1e-9 {
        (dh_dr * du / r * to_world, dh_dr * dv / r * to_world)
    } else {
        (0.0, 0.0)
    };
    (h, gx, gz)
}

/// The geometric normal of the bumpy surface at (u, v): (−∂h/∂x, 1, −∂h/∂z) normalised.
fn true_normal(u: f64, v: f64) -> glam::DVec3 {
    let (_, gx, gz) = height(u, v);
    glam::DVec3::new(-gx, 1.0, -gz).normalize()
}

/// The bump normal map in tangent space, glTF convention: n = T x + B y + N z with T = +X =
/// ∂P/∂u and B = −∂P/∂v = −Z (towards decreasing v, up in the image), N = +Y; encoded n × ½ + ½.
fn bump_normal_map() -> Texture {
    let mut rgba = Vec::new();
    for j in 0..MAP {
        for i in 0..MAP {
            let (u, v) = ((i as f64 + 0.5) / MAP as f64, (j as f64 + 0.5) / MAP as f64);
            let n = true_normal(u, v);
            let ts = [n.x, -n.z, n.y]; // (T, B, N) components
            for c in ts {
                rgba.push(((c * 0.5 + 0.5) * 255.0).round() as u8);
            }
            rgba.push(255);
        }
    }
    Texture::new(TextureData::new(MAP, MAP, rgba, false).unwrap())
}

fn stripes_mask() -> Texture {
    let mut rgba = Vec::new();
    for _ in 0..MAP {
        for i in 0..MAP {
            let on = (i * 8 / MAP).is_multiple_of(2);
            let v = if on { 255 } else { 0 };
            rgba.extend([v, v, v, 255]);
        }
    }
    Texture::new(TextureData::new(MAP, MAP, rgba, false).unwrap())
}

fn plane_world(material: Material) -> (World, Entity) {
    let mut world = World::new();
    let cam = world.spawn((
        Camera {
            clear_color: Vec3::ZERO,
            fov_y: 50f32.to_radians(),
            ..Camera::default().with_size(SIZE, SIZE)
        },
        Transform::looking_at(Vec3::new(0.0, 4.2, 0.001), Vec3::ZERO, Vec3::Y),
    ));
    world.spawn((
        Transform::IDENTITY,
        Mesh::new(MeshData::plane(PLANE, 4)),
        material,
    ));
    (world, cam)
}

fn render(world: &World) -> (image::RgbaImage, glint::render::Frame) {
    let mut r = renderer();
    let frames = r.render(&extract(world, &Time::default())).unwrap();
    (r.read_output(frames[0].camera).unwrap(), frames[0].clone())
}

fn to_u8(v: f64) -> i32 {
    (linear_to_srgb(v) * 255.0).round() as i32
}

#[test]
fn normal_mapped_plane_lights_from_the_correct_side() {
    let material = Material {
        normal_texture: Some(bump_normal_map()),
        ..Material::color(Vec3::splat(0.7)).with_specular(0.0, 1.0)
    };
    // Light from +X, −X, +Z, −Z, 40° above the horizon.
    let elevation = 40f32.to_radians();
    let mut brightness_by_side = Vec::new();
    for (name, from) in [
        ("+X", Vec3::X),
        ("-X", Vec3::NEG_X),
        ("+Z", Vec3::Z),
        ("-Z", Vec3::NEG_Z),
    ] {
        let (mut world, _) = plane_world(material.clone());
        let direction = -(from * elevation.cos() + Vec3::Y * elevation.sin());
        world.spawn((DirectionalLight {
            direction,
            color: Vec3::ONE,
            intensity: 1.0,
            shadows: None,
        },));
        let (out, frame) = render(&world);
        let variants = match &frame.plan.passes[0].kind {
            PassKind::Lit { variants, .. } => variants.clone(),
            _ => unreachable!(),
        };
        assert!(
            variants
                .iter()
                .all(|v| v.normal_map && !v.base_map && !v.specular_map),
            "{variants:?}"
        );

        // Against the f64 reference (same normal map, bilinear at mip 0).
        let scene = extract(&world, &Time::default());
        let (reference, hits) = render_reference(&scene, &scene.cameras[0]);
        let mut worst_ref = 0;
        // Against shading with the bump geometry's true normal at the same point.
        let mut worst_true = 0;
        let mut flank = [0.0f64; 2]; // mean output on the flanks facing towards / away from `from`
        let mut flank_n = [0usize; 2];
        for y in 4..SIZE - 4 {
            for x in 4..SIZE - 4 {
                let Some(hit) = hits[(y * SIZE + x) as usize] else {
                    continue;
                };
                let px = out.get_pixel(x, y);
                let want = to_u8(reference.get(x, y)[0] as f64);
                worst_ref = worst_ref.max((px[0] as i32 - want).abs());
                let m = &scene.draws[hit.draw].material;
                let plain = Material {
                    normal_texture: None,
                    ..m.clone()
                };
                let mut p = SurfacePoint::at_hit(&hit, &plain);
                p.normal = true_normal(hit.uv.x, hit.uv.y);
                let truth = to_u8(shade(&scene, &p, scene.cameras[0].position).x);
                worst_true = worst_true.max((px[0] as i32 - truth).abs());
                let n = p.normal;
                let towards = n.dot(from.as_dvec3());
                if towards.abs() > 0.15 {
                    let k = usize::from(towards < 0.0);
                    flank[k] += px[0] as f64;
                    flank_n[k] += 1;
                }
            }
        }
        let (lit, shadowed) = (flank[0] / flank_n[0] as f64, flank[1] / flank_n[1] as f64);
        println!(
            "light from {name}: max 8-bit error vs reference {worst_ref}, vs true geometry {worst_true}; flanks facing the light {lit:.1}, facing away {shadowed:.1}"
        );
        brightness_by_side.push((lit, shadowed));
        // The GPU filters the 8-bit map with 8-bit sub-texel weights (lavapipe): ≤ 3/255.
        assert!(
            worst_ref <= 3,
            "light from {name}: {worst_ref}/255 off the f64 reference"
        );
        // The map is 8-bit and 64² over the plane: its normals are close to, not equal to, the
        // true ones; a map with a flipped axis would be off by far more than this.
        assert!(
            worst_true <= 12,
            "light from {name}: {worst_true}/255 off the bump geometry"
        );
        assert!(
            lit > shadowed + 20.0,
            "light from {name}: the bumps light from the wrong side ({lit} vs {shadowed})"
        );
    }
}

#[test]
fn masked_areas_have_no_highlight() {
    let material = Material {
        specular_texture: Some(stripes_mask()),
        ..Material::color(Vec3::splat(0.3)).with_specular(1.0, 24.0)
    };
    let (mut world, _) = plane_world(material.clone());
    world.spawn((
        PointLight {
            color: Vec3::ONE,
            intensity: 4.0,
            range: 20.0,
            shadows: None,
        },
        Transform::from_translation(Vec3::new(0.0, 1.5, 0.0)),
    ));
    let (out, _) = render(&world);
    let scene = extract(&world, &Time::default());
    let (reference, hits) = render_reference(&scene, &scene.cameras[0]);
    // The same scene without any specular: what a masked texel must show.
    let mut diffuse_world = world;
    for (_, m) in diffuse_world.query_mut::<(Entity, &mut Material)>() {
        m.specular_texture = None;
        m.specular_strength = 0.0;
    }
    let diffuse_scene = extract(&diffuse_world, &Time::default());
    let (diffuse, _) = render_reference(&diffuse_scene, &diffuse_scene.cameras[0]);
    let (mut worst, mut masked_worst, mut highlight) = (0, 0, 0);
    for y in 2..SIZE - 2 {
        for x in 2..SIZE - 2 {
            let Some(hit) = hits[(y * SIZE + x) as usize] else {
                continue;
            };
            let px = out.get_pixel(x, y)[0] as i32;
            let stripe = ((hit.uv.x * 8.0).floor() as i64) % 2 == 0;
            let texel_edge = (hit.uv.x * 8.0).fract().min(1.0 - (hit.uv.x * 8.0).fract()) < 0.1;
            if texel_edge {
                // Bilinear filtering blends the stripes' hard edges over one texel, where the
                // GPU's sub-texel weight precision (8 bits on lavapipe) moves the result.
                continue;
            }
            worst = worst.max((px - to_u8(reference.get(x, y)[0] as f64)).abs());
            let plain = to_u8(diffuse.get(x, y)[0] as f64);
            if stripe {
                highlight = highlight.max(px - plain);
            } else {
                masked_worst = masked_worst.max((px - plain).abs());
            }
        }
    }
    println!(
        "specular mask: max error vs reference {worst}, masked stripes vs no specular {masked_worst}, brightest highlight +{highlight}"
    );
    assert!(worst <= 2, "{worst}/255 off the reference");
    assert!(
        masked_worst <= 1,
        "a masked stripe shows {masked_worst}/255 of highlight"
    );
    assert!(highlight > 40, "the unmasked stripes show no highlight");
}

#[test]
fn a_plain_scene_compiles_no_map_variants_and_maps_free_with_their_materials() {
    let (mut world, _) = plane_world(Material::default());
    world.spawn((DirectionalLight::default(),));
    let mut r = renderer();
    let frames = r.render(&extract(&world, &Time::default())).unwrap();
    match &frames[0].plan.passes[0].kind {
        PassKind::Lit { variants, .. } => assert!(
            variants
                .iter()
                .all(|v| !v.base_map && !v.normal_map && !v.specular_map)
        ),
        _ => unreachable!(),
    }
    assert_eq!(r.stats().textures, 0);
    let textured = world.spawn((
        Transform::from_translation(Vec3::Y),
        Mesh::new(MeshData::cube()),
        Material {
            base_color_texture: Some(stripes_mask()),
            normal_texture: Some(bump_normal_map()),
            ..Default::default()
        },
    ));
    r.render(&extract(&world, &Time::default())).unwrap();
    assert_eq!(r.stats().textures, 2);
    assert_eq!(r.stats().lit_pipelines, 2);
    world.despawn(textured).unwrap();
    r.render(&extract(&world, &Time::default())).unwrap();
    assert_eq!(r.stats().textures, 0, "textures outlived their material");
}

#[test]
fn golden_bumpy_checker() {
    let mut checker = Vec::new();
    for j in 0..16u32 {
        for i in 0..16u32 {
            let c = if (i + j).is_multiple_of(2) {
                [200, 80, 60, 255]
            } else {
                [230, 220, 200, 255]
            };
            checker.extend(c);
        }
    }
    let mut base = TextureData::new(16, 16, checker, true).unwrap();
    base.wrap = [WrapMode::Repeat; 2];
    let material = Material {
        base_color_texture: Some(Texture::new(base)),
        normal_texture: Some(bump_normal_map()),
        specular_texture: Some(stripes_mask()),
        ..Material::default().with_specular(0.8, 48.0)
    };
    let (mut world, _) = plane_world(material);
    world.spawn((DirectionalLight {
        direction: Vec3::new(0.6, -0.7, 0.4),
        ..Default::default()
    },));
    world.spawn((
        PointLight {
            color: Vec3::new(0.4, 0.6, 1.0),
            intensity: 3.0,
            range: 10.0,
            shadows: None,
        },
        Transform::from_translation(Vec3::new(-1.0, 1.0, -1.0)),
    ));
    let (out, _) = render(&world);
    assert_golden(
        "bumpy_checker_128",
        &out,
        Tolerance {
            flip_mean: 0.005,
            flip_p99: 0.1,
            max_abs: 24,
        },
    );
}

#[test]
fn base_color_map_matches_the_reference() {
    // A smooth sRGB gradient (no hard edges, so filtering precision does not dominate).
    let mut rgba = Vec::new();
    for j in 0..32u32 {
        for i in 0..32u32 {
            rgba.extend([(i * 8) as u8, (j * 8) as u8, 128, 255]);
        }
    }
    let base = Texture::new(TextureData::new(32, 32, rgba, true).unwrap());
    let (mut world, _) = plane_world(Material {
        base_color_texture: Some(base),
        ..Material::color(Vec3::ONE).with_specular(0.0, 1.0)
    });
    world.spawn((DirectionalLight {
        direction: Vec3::new(0.2, -1.0, 0.1),
        ..Default::default()
    },));
    let (out, frame) = render(&world);
    match &frame.plan.passes[0].kind {
        PassKind::Lit { variants, .. } => {
            assert!(variants.iter().all(|v| v.base_map && !v.normal_map))
        }
        _ => unreachable!(),
    }
    let scene = extract(&world, &Time::default());
    let (reference, hits) = render_reference(&scene, &scene.cameras[0]);
    let mut worst = 0;
    for y in 2..SIZE - 2 {
        for x in 2..SIZE - 2 {
            if hits[(y * SIZE + x) as usize].is_none() {
                continue;
            }
            for c in 0..3 {
                worst = worst.max(
                    (out.get_pixel(x, y)[c] as i32 - to_u8(reference.get(x, y)[c] as f64)).abs(),
                );
            }
        }
    }
    println!("base colour map: max 8-bit error vs reference {worst}");
    assert!(worst <= 2, "{worst}/255 off the reference");
}

/// A 4×4 plane whose left half mirrors U (u = |x| / 2), so the bumps there are mirrored in
/// world space, with MikkTSpace tangents generated by glint-assets.
fn mirrored_plane() -> MeshData {
    let mut mesh = MeshData::plane(PLANE, 16);
    for (p, uv) in mesh.positions.iter().zip(mesh.uvs.iter_mut()) {
        *uv = Vec2::new(p.x.abs() / PLANE, p.z / PLANE + 0.5);
    }
    let report = glint::assets::generate_tangents(&mut mesh);
    println!("mirrored plane tangents: {report:?}");
    mesh
}

#[test]
fn mirrored_uvs_with_generated_tangents_keep_the_bumps_consistent() {
    // Without generated tangents (the plane's own, all pointing +X) the mirrored half lights its
    // bumps from the wrong side: this test was seen to fail that way.
    let mesh = Mesh::new(mirrored_plane());
    let material = Material {
        normal_texture: Some(bump_normal_map()),
        ..Material::color(Vec3::splat(0.7)).with_specular(0.0, 1.0)
    };
    for (name, from) in [("+X", Vec3::X), ("-X", Vec3::NEG_X), ("+Z", Vec3::Z)] {
        let mut world = World::new();
        world.spawn((
            Camera {
                clear_color: Vec3::ZERO,
                fov_y: 50f32.to_radians(),
                ..Camera::default().with_size(SIZE, SIZE)
            },
            Transform::looking_at(Vec3::new(0.0, 4.2, 0.001), Vec3::ZERO, Vec3::Y),
        ));
        world.spawn((Transform::IDENTITY, mesh.clone(), material.clone()));
        let direction = -(from * 0.64 + Vec3::Y * 0.77);
        world.spawn((DirectionalLight {
            direction,
            color: Vec3::ONE,
            intensity: 1.0,
            shadows: None,
        },));
        let (out, _) = render(&world);
        let scene = extract(&world, &Time::default());
        let (_, hits) = render_reference(&scene, &scene.cameras[0]);
        // Per half: mean brightness of the flanks that face the light, by the true geometry.
        let mut sums = [[0.0f64; 2]; 2];
        let mut counts = [[0usize; 2]; 2];
        for y in 4..SIZE - 4 {
            for x in 4..SIZE - 4 {
                let Some(hit) = hits[(y * SIZE + x) as usize] else {
                    continue;
                };
                let half = usize::from(hit.position.x < 0.0);
                // The world-space normal of the mirrored bump field: mirror x on the left half.
                let mut n = true_normal(hit.uv.x, hit.uv.y);
                if hit.position.x < 0.0 {
                    n.x = -n.x;
                }
                let towards = n.dot(from.as_dvec3());
                if towards.abs() > 0.15 {
                    let k = usize::from(towards < 0.0);
                    sums[half][k] += out.get_pixel(x, y)[0] as f64;
                    counts[half][k] += 1;
                }
            }
        }
        for (half, label) in [(0, "right (plain UVs)"), (1, "left (mirrored U)")] {
            let lit = sums[half][0] / counts[half][0].max(1) as f64;
            let away = sums[half][1] / counts[half][1].max(1) as f64;
            println!("light from {name}, {label}: facing {lit:.1}, away {away:.1}");
            assert!(
                lit > away + 20.0,
                "light from {name}: the {label} half lights its bumps from the wrong side"
            );
        }
    }
}
