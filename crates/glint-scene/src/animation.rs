//! Keyframe animation of a node hierarchy (glTF's model): clips of translation, rotation and
//! scale channels with step, linear or cubic-spline interpolation, played on the fixed-step
//! clock by [`play_animations`], so that frame N's pose depends only on N × dt.
//!
//! A [`Rig`] is the hierarchy as loaded: each node's parent and rest pose, and the entities
//! whose transform is a node's world transform. An [`AnimationPlayer`] on any entity plays one
//! of the rig's clips; the system writes the targets' [`Transform`]s (and a directional light's
//! direction) each step, the [`Skin`]s of its skinned meshes and the
//! [`MorphWeights`](crate::MorphWeights) of its morphed ones.

use std::sync::Arc;

use glam::{DMat4, Mat4, Quat, Vec3, Vec4};
use hecs::{Entity, World};

use crate::light::DirectionalLight;
use crate::skin::Skin;
use crate::time::Time;
use crate::transform::Transform;

/// How values between two keys are found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interpolation {
    /// The earlier key's value, until the next key.
    Step,
    /// Straight lines; rotations by spherical interpolation along the shorter arc.
    Linear,
    /// Cubic Hermite splines with the keys' in- and out-tangents (glTF `CUBICSPLINE`).
    CubicSpline,
}

/// What a channel animates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Property {
    /// Translation (xyz) relative to the parent node.
    Translation,
    /// A unit quaternion (x, y, z, w).
    Rotation,
    /// Scale factor per local axis (xyz).
    Scale,
    /// The weights of the morph targets of the node's mesh: `values` holds one per target
    /// per key (in x), [`Channel::sample_weights`] reads them.
    Weights,
}

/// One property of one node over time.
#[derive(Clone, Debug, PartialEq)]
pub struct Channel {
    /// Index into [`Rig::nodes`].
    pub node: usize,
    /// Which of the node's properties the channel drives.
    pub property: Property,
    /// How values between the keys are found.
    pub interpolation: Interpolation,
    /// Key times in seconds, strictly increasing.
    pub times: Vec<f32>,
    /// One value per key (xyz, w unused, for translation and scale; a quaternion for
    /// rotation); for [`Interpolation::CubicSpline`] three per key: in-tangent, value,
    /// out-tangent.
    pub values: Vec<Vec4>,
}

impl Channel {
    /// A [`Property::Weights`] channel's weights at `t` seconds (clamped to the first and last
    /// key): one per target, into `out`.
    pub fn sample_weights(&self, t: f32, out: &mut Vec<f32>) {
        out.clear();
        let n = self.times.len();
        let per_key = if self.interpolation == Interpolation::CubicSpline {
            3
        } else {
            1
        };
        if n == 0 || !self.values.len().is_multiple_of(n * per_key) {
            return;
        }
        let targets = self.values.len() / (n * per_key);
        // Element `w` of part `part` (0 in-tangent, 1 value, 2 out-tangent) of key `k`.
        let at = |k: usize, part: usize, w: usize| {
            let part = if per_key == 3 { part } else { 0 };
            self.values[(k * per_key + part) * targets + w].x
        };
        let key = |k: usize, out: &mut Vec<f32>| out.extend((0..targets).map(|w| at(k, 1, w)));
        if n == 1 || t.is_nan() || t <= self.times[0] {
            return key(0, out);
        }
        if t >= self.times[n - 1] {
            return key(n - 1, out);
        }
        let k = self.times.partition_point(|&key| key <= t) - 1;
        let (t0, t1) = (self.times[k], self.times[k + 1]);
        let dt = t1 - t0;
        let s = (t - t0) / dt;
        match self.interpolation {
            Interpolation::Step => key(k, out),
            Interpolation::Linear => {
                out.extend((0..targets).map(|w| at(k, 1, w) + (at(k + 1, 1, w) - at(k, 1, w)) * s))
            }
            Interpolation::CubicSpline => {
                let (s2, s3) = (s * s, s * s * s);
                out.extend((0..targets).map(|w| {
                    at(k, 1, w) * (2.0 * s3 - 3.0 * s2 + 1.0)
                        + at(k, 2, w) * (dt * (s3 - 2.0 * s2 + s))
                        + at(k + 1, 1, w) * (-2.0 * s3 + 3.0 * s2)
                        + at(k + 1, 0, w) * (dt * (s3 - s2))
                }))
            }
        }
    }

