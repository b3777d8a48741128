//! "Arena": dodge the glowing projectiles. A start screen waits for Enter (or Space); WASD moves the player (the blue cube); every
//! projectile that leaves the arena without touching you scores a point; a hit costs one of five
//! health points (the red pips). Reach [`WIN_SCORE`] to win; at 0 health the game is over;
//! R restarts. The camera has motion blur and bloom (projectiles and health pips glow: emissive
//! materials far above 1, which bloom spreads); the colour grade drains and turns red as health
//! falls. The HUD ([`hud`]) shows the score and health, the start screen, "game over" and the
//! win.

use glam::{Vec3, Vec4};
use glint_scene::post::{Bloom, ColorCorrection, MotionBlur, Tonemap, Vignette};
use glint_scene::{
    AmbientLight, AmbientOcclusion, Camera, DirectionalLight, Material, Mesh, MeshData, Name,
    PostEffect, PostStack, ShadowSettings, Spin, Time, Transform, animate, set_parent,
};
use hecs::{Entity, World};
use winit::keyboard::KeyCode;

use crate::app::App;
use crate::input::Input;
use crate::options::Options;

mod hud;
pub use hud::{hud, hud_scale};

/// Points that win the game.
pub const WIN_SCORE: u32 = 50;
/// Health at the start: the hits the player can take before losing.
pub const MAX_HEALTH: u32 = 5;
/// Half the arena's side; the player stays inside, projectiles leaving past `EXIT` score.
pub const BOUNDS: f32 = 8.0;
/// Half the side of the square past which projectiles leave and score, in world units.
pub const EXIT: f32 = 11.0;
const PLAYER_RADIUS: f32 = 0.5;
const PROJECTILE_RADIUS: f32 = 0.3;
const PLAYER_SPEED: f32 = 7.0;
/// Keys that leave the start screen.
pub const START_KEYS: [KeyCode; 3] = [KeyCode::Enter, KeyCode::NumpadEnter, KeyCode::Space];
/// Index of the colour grade in the camera's stack.
const GRADE: usize = 2;

/// Where the game stands (one entity holds it).
#[derive(Clone, Debug, PartialEq)]
pub struct Arena {
    /// Projectiles that left the arena without touching the player.
    pub score: u32,
    /// Health points left, from [`MAX_HEALTH`] down; 0 loses.
    pub health: u32,
    /// Projectiles that hit the player since the (re)start.
    pub hits: u32,
    /// Playing, won or lost.
    pub state: GameState,
    rng: u64,
    next_spawn: u64,
    camera: Entity,
    pips: Vec<Entity>,
}

/// Whether the game waits to start, goes on or has ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GameState {
    /// The start screen: nothing moves until Enter or Space ([`START_KEYS`]).
    Ready,
    /// Projectiles spawn and the player moves.
    Playing,
    /// The score reached [`WIN_SCORE`]; R restarts.
    Won,
    /// Health ran out; R restarts.
    Lost,
}

/// Marks the player's cube, moved with WASD or the arrow keys.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Player;

/// A glowing projectile: flies straight until it hits the player or leaves past [`EXIT`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projectile {
    /// Velocity in world units per second, horizontal (y is 0).
    pub velocity: Vec3,
}

impl Arena {
    fn random(&mut self) -> f32 {
        // SplitMix64: deterministic, good enough for a game.
        self.rng = self.rng.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.rng;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 40) as f32 / (1u64 << 24) as f32
    }
}

