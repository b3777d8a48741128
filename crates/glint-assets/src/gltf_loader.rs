//! glTF 2.0 (`.gltf` with external or `data:` buffers, and `.glb`) into a hecs [`World`].
//!
//! What is read, and how it maps onto Glint's components:
//!
//! * **Nodes**: the hierarchy of the default scene (or the first, or every root node when the
//!   file has no scene) is flattened: world = parent × local, decomposed into a [`Transform`]. A
//!   matrix with shear cannot be a `Transform`; it is approximated by the decomposition and a
//!   warning is logged once per file.
//! * **Meshes**: every primitive of mode `TRIANGLES` becomes one entity with `Transform`, `Mesh`
//!   and `Material` (other modes are skipped with a warning). Indices may be u8/u16/u32 or absent
//!   (0..n). A primitive without `NORMAL` gets **flat normals**: its vertices are split per
//!   triangle and each gets its face's normal. Without `TEXCOORD_0` the UVs are zero and the
//!   tangents any orthonormal frame of the normal (nothing can be mapped). Tangents
//!   come from `TANGENT` when present; otherwise they are **always generated** with MikkTSpace
//!   ([`crate::generate_tangents`]: every Glint mesh needs a tangent per vertex, and the cost is
//!   small), in the glTF convention described in [`crate::tangents`]. UVs are used as stored:
//!   glTF's (0, 0) is the image's top-left and [`TextureData`] rows are top row first, so there
//!   is no V flip.
//! * **Materials**: see [`material_from_gltf`] for the metallic/roughness → Blinn-Phong mapping.
//! * **Images**: PNG/JPEG, from a bufferView, a `data:` URI or a file next to the glTF. Missing,
//!   undecodable or oversized images become the magenta/black placeholder with a warning.
//! * **KHR_lights_punctual**: directional → [`DirectionalLight`] (direction = the node's −Z in
//!   world space), point → [`PointLight`], spot → `PointLight` with a warning. Intensities are
//!   taken as they are (times [`LoadOptions::light_scale`]): glTF point lights are in candela,
//!   and a candela at distance d gives I/d² lux, which is exactly Glint's `intensity / d²`
//!   falloff; directional lights are in lux, which Glint uses directly. So one Glint intensity
//!   unit is one lux at the surface.
//! * **Cameras**: perspective → [`Camera`] (yfov, znear, zfar or 1000 when absent), size from
//!   [`LoadOptions::size`], transform from the node (scale dropped). Orthographic is skipped.
//! * With [`LoadOptions::add_defaults`], a file without lights gets a directional light and a
//!   file without cameras gets one framing the scene's bounds.

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use glam::{DMat4, DVec3, Mat4, UVec2, Vec2, Vec3, Vec4};
use glint_scene::{
    Camera, DirectionalLight, Material, Mesh, MeshData, PointLight, Texture, TextureData,
    Transform, WrapMode,
};
use hecs::{Entity, World};

use crate::AssetError;
use crate::image_loader::{decode_texture_data, placeholder_texture_data};
use crate::tangents::generate_tangents;
use crate::util::{decode_data_uri, percent_decode};

/// Required extensions this loader implements.
pub const SUPPORTED_EXTENSIONS: &[&str] = &["KHR_lights_punctual", "KHR_materials_specular"];

/// The `ambient` factor given to every glTF material (glTF has no ambient term).
pub const GLTF_AMBIENT: f32 = 0.1;

/// How to load a glTF file.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadOptions {
    /// Add a directional light when the file has no light, and a camera framing the scene when
    /// it has no camera.
    pub add_defaults: bool,
    /// Output size given to every camera created.
    pub size: UVec2,
    /// Multiplies every light intensity read from the file.
    pub light_scale: f32,
}

impl Default for LoadOptions {
    fn default() -> Self {
        Self {
            add_defaults: true,
            size: UVec2::new(1280, 720),
            light_scale: 1.0,
        }
    }
}

