//! Surface features against the f64 reference: opacity (masked and blended surfaces),
//! double-sided surfaces, occlusion maps, gloss in the specular map's alpha, a second UV set
//! and vertex colours; the order blended surfaces are drawn in, what they leave of the
//! velocity target, and what the plan pays for them.

use crate::common;

use common::{assert_hdr_sane, renderer};
use glint::prelude::*;
use glint::reference::raycast::blended_hits;
use glint::reference::{linear_to_srgb, raycast, render_reference, world_meshes};

const SIZE: u32 = 96;

/// What each pixel's ray meets: the opaque draw and the blended ones in front of it.
fn signatures(scene: &RenderScene) -> Vec<Vec<Option<usize>>> {
    let camera = &scene.cameras[0];
    let size = camera.camera.size;
    let meshes = world_meshes(scene);
    let hits = raycast(scene, camera);
    (0..size.y)
        .flat_map(|y| (0..size.x).map(move |x| (x, y)))
        .map(|(x, y)| signature(scene, &meshes, hits[(y * size.x + x) as usize], x, y))
        .collect()
}

fn signature(
    scene: &RenderScene,
    meshes: &[glint::reference::raycast::WorldMesh],
    opaque: Option<glint::reference::Hit>,
    x: u32,
    y: u32,
) -> Vec<Option<usize>> {
    let (o, d) = scene.cameras[0].ray(x as f64 + 0.5, y as f64 + 0.5);
    let mut s = vec![opaque.map(|h| h.draw)];
    let max_t = opaque.map_or(f64::INFINITY, |h| h.t);
    s.extend(
        blended_hits(scene, meshes, o, d, max_t)
            .iter()
            .map(|h| Some(h.draw)),
    );
    s
}

/// The largest 8-bit difference from the reference over the pixels whose 3×3 neighbourhood
/// meets the same surfaces (no silhouette, no mask edge), and how many were compared.
fn against_reference(world: &World) -> (u8, usize) {
    let mut r = renderer();
    let scene = extract(world, &Time::default());
    let frames = r.render(&scene).unwrap();
    assert_hdr_sane(&r, frames[0].camera);
    let output = r.read_output(frames[0].camera).unwrap();
    let camera = &scene.cameras[0];
    let (reference, _) = render_reference(&scene, camera);
    let size = camera.camera.size;
    let signatures = signatures(&scene);
    let at = |x: u32, y: u32| &signatures[(y * size.x + x) as usize];
    let (mut worst, mut compared) = (0u8, 0usize);
    let mut worst_at = (0, 0, image::Rgba([0u8; 4]), 0);
    for y in 1..size.y - 1 {
        for x in 1..size.x - 1 {
            let interior = (-1i32..=1).all(|dy| {
                (-1i32..=1).all(|dx| at((x as i32 + dx) as u32, (y as i32 + dy) as u32) == at(x, y))
            });
            if !interior {
                continue;
            }
            compared += 1;
            let (o, want) = (output.get_pixel(x, y), reference.get(x, y));
            for c in 0..3 {
                let w = (linear_to_srgb(want[c] as f64) * 255.0).round() as i32;
                let e = (o[c] as i32 - w).unsigned_abs() as u8;
                if e > worst {
                    worst_at = (x, y, *o, w);
                }
                worst = worst.max(e);
            }
        }
    }
    if worst > 1 {
        println!("worst at {worst_at:?} (x, y, output, wanted channel)");
    }
    (worst, compared)
}

/// A grey ground seen from above under a sun, with `extra` over it.
fn ground_world(extra: Vec<(Transform, Mesh, Material)>) -> World {
    let mut world = World::new();
    world.spawn((
        Camera {
            clear_color: Vec3::ZERO,
            fov_y: 50f32.to_radians(),
            ..Camera::default().with_size(SIZE, SIZE)
        },
        Transform::looking_at(Vec3::new(0.0, 4.2, 0.001), Vec3::ZERO, Vec3::Y),
    ));
    world.spawn((
        Transform::IDENTITY,
        Mesh::new(MeshData::plane(4.0, 1)),
        Material::color(Vec3::new(0.2, 0.3, 0.8)).with_specular(0.2, 16.0),
    ));
    world.spawn((DirectionalLight {
        direction: Vec3::new(-0.3, -1.0, -0.4),
        intensity: 1.0,
        ..Default::default()
    },));
    world.spawn((AmbientLight {
        color: Vec3::ONE,
        intensity: 0.2,
    },));
    for e in extra {
        world.spawn(e);
    }
    world
}