/// Builds the arena in `world` for a `width`×`height` view; returns the camera.
pub fn build(world: &mut World, width: u32, height: u32) -> Entity {
    world.spawn((
        Transform::IDENTITY,
        Mesh::new(MeshData::plane(2.0 * EXIT, 1)),
        Material::color(Vec3::new(0.12, 0.13, 0.16)).with_specular(0.2, 16.0),
    ));
    // The arena's rim: four low walls.
    let wall = Mesh::new(MeshData::cube());
    for (pos, scale) in [
        (
            Vec3::new(0.0, 0.15, -BOUNDS - 0.6),
            Vec3::new(2.0 * BOUNDS + 1.4, 0.3, 0.2),
        ),
        (
            Vec3::new(0.0, 0.15, BOUNDS + 0.6),
            Vec3::new(2.0 * BOUNDS + 1.4, 0.3, 0.2),
        ),
        (
            Vec3::new(-BOUNDS - 0.6, 0.15, 0.0),
            Vec3::new(0.2, 0.3, 2.0 * BOUNDS + 1.4),
        ),
        (
            Vec3::new(BOUNDS + 0.6, 0.15, 0.0),
            Vec3::new(0.2, 0.3, 2.0 * BOUNDS + 1.4),
        ),
    ] {
        world.spawn((
            Transform::from_translation(pos).with_scale(scale),
            wall.clone(),
            Material::color(Vec3::new(0.3, 0.32, 0.4)),
        ));
    }
    let player = world.spawn((
        Name::new("player"),
        Transform::from_translation(Vec3::new(0.0, 0.5, 0.0)),
        Mesh::new(MeshData::cube()),
        Material::color(Vec3::new(0.15, 0.45, 1.0)).with_specular(0.6, 48.0),
        Player,
    ));
    // A turret riding the player (a child: it moves with it) that sweeps round, with a barrel
    // (the turret's child) pointing out of it.
    let metal = Material::color(Vec3::new(0.55, 0.6, 0.7)).with_specular(0.8, 96.0);
    let turret = world.spawn((
        Name::new("turret"),
        Transform::from_translation(Vec3::new(0.0, 0.62, 0.0))
            .with_scale(Vec3::new(0.6, 0.25, 0.6)),
        Mesh::new(MeshData::uv_sphere(0.5, 24, 12)),
        metal.clone(),
        Spin::new(Vec3::Y, 1.5),
    ));
    let barrel = world.spawn((
        Name::new("barrel"),
        // In the turret's squashed frame: 1 / scale undoes it, so the barrel is round.
        Transform::from_translation(Vec3::new(0.0, 0.0, -0.7)).with_scale(Vec3::new(
            0.12 / 0.6,
            0.12 / 0.25,
            0.8 / 0.6,
        )),
        Mesh::new(MeshData::cube()),
        metal,
    ));
    // Both links join entities spawned just above, so neither can be refused.
    let _ = set_parent(world, turret, player);
    let _ = set_parent(world, barrel, turret);
    world.spawn((DirectionalLight {
        direction: Vec3::new(-0.4, -1.0, -0.3).normalize(),
        color: Vec3::ONE,
        intensity: 1.6,
        shadows: Some(ShadowSettings {
            max_distance: 40.0,
            ..Default::default()
        }),
    },));
    world.spawn((AmbientLight {
        color: Vec3::new(0.6, 0.7, 1.0),
        intensity: 0.15,
    },));
    let camera = Camera {
        fov_y: 50f32.to_radians(),
        clear_color: Vec3::new(0.01, 0.01, 0.02),
        post: PostStack::new([
            MotionBlur {
                shutter_angle: 0.75,
                ..Default::default()
            }
            .into(),
            Bloom {
                threshold: 1.0,
                intensity: 0.5,
                ..Default::default()
            }
            .into(),
            ColorCorrection::default().into(),
            Tonemap::default().into(),
            Vignette {
                intensity: 0.35,
                ..Default::default()
            }
            .into(),
        ]),
        // The arena's walls and pillars ground the ships and pickups near them.
        ambient_occlusion: Some(AmbientOcclusion::default()),
        // MSAA 4× by the report's "Anti-aliasing: arena" study and the bench's arena rows: at
        // 640×360 its edge error is 4.6e-2 against SMAA's 6.9e-2 and FXAA's 8.1e-2, and in the
        // whole game frame at 1280×720 it costs about what SMAA does (+58 ms and +53 ms on
        // lavapipe over 142 ms; far less on a GPU, where MSAA is the hardware's).
        msaa: 4,
        ..Camera::default().with_size(width, height)
    };
    let camera = world.spawn((
        camera,
        Transform::looking_at(Vec3::new(0.0, 17.0, 9.0), Vec3::new(0.0, 0.0, 0.5), Vec3::Y),
    ));
    let pip = Mesh::new(MeshData::cube());
    let pips = (0..MAX_HEALTH)
        .map(|i| {
            world.spawn((
                Transform::from_translation(Vec3::new(
                    -BOUNDS + 0.6 * i as f32,
                    0.6,
                    -BOUNDS - 0.6,
                ))
                .with_scale(Vec3::splat(0.4)),
                pip.clone(),
                Material::color(Vec3::new(0.5, 0.05, 0.05))
                    .with_emission(Vec3::new(1.0, 0.1, 0.1), 2.5),
            ))
        })
        .collect();
    world.spawn((Arena {
        score: 0,
        health: MAX_HEALTH,
        hits: 0,
        state: GameState::Ready,
        rng: 0x5EED,
        next_spawn: 0,
        camera,
        pips,
    },));
    camera
}

