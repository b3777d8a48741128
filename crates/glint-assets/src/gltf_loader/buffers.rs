//! Buffers (GLB chunk, `data:` URI or file) and accessor bounds.

use super::Loader;
use crate::AssetError;
use crate::util::decode_data_uri;

pub(super) fn load_buffer(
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
pub(super) fn check_accessor(loader: &Loader, accessor: &gltf::Accessor) -> Result<(), AssetError> {
    let error = |message: String| AssetError::Accessor {
        path: loader.label.clone(),
        index: accessor.index(),
        message,
    };
    let count = accessor.count();
    if count == 0 {
        return Err(error("has count 0".into()));
    }
    // Without a bufferView the elements are zeros (sparse values on top, checked as they are
    // read).
    let Some(view) = accessor.view() else {
        return if accessor.sparse().is_some() {
            Ok(())
        } else {
            Err(error("has no bufferView and is not sparse".into()))
        };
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

/// What a mesh reads an accessor as.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum AccessorUse {
    Position,
    Normal,
    Tangent,
    TexCoord,
    Indices,
    /// Vertex colours (`COLOR_0`).
    Color,
    /// An animation's key times.
    KeyTimes,
    /// An animation's translations or scales.
    Vector3,
    /// An animation's rotations.
    Rotation,
    /// A skinned vertex's joint indices (`JOINTS_0`).
    Joints,
    /// Their weights (`WEIGHTS_0`).
    Weights,
    /// A skin's inverse bind matrices.
    Matrix4,
    /// A morph target's position, normal or tangent offsets (VEC3).
    MorphOffset,
    /// An animation's morph target weights (SCALAR).
    MorphWeights,
}

/// Checks that an accessor has the shape and component type its use allows (glTF 2.0, §3.7.2.1
/// and §3.7.2.1's index rules): the `gltf` crate's readers assume it, reading garbage or
/// reaching `unreachable!` otherwise.
pub(super) fn check_use(
    loader: &Loader,
    accessor: &gltf::Accessor,
    used_as: AccessorUse,
) -> Result<(), AssetError> {
    use gltf::accessor::{DataType, Dimensions};
    let (dims, ty, normalized) = (
        accessor.dimensions(),
        accessor.data_type(),
        accessor.normalized(),
    );
    // glTF 2.0 with KHR_mesh_quantization's additions (8- and 16-bit positions, normals,
    // tangents and texture coordinates).
    let small = matches!(
        ty,
        DataType::I8 | DataType::U8 | DataType::I16 | DataType::U16
    );
    let signed_normalized = matches!(ty, DataType::I8 | DataType::I16) && normalized;
    let ok = match used_as {
        AccessorUse::Position => dims == Dimensions::Vec3 && (ty == DataType::F32 || small),
        AccessorUse::Normal => {
            dims == Dimensions::Vec3 && (ty == DataType::F32 || signed_normalized)
        }
        AccessorUse::Tangent => {
            dims == Dimensions::Vec4 && (ty == DataType::F32 || signed_normalized)
        }
        AccessorUse::TexCoord => dims == Dimensions::Vec2 && (ty == DataType::F32 || small),
        AccessorUse::Indices => {
            dims == Dimensions::Scalar
                && !normalized
                && matches!(ty, DataType::U8 | DataType::U16 | DataType::U32)
        }
        AccessorUse::Color => {
            matches!(dims, Dimensions::Vec3 | Dimensions::Vec4)
                && match ty {
                    DataType::F32 => true,
                    DataType::U8 | DataType::U16 => normalized,
                    _ => false,
                }
        }
        AccessorUse::KeyTimes => dims == Dimensions::Scalar && ty == DataType::F32,
        AccessorUse::Vector3 => dims == Dimensions::Vec3 && ty == DataType::F32,
        AccessorUse::Joints => {
            dims == Dimensions::Vec4 && !normalized && matches!(ty, DataType::U8 | DataType::U16)
        }
        AccessorUse::Weights => {
            dims == Dimensions::Vec4
                && match ty {
                    DataType::F32 => true,
                    DataType::U8 | DataType::U16 => normalized,
                    _ => false,
                }
        }
        AccessorUse::Matrix4 => dims == Dimensions::Mat4 && ty == DataType::F32,
        // KHR_mesh_quantization allows normalized and plain small integers for offsets too.
        AccessorUse::MorphOffset => dims == Dimensions::Vec3 && (ty == DataType::F32 || small),
        AccessorUse::MorphWeights => {
            dims == Dimensions::Scalar
                && match ty {
                    DataType::F32 => true,
                    DataType::I8 | DataType::U8 | DataType::I16 | DataType::U16 => normalized,
                    _ => false,
                }
        }
        AccessorUse::Rotation => {
            dims == Dimensions::Vec4
                && match ty {
                    DataType::F32 => true,
                    DataType::I8 | DataType::U8 | DataType::I16 | DataType::U16 => normalized,
                    _ => false,
                }
        }
    };
    if ok {
        Ok(())
    } else {
        Err(AssetError::Accessor {
            path: loader.label.clone(),
            index: accessor.index(),
            message: format!(
                "is {dims:?} of {ty:?}{}, which is not allowed for {used_as:?}",
                if normalized { " (normalized)" } else { "" }
            ),
        })
    }
}