fn blended(color: Vec3, alpha: f32) -> Material {
    Material {
        alpha,
        alpha_mode: AlphaMode::Blend,
        ..Material::color(color)
    }
}

fn above(y: f32, x: f32) -> Transform {
    Transform::from_translation(Vec3::new(x, y, 0.0))
}

#[test]
fn blended_surfaces_mix_over_what_is_behind_them_back_to_front() {
    // Two overlapping blended planes over the ground; the nearer one is spawned first, so the
    // draw order must come from the sort, not from the world.
    let plane = Mesh::new(MeshData::plane(1.6, 1));
    let world = ground_world(vec![
        (
            above(1.2, 0.4),
            plane.clone(),
            blended(Vec3::new(0.1, 0.9, 0.1), 0.5),
        ),
        (
            above(0.6, -0.4),
            plane,
            blended(Vec3::new(0.9, 0.1, 0.1), 0.35),
        ),
    ]);
    let (worst, compared) = against_reference(&world);
    println!("blended: {worst} steps over {compared} px");
    assert!(compared > 3000, "{compared}");
    assert!(worst <= 1, "{worst} steps off the reference");

    // Drawn in the wrong order, the overlap would differ: check that it is order-sensitive.
    let mix = |front: Vec3, a: f32, back: Vec3| front * a + back * (1.0 - a);
    let (g, r, ground) = (
        Vec3::new(0.1, 0.9, 0.1),
        Vec3::new(0.9, 0.1, 0.1),
        Vec3::new(0.2, 0.3, 0.8),
    );
    let right = mix(g, 0.5, mix(r, 0.35, ground));
    let wrong = mix(r, 0.35, mix(g, 0.5, ground));
    assert!((right - wrong).abs().max_element() > 0.1);
}

#[test]
fn masked_surfaces_keep_what_reaches_the_cutoff() {
    // Opacity rising left to right over an 8×8 texture, magnified: the left of the plane is
    // cut away, the right drawn opaque.
    let mut rgba = Vec::new();
    for _ in 0..8u32 {
        for x in 0..8u32 {
            rgba.extend([230, 180, 40, (x * 36) as u8]);
        }
    }
    let texture = Texture::new(TextureData::new(8, 8, rgba, true).unwrap());
    let material = Material {
        base_color_texture: Some(texture),
        alpha_mode: AlphaMode::Mask { cutoff: 0.5 },
        ..Material::color(Vec3::ONE)
    };
    let world = ground_world(vec![(
        above(0.8, 0.0),
        Mesh::new(MeshData::plane(2.4, 1)),
        material.clone(),
    )]);
    let (worst, compared) = against_reference(&world);
    println!("masked: {worst} steps over {compared} px");
    assert!(compared > 3000, "{compared}");
    assert!(worst <= 1, "{worst} steps off the reference");

    // The cut is where the opacity crosses the cutoff: some of the plane's pixels show the
    // ground, some the plane.
    let mut r = renderer();
    let frames = r.render(&extract(&world, &Time::default())).unwrap();
    let out = r.read_output(frames[0].camera).unwrap();
    let row = SIZE / 2;
    let blue = (0..SIZE)
        .filter(|&x| {
            let p = out.get_pixel(x, row);
            p[2] > p[0]
        })
        .count();
    assert!(
        blue > 20 && blue < SIZE as usize - 20,
        "{blue} ground pixels"
    );

    // Opaque, the same texture's alpha is ignored.
    let opaque = ground_world(vec![(
        above(0.8, 0.0),
        Mesh::new(MeshData::plane(2.4, 1)),
        Material {
            alpha_mode: AlphaMode::Opaque,
            ..material
        },
    )]);
    let frames = r.render(&extract(&opaque, &Time::default())).unwrap();
    let out = r.read_output(frames[0].camera).unwrap();
    let p = out.get_pixel(SIZE / 4 + 4, row);
    assert!(p[0] > p[2], "opaque plane shows the ground at {p:?}");
}

