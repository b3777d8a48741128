//! Scenes shared by the examples, tests and benchmarks.

use std::f32::consts::TAU;

use glam::{Quat, Vec3};
use glint_scene::post::{Bloom, DepthOfField, Tonemap};
use glint_scene::{
    AmbientLight, Camera, DirectionalLight, Environment, Material, Mesh, MeshData, NotShadowCaster,
    Orbit, PointLight, ShadowSettings, Sky, Spin, SpotLight, Transform,
};
use hecs::{Entity, World};

/// The showcase: a ground plane, spheres of rising shininess, a spinning cube and an orbiting
/// one, under a sky (an [`Environment`]) with a directional light for its sun, a spot light and
/// four coloured point lights (two of them orbiting), each with a glowing lamp.
/// Returns the camera entity.
pub fn showcase(world: &mut World, width: u32, height: u32) -> Entity {
    let plane = Mesh::new(MeshData::plane(20.0, 1));
    let sphere = Mesh::new(MeshData::uv_sphere(0.8, 48, 24));
    let cube = Mesh::new(MeshData::cube());
    let bulb = Mesh::new(MeshData::uv_sphere(0.12, 16, 8));

    world.spawn((
        Transform::IDENTITY,
        plane,
        // Specular strengths are reflectances under the sky: the floor reflects 10 % of it.
        Material::color(Vec3::new(0.35, 0.35, 0.4)).with_specular(0.1, 16.0),
    ));
    let colors = [
        Vec3::new(0.8, 0.15, 0.1),
        Vec3::new(0.9, 0.7, 0.2),
        Vec3::new(0.2, 0.7, 0.3),
        Vec3::new(0.2, 0.35, 0.9),
    ];
    for (i, (color, shininess)) in colors.iter().zip([4.0, 32.0, 128.0, 1024.0]).enumerate() {
        world.spawn((
            Transform::from_translation(Vec3::new(-3.6 + 2.4 * i as f32, 0.8, 0.0)),
            sphere.clone(),
            Material::color(*color).with_specular(0.4, shininess),
        ));
    }
    world.spawn((
        Transform::from_translation(Vec3::new(-2.0, 0.75, 2.6)).with_scale(Vec3::splat(1.5)),
        cube.clone(),
        Material::color(Vec3::new(0.85, 0.85, 0.8)).with_specular(0.5, 64.0),
        Spin {
            axis: Vec3::new(0.3, 1.0, 0.1).normalize(),
            speed: 1.2,
            base: Quat::IDENTITY,
        },
    ));
    world.spawn((
        Transform::from_translation(Vec3::new(2.5, 0.5, 2.5)),
        cube,
        Material::color(Vec3::new(0.6, 0.3, 0.8)).with_specular(0.6, 48.0),
        Orbit {
            center: Vec3::new(0.0, 0.5, 1.2),
            radius: 3.2,
            speed: 0.8,
            phase: 0.6,
        },
        Spin::new(Vec3::Y, 2.0),
    ));

    // The sun casts shadows: every object touches the ground through its contact shadow.
    world.spawn((DirectionalLight {
        direction: Vec3::new(-0.4, -1.0, -0.5),
        color: Vec3::new(1.0, 0.95, 0.9),
        intensity: 0.9,
        shadows: Some(ShadowSettings {
            max_distance: 30.0,
            ..Default::default()
        }),
    },));
    // Light from the sky, whose sun stands where the directional light comes from; it draws
    // behind the scene and every surface reflects it.
    world.spawn((Environment::sky(Sky {
        sun_direction: Vec3::new(0.4, 1.0, 0.5),
        ..Sky::default()
    })
    .with_intensity(0.35),));
    // A spot light from above and to the right, its pool of light on the floor by the blue
    // sphere, the sphere's shadow in it.
    world.spawn((
        SpotLight {
            color: Vec3::new(1.0, 0.9, 0.75),
            intensity: 60.0,
            range: 15.0,
            inner_angle: 0.25,
            outer_angle: 0.42,
            shadows: Some(ShadowSettings {
                resolution: 1024,
                ..Default::default()
            }),
        },
        Transform::looking_at(Vec3::new(4.5, 5.5, 3.0), Vec3::new(2.4, 0.0, 0.6), Vec3::Y),
    ));
    let lights = [
        (Vec3::new(1.0, 0.3, 0.2), Vec3::new(-4.0, 2.0, 3.0), None),
        (Vec3::new(0.2, 0.5, 1.0), Vec3::new(4.0, 2.0, 3.0), None),
        (Vec3::new(0.3, 1.0, 0.4), Vec3::ZERO, Some(0.0)),
        (Vec3::new(1.0, 0.8, 0.3), Vec3::ZERO, Some(TAU / 2.0)),
    ];
    for (i, (color, position, orbit)) in lights.into_iter().enumerate() {
        let mut entity = hecs::EntityBuilder::new();
        // The last, warm orbiting light casts shadows too (cube faces of 512²).
        let shadows = (i == 3).then_some(ShadowSettings {
            resolution: 512,
            ..Default::default()
        });
        entity.add(PointLight {
            color,
            intensity: 3.0,
            range: 12.0,
            shadows,
        });
        entity.add(Transform::from_translation(position + Vec3::Y * 1.8));
        if let Some(phase) = orbit {
            entity.add(Orbit {
                center: Vec3::new(0.0, 1.8, 0.0),
                radius: 5.0,
                speed: 0.5,
                phase,
            });
        }
        world.spawn(entity.build());
        // Its lamp: a small glowing bulb where the light is, bright enough for bloom. It casts
        // no shadow, or its own light would be shut inside it.
        let mut lamp = hecs::EntityBuilder::new();
        lamp.add(Transform::from_translation(position + Vec3::Y * 1.8));
        lamp.add(bulb.clone());
        lamp.add(Material::color(color * 0.2).with_emission(color, 12.0));
        lamp.add(NotShadowCaster);
        if let Some(phase) = orbit {
            lamp.add(Orbit {
                center: Vec3::new(0.0, 1.8, 0.0),
                radius: 5.0,
                speed: 0.5,
                phase,
            });
        }
        world.spawn(lamp.build());
    }

    world.spawn((
        Camera::default().with_size(width, height),
        Transform::looking_at(Vec3::new(0.0, 4.5, 10.0), Vec3::new(0.0, 0.6, 0.5), Vec3::Y),
    ))
}

