//! Mesh primitives: attributes and indices into [`MeshData`], with repaired normals and tangents.

use glam::{Vec2, Vec3, Vec4};
use glint_scene::{Material, Mesh, MeshData};

use super::Loader;
use super::buffers::{AccessorUse, check_accessor, check_use};
use super::materials::material_for;
use crate::AssetError;
use crate::tangents::generate_tangents;

pub(super) fn load_primitive(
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
    use gltf::mesh::Mode;
    let mode = primitive.mode();
    if !matches!(
        mode,
        Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan
    ) {
        loader.warn(format!(
            "mesh {mi} primitive {pi} has mode {mode:?}; only triangles are drawn, skipped"
        ));
        return Ok(None);
    }
    let Some(position_accessor) = primitive.get(&gltf::Semantic::Positions) else {
        loader.warn(format!("mesh {mi} primitive {pi} has no POSITION; skipped"));
        return Ok(None);
    };
    let mut used = vec![(position_accessor.clone(), AccessorUse::Position)];
    for (semantic, used_as) in [
        (gltf::Semantic::Normals, AccessorUse::Normal),
        (gltf::Semantic::TexCoords(0), AccessorUse::TexCoord),
        (gltf::Semantic::TexCoords(1), AccessorUse::TexCoord),
        (gltf::Semantic::Colors(0), AccessorUse::Color),
        (gltf::Semantic::Tangents, AccessorUse::Tangent),
    ] {
        used.extend(primitive.get(&semantic).map(|a| (a, used_as)));
    }
    used.extend(primitive.indices().map(|a| (a, AccessorUse::Indices)));
    for (accessor, used_as) in &used {
        check_accessor(loader, accessor)?;
        check_use(loader, accessor, *used_as)?;
    }
    let n = position_accessor.count();
    for (accessor, used_as) in &used[1..] {
        if *used_as == AccessorUse::Indices {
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
    let uvs1: Vec<Vec2> = match primitive.get(&gltf::Semantic::TexCoords(1)) {
        Some(_) => reader
            .read_tex_coords(1)
            .ok_or_else(|| mesh_error(loader, bad_type("TEXCOORD_1")))?
            .into_f32()
            .map(Vec2::from)
            .collect(),
        None => Vec::new(),
    };
    let colors: Vec<Vec4> = match primitive.get(&gltf::Semantic::Colors(0)) {
        Some(_) => reader
            .read_colors(0)
            .ok_or_else(|| mesh_error(loader, bad_type("COLOR_0")))?
            .into_rgba_f32()
            .map(|c| Vec4::from(c).clamp(Vec4::ZERO, Vec4::ONE))
            .collect(),
        None => Vec::new(),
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
    let indices = match mode {
        Mode::TriangleStrip => strip_to_list(&indices),
        Mode::TriangleFan => fan_to_list(&indices),
        _ => indices,
    };
    if indices.is_empty() {
        loader.warn(format!(
            "mesh {mi} primitive {pi} has no triangles ({mode:?}); skipped"
        ));
        return Ok(None);
    }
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
        uvs1,
        colors,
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

/// A triangle strip's triangles as a list, in the strip's winding: triangle i is
/// (v_i, v_{i+1+i%2}, v_{i+2-i%2}) (glTF 2.0, 3.7.2.1).
pub(super) fn strip_to_list(strip: &[u32]) -> Vec<u32> {
    (0..strip.len().saturating_sub(2))
        .flat_map(|i| [strip[i], strip[i + 1 + i % 2], strip[i + 2 - i % 2]])
        .collect()
}

/// A triangle fan's triangles as a list: triangle i is (v_{i+1}, v_{i+2}, v_0).
pub(super) fn fan_to_list(fan: &[u32]) -> Vec<u32> {
    (0..fan.len().saturating_sub(2))
        .flat_map(|i| [fan[i + 1], fan[i + 2], fan[0]])
        .collect()
}

/// Splits the vertices per triangle and gives each its face normal (a zero-area face gets +Z).
pub(super) fn flat_normals(mesh: &mut MeshData, keep_tangents: bool) {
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
            mesh.uvs1.extend(old.uvs1.get(v));
            mesh.colors.extend(old.colors.get(v));
            if keep_tangents {
                mesh.tangents.push(old.tangents[v]);
            }
        }
    }
}

/// Normalises the normals; zero or non-finite ones get the sum of their triangles' face normals
/// (or +Z). Returns how many were replaced.
pub(super) fn repair_normals(mesh: &mut MeshData) -> usize {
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
pub(super) fn repair_tangents(mesh: &mut MeshData) -> usize {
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