#[test]
fn double_sided_back_faces_are_lit_as_fronts_turned_round() {
    // A plane seen from below, lit from below, its normal map tilting every normal along
    // both tangent axes (uniform, so that filtering plays no part): the flipped tangent frame
    // must turn the tilt with the face.
    let from_below = |double_sided: bool| {
        let mut world = World::new();
        world.spawn((
            Camera {
                clear_color: Vec3::ZERO,
                fov_y: 50f32.to_radians(),
                ..Camera::default().with_size(SIZE, SIZE)
            },
            Transform::looking_at(Vec3::new(0.0, -3.0, 0.001), Vec3::ZERO, Vec3::Y),
        ));
        world.spawn((
            Transform::IDENTITY,
            Mesh::new(MeshData::plane(2.0, 1)),
            Material {
                double_sided,
                normal_texture: Some(tilted_normals()),
                ..Material::color(Vec3::new(0.8, 0.5, 0.3)).with_specular(0.6, 24.0)
            },
        ));
        world.spawn((DirectionalLight {
            direction: Vec3::new(0.4, 1.0, 0.2),
            intensity: 1.0,
            ..Default::default()
        },));
        world
    };
    let (worst, compared) = against_reference(&from_below(true));
    println!("double-sided: {worst} steps over {compared} px");
    assert!(compared > 3000, "{compared}");
    assert!(worst <= 2, "{worst} steps off the reference");

    // Single-sided, the back is culled: nothing but the clear colour.
    let mut r = renderer();
    let frames = r
        .render(&extract(&from_below(false), &Time::default()))
        .unwrap();
    let out = r.read_output(frames[0].camera).unwrap();
    assert!(out.pixels().all(|p| p[0] == 0 && p[1] == 0 && p[2] == 0));
}

/// A uniform 4×4 texture of `rgba` (linear).
fn uniform(rgba: [u8; 4]) -> Texture {
    Texture::new(TextureData::new(4, 4, rgba.repeat(16), false).unwrap())
}

/// Every normal tilted toward +tangent and −bitangent.
fn tilted_normals() -> Texture {
    let n = Vec3::new(0.45, -0.3, 0.84).normalize();
    let byte = |v: f32| ((v * 0.5 + 0.5) * 255.0).round() as u8;
    uniform([byte(n.x), byte(n.y), byte(n.z), 255])
}

#[test]
fn occlusion_darkens_only_the_ambient_and_gloss_sharpens_the_highlight() {
    // Two planes of uniform maps (so that only the formulas are compared, not the filtering):
    // the left a quarter unoccluded with gloss 0.5 (shininess 201^0.5 − 1 ≈ 13), the right
    // unoccluded with gloss 1 (shininess 200 exactly).
    let plane = Mesh::new(MeshData::plane(1.3, 1));
    let material = |occlusion: u8, gloss: u8| Material {
        ambient: 0.5,
        occlusion_texture: Some(uniform([occlusion, 0, 0, 255])),
        occlusion_strength: 1.0,
        specular_texture: Some(uniform([255, 255, 255, gloss])),
        ..Material::color(Vec3::splat(0.6)).with_specular(1.0, 200.0)
    };
    let planes = || {
        vec![
            (above(0.8, -0.7), plane.clone(), material(64, 128)),
            (above(0.8, 0.7), plane.clone(), material(255, 255)),
        ]
    };
    let world = ground_world(planes());
    let (worst, compared) = against_reference(&world);
    println!("occlusion and gloss: {worst} steps over {compared} px");
    assert!(compared > 3000, "{compared}");
    assert!(worst <= 1, "{worst} steps off the reference");

    // Under ambient light alone, occlusion 0 is black and 1 is not.
    let mut dark = ground_world(vec![
        (above(0.8, -0.7), plane.clone(), material(0, 255)),
        (above(0.8, 0.7), plane.clone(), material(255, 255)),
    ]);
    let lights: Vec<Entity> = dark
        .query::<(Entity, &DirectionalLight)>()
        .iter()
        .map(|(e, _)| e)
        .collect();
    for e in lights {
        dark.despawn(e).unwrap();
    }
    let mut r = renderer();
    let frames = r.render(&extract(&dark, &Time::default())).unwrap();
    let out = r.read_output(frames[0].camera).unwrap();
    let (left, right) = (
        out.get_pixel(SIZE / 2 - 12, SIZE / 2),
        out.get_pixel(SIZE / 2 + 12, SIZE / 2),
    );
    assert_eq!(left[0], 0, "{left:?}");
    assert!(right[0] > 40, "{right:?}");
}

