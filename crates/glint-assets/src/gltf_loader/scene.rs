//! The walk over a file: validation, buffers, the node hierarchy with its meshes, lights and
//! cameras, and the defaults.

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use glam::{DMat4, DVec3, Mat4, Vec3};
use glint_scene::animation::{SkinnedTarget, TargetKind};
use glint_scene::{
    AnimationPlayer, Camera, DirectionalLight, LocalMatrix, Name, Parent, PointLight, Skin,
    SpotLight, Transform, propagate_transforms,
};
use hecs::World;

use super::animation::{Walk, load_rig};
use super::buffers::load_buffer;
use super::meshes::load_primitive;
use super::nodes::{decompose, framing_camera, has_shear};
use super::{LoadOptions, LoadedScene, Loader, SUPPORTED_EXTENSIONS, map_gltf_error};
use crate::AssetError;

/// A GLB whose header claims a total length shorter than the header itself: the `gltf` crate
/// would subtract past zero, so it is refused here.
fn check_glb_header(bytes: &[u8], label: &Path) -> Result<(), AssetError> {
    if let Some(length) = bytes
        .strip_prefix(b"glTF")
        .and_then(|rest| rest.get(4..8))
        .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        && length < 12
    {
        return Err(AssetError::Glb {
            path: label.to_path_buf(),
            message: format!("the header's total length {length} is shorter than the header"),
        });
    }
    Ok(())
}

