//! Systems: plain functions over a `&mut World`.

use glam::{Quat, Vec3};
use hecs::World;

use crate::hierarchy::{GlobalTransform, propagate_transforms};
use crate::skin::Skin;
use crate::time::Time;
use crate::transform::{PreviousTransform, Teleported, Transform};

/// Spins an entity about `axis` at `speed` rad/s. The rotation is a function of absolute time
/// (`rotation = axis_angle(speed × t) × base`), so frame N is the same however it was reached.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spin {
    /// Rotation axis, unit length ([`Spin::new`] normalises it).
    pub axis: Vec3,
    /// Angular speed in rad/s.
    pub speed: f32,
    /// Orientation at t = 0, which the spin is applied on top of.
    pub base: Quat,
}

impl Spin {
    /// A spin about `axis` (normalised; +Y where it has no direction) at `speed` rad/s,
    /// from the identity.
    pub fn new(axis: Vec3, speed: f32) -> Self {
        Self {
            axis: axis.normalize_or(Vec3::Y),
            speed,
            base: Quat::IDENTITY,
        }
    }
}

/// Moves an entity on a horizontal circle about `center`, a function of absolute time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orbit {
    /// Centre of the circle, in world space.
    pub center: Vec3,
    /// Radius of the circle in world units.
    pub radius: f32,
    /// Angular speed in rad/s.
    pub speed: f32,
    /// Angle at t = 0, radians.
    pub phase: f32,
}

/// Moves an entity in a straight line: translation = origin + velocity × t.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearMotion {
    /// Position at t = 0, in world space.
    pub origin: Vec3,
    /// Units per second.
    pub velocity: Vec3,
}

/// Applies [`Spin`], [`Orbit`], [`LinearMotion`] and every
/// [`AnimationPlayer`](crate::AnimationPlayer) at `time`.
pub fn animate(world: &mut World, time: &Time) {
    crate::animation::play_animations(world, time);
    let t = time.seconds();
    for (transform, motion) in world.query_mut::<(&mut Transform, &LinearMotion)>() {
        transform.translation =
            (motion.origin.as_dvec3() + motion.velocity.as_dvec3() * t).as_vec3();
    }
    for (transform, spin) in world.query_mut::<(&mut Transform, &Spin)>() {
        let angle = (spin.speed as f64 * t) % std::f64::consts::TAU;
        transform.rotation = Quat::from_axis_angle(spin.axis, angle as f32) * spin.base;
    }
    for (transform, orbit) in world.query_mut::<(&mut Transform, &Orbit)>() {
        let angle = (orbit.phase as f64 + orbit.speed as f64 * t) % std::f64::consts::TAU;
        let (s, c) = angle.sin_cos();
        transform.translation =
            orbit.center + Vec3::new(c as f32 * orbit.radius, 0.0, s as f32 * orbit.radius);
    }
}

/// Propagates the hierarchy ([`propagate_transforms`]), then gives every entity with a
/// [`Transform`] a [`PreviousTransform`]: new entities and [`Teleported`] ones (and, in a tree,
/// those below a teleported ancestor) get previous = current (zero velocity this frame). The
/// marker stays for the frame it applies to, so the renderer sees the cut; the next [`step`]
/// removes it.
pub fn sync_previous_transforms(world: &mut World) {
    propagate_transforms(world);
    let fresh: Vec<_> = world
        .query_mut::<hecs::Without<(hecs::Entity, &Transform), &PreviousTransform>>()
        .into_iter()
        .map(|(entity, transform)| (entity, PreviousTransform(transform.matrix())))
        .collect();
    for (entity, prev) in fresh {
        // The entity was just returned by the query, so the insert cannot fail.
        let _ = world.insert_one(entity, prev);
    }
    for (transform, prev, _) in
        world.query_mut::<(&Transform, &mut PreviousTransform, &Teleported)>()
    {
        prev.0 = transform.matrix();
    }
    for (skin, _) in world.query_mut::<(&mut Skin, &Teleported)>() {
        let Skin { joints, previous } = skin;
        previous.clone_from(joints);
    }
    for (morph, _) in world.query_mut::<(&mut crate::MorphWeights, &Teleported)>() {
        let crate::MorphWeights { weights, previous } = morph;
        previous.clone_from(weights);
    }
}