/// How many of each thing a load created.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SceneCounts {
    /// Distinct glTF meshes instanced by nodes.
    pub meshes: usize,
    /// Entities with a `Mesh` (one per instanced triangle primitive).
    pub primitives: usize,
    /// Distinct materials created.
    pub materials: usize,
    /// Distinct textures created (placeholders included).
    pub textures: usize,
    /// Lights spawned from the file (defaults not counted).
    pub lights: usize,
    /// Cameras spawned from the file (defaults not counted).
    pub cameras: usize,
}

/// What [`load_gltf`] put into the world.
#[derive(Clone, Debug, Default)]
pub struct LoadedScene {
    /// Every entity spawned, in order (meshes, lights, cameras, then defaults).
    pub entities: Vec<Entity>,
    /// World-space bounds of all mesh entities, or `None` when there are none.
    pub bounds: Option<(Vec3, Vec3)>,
    pub counts: SceneCounts,
    /// The default light added (see [`LoadOptions::add_defaults`]).
    pub default_light: Option<Entity>,
    /// The default camera added.
    pub default_camera: Option<Entity>,
    /// Everything that was approximated, skipped or replaced; each was also logged.
    pub warnings: Vec<String>,
}

/// Loads a `.gltf` or `.glb` file into `world`. External buffers and images resolve relative to
/// the file's folder.
pub fn load_gltf(
    path: &Path,
    world: &mut World,
    options: &LoadOptions,
) -> Result<LoadedScene, AssetError> {
    let bytes = std::fs::read(path).map_err(|source| AssetError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    load(&bytes, path.parent(), path.to_path_buf(), world, options)
}

/// Loads glTF JSON or GLB bytes. External buffers and images resolve relative to `base_dir`; with
/// `None`, only embedded data can be used (an external buffer is an error, an external image the
/// placeholder). Errors name the file as `<memory>`.
pub fn load_gltf_slice(
    bytes: &[u8],
    base_dir: Option<&Path>,
    world: &mut World,
    options: &LoadOptions,
) -> Result<LoadedScene, AssetError> {
    load(bytes, base_dir, PathBuf::from("<memory>"), world, options)
}

struct Loader<'a> {
    label: PathBuf,
    base_dir: Option<&'a Path>,
    buffers: Vec<Vec<u8>>,
    warnings: Vec<String>,
    textures: HashMap<(usize, bool), Texture>,
    materials: HashMap<Option<usize>, Material>,
    primitives: HashMap<(usize, usize), Option<(Mesh, Material)>>,
    shear_warned: bool,
}

impl Loader<'_> {
    fn warn(&mut self, message: String) {
        log::warn!("{}: {message}", self.label.display());
        self.warnings.push(message);
    }

    fn buffer_error(&self, index: usize, message: impl Into<String>) -> AssetError {
        AssetError::Buffer {
            path: self.label.clone(),
            index,
            message: message.into(),
        }
    }

    /// Resolves a relative URI next to the glTF file.
    fn resolve(&self, uri: &str) -> Option<PathBuf> {
        self.base_dir.map(|dir| dir.join(percent_decode(uri)))
    }
}

fn map_gltf_error(label: &Path, error: gltf::Error) -> AssetError {
    let path = label.to_path_buf();
    match error {
        gltf::Error::Binary(e) => AssetError::Glb {
            path,
            message: e.to_string(),
        },
        gltf::Error::Deserialize(e) => AssetError::Json {
            path,
            message: e.to_string(),
        },
        gltf::Error::Validation(errors) => AssetError::Invalid {
            path,
            message: errors
                .iter()
                .map(|(p, e)| format!("{}: {e}", p.as_str()))
                .collect::<Vec<_>>()
                .join("; "),
        },
        other => AssetError::Invalid {
            path,
            message: other.to_string(),
        },
    }
}