    /// The value at `t` seconds (clamped to the first and last key).
    pub fn sample(&self, t: f32) -> Vec4 {
        let n = self.times.len();
        let per_key = if self.interpolation == Interpolation::CubicSpline {
            3
        } else {
            1
        };
        let value = |k: usize| self.values[k * per_key + per_key / 2];
        if n == 0 || self.values.len() < n * per_key {
            return Vec4::ZERO;
        }
        let out = if n == 1 || t.is_nan() || t <= self.times[0] {
            value(0)
        } else if t >= self.times[n - 1] {
            value(n - 1)
        } else {
            // The key at or before t: times[k] <= t < times[k + 1].
            let k = self.times.partition_point(|&key| key <= t) - 1;
            let (t0, t1) = (self.times[k], self.times[k + 1]);
            let dt = t1 - t0;
            let s = (t - t0) / dt;
            match self.interpolation {
                Interpolation::Step => value(k),
                _ if s <= 0.0 => value(k),
                Interpolation::Linear if self.property == Property::Rotation => {
                    let (a, b) = (Quat::from_vec4(value(k)), Quat::from_vec4(value(k + 1)));
                    Vec4::from(slerp(a, b, s))
                }
                Interpolation::Linear => value(k).lerp(value(k + 1), s),
                Interpolation::CubicSpline => {
                    let (s2, s3) = (s * s, s * s * s);
                    let out_tangent = self.values[k * 3 + 2];
                    let in_tangent = self.values[(k + 1) * 3];
                    value(k) * (2.0 * s3 - 3.0 * s2 + 1.0)
                        + out_tangent * (dt * (s3 - 2.0 * s2 + s))
                        + value(k + 1) * (-2.0 * s3 + 3.0 * s2)
                        + in_tangent * (dt * (s3 - s2))
                }
            }
        };
        if self.property == Property::Rotation {
            let q = Quat::from_vec4(out);
            let len = q.length();
            if len > 1e-12 && len.is_finite() {
                return Vec4::from(q / len);
            }
            return Vec4::from(Quat::IDENTITY);
        }
        out
    }
}

/// Spherical interpolation along the shorter arc (q and −q are one rotation), falling back to
/// a normalised lerp where the two are nearly equal.
fn slerp(a: Quat, b: Quat, s: f32) -> Quat {
    let mut cos = a.dot(b);
    let b = if cos < 0.0 {
        cos = -cos;
        -b
    } else {
        b
    };
    if cos > 0.9995 {
        return (a * (1.0 - s) + b * s).normalize();
    }
    let angle = cos.clamp(-1.0, 1.0).acos();
    let sin = angle.sin();
    a * (((1.0 - s) * angle).sin() / sin) + b * ((s * angle).sin() / sin)
}

/// A named set of channels.
#[derive(Clone, Debug, PartialEq)]
pub struct AnimationClip {
    /// Name of the clip (the file's, as loaded).
    pub name: String,
    /// The channels, each driving one property of one node.
    pub channels: Vec<Channel>,
    /// The last key time of any channel.
    pub duration: f32,
}

/// A node of a [`Rig`]: its parent and its pose when no channel moves it.
#[derive(Clone, Debug, PartialEq)]
pub struct RigNode {
    /// Index of the parent node in [`Rig::nodes`]; `None` for a root.
    pub parent: Option<usize>,
    /// The rest pose as a matrix (exactly as the file gives it).
    pub rest: DMat4,
    /// The rest pose decomposed, which animated properties replace.
    pub translation: Vec3,
    /// Rest rotation relative to the parent (unit quaternion).
    pub rotation: Quat,
    /// Rest scale per local axis.
    pub scale: Vec3,
}