/// Benchmark scene A, exactly as specified for the side-by-side engine comparison: 1280×720,
/// 60° fov camera at (0, 6, 14) looking at the origin; a 40×40 ground plane; 100 unit cubes in a
/// 10×10 grid spaced 2 units, centred, at y = 1, each spinning about Y at 1 rad/s; one
/// directional light along (−0.3, −1, −0.2); 8 point lights on a circle of radius 8 at y = 3; one
/// plain colour material per cube with some specular. Returns the camera entity.
pub fn scene_a(world: &mut World, width: u32, height: u32) -> Entity {
    world.spawn((
        Transform::IDENTITY,
        Mesh::new(MeshData::plane(40.0, 1)),
        Material::color(Vec3::splat(0.5)).with_specular(0.1, 16.0),
    ));
    let cube = Mesh::new(MeshData::cube());
    for i in 0..10 {
        for j in 0..10 {
            let x = -9.0 + 2.0 * i as f32;
            let z = -9.0 + 2.0 * j as f32;
            // A distinct hue per cube, deterministic.
            let hue = (i * 10 + j) as f32 / 100.0;
            let color = hue_to_rgb(hue) * 0.8 + Vec3::splat(0.1);
            world.spawn((
                Transform::from_translation(Vec3::new(x, 1.0, z)),
                cube.clone(),
                Material::color(color).with_specular(0.5, 32.0),
                Spin::new(Vec3::Y, 1.0),
            ));
        }
    }
    world.spawn((DirectionalLight {
        direction: Vec3::new(-0.3, -1.0, -0.2),
        color: Vec3::ONE,
        intensity: 0.8,
        shadows: None,
    },));
    world.spawn((AmbientLight {
        color: Vec3::ONE,
        intensity: 0.3,
    },));
    for k in 0..8 {
        let a = k as f32 / 8.0 * TAU;
        world.spawn((
            PointLight {
                color: hue_to_rgb(k as f32 / 8.0),
                intensity: 8.0,
                range: 16.0,
                shadows: None,
            },
            Transform::from_translation(Vec3::new(8.0 * a.cos(), 3.0, 8.0 * a.sin())),
        ));
    }
    world.spawn((
        Camera {
            fov_y: 60f32.to_radians(),
            ..Camera::default().with_size(width, height)
        },
        Transform::looking_at(Vec3::new(0.0, 6.0, 14.0), Vec3::ZERO, Vec3::Y),
    ))
}

/// A fully saturated colour of hue `h` in [0, 1).
pub fn hue_to_rgb(h: f32) -> Vec3 {
    let h6 = h.rem_euclid(1.0) * 6.0;
    let f = |n: f32| {
        let k = (n + h6) % 6.0;
        1.0 - (k.min(4.0 - k).clamp(0.0, 1.0))
    };
    Vec3::new(f(5.0), f(3.0), f(1.0))
}

/// Scene A's `full` variant puts bloom, motion blur, depth of field (focus 14) and a tonemap on
/// the camera; `plain` keeps tonemapping only. Effects are added as they exist.
pub fn apply_scene_a_variant(world: &mut World, camera: Entity, full: bool) {
    let Ok(mut cam) = world.get::<&mut glint_scene::Camera>(camera) else {
        return;
    };
    cam.post.effects.clear();
    if full {
        cam.post.effects.push(Bloom::default().into());
        cam.post
            .effects
            .push(glint_scene::post::MotionBlur::default().into());
        cam.post.effects.push(
            DepthOfField {
                focus_distance: 14.0,
                aperture: 0.15,
                ..Default::default()
            }
            .into(),
        );
    }
    cam.post.effects.push(Tonemap::default().into());
}

/// A sharp sphere in focus at 8, a far wall of coloured tiles at 30, a thin near bar at 3 across
/// the sphere's left side.
pub fn dof_test_scene(size: u32) -> (World, Entity) {
    let mut world = World::new();
    let cam = world.spawn((
        Camera {
            near: 0.1,
            far: 100.0,
            clear_color: Vec3::ZERO,
            ..Camera::default().with_size(size, size * 3 / 4)
        },
        Transform::IDENTITY,
    ));
    let quad = Mesh::new(MeshData::plane(1.0, 1));
    for i in -8..8 {
        for j in -6..6 {
            let color = hue_to_rgb(((i * 7 + j * 13) as f32 * 0.137).rem_euclid(1.0));
            world.spawn((
                Transform::from_translation(Vec3::new(
                    i as f32 * 2.0 + 1.0,
                    j as f32 * 2.0 + 1.0,
                    -30.0,
                ))
                .with_rotation(Quat::from_rotation_x(std::f32::consts::FRAC_PI_2))
                .with_scale(Vec3::splat(1.9)),
                quad.clone(),
                Material {
                    ambient: 1.0,
                    ..Material::color(color * 0.8)
                },
            ));
        }
    }
    world.spawn((
        Transform::from_translation(Vec3::new(0.0, 0.0, -8.0)),
        Mesh::new(MeshData::uv_sphere(1.6, 48, 24)),
        Material {
            ambient: 1.0,
            ..Material::color(Vec3::new(0.9, 0.9, 0.85))
        },
    ));
    world.spawn((
        Transform::from_translation(Vec3::new(-0.5, 0.0, -3.0))
            .with_scale(Vec3::new(0.12, 3.0, 0.12)),
        Mesh::new(MeshData::cube()),
        Material {
            ambient: 1.0,
            ..Material::color(Vec3::new(1.0, 0.3, 0.1))
        },
    ));
    world.spawn((AmbientLight::default(),));
    (world, cam)
}

/// The motion blur test scenes: each a world with a camera, at frame 0, to be stepped with
/// [`glint_scene::animate`]. Flat-lit (ambient only) so edges and streaks are easy to measure.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MotionScene {
    /// A cube crossing the view left to right.
    TranslatingCube {
        /// Its speed on screen, in pixels per frame at the size the scene is built at.
        pixels_per_frame: u32,
    },
    /// A spoked wheel spinning fast in front of a still backdrop.
    SpinningWheel,
    /// A still scene with the camera panning across it.
    CameraPan,
    /// A cube coming straight at the camera.
    TowardCamera,
    /// A thin bar moving fast sideways (where per-pixel blur breaks up).
    ThinFastObject,
    /// Two skinned legs seen from the side, running: each swings at the hip and bends at the
    /// knee, half a stride apart, so during frame 3's shutter they cross each other, moving
    /// opposite ways.
    CrossingLimbs,
}