fn load(
    bytes: &[u8],
    base_dir: Option<&Path>,
    label: PathBuf,
    world: &mut World,
    options: &LoadOptions,
) -> Result<LoadedScene, AssetError> {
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
    let root = document.into_json();
    check_references(&root, &label)?;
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
        materials: HashMap::new(),
        primitives: HashMap::new(),
        shear_warned: false,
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
    let mut stack: Vec<(gltf::Node, DMat4)> = roots
        .into_iter()
        .rev()
        .map(|n| (n, DMat4::IDENTITY))
        .collect();
    let mut visited = HashSet::new();
    let mut meshes_used = HashSet::new();
    let mut lo = Vec3::splat(f32::INFINITY);
    let mut hi = Vec3::splat(f32::NEG_INFINITY);
    while let Some((node, parent)) = stack.pop() {
        if !visited.insert(node.index()) {
            loader.warn(format!(
                "node {} is reached twice (a cycle?); skipped",
                node.index()
            ));
            continue;
        }
        let local = Mat4::from_cols_array_2d(&node.transform().matrix()).as_dmat4();
        let world_m = parent * local;
        for child in node.children().collect::<Vec<_>>().into_iter().rev() {
            stack.push((child, world_m));
        }
        let Some(transform) = decompose(&mut loader, &world_m, node.index()) else {
            continue;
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
                    let matrix = transform.matrix();
                    for i in 0..8 {
                        let corner = Vec3::new(
                            if i & 1 == 0 { a.x } else { b.x },
                            if i & 2 == 0 { a.y } else { b.y },
                            if i & 4 == 0 { a.z } else { b.z },
                        );
                        let p = matrix.transform_point3(corner);
                        lo = lo.min(p);
                        hi = hi.max(p);
                    }
                }
                scene.entities.push(world.spawn((transform, m, mat)));
                scene.counts.primitives += 1;
            }
        }
        if let Some(light) = node.light() {
            let color = Vec3::from(light.color());
            let intensity = light.intensity() * options.light_scale;
            let entity = match light.kind() {
                gltf::khr_lights_punctual::Kind::Directional => {
                    let direction = world_m
                        .transform_vector3(DVec3::NEG_Z)
                        .normalize_or(DVec3::NEG_Z)
                        .as_vec3();
                    world.spawn((
                        Transform::from_translation(transform.translation),
                        DirectionalLight {
                            direction,
                            color,
                            intensity,
                        },
                    ))
                }
                kind => {
                    if matches!(kind, gltf::khr_lights_punctual::Kind::Spot { .. }) {
                        loader.warn(format!(
                            "light {} is a spot light; loaded as a point light (no cone)",
                            light.index()
                        ));
                    }
                    world.spawn((
                        Transform::from_translation(transform.translation),
                        PointLight {
                            color,
                            intensity,
                            range: light.range().filter(|r| *r > 0.0).unwrap_or(f32::INFINITY),
                        },
                    ))
                }
            };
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
                    let t = Transform {
                        scale: Vec3::ONE,
                        ..transform
                    };
                    scene.entities.push(world.spawn((cam, t)));
                    scene.counts.cameras += 1;
                }
                gltf::camera::Projection::Orthographic(_) => loader.warn(format!(
                    "camera {} is orthographic, which Glint does not have; skipped",
                    camera.index()
                )),
            }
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
    scene.warnings = loader.warnings;
    Ok(scene)
}