/// What an entity takes from its node's world transform.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TargetKind {
    /// The whole transform (meshes).
    Transform,
    /// The transform without scale (cameras).
    Unscaled,
    /// The position, and the node's −Z as a directional light's direction.
    Light,
    /// The node's local translation, rotation and scale, relative to its parent: the entity
    /// stands for the node in a scene graph (its `Parent` is the parent node's entity).
    Local,
    /// Only the node's −Z, as a directional light's direction (its position comes from the
    /// scene graph).
    Direction,
}

/// A skin of a [`Rig`]: the nodes that are its joints and their inverse bind matrices (each
/// takes the mesh's bind-pose space to its joint's space).
#[derive(Clone, Debug, PartialEq)]
pub struct RigSkin {
    /// The joints as indices into [`Rig::nodes`], in the order the mesh's joint indices use.
    pub joints: Vec<usize>,
    /// One inverse bind matrix per joint, in the order of `joints`.
    pub inverse_bind: Vec<DMat4>,
}

/// An entity whose [`Skin`] follows skin `skin` of the rig, its mesh placed at node `node`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SkinnedTarget {
    /// The entity whose [`Skin`] is written.
    pub entity: Entity,
    /// Index into [`Rig::skins`].
    pub skin: usize,
    /// Index into [`Rig::nodes`] of the node the mesh sits at (the joint matrices are
    /// relative to it).
    pub node: usize,
}

/// A node hierarchy, its clips and the entities that follow its nodes.
#[derive(Clone, Debug, PartialEq)]
pub struct Rig {
    /// Every node of the hierarchy; channels, targets and skins index into it.
    pub nodes: Vec<RigNode>,
    /// The nodes, parents before children.
    pub order: Vec<usize>,
    /// The animation clips; [`AnimationPlayer::clip`] indexes into it.
    pub clips: Vec<AnimationClip>,
    /// Entities that follow a node: (entity, index into `nodes`, what it takes).
    pub targets: Vec<(Entity, usize, TargetKind)>,
    /// The skins; [`SkinnedTarget::skin`] indexes into it.
    pub skins: Vec<RigSkin>,
    /// Entities whose [`Skin`] follows one of `skins`.
    pub skinned: Vec<SkinnedTarget>,
    /// Entities whose [`MorphWeights`](crate::MorphWeights) follow a node's `weights`
    /// channels: (entity, index into `nodes`).
    pub morphed: Vec<(Entity, usize)>,
}

impl Rig {
    /// Every node's world matrix with `clip` at `t` seconds (the rest pose where no channel
    /// moves a property).
    pub fn pose(&self, clip: Option<&AnimationClip>, t: f32) -> Vec<DMat4> {
        self.world_pose(&self.local_pose(clip, t))
    }

    /// Every node's local translation, rotation and scale with `clip` at `t` seconds, and
    /// whether a channel moved it (else the rest pose's, whose exact matrix is `rest`).
    pub fn local_pose(
        &self,
        clip: Option<&AnimationClip>,
        t: f32,
    ) -> Vec<(Vec3, Quat, Vec3, bool)> {
        let mut local: Vec<(Vec3, Quat, Vec3, bool)> = self
            .nodes
            .iter()
            .map(|n| (n.translation, n.rotation, n.scale, false))
            .collect();
        for c in clip.iter().flat_map(|c| &c.channels) {
            let Some(l) = local.get_mut(c.node) else {
                continue;
            };
            if c.property == Property::Weights {
                continue; // not a pose (play_animations writes the weights)
            }
            let v = c.sample(t);
            match c.property {
                Property::Translation => l.0 = v.truncate(),
                Property::Rotation => l.1 = Quat::from_vec4(v),
                Property::Scale => l.2 = v.truncate(),
                Property::Weights => {}
            }
            l.3 = true;
        }
        local
    }