/// Builds a [`MotionScene`] with a camera of `width × height`; returns the camera.
pub fn motion_scene(world: &mut World, kind: MotionScene, width: u32, height: u32) -> Entity {
    use glint_scene::LinearMotion;
    let flat = |c: Vec3| Material {
        ambient: 1.0,
        specular_strength: 0.0,
        ..Material::color(c)
    };
    let cube = Mesh::new(MeshData::cube());
    // Backdrop: a wall of coloured tiles at z = -12 (not behind the translating cube, whose
    // streaks are measured against black).
    let quad = Mesh::new(MeshData::plane(1.0, 1));
    let backdrop = !matches!(kind, MotionScene::TranslatingCube { .. });
    for i in (-10..10).filter(|_| backdrop) {
        for j in -6..6 {
            let color = hue_to_rgb(((i * 5 + j * 11) as f32 * 0.071).rem_euclid(1.0)) * 0.5
                + Vec3::splat(0.1);
            world.spawn((
                Transform::from_translation(Vec3::new(i as f32 + 0.5, j as f32 + 0.5, -12.0))
                    .with_rotation(Quat::from_rotation_x(std::f32::consts::FRAC_PI_2))
                    .with_scale(Vec3::splat(1.0)),
                quad.clone(),
                flat(color),
            ));
        }
    }
    world.spawn((AmbientLight::default(),));
    let camera = Camera {
        near: 0.1,
        far: 100.0,
        clear_color: Vec3::ZERO,
        ..Camera::default().with_size(width, height)
    };
    // Pixels per unit at distance d for this camera.
    let px_per_unit = |d: f32| height as f32 / (2.0 * d * (camera.fov_y * 0.5).tan());
    let dt = 1.0 / 60.0;
    match kind {
        MotionScene::TranslatingCube { pixels_per_frame } => {
            // The cube's front face is at distance 5.5.
            let speed = pixels_per_frame as f32 / px_per_unit(5.5) / dt;
            let origin = Vec3::new(-speed * dt * 3.0, 0.0, -6.0);
            world.spawn((
                Transform::from_translation(origin),
                cube,
                flat(Vec3::new(1.0, 0.9, 0.2)),
                LinearMotion {
                    origin,
                    velocity: Vec3::new(speed, 0.0, 0.0),
                },
            ));
        }
        MotionScene::SpinningWheel => {
            let wheel = world.spawn((
                Transform::from_translation(Vec3::new(0.0, 0.0, -5.0)),
                Mesh::new(MeshData::uv_sphere(0.25, 16, 8)),
                flat(Vec3::splat(0.9)),
            ));
            let _ = wheel;
            for k in 0..6 {
                let base = Quat::from_rotation_z(k as f32 * std::f32::consts::PI / 3.0);
                world.spawn((
                    Transform::from_translation(Vec3::new(0.0, 0.0, -5.0)),
                    Mesh::new(spoke()),
                    flat(hue_to_rgb(k as f32 / 6.0)),
                    Spin {
                        axis: Vec3::Z,
                        speed: 20.0,
                        base,
                    },
                ));
            }
        }
        MotionScene::CameraPan => {
            world.spawn((
                Transform::from_translation(Vec3::new(0.0, 0.0, -6.0)),
                cube,
                flat(Vec3::new(1.0, 0.9, 0.2)),
            ));
            return world.spawn((camera, Transform::IDENTITY, Spin::new(Vec3::Y, 6.0)));
        }
        MotionScene::TowardCamera => {
            let origin = Vec3::new(0.3, 0.2, -9.0);
            world.spawn((
                Transform::from_translation(origin),
                cube,
                flat(Vec3::new(1.0, 0.9, 0.2)),
                LinearMotion {
                    origin,
                    velocity: Vec3::new(0.0, 0.0, 40.0),
                },
            ));
        }
        MotionScene::ThinFastObject => {
            let speed = 40.0 / px_per_unit(6.0) / dt;
            let origin = Vec3::new(-speed * dt * 2.0, 0.0, -6.0);
            world.spawn((
                Transform::from_translation(origin).with_scale(Vec3::new(0.12, 2.0, 0.12)),
                cube,
                flat(Vec3::new(1.0, 1.0, 1.0)),
                LinearMotion {
                    origin,
                    velocity: Vec3::new(speed, 0.0, 0.0),
                },
            ));
        }
        MotionScene::CrossingLimbs => {
            crossing_limbs(world, flat);
        }
    }
    world.spawn((camera, Transform::IDENTITY))
}

/// The legs of [`MotionScene::CrossingLimbs`]: one skinned mesh of two limbs (thigh and shin,
/// 1 unit each, hanging from hips 1 unit above the mesh's origin, one 0.3 nearer the camera
/// than the other) and a rig whose looping clip swings each hip ±40° about the view axis and
/// bends each knee as it swings back, the legs half a cycle apart.
fn crossing_limbs(world: &mut World, flat: impl Fn(Vec3) -> Material) {
    use glam::{DMat4, Vec4};
    use glint_scene::Skin;
    use glint_scene::animation::{
        AnimationClip, Channel, Interpolation, Property, Rig, RigNode, RigSkin, SkinnedTarget,
    };
    // A stride of 0.21 s: the feet cross at up to 25 px a frame at 256 × 192.
    const RATE: f32 = 30.0; // rad/s
    const KEYS: usize = 64;
    let duration = TAU / RATE;
    let hip_z = [0.15, -0.15];
    let node = |parent: Option<usize>, translation: Vec3| RigNode {
        parent,
        rest: DMat4::from_translation(translation.as_dvec3()),
        translation,
        rotation: Quat::IDENTITY,
        scale: Vec3::ONE,
    };
    let mut nodes = vec![node(None, Vec3::ZERO)];
    let mut channels = Vec::new();
    let times: Vec<f32> = (0..=KEYS)
        .map(|k| duration * k as f32 / KEYS as f32)
        .collect();
    for (leg, z) in hip_z.into_iter().enumerate() {
        let hip = nodes.len();
        nodes.push(node(Some(0), Vec3::new(0.0, 1.0, z)));
        nodes.push(node(Some(hip), Vec3::new(0.0, -1.0, 0.0)));
        // The phase puts the crossing (both legs upright, swinging fastest) halfway through
        // frame 3's shutter at 60 Hz (a crossing at the frame's instant hides the far leg
        // behind the near one in the frame itself, which no filter of the frame can undo).
        let phase = |t: f32| RATE * (t - 2.5 / 60.0) + leg as f32 * std::f32::consts::PI;
        let hip_angle = |t: f32| 0.7 * phase(t).sin();
        // The knee bends (backwards, about +Z) while the leg swings back.
        let knee_angle = |t: f32| -0.5 * (1.0 - phase(t).cos()) * 0.5 * (1.0 - phase(t).sin());
        for (node, angle) in [
            (hip, &hip_angle as &dyn Fn(f32) -> f32),
            (hip + 1, &knee_angle),
        ] {
            channels.push(Channel {
                node,
                property: Property::Rotation,
                interpolation: Interpolation::Linear,
                times: times.clone(),
                values: times
                    .iter()
                    .map(|&t| Vec4::from(Quat::from_rotation_z(angle(t))))
                    .collect(),
            });
        }
    }
    let inverse_bind = [1, 2, 3, 4]
        .iter()
        .map(|&j| {
            let mut m = DMat4::IDENTITY;
            let mut at = Some(j);
            while let Some(n) = at {
                m = nodes[n].rest * m;
                at = nodes[n].parent;
            }
            m.inverse()
        })
        .collect();
    // One mesh, each leg its own vertex colour: the near one orange, the far one blue.
    let colors = [
        Vec4::new(0.95, 0.55, 0.2, 1.0),
        Vec4::new(0.25, 0.5, 0.95, 1.0),
    ];
    let mut mesh = MeshData::default();
    for (leg, z) in hip_z.into_iter().enumerate() {
        let joints = [2 * leg as u16, 2 * leg as u16 + 1];
        limb(&mut mesh, Vec3::new(0.0, 1.0, z), 0.13, joints);
        mesh.colors.resize(mesh.positions.len(), colors[leg]);
    }
    let legs = world.spawn((
        Transform::from_translation(Vec3::new(0.0, 0.0, -6.0)),
        Mesh::new(mesh),
        flat(Vec3::ONE),
        Skin::new(vec![glam::Mat4::IDENTITY; 4]),
    ));
    let rig = Rig {
        order: (0..nodes.len()).collect(),
        nodes,
        clips: vec![AnimationClip {
            name: "run".into(),
            channels,
            duration,
        }],
        targets: Vec::new(),
        skins: vec![RigSkin {
            joints: vec![1, 2, 3, 4],
            inverse_bind,
        }],
        skinned: vec![SkinnedTarget {
            entity: legs,
            skin: 0,
            node: 0,
        }],
        morphed: Vec::new(),
    };
    let _ = world.insert_one(
        legs,
        glint_scene::AnimationPlayer::new(std::sync::Arc::new(rig)),
    );
}