/// Checks the accessor references of mesh primitives (gltf-json's validator indexes POSITION's
/// accessor before checking it exists).
fn check_references(root: &gltf::json::Root, label: &Path) -> Result<(), AssetError> {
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

/// A camera looking at the centre of `bounds` from the front (+Z) and above, far enough that the
/// bounding sphere fits in both the vertical and the horizontal field of view.
pub fn framing_camera(bounds: Option<(Vec3, Vec3)>, size: UVec2) -> (Camera, Transform) {
    let camera = Camera::default().with_size(size.x, size.y);
    let (lo, hi) = bounds.unwrap_or((Vec3::splat(-1.0), Vec3::ONE));
    let centre = (lo + hi) * 0.5;
    let radius = ((hi - lo).length() * 0.5).max(1e-3);
    let half_v = camera.fov_y * 0.5;
    let half_h = (half_v.tan() * camera.aspect() as f32).atan();
    let half = half_v.min(half_h);
    let distance = radius / half.sin() * 1.05;
    let eye = centre + Vec3::new(0.0, 0.5, 1.0).normalize() * distance;
    let camera = Camera {
        near: ((distance - radius) * 0.5).max(distance * 1e-4),
        far: (distance + radius) * 2.0,
        ..camera
    };
    (camera, Transform::looking_at(eye, centre, Vec3::Y))
}

fn decompose(loader: &mut Loader, m: &DMat4, node: usize) -> Option<Transform> {
    if !m.is_finite() {
        loader.warn(format!("node {node} has a non-finite transform; skipped"));
        return None;
    }
    let (c0, c1, c2) = (
        m.x_axis.truncate(),
        m.y_axis.truncate(),
        m.z_axis.truncate(),
    );
    let (l0, l1, l2) = (c0.length(), c1.length(), c2.length());
    if l0 > 1e-12 && l1 > 1e-12 && l2 > 1e-12 {
        let skew = (c0.dot(c1) / (l0 * l1))
            .abs()
            .max((c0.dot(c2) / (l0 * l2)).abs())
            .max((c1.dot(c2) / (l1 * l2)).abs());
        if skew > 1e-4 && !loader.shear_warned {
            loader.shear_warned = true;
            loader.warn(format!(
                "node {node}'s world matrix has shear, which a Transform cannot hold; approximated (further sheared nodes not reported)"
            ));
        }
    }
    let (scale, rotation, translation) = m.to_scale_rotation_translation();
    let rotation = rotation.as_quat().normalize();
    let t = Transform {
        translation: translation.as_vec3(),
        rotation: if rotation.is_finite() {
            rotation
        } else {
            glam::Quat::IDENTITY
        },
        scale: scale.as_vec3(),
    };
    Some(t)
}

fn load_buffer(
    loader: &Loader,
    buffer: &gltf::Buffer,
    blob: &mut Option<Vec<u8>>,
) -> Result<Vec<u8>, AssetError> {
    let index = buffer.index();
    let data = match buffer.source() {
        gltf::buffer::Source::Bin => blob.take().ok_or_else(|| {
            loader.buffer_error(index, "refers to the GLB binary chunk, which is missing")
        })?,
        gltf::buffer::Source::Uri(uri) => match decode_data_uri(uri) {
            Some(decoded) => {
                decoded.map_err(|e| loader.buffer_error(index, format!("bad data URI: {e}")))?
            }
            None => {
                let path = loader.resolve(uri).ok_or_else(|| {
                    loader.buffer_error(
                        index,
                        format!("external file {uri:?} but no base folder to find it in"),
                    )
                })?;
                std::fs::read(&path).map_err(|e| {
                    loader.buffer_error(index, format!("cannot read {}: {e}", path.display()))
                })?
            }
        },
    };
    if data.len() < buffer.length() {
        return Err(loader.buffer_error(
            index,
            format!(
                "has {} bytes but byteLength is {} (truncated?)",
                data.len(),
                buffer.length()
            ),
        ));
    }
    Ok(data)
}

/// Checks that an accessor's elements lie inside its bufferView (views were checked against
/// their buffers already).
fn check_accessor(loader: &Loader, accessor: &gltf::Accessor) -> Result<(), AssetError> {
    let error = |message: String| AssetError::Accessor {
        path: loader.label.clone(),
        index: accessor.index(),
        message,
    };
    let count = accessor.count();
    if count == 0 {
        return Err(error("has count 0".into()));
    }
    if accessor.sparse().is_some() {
        return Err(error("is sparse, which this loader does not read".into()));
    }
    let Some(view) = accessor.view() else {
        return Err(error("has no bufferView".into()));
    };
    let elem = accessor.size();
    let stride = view.stride().unwrap_or(elem);
    let end = (count - 1)
        .checked_mul(stride)
        .and_then(|n| n.checked_add(elem))
        .and_then(|n| n.checked_add(accessor.offset()));
    if end.is_none_or(|end| end > view.length()) {
        return Err(error(format!(
            "{count} elements of {elem} bytes (stride {stride}, offset {}) run past bufferView {} ({} bytes)",
            accessor.offset(),
            view.index(),
            view.length()
        )));
    }
    Ok(())
}

fn load_primitive(
    loader: &mut Loader,
    document: &gltf::Document,
    mesh: &gltf::Mesh,
    primitive: &gltf::Primitive,
) -> Result<Option<(Mesh, Material)>, AssetError> {
    let (mi, pi) = (mesh.index(), primitive.index());
    let mesh_error = |loader: &Loader, message: String| AssetError::Mesh {
        path: loader.label.clone(),
        mesh: mi,
        primitive: pi,
        message,
    };
    if primitive.mode() != gltf::mesh::Mode::Triangles {
        loader.warn(format!(
            "mesh {mi} primitive {pi} has mode {:?}; only TRIANGLES are drawn, skipped",
            primitive.mode()
        ));
        return Ok(None);
    }
    let Some(position_accessor) = primitive.get(&gltf::Semantic::Positions) else {
        loader.warn(format!("mesh {mi} primitive {pi} has no POSITION; skipped"));
        return Ok(None);
    };
    let mut used = vec![position_accessor.clone()];
    for semantic in [
        gltf::Semantic::Normals,
        gltf::Semantic::TexCoords(0),
        gltf::Semantic::Tangents,
    ] {
        used.extend(primitive.get(&semantic));
    }
    used.extend(primitive.indices());
    for accessor in &used {
        check_accessor(loader, accessor)?;
    }
    let n = position_accessor.count();
    for accessor in &used[1..] {
        if primitive
            .indices()
            .is_some_and(|i| i.index() == accessor.index())
        {
            continue;
        }
        if accessor.count() != n {
            return Err(mesh_error(
                loader,
                format!(
                    "accessor {} has {} elements for {n} vertices",
                    accessor.index(),
                    accessor.count()
                ),
            ));
        }
    }

    let buffers = &loader.buffers;
    let reader = primitive.reader(|b| buffers.get(b.index()).map(|d| d.as_slice()));
    let bad_type =
        |what: &str| format!("{what} accessor has an unsupported component type or layout");
    let positions: Vec<Vec3> = reader
        .read_positions()
        .ok_or_else(|| mesh_error(loader, bad_type("POSITION")))?
        .map(Vec3::from)
        .collect();
    let normals: Option<Vec<Vec3>> = match primitive.get(&gltf::Semantic::Normals) {
        Some(_) => Some(
            reader
                .read_normals()
                .ok_or_else(|| mesh_error(loader, bad_type("NORMAL")))?
                .map(Vec3::from)
                .collect(),
        ),
        None => None,
    };
    let uvs: Option<Vec<Vec2>> = match primitive.get(&gltf::Semantic::TexCoords(0)) {
        Some(_) => Some(
            reader
                .read_tex_coords(0)
                .ok_or_else(|| mesh_error(loader, bad_type("TEXCOORD_0")))?
                .into_f32()
                .map(Vec2::from)
                .collect(),
        ),
        None => None,
    };
    let tangents: Option<Vec<Vec4>> = match primitive.get(&gltf::Semantic::Tangents) {
        Some(_) => Some(
            reader
                .read_tangents()
                .ok_or_else(|| mesh_error(loader, bad_type("TANGENT")))?
                .map(Vec4::from)
                .collect(),
        ),
        None => None,
    };
    let indices: Vec<u32> = match primitive.indices() {
        Some(_) => reader
            .read_indices()
            .ok_or_else(|| mesh_error(loader, bad_type("indices")))?
            .into_u32()
            .collect(),
        None => (0..n as u32).collect(),
    };
    for (name, len) in [
        ("POSITION", positions.len()),
        ("NORMAL", normals.as_ref().map_or(n, Vec::len)),
        ("TEXCOORD_0", uvs.as_ref().map_or(n, Vec::len)),
        ("TANGENT", tangents.as_ref().map_or(n, Vec::len)),
    ] {
        if len != n {
            return Err(mesh_error(
                loader,
                format!("read {len} {name} values, expected {n}"),
            ));
        }
    }
    if let Some(&bad) = indices.iter().find(|&&i| i as usize >= n) {
        return Err(mesh_error(
            loader,
            format!("index {bad} is past the vertex count {n}"),
        ));
    }
    if !indices.len().is_multiple_of(3) {
        return Err(mesh_error(
            loader,
            format!(
                "{} indices is not a whole number of triangles",
                indices.len()
            ),
        ));
    }

    let has_uvs = uvs.is_some();
    let material = material_for(loader, document, primitive.material());
    let mut data = MeshData {
        positions,
        normals: normals.clone().unwrap_or_default(),
        uvs: uvs.unwrap_or_else(|| vec![Vec2::ZERO; n]),
        tangents: tangents.clone().unwrap_or_default(),
        indices,
    };
    if normals.is_none() {
        flat_normals(&mut data, tangents.is_some());
    } else {
        let fixed = repair_normals(&mut data);
        if fixed > 0 {
            loader.warn(format!(
                "mesh {mi} primitive {pi}: {fixed} zero or non-finite normals replaced by face normals"
            ));
        }
    }
    match tangents {
        Some(_) => {
            let fixed = repair_tangents(&mut data);
            if fixed > 0 {
                loader.warn(format!(
                    "mesh {mi} primitive {pi}: {fixed} unusable TANGENT values replaced by a basis from the normal"
                ));
            }
        }
        None if !has_uvs => {
            // No UVs, so no texture can be mapped: any frame will do, and that is no defect.
            data.tangents = data
                .normals
                .iter()
                .map(|&n| crate::tangents::fallback_tangent(n))
                .collect();
        }
        None => {
            let report = generate_tangents(&mut data);
            if report.fallback_vertices > 0 {
                loader.warnings.push(format!(
                    "mesh {mi} primitive {pi}: {} vertices with degenerate UVs or normals got a fallback tangent basis",
                    report.fallback_vertices
                ));
            }
        }
    }
    data.validate()
        .map_err(|e| mesh_error(loader, e.to_string()))?;
    Ok(Some((Mesh::new(data), material)))
}

/// Splits the vertices per triangle and gives each its face normal (a zero-area face gets +Z).
fn flat_normals(mesh: &mut MeshData, keep_tangents: bool) {
    let old = std::mem::take(mesh);
    for tri in old.indices.chunks_exact(3) {
        let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| i as usize);
        let (pa, pb, pc) = (old.positions[a], old.positions[b], old.positions[c]);
        let normal = (pb - pa).cross(pc - pa).normalize_or(Vec3::Z);
        for v in [a, b, c] {
            mesh.indices.push(mesh.positions.len() as u32);
            mesh.positions.push(old.positions[v]);
            mesh.normals.push(normal);
            mesh.uvs.push(old.uvs[v]);
            if keep_tangents {
                mesh.tangents.push(old.tangents[v]);
            }
        }
    }
}