pub(super) fn load(
    bytes: &[u8],
    base_dir: Option<&Path>,
    label: PathBuf,
    world: &mut World,
    options: &LoadOptions,
) -> Result<LoadedScene, AssetError> {
    check_glb_header(bytes, &label)?;
    let gltf::Gltf { document, blob } =
        gltf::Gltf::from_slice_without_validation(bytes).map_err(|e| map_gltf_error(&label, e))?;
    if let Some(ext) = document
        .extensions_required()
        .find(|e| !SUPPORTED_EXTENSIONS.contains(e))
    {
        return Err(AssetError::UnsupportedExtension {
            path: label,
            extension: ext.to_string(),
        });
    }
    let mut root = document.into_json();
    // Every required extension is one this loader implements (checked above); those the
    // `gltf` crate does not know itself (KHR_mesh_quantization, KHR_materials_specular) would
    // fail its validation, so it is shown only the ones it knows.
    root.extensions_required
        .retain(|e| gltf::json::extensions::ENABLED_EXTENSIONS.contains(&e.as_str()));
    check_references(&mut root, &label)?;
    // gltf-json's validation indexes some references without checking them; the ones known to
    // panic are checked above, and any other panic becomes an error rather than a crash.
    let validated = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        gltf::Document::from_json(root)
    }));
    let document = match validated {
        Ok(result) => result.map_err(|e| map_gltf_error(&label, e))?,
        Err(_) => {
            return Err(AssetError::Invalid {
                path: label,
                message: "the glTF validator failed on a broken reference".into(),
            });
        }
    };

    let mut loader = Loader {
        label,
        base_dir,
        buffers: Vec::new(),
        warnings: Vec::new(),
        textures: HashMap::new(),
        images: HashMap::new(),
        materials: HashMap::new(),
        primitives: HashMap::new(),
        metal_share: options.metal_diffuse_share,
    };
    let mut blob = blob;
    for buffer in document.buffers() {
        let data = load_buffer(&loader, &buffer, &mut blob)?;
        loader.buffers.push(data);
    }
    for view in document.views() {
        let len = loader.buffers[view.buffer().index()].len();
        let end = view.offset().checked_add(view.length());
        if end.is_none_or(|end| end > len) {
            return Err(AssetError::Invalid {
                path: loader.label.clone(),
                message: format!(
                    "bufferView {} (offset {}, length {}) is past the end of buffer {} ({len} bytes)",
                    view.index(),
                    view.offset(),
                    view.length(),
                    view.buffer().index()
                ),
            });
        }
    }

    super::materials::decode_images(&mut loader, &document);

    let mut scene = LoadedScene::default();
    let roots: Vec<gltf::Node> = match document
        .default_scene()
        .or_else(|| document.scenes().next())
    {
        Some(s) => s.nodes().collect(),
        None => {
            let children: HashSet<usize> = document
                .nodes()
                .flat_map(|n| n.children().map(|c| c.index()).collect::<Vec<_>>())
                .collect();
            document
                .nodes()
                .filter(|n| !children.contains(&n.index()))
                .collect()
        }
    };
    // (node, its parent's world matrix, its parent's index, whether an ancestor is animated)
    let mut stack: Vec<(gltf::Node, DMat4, Option<usize>, bool)> = roots
        .into_iter()
        .rev()
        .map(|n| (n, DMat4::IDENTITY, None, false))
        .collect();
    let mut walk = Walk::new(document.nodes().len());
    // Nodes a channel moves: their entities follow the clip's local transforms.
    // Read from the JSON: the `gltf` crate's accessors index a broken channel's node unchecked.
    let animated: HashSet<usize> = document
        .as_json()
        .animations
        .iter()
        .flat_map(|a| a.channels.iter().map(|c| c.target.node.value()))
        .filter(|&n| n < document.nodes().len())
        .collect();
    let mut node_entities: Vec<Option<hecs::Entity>> = vec![None; document.nodes().len()];
    let mut visited = HashSet::new();
    let mut meshes_used = HashSet::new();
    let mut lo = Vec3::splat(f32::INFINITY);
    let mut hi = Vec3::splat(f32::NEG_INFINITY);
    while let Some((node, parent, parent_index, moving_above)) = stack.pop() {
        if !visited.insert(node.index()) {
            loader.warn(format!(
                "node {} is reached twice (a cycle?); skipped",
                node.index()
            ));
            continue;
        }
        walk.order.push(node.index());
        walk.parents[node.index()] = parent_index;
        let local = Mat4::from_cols_array_2d(&node.transform().matrix()).as_dmat4();
        let world_m = parent * local;
        // The node's entity: its name, its local transform (a shear, which a Transform cannot
        // hold, kept whole as a LocalMatrix) and its parent's entity. A node that cannot be
        // placed is skipped with everything below it.
        let Some(local_t) = decompose(&mut loader, &local, node.index()) else {
            continue;
        };
        let moving = moving_above || animated.contains(&node.index());
        for child in node.children().collect::<Vec<_>>().into_iter().rev() {
            stack.push((child, world_m, Some(node.index()), moving));
        }
        let name = node
            .name()
            .map_or_else(|| format!("node {}", node.index()), str::to_owned);
        let node_entity = world.spawn((Name::new(name.clone()), local_t));
        // An animated node is TRS by the spec (its channels replace T, R and S), so only a still
        // one keeps a whole matrix.
        if has_shear(&local) && !animated.contains(&node.index()) {
            let _ = world.insert_one(node_entity, LocalMatrix(local));
        }
        if let Some(p) = parent_index.and_then(|p| node_entities[p]) {
            let _ = world.insert_one(node_entity, Parent(p));
        }
        node_entities[node.index()] = Some(node_entity);
        scene.entities.push(node_entity);
        if animated.contains(&node.index()) {
            walk.targets
                .push((node_entity, node.index(), TargetKind::Local));
        }
        // What the node holds hangs below it, placed by it (built whole, spawned once).
        let attached = |extra: &str| {
            let mut entity = hecs::EntityBuilder::new();
            entity
                .add(Name::new(format!("{name} {extra}")))
                .add(Transform::IDENTITY)
                .add(Parent(node_entity));
            entity
        };
        if let Some(mesh) = node.mesh() {
            meshes_used.insert(mesh.index());
            for primitive in mesh.primitives() {
                let key = (mesh.index(), primitive.index());
                if !loader.primitives.contains_key(&key) {
                    let value = load_primitive(&mut loader, &document, &mesh, &primitive)?;
                    loader.primitives.insert(key, value);
                }
                let Some((m, mat)) = loader.primitives[&key].clone() else {
                    continue;
                };
                if let Some((a, b)) = m.data().bounds() {
                    for i in 0..8 {
                        let corner = Vec3::new(
                            if i & 1 == 0 { a.x } else { b.x },
                            if i & 2 == 0 { a.y } else { b.y },
                            if i & 4 == 0 { a.z } else { b.z },
                        );
                        let p = world_m.transform_point3(corner.as_dvec3()).as_vec3();
                        lo = lo.min(p);
                        hi = hi.max(p);
                    }
                }
                let skinned = node.skin().filter(|_| m.data().is_skinned());
                let targets = m.data().morph_targets.len();
                let mut built = attached(&format!("primitive {}", primitive.index()));
                built.add(m).add(mat);
                if skinned.is_some() {
                    // Its matrices once the rig is known (after the walk).
                    built.add(Skin::default());
                }
                if targets > 0 {
                    // The node's default weights, else the mesh's, else none (glTF §3.7.2.2).
                    let defaults = node.weights().or(mesh.weights()).unwrap_or(&[]);
                    let mut weights = vec![0.0; targets];
                    for (w, &d) in weights.iter_mut().zip(defaults) {
                        *w = if d.is_finite() { d } else { 0.0 };
                    }
                    built.add(glint_scene::MorphWeights::new(weights));
                }
                let entity = world.spawn(built.build());
                if targets > 0 {
                    walk.morphed.push((entity, node.index()));
                }
                if let Some(skin) = skinned {
                    walk.skinned.push(SkinnedTarget {
                        entity,
                        skin: skin.index(),
                        node: node.index(),
                    });
                }
                scene.entities.push(entity);
                scene.counts.primitives += 1;
            }
        }
        if let Some(light) = node.light() {
            let color = Vec3::from(light.color());
            let intensity = light.intensity() * options.light_scale;
            let mut built = attached("light");
            let directional = match light.kind() {
                gltf::khr_lights_punctual::Kind::Directional => {
                    let direction = world_m
                        .transform_vector3(DVec3::NEG_Z)
                        .normalize_or(DVec3::NEG_Z)
                        .as_vec3();
                    built.add(DirectionalLight {
                        direction,
                        color,
                        intensity,
                        shadows: None,
                    });
                    true
                }
                gltf::khr_lights_punctual::Kind::Spot {
                    inner_cone_angle,
                    outer_cone_angle,
                } => {
                    // Along the node's −Z, which the spot's global transform carries.
                    built.add(SpotLight {
                        color,
                        intensity,
                        range: light.range().filter(|r| *r > 0.0).unwrap_or(f32::INFINITY),
                        inner_angle: inner_cone_angle,
                        outer_angle: outer_cone_angle,
                        shadows: None,
                    });
                    false
                }
                gltf::khr_lights_punctual::Kind::Point => {
                    built.add(PointLight {
                        color,
                        intensity,
                        range: light.range().filter(|r| *r > 0.0).unwrap_or(f32::INFINITY),
                        shadows: None,
                    });
                    false
                }
            };
            let entity = world.spawn(built.build());
            // A directional light's direction follows the node's world −Z wherever a clip
            // turns it.
            if directional && moving {
                walk.targets
                    .push((entity, node.index(), TargetKind::Direction));
            }
            scene.entities.push(entity);
            scene.counts.lights += 1;
        }
        if let Some(camera) = node.camera() {
            match camera.projection() {
                gltf::camera::Projection::Perspective(p) => {
                    let cam = Camera {
                        fov_y: p.yfov(),
                        near: p.znear(),
                        far: p.zfar().unwrap_or(1000.0),
                        size: options.size,
                        ..Camera::default()
                    };
                    // Its view is the rigid part of the node's world transform (scale dropped).
                    let mut built = attached("camera");
                    built.add(cam);
                    let entity = world.spawn(built.build());
                    scene.entities.push(entity);
                    scene.counts.cameras += 1;
                }
                gltf::camera::Projection::Orthographic(_) => loader.warn(format!(
                    "camera {} is orthographic, which Glint does not have; skipped",
                    camera.index()
                )),
            }
        }
    }

    if let Some(rig) = load_rig(&mut loader, &document, walk) {
        // Skins start in the rest pose; one that cannot be posed leaves its mesh in its bind
        // pose, unskinned.
        let rest = rig.pose(None, 0.0);
        for target in &rig.skinned {
            let needed = world
                .get::<&glint_scene::Mesh>(target.entity)
                .map_or(0, |m| m.joints_needed());
            match rig.skin_matrices(&rest, target.skin, target.node) {
                Some(joints) if joints.len() >= needed => {
                    let _ = world.insert_one(target.entity, Skin::new(joints));
                }
                found => {
                    loader.warn(format!(
                        "the mesh of node {} needs {needed} joints of skin {}, which has {}; drawn unskinned",
                        target.node,
                        target.skin,
                        found.map_or(0, |j| j.len())
                    ));
                    let _ = world.remove_one::<Skin>(target.entity);
                }
            }
        }
        scene.counts.animations = rig.clips.len();
        scene.counts.skins = rig.skins.iter().filter(|s| !s.joints.is_empty()).count();
        if !rig.clips.is_empty() {
            let player = world.spawn((AnimationPlayer::new(std::sync::Arc::new(rig)),));
            scene.entities.push(player);
        }
    }
    scene.bounds = (lo.x <= hi.x).then_some((lo, hi));
    scene.counts.meshes = meshes_used.len();
    scene.counts.materials = loader.materials.len();
    scene.counts.textures = loader.textures.len();
    if options.add_defaults {
        if scene.counts.lights == 0 {
            let e = world.spawn((DirectionalLight::default(),));
            scene.default_light = Some(e);
            scene.entities.push(e);
        }
        if scene.counts.cameras == 0 {
            let (camera, transform) = framing_camera(scene.bounds, options.size);
            let e = world.spawn((camera, transform));
            scene.default_camera = Some(e);
            scene.entities.push(e);
        }
    }
    // Global transforms from the first moment, before any step.
    propagate_transforms(world);
    scene.warnings = loader.warnings;
    scene.nodes = node_entities;
    Ok(scene)
}