/// Appends a square limb 2 units long and of half-width `half` hanging from `hip` along −Y, in
/// 16 rings, each vertex weighted to joint `joints[0]` (hip) above the knee (halfway down) and
/// `joints[1]` below it, blended over a fifth of the limb's length about the knee.
fn limb(mesh: &mut MeshData, hip: Vec3, half: f32, joints: [u16; 2]) {
    use glam::{Vec2, Vec4};
    const RINGS: u32 = 16;
    let length = 2.0;
    let weight = |y: f32| {
        // y below the hip; the knee at length / 2.
        let below = ((y - length * 0.4) / (length * 0.2)).clamp(0.0, 1.0);
        Vec4::new(1.0 - below, below, 0.0, 0.0)
    };
    let push = |mesh: &mut MeshData, p: Vec3, n: Vec3, uv: Vec2, down: f32| {
        mesh.positions.push(hip + p);
        mesh.normals.push(n);
        mesh.uvs.push(uv);
        mesh.tangents.push(n.any_orthonormal_vector().extend(1.0));
        mesh.joints.push([joints[0], joints[1], 0, 0]);
        mesh.weights.push(weight(down));
    };
    // Four sides: (outward normal, the side's right-hand axis seen from outside).
    for (normal, right) in [
        (Vec3::Z, Vec3::X),
        (Vec3::X, Vec3::NEG_Z),
        (Vec3::NEG_Z, Vec3::NEG_X),
        (Vec3::NEG_X, Vec3::Z),
    ] {
        let base = mesh.positions.len() as u32;
        for i in 0..=RINGS {
            let down = length * i as f32 / RINGS as f32;
            for side in [-1.0, 1.0] {
                let p = normal * half + right * (half * side) - Vec3::Y * down;
                push(
                    mesh,
                    p,
                    normal,
                    Vec2::new(side * 0.5 + 0.5, i as f32 / RINGS as f32),
                    down,
                );
            }
        }
        for i in 0..RINGS {
            let (a, b) = (base + 2 * i, base + 2 * i + 2);
            // a, a+1 on this ring (left, right); b, b+1 on the next, lower one.
            mesh.indices.extend([a, b, b + 1, a, b + 1, a + 1]);
        }
    }
    // The caps: the hip's facing up, the foot's facing down.
    for (down, normal) in [(0.0, Vec3::Y), (length, Vec3::NEG_Y)] {
        let base = mesh.positions.len() as u32;
        for (x, z) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            let p = Vec3::new(x * half, -down, z * half);
            push(
                mesh,
                p,
                normal,
                Vec2::new(x * 0.5 + 0.5, z * 0.5 + 0.5),
                down,
            );
        }
        if normal.y > 0.0 {
            mesh.indices
                .extend([base, base + 3, base + 2, base, base + 2, base + 1]);
        } else {
            mesh.indices
                .extend([base, base + 1, base + 2, base, base + 2, base + 3]);
        }
    }
}

/// One spoke of the wheel: a thin box from the hub outwards along +X.
fn spoke() -> MeshData {
    let mut m = MeshData::cube();
    for p in &mut m.positions {
        *p = Vec3::new((p.x + 0.5) * 1.6, p.y * 0.18, p.z * 0.1);
    }
    m
}

/// `count` unit cubes (half of them spinning, half orbiting) in a square grid over a plane, one
/// directional light, a camera seeing the whole grid: the CPU-at-scale benchmark. Returns the
/// camera entity.
pub fn moving_cubes(world: &mut World, count: usize, width: u32, height: u32) -> Entity {
    let side = (count as f64).sqrt().ceil().max(1.0) as usize;
    let spacing = 1.5;
    let half = side as f32 * spacing * 0.5;
    world.spawn((
        Transform::IDENTITY,
        Mesh::new(MeshData::plane(2.0 * half + 4.0, 1)),
        Material::color(Vec3::splat(0.5)),
    ));
    let cube = Mesh::new(MeshData::cube());
    let materials: Vec<Material> = (0..8)
        .map(|k| Material::color(hue_to_rgb(k as f32 / 8.0)).with_specular(0.4, 32.0))
        .collect();
    for i in 0..count {
        let (x, z) = ((i % side) as f32, (i / side) as f32);
        let at = Vec3::new(x * spacing - half, 0.5, z * spacing - half);
        let material = materials[i % materials.len()].clone();
        let entity = world.spawn((
            Transform::from_translation(at).with_scale(Vec3::splat(0.5)),
            cube.clone(),
            material,
        ));
        if i % 2 == 0 {
            let _ = world.insert_one(entity, Spin::new(Vec3::Y, 1.0 + (i % 7) as f32 * 0.1));
        } else {
            let _ = world.insert_one(
                entity,
                Orbit {
                    center: at,
                    radius: 0.2,
                    speed: 2.0,
                    phase: i as f32,
                },
            );
        }
    }
    world.spawn((DirectionalLight {
        direction: Vec3::new(-0.3, -1.0, -0.2),
        color: Vec3::ONE,
        intensity: 1.0,
        shadows: None,
    },));
    world.spawn((
        Camera::default().with_size(width, height),
        Transform::looking_at(
            Vec3::new(0.0, half * 1.2 + 3.0, half * 1.6 + 3.0),
            Vec3::ZERO,
            Vec3::Y,
        ),
    ))
}