/// Normalises the normals; zero or non-finite ones get the sum of their triangles' face normals
/// (or +Z). Returns how many were replaced.
fn repair_normals(mesh: &mut MeshData) -> usize {
    let bad: Vec<bool> = mesh
        .normals
        .iter()
        .map(|n| !n.is_finite() || n.length_squared() < 1e-12)
        .collect();
    let count = bad.iter().filter(|b| **b).count();
    if count > 0 {
        let mut acc = vec![Vec3::ZERO; mesh.positions.len()];
        for tri in mesh.indices.chunks_exact(3) {
            let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| i as usize);
            let face = (mesh.positions[b] - mesh.positions[a])
                .cross(mesh.positions[c] - mesh.positions[a]);
            if face.is_finite() {
                for v in [a, b, c] {
                    acc[v] += face;
                }
            }
        }
        for (i, n) in mesh.normals.iter_mut().enumerate() {
            if bad[i] {
                *n = acc[i].normalize_or(Vec3::Z);
            }
        }
    }
    for n in &mut mesh.normals {
        *n = n.normalize_or(Vec3::Z);
    }
    count
}

/// Orthonormalises supplied tangents against the normals and snaps w to ±1; unusable ones get
/// the fallback basis. Returns how many were replaced.
fn repair_tangents(mesh: &mut MeshData) -> usize {
    let mut fixed = 0;
    for (t, n) in mesh.tangents.iter_mut().zip(&mesh.normals) {
        let v = t.truncate();
        let v = v - *n * n.dot(v);
        let w = if t.w < 0.0 { -1.0 } else { 1.0 };
        if v.is_finite() && v.length_squared() > 1e-12 {
            *t = v.normalize().extend(w);
        } else {
            *t = crate::tangents::fallback_tangent(*n);
            fixed += 1;
        }
    }
    fixed
}