/// The game's state (a copy).
pub fn state(world: &World) -> Option<Arena> {
    world.query::<&Arena>().iter().next().cloned()
}

/// The game system: move, spawn, collide, score, grade.
pub fn system(world: &mut World, time: &Time, input: &Input) {
    let Some(arena_entity) = world
        .query::<(Entity, &Arena)>()
        .iter()
        .next()
        .map(|(e, _)| e)
    else {
        return;
    };
    let mut arena: Arena = (*world.get::<&Arena>(arena_entity).unwrap()).clone();
    if arena.state == GameState::Ready {
        if START_KEYS.iter().any(|&key| input.just_pressed(key)) {
            // The game as built (a test may have set its health or score): play it.
            arena.state = GameState::Playing;
            arena.next_spawn = time.frame + 30;
            apply_health(world, &arena);
            *world.get::<&mut Arena>(arena_entity).unwrap() = arena;
        }
        return;
    }
    if arena.state != GameState::Playing {
        if input.just_pressed(KeyCode::KeyR) {
            restart(world, &mut arena, time);
            *world.get::<&mut Arena>(arena_entity).unwrap() = arena;
        }
        return;
    }
    let dt = time.dt() as f32;

    // Player.
    let mut dir = Vec3::ZERO;
    for (key, v) in [
        (KeyCode::KeyW, Vec3::NEG_Z),
        (KeyCode::KeyS, Vec3::Z),
        (KeyCode::KeyA, Vec3::NEG_X),
        (KeyCode::KeyD, Vec3::X),
        (KeyCode::ArrowUp, Vec3::NEG_Z),
        (KeyCode::ArrowDown, Vec3::Z),
        (KeyCode::ArrowLeft, Vec3::NEG_X),
        (KeyCode::ArrowRight, Vec3::X),
    ] {
        if input.pressed(key) {
            dir += v;
        }
    }
    let mut player_pos = Vec3::ZERO;
    for (t, _) in world.query_mut::<(&mut Transform, &Player)>() {
        t.translation += dir.normalize_or_zero() * PLAYER_SPEED * dt;
        t.translation.x = t.translation.x.clamp(-BOUNDS, BOUNDS);
        t.translation.z = t.translation.z.clamp(-BOUNDS, BOUNDS);
        player_pos = t.translation;
    }

    // Spawn: faster as the score rises.
    if time.frame >= arena.next_spawn {
        let angle = arena.random() * std::f32::consts::TAU;
        let from = Vec3::new(angle.cos(), 0.0, angle.sin()) * (EXIT - 0.5) + Vec3::Y * 0.5;
        let aim = player_pos + Vec3::new(arena.random() - 0.5, 0.0, arena.random() - 0.5) * 3.0;
        let speed = 9.0 + 5.0 * arena.random() + 0.1 * arena.score as f32;
        let mut to = aim - from;
        to.y = 0.0;
        let velocity = to.normalize_or(Vec3::X) * speed;
        let hue = arena.random();
        let color = if hue < 0.5 {
            Vec3::new(1.0, 0.45, 0.05)
        } else {
            Vec3::new(1.0, 0.1, 0.8)
        };
        world.spawn((
            Transform::from_translation(from),
            Mesh::new(MeshData::uv_sphere(PROJECTILE_RADIUS, 16, 8)),
            Material::color(color * 0.3).with_emission(color, 8.0),
            Projectile { velocity },
        ));
        let interval = 24u64.saturating_sub(arena.score as u64 / 5).max(8);
        arena.next_spawn = time.frame + interval;
    }

    // Move, collide, score.
    let mut gone = Vec::new();
    for (e, (t, p)) in world.query_mut::<(Entity, (&mut Transform, &Projectile))>() {
        t.translation += p.velocity * dt;
        let d = t.translation - player_pos;
        if Vec3::new(d.x, 0.0, d.z).length() < PLAYER_RADIUS + PROJECTILE_RADIUS {
            arena.health = arena.health.saturating_sub(1);
            arena.hits += 1;
            gone.push(e);
        } else if t.translation.x.abs() > EXIT || t.translation.z.abs() > EXIT {
            arena.score += 1;
            gone.push(e);
        }
    }
    for e in gone {
        let _ = world.despawn(e);
    }
    if arena.health == 0 {
        arena.state = GameState::Lost;
        log::info!("arena: game over with {} points (R restarts)", arena.score);
    } else if arena.score >= WIN_SCORE {
        arena.state = GameState::Won;
        log::info!(
            "arena: you win! {} points, {} hits taken",
            arena.score,
            arena.hits
        );
    }
    apply_health(world, &arena);
    *world.get::<&mut Arena>(arena_entity).unwrap() = arena;
}