/// A sphere, a cube and a thin pole over a plane, lit by a sun shining along `sun` that casts
/// shadows with `settings` (none: no shadows), everything moved by `offset`: the scene shadows
/// are measured on against ray-traced shadows.
pub fn shadow_scene(
    world: &mut World,
    sun: Vec3,
    settings: Option<ShadowSettings>,
    offset: Vec3,
    width: u32,
    height: u32,
) -> Entity {
    let camera = world.spawn((
        Camera {
            near: 0.1,
            far: 100.0,
            clear_color: Vec3::ZERO,
            ..Camera::default().with_size(width, height)
        },
        Transform::looking_at(
            offset + Vec3::new(0.5, 3.2, 4.2),
            offset + Vec3::new(0.3, 0.2, -0.2),
            Vec3::Y,
        ),
    ));
    let grey = Material {
        specular_strength: 0.0,
        ..Material::color(Vec3::splat(0.7))
    };
    world.spawn((
        Transform::from_translation(offset),
        Mesh::new(MeshData::plane(12.0, 1)),
        grey.clone(),
    ));
    world.spawn((
        Transform::from_translation(offset + Vec3::new(-1.5, 0.8, 0.0)),
        Mesh::new(MeshData::uv_sphere(0.8, 32, 16)),
        grey.clone(),
    ));
    world.spawn((
        Transform::from_translation(offset + Vec3::new(1.2, 0.5, 0.5)),
        Mesh::new(MeshData::cube()),
        grey.clone(),
    ));
    world.spawn((
        Transform::from_translation(offset + Vec3::new(0.2, 1.0, -1.2))
            .with_scale(Vec3::new(0.08, 2.0, 0.08)),
        Mesh::new(MeshData::cube()),
        grey,
    ));
    world.spawn((DirectionalLight {
        direction: sun,
        intensity: 1.0,
        shadows: settings,
        ..Default::default()
    },));
    world.spawn((AmbientLight {
        color: Vec3::ONE,
        intensity: 0.2,
    },));
    camera
}

/// Anti-aliasing's hard case: twelve thin wires (0.6 to 2.4 pixels wide at 640×360) at angles
/// spread over a half turn, in front of a bright wall, and a thin bar spinning about the view
/// axis, so each frame shows its edge at a new angle. Returns the camera entity.
pub fn wires(world: &mut World, width: u32, height: u32) -> Entity {
    let cube = Mesh::new(MeshData::cube());
    world.spawn((
        Transform::from_translation(Vec3::new(0.0, 0.0, -1.5))
            .with_scale(Vec3::new(40.0, 24.0, 0.2)),
        cube.clone(),
        Material::color(Vec3::new(0.85, 0.8, 0.7)).with_specular(0.1, 8.0),
    ));
    let wire = Material::color(Vec3::new(0.05, 0.05, 0.08)).with_specular(0.6, 64.0);
    for i in 0..12 {
        let (col, row) = ((i % 4) as f32, (i / 4) as f32);
        let angle = std::f32::consts::PI * i as f32 / 12.0 + 0.07;
        // A pixel is about 0.026 m wide at the wires' distance.
        let thickness = 0.016 + 0.0042 * i as f32;
        world.spawn((
            Transform {
                translation: Vec3::new(-3.6 + 2.4 * col, 1.9 - 1.9 * row, 0.0),
                rotation: Quat::from_rotation_z(angle),
                scale: Vec3::new(2.2, thickness, thickness),
            },
            cube.clone(),
            wire.clone(),
        ));
    }
    world.spawn((
        Transform {
            translation: Vec3::new(0.0, -0.2, 0.5),
            rotation: Quat::IDENTITY,
            scale: Vec3::new(6.5, 0.05, 0.05),
        },
        cube,
        Material::color(Vec3::new(0.9, 0.2, 0.1)).with_specular(0.8, 128.0),
        Spin::new(Vec3::Z, 0.35),
    ));
    world.spawn((DirectionalLight {
        direction: Vec3::new(-0.3, -0.5, -1.0),
        color: Vec3::ONE,
        intensity: 1.2,
        shadows: None,
    },));
    world.spawn((AmbientLight {
        color: Vec3::ONE,
        intensity: 0.3,
    },));
    world.spawn((
        Camera {
            post: glint_scene::PostStack::new([Tonemap::default().into()]),
            ..Camera::default().with_size(width, height)
        },
        Transform::looking_at(Vec3::new(0.0, 0.0, 8.0), Vec3::ZERO, Vec3::Y),
    ))
}

/// A cart in the scene graph: a root moving along +X (`LinearMotion`), its body, and four
/// wheels that roll (each spinning about its axle at speed / radius, so its lowest point is
/// still against the ground and its top moves at twice the cart's speed), each wheel the parent
/// of three spokes. A camera of `width × height` looks at it from the side; returns the camera.
/// Nothing but the root moves in world space by itself: the wheels' and spokes' motion is the
/// sum of their ancestors'.
pub fn cart(world: &mut World, width: u32, height: u32) -> Entity {
    use glint_scene::{LinearMotion, Name, set_parent};
    const SPEED: f32 = 6.0; // world units per second
    const WHEEL_RADIUS: f32 = 0.4;
    let paint = |c: Vec3, shine: f32| Material::color(c).with_specular(0.4, shine);
    world.spawn((
        Transform::from_translation(Vec3::new(0.0, -WHEEL_RADIUS, 0.0)),
        Mesh::new(MeshData::plane(40.0, 1)),
        paint(Vec3::new(0.22, 0.24, 0.2), 8.0),
    ));
    world.spawn((DirectionalLight {
        direction: Vec3::new(-0.3, -1.0, -0.5),
        intensity: 1.8,
        ..Default::default()
    },));
    world.spawn((AmbientLight {
        color: Vec3::new(0.6, 0.7, 1.0),
        intensity: 0.6,
    },));
    let origin = Vec3::new(-2.0, 0.0, 0.0);
    let cart = world.spawn((
        Name::new("cart"),
        Transform::from_translation(origin),
        LinearMotion {
            origin,
            velocity: Vec3::new(SPEED, 0.0, 0.0),
        },
    ));
    let body = world.spawn((
        Name::new("body"),
        Transform::from_translation(Vec3::new(0.0, 0.55, 0.0)).with_scale(Vec3::new(2.2, 0.6, 1.0)),
        Mesh::new(MeshData::cube()),
        paint(Vec3::new(0.75, 0.12, 0.08), 64.0),
    ));
    // Each call below links entities this function just spawned, so it cannot fail.
    let _ = set_parent(world, body, cart);
    let spoke = Mesh::new({
        let mut m = MeshData::cube();
        for p in &mut m.positions {
            *p = Vec3::new(p.x * 1.9 * WHEEL_RADIUS, p.y * 0.08, p.z * 0.16);
        }
        m
    });
    let hub = Mesh::new(MeshData::uv_sphere(WHEEL_RADIUS * 0.25, 16, 8));
    let disc = Mesh::new(MeshData::uv_sphere(WHEEL_RADIUS, 32, 16));
    for (i, (x, z)) in [(-0.75, 0.55), (0.75, 0.55), (-0.75, -0.55), (0.75, -0.55)]
        .into_iter()
        .enumerate()
    {
        let wheel = world.spawn((
            Name::new(format!("wheel {i}")),
            Transform::from_translation(Vec3::new(x, 0.0, z)),
            hub.clone(),
            paint(Vec3::splat(0.15), 16.0),
            // Rolling to +X turns the wheel clockwise seen from +Z: a negative rate about +Z.
            Spin::new(Vec3::Z, -SPEED / WHEEL_RADIUS),
        ));
        let _ = set_parent(world, wheel, cart);
        // The tyre: a flattened sphere, round, so only the spokes show the spin.
        let tyre = world.spawn((
            Name::new(format!("wheel {i} tyre")),
            Transform::IDENTITY.with_scale(Vec3::new(1.0, 1.0, 0.15)),
            disc.clone(),
            paint(Vec3::splat(0.05), 8.0),
        ));
        let _ = set_parent(world, tyre, wheel);
        for k in 0..3 {
            let angle = k as f32 * std::f32::consts::PI / 3.0;
            let spoke = world.spawn((
                Name::new(format!("wheel {i} spoke {k}")),
                Transform::IDENTITY.with_rotation(Quat::from_rotation_z(angle)),
                spoke.clone(),
                paint(hue_to_rgb(k as f32 / 3.0) * 0.8 + Vec3::splat(0.1), 32.0),
            ));
            let _ = set_parent(world, spoke, wheel);
        }
    }
    world.spawn((
        Name::new("camera"),
        Camera {
            near: 0.1,
            far: 100.0,
            clear_color: Vec3::new(0.05, 0.06, 0.09),
            ..Camera::default().with_size(width, height)
        },
        Transform::looking_at(Vec3::new(0.0, 0.9, 3.6), Vec3::new(0.0, 0.25, 0.0), Vec3::Y),
    ))
}