fn material_for(
    loader: &mut Loader,
    document: &gltf::Document,
    material: gltf::Material,
) -> Material {
    let key = material.index();
    if let Some(m) = loader.materials.get(&key) {
        return m.clone();
    }
    let m = material_from_gltf(loader, document, &material);
    loader.materials.insert(key, m.clone());
    m
}

/// Roughness → Blinn-Phong shininess: `2 / max(roughness⁴, 1e-4) − 2`, clamped to [1, 4096]
/// (the Beckmann/Blinn-Phong equivalence with α = roughness²).
pub fn roughness_to_shininess(roughness: f32) -> f32 {
    let a2 = roughness.clamp(0.0, 1.0).powi(4).max(1e-4);
    (2.0 / a2 - 2.0).clamp(1.0, 4096.0)
}

/// Builds a Blinn-Phong [`Material`] from a glTF material (factors are linear in glTF):
///
/// * diffuse `base_color` = baseColorFactor.rgb × (1 − metallic), with `baseColorTexture` (sRGB)
///   multiplying it;
/// * `specular_color` = mix(F0, baseColorFactor.rgb, metallic), where the dielectric
///   F0 = min(0.04 × specularColorFactor, 1) (specularColorFactor = 1 without
///   `KHR_materials_specular`);
/// * `specular_strength` = specularFactor (1 without the extension);
/// * `shininess` = [`roughness_to_shininess`]\(roughnessFactor\) = clamp(2 / max(r⁴, 1e-4) − 2,
///   1, 4096);
/// * `ambient` = [`GLTF_AMBIENT`];
/// * `normalTexture` (linear) with its `scale` → `normal_texture`, `normal_scale`.
///
/// Ignored, with a warning when a texture is dropped: metallicRoughnessTexture, occlusion,
/// emissive, alpha, the specular textures, and texture sets other than TEXCOORD_0.
fn material_from_gltf(
    loader: &mut Loader,
    document: &gltf::Document,
    material: &gltf::Material,
) -> Material {
    let name = match material.index() {
        Some(i) => format!("material {i}"),
        None => "default material".to_string(),
    };
    let pbr = material.pbr_metallic_roughness();
    let base = Vec4::from(pbr.base_color_factor()).truncate();
    // The metallic-roughness texture is not read. Its factors then only scale texel values we
    // do not have: a factor of 1 over a mostly dielectric texture would turn the whole material
    // black. So with a texture present, metallic counts as 0 (diffuse keeps the base colour)
    // and roughness as half its factor.
    let (metallic, roughness) = if pbr.metallic_roughness_texture().is_some() {
        loader.warn(format!(
            "{name}: metallicRoughnessTexture is not read; metallic taken as 0, roughness as half its factor"
        ));
        (0.0, pbr.roughness_factor() * 0.5)
    } else {
        (
            pbr.metallic_factor().clamp(0.0, 1.0),
            pbr.roughness_factor(),
        )
    };
    let (specular_factor, specular_color_factor) = match material.specular() {
        Some(s) => {
            if s.specular_texture().is_some() || s.specular_color_texture().is_some() {
                loader.warn(format!(
                    "{name}: KHR_materials_specular textures are ignored (factors used)"
                ));
            }
            (s.specular_factor(), Vec3::from(s.specular_color_factor()))
        }
        None => (1.0, Vec3::ONE),
    };
    let f0 = (specular_color_factor * 0.04).min(Vec3::ONE);
    let mut m = Material {
        base_color: base * (1.0 - metallic),
        ambient: GLTF_AMBIENT,
        specular_color: f0.lerp(base, metallic),
        specular_strength: specular_factor,
        shininess: roughness_to_shininess(roughness),
        ..Material::default()
    };
    if let Some(info) = pbr.base_color_texture() {
        if info.tex_coord() != 0 {
            loader.warn(format!(
                "{name}: baseColorTexture uses TEXCOORD_{}; TEXCOORD_0 used instead",
                info.tex_coord()
            ));
        }
        m.base_color_texture = Some(texture_for(loader, document, &info.texture(), true));
    }
    if let Some(normal) = material.normal_texture() {
        if normal.tex_coord() != 0 {
            loader.warn(format!(
                "{name}: normalTexture uses TEXCOORD_{}; TEXCOORD_0 used instead",
                normal.tex_coord()
            ));
        }
        m.normal_texture = Some(texture_for(loader, document, &normal.texture(), false));
        m.normal_scale = normal.scale();
    }
    if pbr.metallic_roughness_texture().is_some() {
        log::debug!(
            "{}: {name}: metallicRoughnessTexture ignored (factors used)",
            loader.label.display()
        );
    }
    m
}