/// Health pips and the colour grade follow health.
fn apply_health(world: &mut World, arena: &Arena) {
    for (i, &pip) in arena.pips.iter().enumerate() {
        if let Ok(mut t) = world.get::<&mut Transform>(pip) {
            t.scale = Vec3::splat(if (i as u32) < arena.health { 0.4 } else { 0.0 });
        }
    }
    let h = arena.health as f32 / MAX_HEALTH as f32;
    if let Ok(mut cam) = world.get::<&mut Camera>(arena.camera)
        && let Some(PostEffect::ColorCorrection(grade)) = cam.post.effects.get_mut(GRADE)
    {
        // Full health: neutral. Low health: drained and pushed to red.
        let danger = (1.0 - h).powi(2);
        grade.saturation = 1.0 - 0.7 * danger;
        grade.matrix = [
            Vec4::new(1.0 + 0.6 * danger, 0.0, 0.0, 0.02 * danger),
            Vec4::new(0.0, 1.0 - 0.5 * danger, 0.0, 0.0),
            Vec4::new(0.0, 0.0, 1.0 - 0.5 * danger, 0.0),
        ];
    }
}

fn restart(world: &mut World, arena: &mut Arena, time: &Time) {
    let shots: Vec<Entity> = world
        .query::<(Entity, &Projectile)>()
        .iter()
        .map(|(e, _)| e)
        .collect();
    for e in shots {
        let _ = world.despawn(e);
    }
    for (t, _) in world.query_mut::<(&mut Transform, &Player)>() {
        t.translation = Vec3::new(0.0, 0.5, 0.0);
    }
    arena.score = 0;
    arena.health = MAX_HEALTH;
    arena.hits = 0;
    arena.state = GameState::Playing;
    arena.next_spawn = time.frame + 30;
    apply_health(world, arena);
}

/// The built-in input script for headless runs: Space on the first frame (leaving the start
/// screen), then a fixed dance of WASD.
pub fn script(frame: u64, input: &mut Input) {
    use KeyCode::*;
    if frame == 1 {
        input.set_keys(&[Space]);
        return;
    }
    let moves: [&[KeyCode]; 8] = [
        &[KeyD],
        &[KeyW],
        &[KeyA, KeyW],
        &[],
        &[KeyS],
        &[KeyA],
        &[KeyD, KeyS],
        &[KeyW],
    ];
    input.set_keys(moves[(frame / 20 % moves.len() as u64) as usize]);
}

/// The arena as an [`App`]: the game system and its HUD, with the input script when headless
/// (or when `scripted`).
pub fn app(options: Options, scripted: bool) -> App {
    let mut world = World::new();
    build(&mut world, options.size.0, options.size.1);
    let scripted = scripted || options.headless;
    let mut app = App::new(world)
        .with_title("Glint arena: dodge! (Enter starts, WASD, R restarts, F1 inspector)")
        .with_options(options)
        .add_system(system)
        .add_system(|world, time, _| animate(world, time)) // the turret's sweep
        .with_ui(hud);
    if scripted {
        app = app.with_input_script(script);
    }
    app
}