/// Checks the references the `gltf` crate would index without checking (found by fuzzing):
/// mesh primitives' accessors (its validator indexes POSITION's before checking it exists),
/// and images, whose source it unwraps: an image needs a URI or a bufferView in range, and one
/// in a bufferView gets a MIME type where it has none (the decoder reads the format from the
/// bytes anyway).
pub(super) fn check_references(
    root: &mut gltf::json::Root,
    label: &Path,
) -> Result<(), AssetError> {
    let views = root.buffer_views.len();
    for (i, image) in root.images.iter_mut().enumerate() {
        let invalid = |message: String| AssetError::Invalid {
            path: label.to_path_buf(),
            message,
        };
        match (&image.buffer_view, &image.uri) {
            (Some(view), _) if view.value() >= views => {
                return Err(invalid(format!(
                    "image {i} refers to bufferView {}, but there are {views}",
                    view.value()
                )));
            }
            (Some(_), _) if image.mime_type.is_none() => {
                image.mime_type = Some(gltf::json::image::MimeType("image/png".into()));
            }
            (None, None) => {
                return Err(invalid(format!(
                    "image {i} has neither a uri nor a bufferView"
                )));
            }
            _ => {}
        }
    }
    let count = root.accessors.len();
    for (mi, mesh) in root.meshes.iter().enumerate() {
        for (pi, primitive) in mesh.primitives.iter().enumerate() {
            let refs = primitive
                .attributes
                .values()
                .map(|a| a.value())
                .chain(primitive.indices.map(|i| i.value()));
            for index in refs {
                if index >= count {
                    return Err(AssetError::Invalid {
                        path: label.to_path_buf(),
                        message: format!(
                            "mesh {mi} primitive {pi} refers to accessor {index}, but there are {count}"
                        ),
                    });
                }
            }
        }
    }
    Ok(())
}