#[test]
fn blended_surfaces_leave_velocity_and_the_plan_pays_only_for_them() {
    // A plane moving 3 units/s over the ground (about 1.2 px a frame), with motion blur: its
    // velocity is written where it is opaque, and left to the ground where it is blended.
    let velocity_and_plan = |material: Material| {
        let plane = Mesh::new(MeshData::plane(1.6, 1));
        let mut world = ground_world(vec![]);
        world.spawn((
            above(1.0, 0.0),
            plane,
            material,
            LinearMotion {
                origin: Vec3::new(0.0, 1.0, 0.0),
                velocity: Vec3::new(3.0, 0.0, 0.0),
            },
        ));
        let camera = world.query::<(Entity, &Camera)>().iter().next().unwrap().0;
        world.query_one_mut::<&mut Camera>(camera).unwrap().post =
            PostStack::new([MotionBlur::default().into(), Tonemap::default().into()]);
        let mut app = Headless::new(world).unwrap();
        while app.time.frame < 3 {
            app.step(animate);
        }
        let frames = app.render().unwrap();
        let velocity = app
            .renderer
            .read_target(camera, glint::render::TargetRole::Velocity)
            .unwrap();
        let v = velocity.get(SIZE / 2, SIZE / 2);
        (Vec2::new(v[0], v[1]).length(), frames[0].plan.to_string())
    };
    let (opaque, _) = velocity_and_plan(Material::color(Vec3::X));
    let (glass, plan) = velocity_and_plan(blended(Vec3::X, 0.5));
    println!("velocity: opaque {opaque} px, blended {glass} px");
    assert!(opaque > 0.8, "the opaque plane moves {opaque} px");
    assert!(glass < 0.01, "the blended plane wrote {glass} px");
    assert!(plan.contains("+blend"), "{plan}");

    // A scene without blending has no blended variant; one with blending and a per-pixel
    // stack does not close the frame in the lit pass (blending needs the HDR colour).
    let mut r = renderer();
    r.set_scene_color_readable(false);
    let plain = ground_world(vec![]);
    let frames = r.render(&extract(&plain, &Time::default())).unwrap();
    let text = frames[0].plan.to_string();
    assert!(!text.contains("+blend"), "{text}");
    let closes = |f: &Frame| {
        f.plan.passes.iter().any(
            |p| matches!(&p.kind, glint::render::PassKind::Lit { closing, .. } if closing.is_some()),
        )
    };
    assert!(closes(&frames[0]), "{text}");
    let with_glass = ground_world(vec![(
        above(1.0, 0.0),
        Mesh::new(MeshData::plane(1.6, 1)),
        blended(Vec3::X, 0.5),
    )]);
    let frames = r.render(&extract(&with_glass, &Time::default())).unwrap();
    assert!(!closes(&frames[0]), "{}", frames[0].plan);
}

/// An 8×8 sRGB texture of gentle ramps (red along u, blue along v, 28 and 20 steps a texel:
/// smooth enough that lavapipe's coarse bilinear weights stay within a few steps), wrapping
/// by `wrap`.
fn ramps(wrap: WrapMode) -> Texture {
    let mut rgba = Vec::new();
    for y in 0..8u32 {
        for x in 0..8u32 {
            rgba.extend([(40 + x * 28) as u8, 120, (60 + y * 20) as u8, 255]);
        }
    }
    let mut data = TextureData::new(8, 8, rgba, true).unwrap();
    data.wrap = [wrap; 2];
    Texture::new(data)
}

