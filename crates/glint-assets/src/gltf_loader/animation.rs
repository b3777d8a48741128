//! glTF animations → a [`Rig`] and its clips. Every channel's accessors are checked before the
//! `gltf` crate's reader touches them; a channel that fails (wrong type, sparse, counts that
//! disagree, times not increasing, non-finite values) is skipped with a warning, and the model
//! still loads. A `weights` channel drives the morph weights of its node's meshes.

use glam::{Quat, Vec3, Vec4};
use glint_scene::animation::{
    AnimationClip, Channel, Interpolation, Property, Rig, RigNode, RigSkin, SkinnedTarget,
    TargetKind,
};
use hecs::Entity;

use super::Loader;
use super::accessors::read_f32;
use super::buffers::{AccessorUse, check_accessor, check_use};

/// The node walk's record: each visited node's parent, in visiting order (parents first).
pub(super) struct Walk {
    pub order: Vec<usize>,
    pub parents: Vec<Option<usize>>,
    pub targets: Vec<(Entity, usize, TargetKind)>,
    /// The entities of skinned meshes, spawned with an empty [`glint_scene::Skin`].
    pub skinned: Vec<SkinnedTarget>,
    /// The entities of morphed meshes (with [`glint_scene::MorphWeights`]) and their nodes.
    pub morphed: Vec<(Entity, usize)>,
}

impl Walk {
    pub fn new(nodes: usize) -> Self {
        Self {
            order: Vec::new(),
            parents: vec![None; nodes],
            targets: Vec::new(),
            skinned: Vec::new(),
            morphed: Vec::new(),
        }
    }
}

/// A skin's joints and inverse bind matrices (identity where the file gives none), checked:
/// joints that exist, a MAT4 float accessor with a finite matrix for each joint.
fn load_skin(
    loader: &Loader,
    document: &gltf::Document,
    skin: &gltf::Skin,
) -> Result<RigSkin, String> {
    let nodes = document.nodes().len();
    let joints: Vec<usize> = skin.joints().map(|j| j.index()).collect();
    if let Some(&bad) = joints.iter().find(|&&j| j >= nodes) {
        return Err(format!("joint node {bad} does not exist"));
    }
    let inverse_bind = match skin.inverse_bind_matrices() {
        Some(accessor) => {
            check_accessor(loader, &accessor).map_err(|e| e.to_string())?;
            check_use(loader, &accessor, AccessorUse::Matrix4).map_err(|e| e.to_string())?;
            if accessor.count() < joints.len() {
                return Err(format!(
                    "{} inverse bind matrices for {} joints",
                    accessor.count(),
                    joints.len()
                ));
            }
            let values = read_f32(loader, &accessor)?;
            let matrices: Vec<glam::DMat4> = values
                .chunks_exact(16)
                .take(joints.len())
                .map(|m| glam::Mat4::from_cols_slice(m).as_dmat4())
                .collect();
            if matrices.len() != joints.len() || !matrices.iter().all(|m| m.is_finite()) {
                return Err("its inverse bind matrices are not finite".into());
            }
            matrices
        }
        None => vec![glam::DMat4::IDENTITY; joints.len()],
    };
    Ok(RigSkin {
        joints,
        inverse_bind,
    })
}

