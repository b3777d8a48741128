//! Glint's assets: glTF 2.0 and PNG/JPEG loading into the hecs world, MikkTSpace tangents and
//! procedural textures.
//!
//! * [`load_gltf`] / [`load_gltf_slice`]: a glTF scene into a `World` (see [`gltf_loader`]).
//! * [`load_texture`] / [`decode_texture`]: one image, with size limits.
//! * [`generate_tangents`]: MikkTSpace tangents for any [`glint_scene::MeshData`] (glTF
//!   convention, see [`tangents`]).
//! * [`procedural`]: the project's own textures and its `bumps.gltf` scene.
#![warn(missing_docs)]

pub mod environment;
mod error;
pub mod gltf_loader;
pub mod image_loader;
pub mod lut;
pub mod procedural;
pub mod tangents;
mod util;

pub use environment::{decode_environment, default_sky_map, encode_environment, load_environment};
pub use error::AssetError;
pub use gltf_loader::{
    GLTF_AMBIENT, LoadOptions, LoadedScene, SceneCounts, framing_camera, load_gltf,
    load_gltf_slice, roughness_to_shininess,
};
pub use image_loader::{
    MAX_TEXTURE_BYTES, MAX_TEXTURE_SIDE, decode_texture, decode_texture_data, load_texture,
    placeholder_texture_data,
};
pub use lut::{LutError, load_cube, lut_from_png_strip, parse_cube};
pub use tangents::{TangentReport, generate_tangents};
pub use util::base64_encode;

#[cfg(test)]
mod gltf_tests;
#[cfg(test)]
mod mutation_tests;