fn wrap_mode(mode: gltf::texture::WrappingMode) -> WrapMode {
    match mode {
        gltf::texture::WrappingMode::ClampToEdge => WrapMode::ClampToEdge,
        gltf::texture::WrappingMode::MirroredRepeat => WrapMode::MirroredRepeat,
        gltf::texture::WrappingMode::Repeat => WrapMode::Repeat,
    }
}

fn texture_for(
    loader: &mut Loader,
    _document: &gltf::Document,
    texture: &gltf::Texture,
    srgb: bool,
) -> Texture {
    let key = (texture.index(), srgb);
    if let Some(t) = loader.textures.get(&key) {
        return t.clone();
    }
    let image = texture.source();
    let mut data = match image_data(loader, &image, srgb) {
        Ok(data) => data,
        Err(e) => {
            loader.warn(format!("{e}; using the placeholder texture"));
            placeholder_texture_data(srgb)
        }
    };
    let sampler = texture.sampler();
    data.wrap = [wrap_mode(sampler.wrap_s()), wrap_mode(sampler.wrap_t())];
    let t = Texture::new(data);
    loader.textures.insert(key, t.clone());
    t
}

fn image_data(loader: &Loader, image: &gltf::Image, srgb: bool) -> Result<TextureData, AssetError> {
    let described = |what: String| {
        format!(
            "{} image {} ({what})",
            loader.label.display(),
            image.index()
        )
    };
    match image.source() {
        gltf::image::Source::View { view, .. } => {
            let buffer = &loader.buffers[view.buffer().index()];
            let bytes = &buffer[view.offset()..view.offset() + view.length()];
            decode_texture_data(
                bytes,
                srgb,
                &described(format!("bufferView {}", view.index())),
            )
        }
        gltf::image::Source::Uri { uri, .. } => match decode_data_uri(uri) {
            Some(decoded) => {
                let bytes = decoded.map_err(|message| AssetError::Image {
                    path: PathBuf::from(described("data URI".into())),
                    message,
                })?;
                decode_texture_data(&bytes, srgb, &described("data URI".into()))
            }
            None => {
                let path = loader.resolve(uri).ok_or_else(|| AssetError::Image {
                    path: PathBuf::from(uri),
                    message: "external image, but no base folder to find it in".into(),
                })?;
                let bytes = std::fs::read(&path).map_err(|source| AssetError::Io {
                    path: path.clone(),
                    source,
                })?;
                decode_texture_data(&bytes, srgb, &path.display().to_string())
            }
        },
    }
}