/// What [`lamp_floor`] puts on its floor.
#[derive(Clone, Copy, Debug)]
pub struct Lamps {
    /// How many point lights.
    pub count: usize,
    /// Each light's range in metres.
    pub range: f32,
    /// Each lamp circles a point of its own (a projectile, a firefly); otherwise it stands still.
    pub moving: bool,
    /// A small glowing ball at each lamp.
    pub bulbs: bool,
}

/// The side of [`lamp_floor`]'s floor, in metres.
pub const LAMP_FLOOR_SIDE: f32 = 40.0;

/// The many-lights scene: a 40 × 40 m floor with a few pillars, seen from straight above at
/// `width × height`, lit by a dim sun and `lamps.count` point lights scattered over it, each
/// 0.15 × its range above the floor, so that a lamp lights a disc of about its range (1,024
/// lamps of range 1.5 reach a point of the floor 4.5 times on average). The lamps' brightness
/// scales with their range², so that the floor is about as bright at any density. Returns the
/// camera entity.
pub fn lamp_floor(world: &mut World, lamps: Lamps, width: u32, height: u32) -> Entity {
    let half = LAMP_FLOOR_SIDE * 0.5;
    world.spawn((
        Transform::IDENTITY,
        Mesh::new(MeshData::plane(LAMP_FLOOR_SIDE, 8)),
        Material::color(Vec3::new(0.55, 0.55, 0.5)).with_specular(0.3, 24.0),
    ));
    let pillar = Mesh::new(MeshData::cube());
    for i in 0..16 {
        let (x, z) = ((i % 4) as f32 - 1.5, (i / 4) as f32 - 1.5);
        world.spawn((
            Transform::from_translation(Vec3::new(x * 9.0, 1.0, z * 9.0))
                .with_scale(Vec3::new(1.0, 2.0, 1.0)),
            pillar.clone(),
            Material::color(Vec3::new(0.45, 0.4, 0.38)).with_specular(0.2, 16.0),
        ));
    }
    world.spawn((DirectionalLight {
        direction: Vec3::new(-0.3, -1.0, -0.2),
        color: Vec3::new(0.6, 0.7, 1.0),
        intensity: 0.08,
        shadows: None,
    },));
    // A small deterministic generator: the same lamps in every run.
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 40) as f32 / (1u64 << 24) as f32
    };
    let bulb = Mesh::new(MeshData::uv_sphere(0.08, 8, 4));
    for _ in 0..lamps.count {
        let at = Vec3::new(
            (next() - 0.5) * LAMP_FLOOR_SIDE,
            0.15 * lamps.range,
            (next() - 0.5) * LAMP_FLOOR_SIDE,
        );
        let color = hue_to_rgb(next());
        let light = PointLight {
            color,
            intensity: 0.1 * lamps.range * lamps.range,
            range: lamps.range,
            shadows: None,
        };
        let entity = world.spawn((light, Transform::from_translation(at)));
        if lamps.bulbs {
            let _ = world.insert(
                entity,
                (
                    bulb.clone(),
                    Material::color(Vec3::ZERO).with_emission(color, 3.0),
                    NotShadowCaster,
                ),
            );
        }
        if lamps.moving {
            let _ = world.insert_one(
                entity,
                Orbit {
                    center: at,
                    radius: 0.5 + 1.5 * next(),
                    speed: (0.5 + next()) * if next() < 0.5 { -1.0 } else { 1.0 },
                    phase: next() * TAU,
                },
            );
        }
    }
    // High enough that the floor fills the frame's width.
    let tan = (Camera::default().fov_y * 0.5).tan() * width.max(1) as f32 / height.max(1) as f32;
    world.spawn((
        Camera {
            clear_color: Vec3::new(0.01, 0.01, 0.015),
            ..Camera::default().with_size(width, height)
        },
        Transform::looking_at(Vec3::new(0.0, half / tan, 0.0), Vec3::ZERO, Vec3::NEG_Z),
    ))
}

