//! glTF 2.0 (`.gltf` with external or `data:` buffers, and `.glb`) into a hecs [`World`].
//!
//! What is read, and how it maps onto Glint's components:
//!
//! * **Nodes**: every node of the default scene (or the first, or every root node when the file
//!   has no scene) becomes an entity of the scene graph: a `Name` (the node's, else `node N`),
//!   its local `Transform` and a `Parent` (its parent node's entity). A local `matrix` with
//!   shear, which no translation, rotation and scale can hold, is kept whole as a `LocalMatrix`
//!   beside its nearest `Transform`, so it survives exactly. A node's meshes, light and camera
//!   are entities below it (named after it, at the identity); global transforms are propagated
//!   before the load returns, and animation channels write the nodes' local transforms.
//! * **Meshes**: every primitive of mode `TRIANGLES`, `TRIANGLE_STRIP` or `TRIANGLE_FAN` (the
//!   last two converted to lists, winding kept) becomes one entity with `Transform`, `Mesh` and
//!   `Material`, a child of its node's entity (points and lines are skipped with a warning). Indices may be u8/u16/u32 or absent
//!   (0..n). A primitive without `NORMAL` gets **flat normals**: its vertices are split per
//!   triangle and each gets its face's normal. Without `TEXCOORD_0` the UVs are zero and the
//!   tangents any orthonormal frame of the normal (nothing can be mapped). Tangents
//!   come from `TANGENT` when present; otherwise they are **always generated** with MikkTSpace
//!   ([`crate::generate_tangents`]: every Glint mesh needs a tangent per vertex, and the cost is
//!   small), in the glTF convention described in [`crate::tangents`]. UVs are used as stored:
//!   glTF's (0, 0) is the image's top-left and [`TextureData`](glint_scene::TextureData) rows are top row first, so there
//!   is no V flip.
//! * **Accessors** are checked before anything reads them: within their bufferView, and of the
//!   shape and component type their use allows (POSITION and NORMAL f32 VEC3, TANGENT f32 VEC4,
//!   TEXCOORD_0/1 f32 or normalized u8/u16 VEC2, COLOR_0 f32 or normalized u8/u16 VEC3/VEC4,
//!   indices u8/u16/u32 SCALAR, animation times f32 SCALAR, translations and scales f32 VEC3,
//!   rotations f32 or normalized 8/16-bit VEC4), so no reader of the
//!   `gltf` crate reads garbage or reaches a panic; a GLB header shorter than itself is refused.
//!   `mutation_tests.rs` feeds the loader hundreds of broken files, none of which may panic it.
//! * **Materials**: see `material_from_gltf` (in `materials.rs`) and [`pbr`] for the
//!   metallic/roughness → Blinn-Phong mapping (per texel where the file has textures), alpha
//!   modes, double-sidedness, occlusion, the UV set of each map and `KHR_materials_unlit`.
//! * **Animations**: node translation, rotation and scale channels (STEP, LINEAR, CUBICSPLINE)
//!   become one `AnimationPlayer` over a `Rig` of the walked hierarchy (`animation.rs`); a
//!   channel whose accessors fail the checks is skipped with a warning.
//! * **Images**: PNG/JPEG, from a bufferView, a `data:` URI or a file next to the glTF. Missing,
//!   undecodable or oversized images become the magenta/black placeholder with a warning.
//! * **KHR_lights_punctual**: directional → [`DirectionalLight`](glint_scene::DirectionalLight) (direction = the node's −Z in
//!   world space), point → [`PointLight`](glint_scene::PointLight), spot → [`SpotLight`](glint_scene::SpotLight) (its cone angles; along the node's −Z). Intensities are
//!   taken as they are (times [`LoadOptions::light_scale`]): glTF point lights are in candela,
//!   and a candela at distance d gives I/d² lux, which is exactly Glint's `intensity / d²`
//!   falloff; directional lights are in lux, which Glint uses directly. So one Glint intensity
//!   unit is one lux at the surface.
//! * **Cameras**: perspective → [`Camera`](glint_scene::Camera) (yfov, znear, zfar or 1000 when absent), size from
//!   [`LoadOptions::size`], transform from the node (scale dropped). Orthographic is skipped.
//! * With [`LoadOptions::add_defaults`], a file without lights gets a directional light and a
//!   file without cameras gets one framing the scene's bounds.

mod accessors;
mod animation;
mod buffers;
mod materials;
mod meshes;
mod nodes;
pub mod pbr;
mod scene;

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use glam::{UVec2, Vec3};
use glint_scene::{Material, Mesh, Texture};
use hecs::{Entity, World};

use crate::AssetError;
use crate::util::percent_decode;

pub use nodes::framing_camera;
pub use pbr::roughness_to_shininess;
use scene::load;

/// Required extensions this loader implements.
pub const SUPPORTED_EXTENSIONS: &[&str] = &[
    "KHR_lights_punctual",
    "KHR_materials_specular",
    "KHR_materials_emissive_strength",
    "KHR_materials_unlit",
    "KHR_mesh_quantization",
    "KHR_texture_transform",
];

/// The `ambient` factor given to every glTF material (glTF has no ambient term).
pub const GLTF_AMBIENT: f32 = 0.1;

