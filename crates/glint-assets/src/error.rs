//! The one error type of this crate: every failure names the file (or `<memory>`) and what is
//! wrong with it. Loading never panics on bad input.

use std::path::PathBuf;

/// Why an asset could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum AssetError {
    /// The file (or a file it references) could not be read.
    #[error("{path}: cannot read: {source}")]
    Io {
        /// The path that failed: a glTF file or image read, or a procedural asset (or its folder)
        /// written.
        path: PathBuf,
        /// The underlying I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The `.glb` container is malformed (bad magic, version, truncated chunks).
    #[error("{path}: malformed .glb: {message}")]
    Glb {
        /// The glTF file, or `<memory>` for [`crate::load_gltf_slice`].
        path: PathBuf,
        /// What is wrong with the container.
        message: String,
    },
    /// The glTF JSON does not parse.
    #[error("{path}: glTF JSON error: {message}")]
    Json {
        /// The glTF file, or `<memory>` for [`crate::load_gltf_slice`].
        path: PathBuf,
        /// The JSON parser's message.
        message: String,
    },
    /// The glTF JSON parses but breaks the schema (bad references, missing fields).
    #[error("{path}: invalid glTF: {message}")]
    Invalid {
        /// The glTF file, or `<memory>` for [`crate::load_gltf_slice`].
        path: PathBuf,
        /// What breaks the schema (several validation errors are joined with `; `).
        message: String,
    },
    /// The file lists a required extension this loader does not implement.
    #[error("{path}: required extension {extension} is not supported")]
    UnsupportedExtension {
        /// The glTF file, or `<memory>` for [`crate::load_gltf_slice`].
        path: PathBuf,
        /// Name of the unsupported extension, as listed in `extensionsRequired`.
        extension: String,
    },
    /// A buffer is missing, cannot be decoded or is shorter than its `byteLength`.
    #[error("{path}: buffer {index}: {message}")]
    Buffer {
        /// The glTF file, or `<memory>` for [`crate::load_gltf_slice`].
        path: PathBuf,
        /// Index of the buffer in the glTF `buffers` array.
        index: usize,
        /// What is wrong with the buffer.
        message: String,
    },
    /// An accessor reads past its bufferView or buffer, or has an unusable layout.
    #[error("{path}: accessor {index}: {message}")]
    Accessor {
        /// The glTF file, or `<memory>` for [`crate::load_gltf_slice`].
        path: PathBuf,
        /// Index of the accessor in the glTF `accessors` array.
        index: usize,
        /// What is wrong with the accessor.
        message: String,
    },
    /// A mesh primitive's data is inconsistent (attribute lengths, indices past the vertices).
    #[error("{path}: mesh {mesh} primitive {primitive}: {message}")]
    Mesh {
        /// The glTF file, or `<memory>` for [`crate::load_gltf_slice`].
        path: PathBuf,
        /// Index of the mesh in the glTF `meshes` array.
        mesh: usize,
        /// Index of the primitive within that mesh's `primitives`.
        primitive: usize,
        /// What is inconsistent.
        message: String,
    },
    /// An image could not be decoded.
    #[error("{path}: cannot decode image: {message}")]
    Image {
        /// The image file, its URI, or a description such as `model.glb image 3 (data URI)`.
        path: PathBuf,
        /// The decoder's message.
        message: String,
    },
    /// An image's header claims a size over [`crate::MAX_TEXTURE_SIDE`] or
    /// [`crate::MAX_TEXTURE_BYTES`]; nothing was decoded.
    #[error(
        "{path}: image is {width}×{height}, over the limit of {max_side} px a side or {max_bytes} bytes decoded"
    )]
    ImageTooLarge {
        /// The image file or a description of the embedded image.
        path: PathBuf,
        /// Width claimed by the header, in pixels.
        width: u32,
        /// Height claimed by the header, in pixels.
        height: u32,
        /// The side limit in force, in pixels ([`crate::MAX_TEXTURE_SIDE`]).
        max_side: u32,
        /// The decoded-size limit in force, in bytes of RGBA8 ([`crate::MAX_TEXTURE_BYTES`]).
        max_bytes: u64,
    },
}
