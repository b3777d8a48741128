//! The one error type of this crate: every failure names the file (or `<memory>`) and what is
//! wrong with it. Loading never panics on bad input.

use std::path::PathBuf;

/// Why an asset could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum AssetError {
    /// The file (or a file it references) could not be read.
    #[error("{path}: cannot read: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The `.glb` container is malformed (bad magic, version, truncated chunks).
    #[error("{path}: malformed .glb: {message}")]
    Glb { path: PathBuf, message: String },
    /// The glTF JSON does not parse.
    #[error("{path}: glTF JSON error: {message}")]
    Json { path: PathBuf, message: String },
    /// The glTF JSON parses but breaks the schema (bad references, missing fields).
    #[error("{path}: invalid glTF: {message}")]
    Invalid { path: PathBuf, message: String },
    /// The file lists a required extension this loader does not implement.
    #[error("{path}: required extension {extension} is not supported")]
    UnsupportedExtension { path: PathBuf, extension: String },
    /// A buffer is missing, cannot be decoded or is shorter than its `byteLength`.
    #[error("{path}: buffer {index}: {message}")]
    Buffer {
        path: PathBuf,
        index: usize,
        message: String,
    },
    /// An accessor reads past its bufferView or buffer, or has an unusable layout.
    #[error("{path}: accessor {index}: {message}")]
    Accessor {
        path: PathBuf,
        index: usize,
        message: String,
    },
    /// A mesh primitive's data is inconsistent (attribute lengths, indices past the vertices).
    #[error("{path}: mesh {mesh} primitive {primitive}: {message}")]
    Mesh {
        path: PathBuf,
        mesh: usize,
        primitive: usize,
        message: String,
    },
    /// An image could not be decoded.
    #[error("{path}: cannot decode image: {message}")]
    Image { path: PathBuf, message: String },
    /// An image's header claims a size over [`crate::MAX_TEXTURE_SIDE`] or
    /// [`crate::MAX_TEXTURE_BYTES`]; nothing was decoded.
    #[error(
        "{path}: image is {width}×{height}, over the limit of {max_side} px a side or {max_bytes} bytes decoded"
    )]
    ImageTooLarge {
        path: PathBuf,
        width: u32,
        height: u32,
        max_side: u32,
        max_bytes: u64,
    },
}