/// The file's animations and skins over the walked hierarchy, or `None` where it has neither
/// (no clip that loads, no skinned mesh).
pub(super) fn load_rig(loader: &mut Loader, document: &gltf::Document, walk: Walk) -> Option<Rig> {
    let mut clips = Vec::new();
    for animation in document.animations() {
        let name = animation.name().map_or_else(
            || format!("animation {}", animation.index()),
            str::to_string,
        );
        let mut channels = Vec::new();
        let json = &document.as_json().animations[animation.index()];
        for channel in animation.channels() {
            let what = format!("{name} channel {}", channel.index());
            // gltf-json does not validate a channel's target (found by fuzzing: the `gltf`
            // crate then unwraps an invalid path, or indexes past the nodes).
            let target = &json.channels[channel.index()].target;
            if !matches!(target.path, gltf::json::validation::Checked::Valid(_)) {
                loader.warn(format!(
                    "{what} skipped: its target path is not one glTF has"
                ));
                continue;
            }
            if target.node.value() >= document.nodes().len() {
                loader.warn(format!(
                    "{what} skipped: its target node {} does not exist",
                    target.node.value()
                ));
                continue;
            }
            match load_channel(loader, document, &channel) {
                Ok(c) => channels.push(c),
                Err(e) => loader.warn(format!("{what} skipped: {e}")),
            }
        }
        if channels.is_empty() {
            continue;
        }
        let duration = channels
            .iter()
            .filter_map(|c| c.times.last().copied())
            .fold(0.0, f32::max);
        clips.push(AnimationClip {
            name,
            channels,
            duration,
        });
    }
    if clips.is_empty() && walk.skinned.is_empty() {
        return None;
    }
    let morphed = walk.morphed;
    let skins = document
        .skins()
        .map(|skin| {
            load_skin(loader, document, &skin).unwrap_or_else(|e| {
                loader.warn(format!(
                    "skin {} is not used (its meshes keep their bind pose): {e}",
                    skin.index()
                ));
                RigSkin {
                    joints: Vec::new(),
                    inverse_bind: Vec::new(),
                }
            })
        })
        .collect();
    let nodes = document
        .nodes()
        .map(|n| {
            let (translation, rotation, scale) = n.transform().decomposed();
            RigNode {
                parent: walk.parents[n.index()],
                rest: glam::Mat4::from_cols_array_2d(&n.transform().matrix()).as_dmat4(),
                translation: Vec3::from(translation),
                rotation: Quat::from_array(rotation).normalize(),
                scale: Vec3::from(scale),
            }
        })
        .collect::<Vec<_>>();
    // A node the walk skipped (unreachable, or reached twice) keeps its rest pose and moves no
    // entity; only reachable nodes are posed, parents first.
    Some(Rig {
        nodes,
        order: walk.order,
        clips,
        targets: walk.targets,
        skins,
        skinned: walk.skinned,
        morphed,
    })
}

/// One channel, checked.
fn load_channel(
    loader: &Loader,
    document: &gltf::Document,
    channel: &gltf::animation::Channel,
) -> Result<Channel, String> {
    use gltf::animation::{Interpolation as I, Property as P};
    let property = match channel.target().property() {
        P::Translation => Property::Translation,
        P::Rotation => Property::Rotation,
        P::Scale => Property::Scale,
        P::MorphTargetWeights => Property::Weights,
    };
    let sampler = channel.sampler();
    let interpolation = match sampler.interpolation() {
        I::Step => Interpolation::Step,
        I::Linear => Interpolation::Linear,
        I::CubicSpline => Interpolation::CubicSpline,
    };
    let (input, output) = (sampler.input(), sampler.output());
    check_accessor(loader, &input).map_err(|e| e.to_string())?;
    check_use(loader, &input, AccessorUse::KeyTimes).map_err(|e| e.to_string())?;
    check_accessor(loader, &output).map_err(|e| e.to_string())?;
    let output_use = match property {
        Property::Rotation => AccessorUse::Rotation,
        Property::Weights => AccessorUse::MorphWeights,
        _ => AccessorUse::Vector3,
    };
    check_use(loader, &output, output_use).map_err(|e| e.to_string())?;
    let per_key = if interpolation == Interpolation::CubicSpline {
        3
    } else {
        1
    };
    // A weights channel has one value per morph target of its node's mesh per key.
    let per_value = match property {
        Property::Weights => {
            let node = document.nodes().nth(channel.target().node().index());
            let targets = node
                .and_then(|n| n.mesh())
                .and_then(|m| m.primitives().next())
                .map_or(0, |p| p.morph_targets().len());
            if targets == 0 {
                return Err(
                    "it animates the weights of a node whose mesh has no morph targets".into(),
                );
            }
            targets
        }
        _ => 1,
    };
    if output.count() != input.count() * per_key * per_value {
        return Err(format!(
            "{} key times but {} values ({} a key for {interpolation:?})",
            input.count(),
            output.count(),
            per_key * per_value
        ));
    }
    let times = read_f32(loader, &input)?;
    if times.iter().any(|t| !t.is_finite()) || times.windows(2).any(|w| w[1] <= w[0]) {
        return Err("its key times are not finite and increasing".into());
    }
    let raw = read_f32(loader, &output)?;
    let values: Vec<Vec4> = match property {
        Property::Rotation => raw.chunks_exact(4).map(Vec4::from_slice).collect(),
        Property::Weights => raw.iter().map(|&w| Vec4::new(w, 0.0, 0.0, 0.0)).collect(),
        _ => raw
            .chunks_exact(3)
            .map(|v| Vec3::from_slice(v).extend(0.0))
            .collect(),
    };
    if values.len() != times.len() * per_key * per_value || !values.iter().all(|v| v.is_finite()) {
        return Err("its values are not finite".into());
    }
    Ok(Channel {
        node: channel.target().node().index(),
        property,
        interpolation,
        times,
        values,
    })
}