/// Ambient occlusion's test scene: a floor meeting a back wall and a side wall in a corner, a
/// sphere tucked into the corner, a cube resting on the floor and a thin pole standing 1.5 in
/// front of the back wall, lit by an ambient light and a dim sun (so that the occlusion shows
/// where only the light from around reaches). The camera has `ao`. Returns the camera entity.
pub fn occlusion_corner(
    world: &mut World,
    ao: Option<glint_scene::AmbientOcclusion>,
    width: u32,
    height: u32,
) -> Entity {
    let camera = world.spawn((
        Camera {
            near: 0.1,
            far: 100.0,
            clear_color: Vec3::ZERO,
            ambient_occlusion: ao,
            ..Camera::default().with_size(width, height)
        },
        Transform::looking_at(
            Vec3::new(1.6, 2.6, 4.6),
            Vec3::new(-0.6, 0.6, -1.0),
            Vec3::Y,
        ),
    ));
    let matte = |c: f32| Material {
        specular_strength: 0.0,
        ambient: 1.0,
        ..Material::color(Vec3::splat(c))
    };
    world.spawn((
        Transform::IDENTITY,
        Mesh::new(MeshData::plane(8.0, 1)),
        matte(0.8),
    ));
    // The back wall (its normal +Z) and the side wall (+X), planes stood up.
    world.spawn((
        Transform::from_translation(Vec3::new(0.0, 2.0, -2.5))
            .with_rotation(Quat::from_rotation_x(std::f32::consts::FRAC_PI_2)),
        Mesh::new(MeshData::plane(12.0, 1)),
        matte(0.7),
    ));
    world.spawn((
        Transform::from_translation(Vec3::new(-2.5, 2.0, 0.0))
            .with_rotation(Quat::from_rotation_z(-std::f32::consts::FRAC_PI_2)),
        Mesh::new(MeshData::plane(8.0, 1)),
        matte(0.75),
    ));
    world.spawn((
        Transform::from_translation(Vec3::new(-1.8, 0.7, -1.8)),
        Mesh::new(MeshData::uv_sphere(0.7, 48, 24)),
        matte(0.6),
    ));
    world.spawn((
        Transform::from_translation(Vec3::new(0.6, 0.5, 0.2)),
        Mesh::new(MeshData::cube()),
        matte(0.65),
    ));
    world.spawn((
        Transform::from_translation(Vec3::new(1.4, 1.0, -1.0))
            .with_scale(Vec3::new(0.06, 2.0, 0.06)),
        Mesh::new(MeshData::cube()),
        matte(0.6),
    ));
    world.spawn((DirectionalLight {
        direction: Vec3::new(-0.4, -1.0, -0.3),
        intensity: 0.3,
        ..Default::default()
    },));
    world.spawn((AmbientLight {
        color: Vec3::ONE,
        intensity: 0.5,
    },));
    camera
}

/// The glTF sample model by others named `name`, at `../shared/gltf-samples/NAME/glTF/NAME.gltf`
/// beside the checkout, where it is there. Studies and tests that use one skip without it: the
/// project never needs the folder.
pub fn shared_sample(name: &str) -> Option<std::path::PathBuf> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/gltf-samples")
        .join(name)
        .join("glTF")
        .join(format!("{name}.gltf"));
    path.is_file().then_some(path)
}

/// A skinned character walking in place (the glTF at `path`, e.g. [`shared_sample`]
/// `("CesiumMan")`, its clip playing from time 0), seen from its side at `width` × `height` under
/// a sun and an ambient light: the motion-blur study of real limbs. Returns the camera.
pub fn walker_from_side(
    world: &mut World,
    path: &std::path::Path,
    width: u32,
    height: u32,
) -> Result<Entity, glint_assets::AssetError> {
    let options = glint_assets::LoadOptions {
        add_defaults: false,
        size: glam::UVec2::new(width, height),
        ..Default::default()
    };
    let loaded = glint_assets::load_gltf(path, world, &options)?;
    // The bind pose's bounds: the clip walks in place about them.
    let (lo, hi) = loaded.bounds.unwrap_or((Vec3::ZERO, Vec3::Y));
    let center = (lo + hi) * 0.5;
    let height_of = (hi.y - lo.y).max(1e-3);
    world.spawn((
        DirectionalLight::default(),
        Transform::looking_at(Vec3::new(1.0, 2.0, 1.5), Vec3::ZERO, Vec3::Y),
    ));
    world.spawn((AmbientLight {
        color: Vec3::ONE,
        intensity: 0.3,
    },));
    // The glTF's forward is +Z: its side faces +X.
    let eye = center + Vec3::new(height_of * 1.1, 0.0, 0.0);
    Ok(world.spawn((
        Camera::default().with_size(width, height),
        Transform::looking_at(eye, center, Vec3::Y),
    )))
}

/// The light of [`exposure_fade`] at `seconds`, as a factor of daylight: daylight for a second,
/// down to a dim room (1/256: eight stops) over two, dim for two, back over two, daylight again.
/// The fades are linear in stops.
pub fn exposure_fade_light(seconds: f64) -> f64 {
    let stops = match seconds {
        t if t < 1.0 => 0.0,
        t if t < 3.0 => -8.0 * (t - 1.0) / 2.0,
        t if t < 5.0 => -8.0,
        t if t < 7.0 => -8.0 * (1.0 - (t - 5.0) / 2.0),
        _ => 0.0,
    };
    stops.exp2()
}

/// How long [`exposure_fade`] takes to go dim and come back, in seconds (then it stays daylight).
pub const EXPOSURE_FADE_SECONDS: f64 = 8.0;

/// Auto exposure's scene: cubes and a sphere on a floor under a sun and an ambient light whose
/// intensities follow [`exposure_fade_light`] (run [`exposure_fade_step`] each step), so that
/// the frame fades from daylight to a dim room and back. The camera's stack is auto exposure
/// and a tonemap. Returns the camera.
pub fn exposure_fade(world: &mut World, width: u32, height: u32) -> Entity {
    use glint_scene::post::AutoExposure;
    world.spawn((
        Transform::IDENTITY,
        Mesh::new(MeshData::plane(40.0, 1)),
        Material::color(Vec3::new(0.55, 0.5, 0.45)),
    ));
    for (i, color) in [
        Vec3::new(0.8, 0.2, 0.2),
        Vec3::new(0.2, 0.7, 0.3),
        Vec3::new(0.25, 0.35, 0.85),
    ]
    .into_iter()
    .enumerate()
    {
        world.spawn((
            Transform::from_translation(Vec3::new(-2.0 + 2.0 * i as f32, 0.5, 0.0)),
            Mesh::new(MeshData::cube()),
            Material::color(color).with_specular(0.4, 32.0),
        ));
    }
    world.spawn((
        Transform::from_translation(Vec3::new(0.0, 0.6, 1.8)),
        Mesh::new(MeshData::uv_sphere(0.6, 24, 16)),
        Material::color(Vec3::splat(0.9)).with_specular(1.0, 200.0),
    ));
    world.spawn((DirectionalLight {
        direction: Vec3::new(-0.4, -1.0, -0.3),
        color: Vec3::new(1.0, 0.95, 0.85),
        intensity: 3.0,
        shadows: None,
    },));
    world.spawn((AmbientLight {
        color: Vec3::new(0.6, 0.7, 1.0),
        intensity: 0.4,
    },));
    let camera = Camera {
        post: glint_scene::PostStack::new([
            AutoExposure::default().into(),
            Tonemap::default().into(),
        ]),
        ..Camera::default().with_size(width, height)
    };
    world.spawn((
        camera,
        // Looking down, so the floor fills the frame: every pixel is lit by the fading lights.
        Transform::looking_at(Vec3::new(0.0, 5.0, 5.0), Vec3::new(0.0, 0.0, 0.0), Vec3::Y),
    ))
}