/// How to load a glTF file.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadOptions {
    /// Add a directional light when the file has no light, and a camera framing the scene when
    /// it has no camera (on by default, so that any file renders as loaded: a test scene that
    /// brings its own light and camera turns it off, or reads what was added from
    /// [`LoadedScene::default_light`] and [`LoadedScene::default_camera`]).
    pub add_defaults: bool,
    /// Output size given to every camera created.
    pub size: UVec2,
    /// Multiplies every light intensity read from the file.
    pub light_scale: f32,
    /// The part of a full metal's base colour kept as diffuse: it stands in for reflected
    /// surroundings where the scene has no sky ([`pbr::METAL_DIFFUSE_SHARE`] by default); a
    /// scene with an `Environment` may use 0, as a metal reflects the sky instead.
    pub metal_diffuse_share: f32,
}

impl Default for LoadOptions {
    fn default() -> Self {
        Self {
            add_defaults: true,
            size: UVec2::new(1280, 720),
            light_scale: 1.0,
            metal_diffuse_share: pbr::METAL_DIFFUSE_SHARE,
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
    /// Animation clips loaded (played by one `AnimationPlayer`).
    pub animations: usize,
    /// Skins that loaded (their meshes follow their joints).
    pub skins: usize,
}

/// What [`load_gltf`] put into the world.
#[derive(Clone, Debug, Default)]
pub struct LoadedScene {
    /// Every entity spawned, in order (meshes, lights, cameras, then defaults).
    pub entities: Vec<Entity>,
    /// The entity each glTF node became, by the node's index in the file; `None` for a node
    /// outside the loaded scene or skipped (see `warnings`). What the node holds (its meshes'
    /// primitives, its light, its camera) hangs below that entity as children. See
    /// [`LoadedScene::node`].
    pub nodes: Vec<Option<Entity>>,
    /// World-space bounds of all mesh entities, or `None` when there are none.
    pub bounds: Option<(Vec3, Vec3)>,
    /// How many meshes, primitives, materials, textures, lights, cameras, animations and skins
    /// the load created.
    pub counts: SceneCounts,
    /// The default light added (see [`LoadOptions::add_defaults`]), else `None`.
    pub default_light: Option<Entity>,
    /// The default camera added.
    pub default_camera: Option<Entity>,
    /// Everything that was approximated, skipped or replaced; each was also logged.
    pub warnings: Vec<String>,
}

impl LoadedScene {
    /// The entity glTF node `index` became, if it was loaded.
    pub fn node(&self, index: usize) -> Option<Entity> {
        self.nodes.get(index).copied().flatten()
    }
}

/// Loads a `.gltf` or `.glb` file into `world`. External buffers and images resolve relative to
/// the file's folder.
///
/// ```
/// use glint_assets::{LoadOptions, load_gltf};
/// use glint_scene::hecs::World;
/// use std::path::Path;
///
/// let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes/bumps.gltf");
/// let mut world = World::new();
/// let loaded = load_gltf(&path, &mut world, &LoadOptions::default()).expect("a valid file");
/// assert!(loaded.counts.primitives > 0);
/// let (low, high) = loaded.bounds.expect("it has meshes"); // world units, after its nodes
/// assert!(low.cmplt(high).all());
/// // The file's node 0 is an entity now, named as in the file; the defaults were added.
/// let node = loaded.node(0).expect("node 0 is in the scene");
/// assert!(world.get::<&glint_scene::Name>(node).is_ok());
/// assert!(loaded.default_light.is_some() == (loaded.counts.lights == 0));
///
/// // Without the defaults, the world holds only what the file says.
/// let mut bare = World::new();
/// let options = LoadOptions { add_defaults: false, ..LoadOptions::default() };
/// let loaded = load_gltf(&path, &mut bare, &options).expect("a valid file");
/// assert!(loaded.default_light.is_none() && loaded.default_camera.is_none());
/// ```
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

pub(super) struct Loader<'a> {
    pub(super) label: PathBuf,
    pub(super) base_dir: Option<&'a Path>,
    pub(super) buffers: Vec<Vec<u8>>,
    pub(super) warnings: Vec<String>,
    pub(super) textures: HashMap<(usize, bool), Texture>,
    /// Images decoded ahead, in parallel, by index (an error as its message).
    pub(super) images: HashMap<usize, Result<glint_scene::TextureData, String>>,
    pub(super) materials: HashMap<Option<usize>, Material>,
    pub(super) primitives: HashMap<(usize, usize), Option<(Mesh, Material)>>,
    /// `LoadOptions::metal_diffuse_share`.
    pub(super) metal_share: f32,
}

impl Loader<'_> {
    pub(super) fn warn(&mut self, message: String) {
        log::warn!("{}: {message}", self.label.display());
        self.warnings.push(message);
    }

    pub(super) fn buffer_error(&self, index: usize, message: impl Into<String>) -> AssetError {
        AssetError::Buffer {
            path: self.label.clone(),
            index,
            message: message.into(),
        }
    }

    /// Resolves a relative URI next to the glTF file.
    pub(super) fn resolve(&self, uri: &str) -> Option<PathBuf> {
        self.base_dir.map(|dir| dir.join(percent_decode(uri)))
    }
}

pub(super) fn map_gltf_error(label: &Path, error: gltf::Error) -> AssetError {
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