    /// Every node's world matrix from a [`Rig::local_pose`].
    pub fn world_pose(&self, local: &[(Vec3, Quat, Vec3, bool)]) -> Vec<DMat4> {
        let mut world = vec![DMat4::IDENTITY; self.nodes.len()];
        for &i in &self.order {
            let (t, r, s, animated) = local[i];
            let m = if animated {
                DMat4::from_scale_rotation_translation(s.as_dvec3(), r.as_dquat(), t.as_dvec3())
            } else {
                self.nodes[i].rest
            };
            world[i] = match self.nodes[i].parent {
                Some(p) => world[p] * m,
                None => m,
            };
        }
        world
    }

    /// The joint matrices of skin `skin` for a mesh at node `node`, in `pose`:
    /// node world⁻¹ × joint world × inverse bind, so that the entity's transform (the node's
    /// world) applies after them. `None` where a joint or the node is missing or the result is
    /// not finite (a node of zero scale).
    pub fn skin_matrices(&self, pose: &[DMat4], skin: usize, node: usize) -> Option<Vec<Mat4>> {
        let skin = self.skins.get(skin)?;
        let to_mesh = pose.get(node)?.inverse();
        let matrices: Option<Vec<Mat4>> = skin
            .joints
            .iter()
            .zip(&skin.inverse_bind)
            .map(|(&j, ibm)| {
                let m = (to_mesh * *pose.get(j)? * *ibm).as_mat4();
                m.is_finite().then_some(m)
            })
            .collect();
        matrices.filter(|m| m.len() == skin.joints.len())
    }
}

/// Plays clip `clip` of `rig`: the time in the clip is `start + seconds × speed`, wrapped into
/// the clip where `looping`, held at its ends otherwise.
#[derive(Clone, Debug, PartialEq)]
pub struct AnimationPlayer {
    /// The rig posed, whose targets are written.
    pub rig: Arc<Rig>,
    /// Index into the rig's `clips` (past the end: the rest pose).
    pub clip: usize,
    /// Playback rate: clip seconds per second of the clock (1 is normal; non-finite counts as 0).
    pub speed: f32,
    /// Wrap the time into the clip; otherwise it holds at either end.
    pub looping: bool,
    /// Seconds into the clip at time 0.
    pub start: f32,
}

impl AnimationPlayer {
    /// Plays the first clip of `rig` from its start, looping, at normal speed.
    pub fn new(rig: Arc<Rig>) -> Self {
        Self {
            rig,
            clip: 0,
            speed: 1.0,
            looping: true,
            start: 0.0,
        }
    }

    /// The time in the clip at `seconds` of the clock (f64 until the wrap, so that a long run
    /// loses no precision).
    pub fn clip_time(&self, seconds: f64) -> f32 {
        let duration = self
            .rig
            .clips
            .get(self.clip)
            .map_or(0.0, |c| c.duration as f64);
        let speed = if self.speed.is_finite() {
            self.speed as f64
        } else {
            0.0
        };
        let t = self.start as f64 + seconds * speed;
        let t = if !t.is_finite() {
            0.0
        } else if self.looping && duration > 0.0 {
            t.rem_euclid(duration)
        } else {
            t.clamp(0.0, duration)
        };
        t as f32
    }
}