/// Advances the world by one fixed step: drops last frame's `Teleported` markers, records each
/// entity's transform as its previous one, moves the clock to the next frame, runs `update`, then
/// settles new and teleported entities (a marker added during the step zeroes its motion).
pub fn step(world: &mut World, time: &mut Time, mut update: impl FnMut(&mut World, &Time)) {
    let stale: Vec<hecs::Entity> = world
        .query_mut::<(hecs::Entity, &Teleported)>()
        .into_iter()
        .map(|(e, _)| e)
        .collect();
    for entity in stale {
        let _ = world.remove_one::<Teleported>(entity);
    }
    for (transform, prev) in world.query_mut::<(&Transform, &mut PreviousTransform)>() {
        prev.0 = transform.matrix();
    }
    for global in world.query_mut::<&mut GlobalTransform>() {
        global.roll();
    }
    for skin in world.query_mut::<&mut Skin>() {
        let Skin { joints, previous } = skin;
        previous.clone_from(joints);
    }
    for morph in world.query_mut::<&mut crate::MorphWeights>() {
        let crate::MorphWeights { weights, previous } = morph;
        previous.clone_from(weights);
    }
    time.frame += 1;
    update(world, time);
    sync_previous_transforms(world);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_is_frame_times_step() {
        let mut t = Time::with_step(0.1);
        t.frame = 3;
        assert_eq!(t.seconds(), 3.0 * 0.1);
        // Pausing freezes the clock where it is; resuming continues from there.
        t.set_step(0.0);
        t.frame = 10;
        assert_eq!(t.seconds(), 3.0 * 0.1);
        t.set_step(0.5);
        t.frame = 12;
        assert_eq!(t.seconds(), 3.0 * 0.1 + 2.0 * 0.5);
    }

    #[test]
    fn previous_transform_follows_one_frame_behind() {
        let mut world = World::new();
        let mut time = Time::default();
        let e = world.spawn((Transform::default(), Spin::new(Vec3::Y, 1.0)));
        sync_previous_transforms(&mut world);
        // Spawned: previous = current.
        let cur = world.get::<&Transform>(e).unwrap().matrix();
        assert_eq!(world.get::<&PreviousTransform>(e).unwrap().0, cur);

        step(&mut world, &mut time, animate);
        let prev = world.get::<&PreviousTransform>(e).unwrap().0;
        let cur = world.get::<&Transform>(e).unwrap().matrix();
        assert_eq!(prev, Transform::default().matrix());
        assert_ne!(prev, cur);

        // Teleporting during a step resets the previous transform; the marker lasts one frame.
        step(&mut world, &mut time, |w, t| {
            animate(w, t);
            w.insert_one(e, Teleported).unwrap();
        });
        let prev = world.get::<&PreviousTransform>(e).unwrap().0;
        assert_eq!(prev, world.get::<&Transform>(e).unwrap().matrix());
        assert!(world.get::<&Teleported>(e).is_ok());
        step(&mut world, &mut time, animate);
        assert!(world.get::<&Teleported>(e).is_err());
        assert_ne!(
            world.get::<&PreviousTransform>(e).unwrap().0,
            world.get::<&Transform>(e).unwrap().matrix()
        );

        // A paused clock (dt = 0) gives previous = current.
        time.set_step(0.0);
        step(&mut world, &mut time, animate);
        let prev = world.get::<&PreviousTransform>(e).unwrap().0;
        assert_eq!(prev, world.get::<&Transform>(e).unwrap().matrix());
    }

    #[test]
    fn animation_depends_only_on_frame_index() {
        let run = |frames: u64| {
            let mut world = World::new();
            let mut time = Time::default();
            let e = world.spawn((
                Transform::default(),
                Spin::new(Vec3::Y, 2.0),
                Orbit {
                    center: Vec3::ZERO,
                    radius: 3.0,
                    speed: 0.5,
                    phase: 0.0,
                },
            ));
            for _ in 0..frames {
                step(&mut world, &mut time, animate);
            }
            *world.get::<&Transform>(e).unwrap()
        };
        // Stepping to frame 30 equals setting the clock to frame 30 directly.
        let mut world = World::new();
        let e = world.spawn((
            Transform::default(),
            Spin::new(Vec3::Y, 2.0),
            Orbit {
                center: Vec3::ZERO,
                radius: 3.0,
                speed: 0.5,
                phase: 0.0,
            },
        ));
        let mut time = Time::default();
        time.frame = 30;
        animate(&mut world, &time);
        assert_eq!(run(30), *world.get::<&Transform>(e).unwrap());
    }
}
