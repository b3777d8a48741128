//! The loader's own accessor reader: any component type (so `KHR_mesh_quantization`'s 8- and
//! 16-bit attributes), normalised or not, strided or tight, with sparse substitution. Every
//! offset is checked before it is read (`check_accessor` checks the views, this the sparse
//! indices), so no file can make it read out of bounds or panic.

use gltf::accessor::{DataType, Dimensions};

use super::Loader;

/// Components per element.
pub(super) fn components(dims: Dimensions) -> usize {
    match dims {
        Dimensions::Scalar => 1,
        Dimensions::Vec2 => 2,
        Dimensions::Vec3 => 3,
        Dimensions::Vec4 => 4,
        Dimensions::Mat2 => 4,
        Dimensions::Mat3 => 9,
        Dimensions::Mat4 => 16,
    }
}

fn component_size(ty: DataType) -> usize {
    match ty {
        DataType::I8 | DataType::U8 => 1,
        DataType::I16 | DataType::U16 => 2,
        DataType::U32 | DataType::F32 => 4,
    }
}

/// Component `bytes` (its size for `ty`) as f32: normalised integers as glTF 2.0 §3.11 maps
/// them (signed: max(c / max, −1)), others as their value.
fn component(bytes: &[u8], ty: DataType, normalized: bool) -> f32 {
    let le2 = || [bytes[0], bytes[1]];
    let le4 = || [bytes[0], bytes[1], bytes[2], bytes[3]];
    match (ty, normalized) {
        (DataType::F32, _) => f32::from_le_bytes(le4()),
        (DataType::I8, true) => (bytes[0] as i8 as f32 / 127.0).max(-1.0),
        (DataType::U8, true) => bytes[0] as f32 / 255.0,
        (DataType::I16, true) => (i16::from_le_bytes(le2()) as f32 / 32767.0).max(-1.0),
        (DataType::U16, true) => u16::from_le_bytes(le2()) as f32 / 65535.0,
        (DataType::U32, true) => u32::from_le_bytes(le4()) as f32 / u32::MAX as f32,
        (DataType::I8, false) => bytes[0] as i8 as f32,
        (DataType::U8, false) => bytes[0] as f32,
        (DataType::I16, false) => i16::from_le_bytes(le2()) as f32,
        (DataType::U16, false) => u16::from_le_bytes(le2()) as f32,
        (DataType::U32, false) => u32::from_le_bytes(le4()) as f32,
    }
}

/// The bytes of `count` elements of `elem` bytes from `offset` of `view`, `stride` apart, or
/// why not (the checks `check_accessor` made, repeated for the sparse views).
fn elements<'a>(
    loader: &'a Loader,
    view: &gltf::buffer::View,
    offset: usize,
    elem: usize,
    stride: usize,
    count: usize,
) -> Result<impl Iterator<Item = &'a [u8]> + 'a, String> {
    let buffer = loader
        .buffers
        .get(view.buffer().index())
        .ok_or("its buffer is missing")?;
    let start = view.offset();
    let end = start
        .checked_add(view.length())
        .filter(|&e| e <= buffer.len())
        .ok_or("its bufferView is past its buffer")?;
    let bytes = &buffer[start..end];
    let last = count
        .checked_sub(1)
        .map_or(Some(0), |n| n.checked_mul(stride))
        .and_then(|n| n.checked_add(elem))
        .and_then(|n| n.checked_add(offset));
    if count > 0 && last.is_none_or(|l| l > bytes.len()) {
        return Err(format!(
            "{count} elements of {elem} bytes (stride {stride}) from offset {offset} run past its bufferView ({} bytes)",
            bytes.len()
        ));
    }
    Ok((0..count).map(move |i| &bytes[offset + i * stride..offset + i * stride + elem]))
}

/// Calls `f(index, bytes)` for each of `accessor`'s `elem`-byte elements: the base view's in
/// order, then the sparse values over them.
fn each_element(
    loader: &Loader,
    accessor: &gltf::Accessor,
    elem: usize,
    mut f: impl FnMut(usize, &[u8]),
) -> Result<(), String> {
    let count = accessor.count();
    if let Some(view) = accessor.view() {
        let stride = view.stride().unwrap_or(elem);
        for (i, e) in elements(loader, &view, accessor.offset(), elem, stride, count)?.enumerate() {
            f(i, e);
        }
    }
    if let Some(sparse) = accessor.sparse() {
        let indices = sparse_indices(loader, &sparse, count)?;
        let values = sparse.values();
        let at = elements(
            loader,
            &values.view(),
            values.offset(),
            elem,
            elem,
            indices.len(),
        )?;
        for (&i, e) in indices.iter().zip(at) {
            f(i, e);
        }
    }
    Ok(())
}

/// Every component of `accessor` as f32, element after element, sparse values substituted.
pub(super) fn read_f32(loader: &Loader, accessor: &gltf::Accessor) -> Result<Vec<f32>, String> {
    let (ty, normalized) = (accessor.data_type(), accessor.normalized());
    let n = components(accessor.dimensions());
    let size = component_size(ty);
    let len = accessor
        .count()
        .checked_mul(n)
        .ok_or("its count overflows")?;
    let mut out = vec![0.0f32; len];
    each_element(loader, accessor, n * size, |i, e| {
        for c in 0..n {
            out[i * n + c] = component(&e[c * size..], ty, normalized);
        }
    })?;
    Ok(out)
}

/// The indices of `accessor` (u8, u16 or u32 scalars), sparse values substituted.
pub(super) fn read_u32(loader: &Loader, accessor: &gltf::Accessor) -> Result<Vec<u32>, String> {
    let ty = accessor.data_type();
    let mut out = vec![0u32; accessor.count()];
    each_element(loader, accessor, component_size(ty), |i, e| {
        out[i] = match ty {
            DataType::U8 => e[0] as u32,
            DataType::U16 => u16::from_le_bytes([e[0], e[1]]) as u32,
            _ => u32::from_le_bytes([e[0], e[1], e[2], e[3]]),
        };
    })?;
    Ok(out)
}

/// A sparse accessor's indices, each checked against the accessor's count.
fn sparse_indices(
    loader: &Loader,
    sparse: &gltf::accessor::sparse::Sparse,
    count: usize,
) -> Result<Vec<usize>, String> {
    use gltf::accessor::sparse::IndexType;
    let indices = sparse.indices();
    let size = match indices.index_type() {
        IndexType::U8 => 1,
        IndexType::U16 => 2,
        IndexType::U32 => 4,
    };
    let n = sparse.count();
    if n > count {
        return Err(format!("{n} sparse values for {count} elements"));
    }
    let read = elements(loader, &indices.view(), indices.offset(), size, size, n)?;
    read.map(|e| {
        let i = match size {
            1 => e[0] as usize,
            2 => u16::from_le_bytes([e[0], e[1]]) as usize,
            _ => u32::from_le_bytes([e[0], e[1], e[2], e[3]]) as usize,
        };
        if i < count {
            Ok(i)
        } else {
            Err(format!("sparse index {i} is past the count {count}"))
        }
    })
    .collect()
}