/// Poses every player's rig at `time` and writes its targets.
pub fn play_animations(world: &mut World, time: &Time) {
    let seconds = time.seconds();
    let mut writes: Vec<(Entity, DMat4, TargetKind)> = Vec::new();
    let mut locals: Vec<(Entity, Transform)> = Vec::new();
    let mut skins: Vec<(Entity, Vec<Mat4>)> = Vec::new();
    let shared: &World = world;
    for player in shared.query::<&AnimationPlayer>().iter() {
        let rig = &player.rig;
        let clip = rig.clips.get(player.clip);
        let clip_time = player.clip_time(seconds);
        // Morph weights are sampled straight into each target's own storage (no copy a frame).
        for c in clip.iter().flat_map(|c| &c.channels) {
            if c.property != Property::Weights {
                continue;
            }
            for &(entity, _) in rig.morphed.iter().filter(|(_, node)| *node == c.node) {
                if let Ok(mut m) = shared.get::<&mut crate::MorphWeights>(entity) {
                    c.sample_weights(clip_time, &mut m.weights);
                }
            }
        }
        let local = rig.local_pose(clip, clip_time);
        let pose = rig.world_pose(&local);
        for &(e, node, kind) in &rig.targets {
            match (kind, local.get(node)) {
                // A node the current clip does not move takes its rest pose (another clip may
                // have moved it); a node with a LocalMatrix is never a target.
                (TargetKind::Local, Some(&(translation, rotation, scale, _))) => {
                    let rotation = rotation.normalize();
                    let rotation = if rotation.is_finite() {
                        rotation
                    } else {
                        Quat::IDENTITY
                    };
                    locals.push((
                        e,
                        Transform {
                            translation,
                            rotation,
                            scale,
                        },
                    ));
                }
                (TargetKind::Local, _) => {}
                (kind, _) => writes.extend(pose.get(node).map(|m| (e, *m, kind))),
            }
        }
        skins.extend(rig.skinned.iter().filter_map(|t| {
            let joints = rig.skin_matrices(&pose, t.skin, t.node)?;
            Some((t.entity, joints))
        }));
    }
    for (entity, joints) in skins {
        if let Ok(skin) = world.query_one_mut::<&mut Skin>(entity) {
            skin.joints = joints;
        }
    }
    for (entity, local) in locals {
        if let Ok(t) = world.query_one_mut::<&mut Transform>(entity) {
            *t = local;
        }
    }
    for (entity, m, kind) in writes {
        if !m.is_finite() {
            continue;
        }
        let (scale, rotation, translation) = m.to_scale_rotation_translation();
        let rotation = rotation.as_quat().normalize();
        let rotation = if rotation.is_finite() {
            rotation
        } else {
            Quat::IDENTITY
        };
        if kind != TargetKind::Direction
            && let Ok(t) = world.query_one_mut::<&mut Transform>(entity)
        {
            t.translation = translation.as_vec3();
            match kind {
                TargetKind::Transform => {
                    t.rotation = rotation;
                    t.scale = scale.as_vec3();
                }
                TargetKind::Unscaled => t.rotation = rotation,
                TargetKind::Light => {}
                // Local targets are written above; Direction moves no Transform.
                TargetKind::Local | TargetKind::Direction => {}
            }
        }
        if matches!(kind, TargetKind::Light | TargetKind::Direction)
            && let Ok(light) = world.query_one_mut::<&mut DirectionalLight>(entity)
        {
            let d = m.transform_vector3(glam::DVec3::NEG_Z);
            if let Some(d) = d.try_normalize() {
                light.direction = d.as_vec3();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn channel(interpolation: Interpolation, property: Property, values: Vec<Vec4>) -> Channel {
        Channel {
            node: 0,
            property,
            interpolation,
            times: vec![0.0, 1.0, 3.0],
            values,
        }
    }

    #[test]
    fn step_and_linear_hit_their_keys_exactly_and_interpolate_between() {
        let keys = vec![Vec4::ZERO, Vec4::new(2.0, 0.0, 0.0, 0.0), Vec4::splat(4.0)];
        let step = channel(Interpolation::Step, Property::Translation, keys.clone());
        let linear = channel(Interpolation::Linear, Property::Translation, keys.clone());
        for (k, &t) in [0.0f32, 1.0, 3.0].iter().enumerate() {
            assert_eq!(step.sample(t), keys[k]);
            assert_eq!(linear.sample(t), keys[k]);
        }
        assert_eq!(step.sample(0.999), keys[0]);
        assert_eq!(step.sample(2.0), keys[1]);
        assert_eq!(linear.sample(0.5), Vec4::new(1.0, 0.0, 0.0, 0.0));
        assert_eq!(linear.sample(2.0), Vec4::new(3.0, 2.0, 2.0, 2.0));
        // Before the first key and after the last: held.
        assert_eq!(linear.sample(-1.0), keys[0]);
        assert_eq!(linear.sample(9.0), keys[2]);
        assert_eq!(linear.sample(f32::NAN), keys[0]);
    }

    #[test]
    fn rotations_slerp_the_short_way_and_stay_unit() {
        let a = Quat::IDENTITY;
        let b = Quat::from_rotation_y(std::f32::consts::FRAC_PI_2);
        // The third key is the same rotation as the second, negated.
        let c = channel(
            Interpolation::Linear,
            Property::Rotation,
            vec![Vec4::from(a), Vec4::from(b), Vec4::from(-b)],
        );
        let half = Quat::from_vec4(c.sample(0.5));
        assert!(half.angle_between(Quat::from_rotation_y(std::f32::consts::FRAC_PI_4)) < 1e-5);
        let between = Quat::from_vec4(c.sample(2.0));
        assert!(between.angle_between(b) < 1e-5, "{between}");
        assert!((between.length() - 1.0).abs() < 1e-6);
    }

    #[test]
    fn cubic_splines_follow_hermite_with_the_keys_tangents() {
        // Keys 0, 1, 0 at t = 0, 1, 3; out-tangent of key 0 is 2, in-tangent of key 1 is -1.
        let v = |x: f32| Vec4::new(x, 0.0, 0.0, 0.0);
        let c = channel(
            Interpolation::CubicSpline,
            Property::Translation,
            vec![
                v(9.0),
                v(0.0),
                v(2.0),
                v(-1.0),
                v(1.0),
                v(0.5),
                v(0.0),
                v(0.0),
                v(9.0),
            ],
        );
        assert_eq!(c.sample(1.0), v(1.0));
        assert_eq!(c.sample(3.0), v(0.0));
        // s = 0.5 on [0, 1] (dt 1): h00 = 0.5, h10 = 0.125, h01 = 0.5, h11 = -0.125.
        let want = 0.0 * 0.5 + 2.0 * 0.125 + 1.0 * 0.5 + -1.0 * -0.125;
        assert!((c.sample(0.5).x - want).abs() < 1e-6, "{}", c.sample(0.5));
        // On [1, 3] (dt 2) the tangents scale by dt: s = 0.5 gives 0.5 + 2 × 0.5 × 0.125.
        let want = 1.0 * 0.5 + 2.0 * 0.5 * 0.125 + 0.0 * 0.5 + 2.0 * 0.0 * -0.125;
        assert!((c.sample(2.0).x - want).abs() < 1e-6, "{}", c.sample(2.0));
    }

    #[test]
    fn players_loop_hold_and_pose_children_under_their_parents() {
        let mut world = World::new();
        let child = world.spawn((Transform::IDENTITY,));
        let rig = Arc::new(Rig {
            nodes: vec![
                RigNode {
                    parent: None,
                    rest: DMat4::IDENTITY,
                    translation: Vec3::ZERO,
                    rotation: Quat::IDENTITY,
                    scale: Vec3::ONE,
                },
                RigNode {
                    parent: Some(0),
                    rest: DMat4::from_translation(glam::DVec3::X),
                    translation: Vec3::X,
                    rotation: Quat::IDENTITY,
                    scale: Vec3::ONE,
                },
            ],
            order: vec![0, 1],
            clips: vec![AnimationClip {
                name: "up".into(),
                channels: vec![Channel {
                    node: 0,
                    property: Property::Translation,
                    interpolation: Interpolation::Linear,
                    times: vec![0.0, 2.0],
                    values: vec![Vec4::ZERO, Vec4::new(0.0, 4.0, 0.0, 0.0)],
                }],
                duration: 2.0,
            }],
            targets: vec![(child, 1, TargetKind::Transform)],
            skins: Vec::new(),
            skinned: Vec::new(),
            morphed: Vec::new(),
        });
        let player = world.spawn((AnimationPlayer::new(rig),));
        let mut time = Time::with_step(0.25);
        time.frame = 2; // 0.5 s
        play_animations(&mut world, &time);
        let at = |w: &World| w.get::<&Transform>(child).unwrap().translation;
        assert_eq!(at(&world), Vec3::new(1.0, 1.0, 0.0));
        time.frame = 10; // 2.5 s: looped to 0.5 s
        play_animations(&mut world, &time);
        assert_eq!(at(&world), Vec3::new(1.0, 1.0, 0.0));
        world.get::<&mut AnimationPlayer>(player).unwrap().looping = false;
        play_animations(&mut world, &time);
        assert_eq!(at(&world), Vec3::new(1.0, 4.0, 0.0));
        // Speed 0 and NaN hold the start.
        world.get::<&mut AnimationPlayer>(player).unwrap().speed = f32::NAN;
        play_animations(&mut world, &time);
        assert_eq!(at(&world), Vec3::new(1.0, 0.0, 0.0));
    }

    #[test]
    fn skins_follow_their_joints_relative_to_the_mesh_node_and_keep_last_frame() {
        use crate::skin::blend;
        let mut world = World::new();
        // The mesh node sits at x = 10; joint 1 (a child of joint 0 at the origin) swings
        // about Z from 0 to 90 degrees over 1 s. Inverse binds put the bind pose at rest.
        let mesh_entity = world.spawn((
            Transform::from_translation(Vec3::X * 10.0),
            Skin::new(vec![Mat4::IDENTITY; 2]),
        ));
        let node = |parent, t: Vec3| RigNode {
            parent,
            rest: DMat4::from_translation(t.as_dvec3()),
            translation: t,
            rotation: Quat::IDENTITY,
            scale: Vec3::ONE,
        };
        let quarter = Quat::from_rotation_z(std::f32::consts::FRAC_PI_2);
        let rig = Arc::new(Rig {
            nodes: vec![
                node(None, Vec3::ZERO),
                node(Some(0), Vec3::Y),
                node(None, Vec3::X * 10.0),
            ],
            order: vec![0, 1, 2],
            clips: vec![AnimationClip {
                name: "bend".into(),
                channels: vec![Channel {
                    node: 1,
                    property: Property::Rotation,
                    interpolation: Interpolation::Linear,
                    times: vec![0.0, 1.0],
                    values: vec![Vec4::from(Quat::IDENTITY), Vec4::from(quarter)],
                }],
                duration: 1.0,
            }],
            targets: vec![(mesh_entity, 2, TargetKind::Transform)],
            skins: vec![RigSkin {
                joints: vec![0, 1],
                inverse_bind: vec![DMat4::IDENTITY, DMat4::from_translation(-glam::DVec3::Y)],
            }],
            skinned: vec![SkinnedTarget {
                entity: mesh_entity,
                skin: 0,
                node: 2,
            }],
            morphed: Vec::new(),
        });
        world.spawn((AnimationPlayer {
            looping: false,
            ..AnimationPlayer::new(rig)
        },));
        let mut time = Time::with_step(0.5);
        crate::step(&mut world, &mut time, play_animations);
        crate::step(&mut world, &mut time, play_animations);
        let skin = world.get::<&Skin>(mesh_entity).unwrap().clone();
        // At 1 s a vertex bound 1 above joint 1 (at y = 2) has swung to (-1, 1) about it;
        // in the mesh node's space (x = 10 subtracted) with the node's transform applied it is
        // back in world space.
        let tip = |joints: &[Mat4]| {
            let m = blend(joints, [1, 0, 0, 0], Vec4::X);
            let world_m = DMat4::from_translation(glam::DVec3::X * 10.0) * m;
            world_m.transform_point3(glam::DVec3::new(0.0, 2.0, 0.0))
        };
        assert!((tip(&skin.joints) - glam::DVec3::new(-1.0, 1.0, 0.0)).length() < 1e-5);
        // Last frame (0.5 s): 45 degrees.
        let h = std::f64::consts::FRAC_1_SQRT_2;
        assert!((tip(&skin.previous) - glam::DVec3::new(-h, 1.0 + h, 0.0)).length() < 1e-5);
        // Joint 0 does not move: its vertices stay put in world space.
        let root = DMat4::from_translation(glam::DVec3::X * 10.0) * skin.joints[0].as_dmat4();
        assert!(
            root.transform_point3(glam::DVec3::Y)
                .abs_diff_eq(glam::DVec3::Y, 1e-6)
        );
    }
}