#[test]
fn a_second_uv_set_and_vertex_colors_match_the_reference() {
    // Gentle ramps (clamped, so that no wrap mixes their edges), read through a second UV set
    // that mirrors the first along u, under vertex colours fading red → white → blue.
    let texture = ramps(WrapMode::ClampToEdge);
    let mut mesh = MeshData::plane(2.4, 1);
    mesh.uvs1 = mesh
        .uvs
        .iter()
        .map(|uv| Vec2::new(1.0 - uv.x, uv.y))
        .collect();
    mesh.colors = vec![
        Vec4::new(1.0, 0.3, 0.3, 1.0),
        Vec4::ONE,
        Vec4::ONE,
        Vec4::new(0.3, 0.4, 1.0, 1.0),
    ];
    let material = |set: u8| Material {
        base_color_texture: Some(texture.clone()),
        uv_sets: glint::scene::UvSets {
            base_color: set,
            ..Default::default()
        },
        ..Material::color(Vec3::ONE)
    };
    let world = ground_world(vec![(
        above(0.8, 0.0),
        Mesh::new(mesh.clone()),
        material(1),
    )]);
    let (worst, compared) = against_reference(&world);
    println!("uv1 and colours: {worst} steps over {compared} px");
    assert!(compared > 3000, "{compared}");
    // Bound: lavapipe's coarse bilinear weights on the ramps' 28 steps a texel (see
    // tests/it/emissive.rs); the mirror read the wrong way round is off by over 100 steps.
    assert!(worst <= 4, "{worst} steps off the reference");

    // The first set shows the quadrants the other way round.
    let mut r = renderer();
    let mut frame = |m: Material| {
        let w = ground_world(vec![(above(0.8, 0.0), Mesh::new(mesh.clone()), m)]);
        let frames = r.render(&extract(&w, &Time::default())).unwrap();
        r.read_output(frames[0].camera).unwrap()
    };
    let (one, zero) = (frame(material(1)), frame(material(0)));
    let differ = one
        .pixels()
        .zip(zero.pixels())
        .filter(|(a, b)| a != b)
        .count();
    assert!(differ > 1000, "the UV set changes {differ} pixels");
}

#[test]
fn a_uv_transform_moves_every_map_as_the_reference_does() {
    // The gentle ramps again, mirrored at the edges so that the transform's wraps stay smooth,
    // turned 30°, scaled 1.5× and offset.
    let texture = ramps(WrapMode::MirroredRepeat);
    let material = |uv_transform| Material {
        base_color_texture: Some(texture.clone()),
        uv_transform,
        ..Material::color(Vec3::ONE)
    };
    let turned = glam::Affine2::from_scale_angle_translation(
        Vec2::splat(1.5),
        30f32.to_radians(),
        Vec2::new(0.2, 0.1),
    );
    let plane = || Mesh::new(MeshData::plane(2.4, 1));
    let world = ground_world(vec![(above(0.8, 0.0), plane(), material(turned))]);
    let (worst, compared) = against_reference(&world);
    println!("uv transform: {worst} steps over {compared} px");
    assert!(compared > 3000, "{compared}");
    assert!(worst <= 4, "{worst} steps off the reference");

    let mut r = renderer();
    let mut frame = |m: Material| {
        let w = ground_world(vec![(above(0.8, 0.0), plane(), m)]);
        let frames = r.render(&extract(&w, &Time::default())).unwrap();
        (
            r.read_output(frames[0].camera).unwrap(),
            frames[0].plan.to_string(),
        )
    };
    let ((moved, plan), (still, plain)) = (
        frame(material(turned)),
        frame(material(glam::Affine2::IDENTITY)),
    );
    let differ = moved
        .pixels()
        .zip(still.pixels())
        .filter(|(a, b)| a != b)
        .count();
    assert!(differ > 1000, "the transform changes {differ} pixels");
    assert!(
        plan.contains("+uv transform") && !plain.contains("+uv transform"),
        "{plan}"
    );
}