/// Sets [`exposure_fade`]'s sun and ambient light to their daylight intensities (3 and 0.4)
/// times [`exposure_fade_light`] at the clock's time.
pub fn exposure_fade_step(world: &mut World, time: &glint_scene::Time) {
    let k = exposure_fade_light(time.seconds()) as f32;
    for sun in world.query_mut::<&mut DirectionalLight>() {
        sun.intensity = 3.0 * k;
    }
    for ambient in world.query_mut::<&mut AmbientLight>() {
        ambient.intensity = 0.4 * k;
    }
}

/// The scenes TAA is measured on, each moving slowly enough to stay in view for a second and
/// for its history to matter ([`taa_scene`], stepped with [`taa_step`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TaaScene {
    /// The showcase tonemapped, held still: only the jitter changes from frame to frame.
    Still,
    /// The showcase tonemapped, its things still and its camera turning at 0.1 rad/s (a quarter
    /// of a pixel a frame at 320 × 180): every edge crawls, where aliasing flickers most.
    Pan,
    /// [`wires`], its camera turning as [`TaaScene::Pan`]'s does: wires under a pixel wide break
    /// into dashes that crawl along them.
    Wires,
    /// [`MotionScene::TranslatingCube`] at 2 pixels a frame (at the size it is built at), over
    /// black: the background it uncovers is where a history ghosts.
    Translation,
    /// [`MotionScene::SpinningWheel`] at a tenth of its speed (2 rad/s).
    Rotation,
    /// [`MotionScene::CrossingLimbs`] at a tenth of its speed: skinned legs swinging.
    SkinnedLimb,
    /// [`MotionScene::ThinFastObject`] at 3 pixels a frame: a bar 3 pixels wide at 320 × 180.
    ThinBar,
    /// The translating cube, which stops dead on frame [`TAA_STOP_FRAME`].
    Stopping,
}

/// The frame [`TaaScene::Stopping`]'s cube stops on.
pub const TAA_STOP_FRAME: u64 = 24;

impl TaaScene {
    /// Every scene, in the study's order.
    pub const ALL: [TaaScene; 8] = [
        TaaScene::Still,
        TaaScene::Pan,
        TaaScene::Wires,
        TaaScene::Translation,
        TaaScene::Rotation,
        TaaScene::SkinnedLimb,
        TaaScene::ThinBar,
        TaaScene::Stopping,
    ];

    /// Its name, as the report's rows give it.
    pub fn name(self) -> &'static str {
        match self {
            TaaScene::Still => "still showcase",
            TaaScene::Pan => "panning showcase",
            TaaScene::Wires => "panning wires",
            TaaScene::Translation => "translation",
            TaaScene::Rotation => "rotation",
            TaaScene::SkinnedLimb => "skinned limb",
            TaaScene::ThinBar => "thin bar",
            TaaScene::Stopping => "a cube that stops",
        }
    }
}

/// Builds `kind` with a camera of `width × height` (its stack: a tonemap for the showcase,
/// nothing for the others, as [`motion_scene`] builds them); returns the camera. The motion
/// scenes' camera is rolled by 4°, so that the backdrop's tiles do not line up with the pixels
/// (where they do, one sample per pixel is already exact there).
pub fn taa_scene(world: &mut World, kind: TaaScene, width: u32, height: u32) -> Entity {
    use glint_scene::{AnimationPlayer, LinearMotion, PostStack};
    let camera = match kind {
        TaaScene::Still | TaaScene::Pan => {
            let camera = showcase(world, width, height);
            if let Ok(mut c) = world.get::<&mut Camera>(camera) {
                c.post = PostStack::new([Tonemap::default().into()]);
            }
            if kind == TaaScene::Pan {
                // Its things hold still: only the camera moves.
                let moving: Vec<Entity> = world
                    .query_mut::<(Entity, Option<&Spin>, Option<&Orbit>)>()
                    .into_iter()
                    .filter(|(_, s, o)| s.is_some() || o.is_some())
                    .map(|(e, _, _)| e)
                    .collect();
                for e in moving {
                    let _ = world.remove::<(Spin, Orbit)>(e);
                }
                pan(world, camera);
            }
            return camera;
        }
        TaaScene::Wires => {
            let camera = wires(world, width, height);
            pan(world, camera);
            return camera;
        }
        TaaScene::Translation | TaaScene::Stopping => {
            let cube = MotionScene::TranslatingCube {
                pixels_per_frame: 2,
            };
            motion_scene(world, cube, width, height)
        }
        TaaScene::Rotation => {
            let camera = motion_scene(world, MotionScene::SpinningWheel, width, height);
            for spin in world.query_mut::<&mut Spin>() {
                spin.speed *= 0.1;
            }
            camera
        }
        TaaScene::SkinnedLimb => {
            let camera = motion_scene(world, MotionScene::CrossingLimbs, width, height);
            for player in world.query_mut::<&mut AnimationPlayer>() {
                player.speed *= 0.1;
            }
            camera
        }
        TaaScene::ThinBar => {
            let camera = motion_scene(world, MotionScene::ThinFastObject, width, height);
            for motion in world.query_mut::<&mut LinearMotion>() {
                motion.velocity *= 3.0 / 40.0;
            }
            camera
        }
    };
    if let Ok(mut t) = world.get::<&mut Transform>(camera) {
        t.rotation = Quat::from_rotation_z(4f32.to_radians()) * t.rotation;
    }
    camera
}

/// Turns `camera` about the vertical at 0.1 rad/s from where it looks now.
fn pan(world: &mut World, camera: Entity) {
    let base = world
        .get::<&Transform>(camera)
        .map_or(Quat::IDENTITY, |t| t.rotation);
    let _ = world.insert_one(
        camera,
        Spin {
            axis: Vec3::Y,
            speed: 0.1,
            base,
        },
    );
}

/// What moves `kind` each step: [`glint_scene::animate`], except that the still showcase holds
/// still and the stopping cube stops on [`TAA_STOP_FRAME`].
pub fn taa_step(kind: TaaScene) -> impl FnMut(&mut World, &glint_scene::Time) {
    move |world, time| match kind {
        TaaScene::Still => {}
        TaaScene::Stopping if time.frame >= TAA_STOP_FRAME => {
            let moving: Vec<Entity> = world
                .query_mut::<(Entity, &glint_scene::LinearMotion)>()
                .into_iter()
                .map(|(e, _)| e)
                .collect();
            for e in moving {
                let _ = world.remove_one::<glint_scene::LinearMotion>(e);
            }
        }
        _ => glint_scene::animate(world, time),
    }
}
