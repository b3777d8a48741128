//! Mesh primitives: attributes and indices into [`MeshData`], with repaired normals and tangents.

use glam::{Vec2, Vec3, Vec4};
use glint_scene::{MAX_MORPH_TARGETS, Material, Mesh, MeshData, MorphTarget};

use super::Loader;
use super::accessors::{components, read_f32, read_u32};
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
        (gltf::Semantic::Joints(0), AccessorUse::Joints),
        (gltf::Semantic::Weights(0), AccessorUse::Weights),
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

    // Read by the loader's own reader: any component type (KHR_mesh_quantization), sparse
    // accessors too; the checks above hold for every offset it reads.
    let floats =
        |loader: &Loader, semantic: gltf::Semantic| -> Result<Option<Vec<f32>>, AssetError> {
            match primitive.get(&semantic) {
                Some(a) => read_f32(loader, &a)
                    .map(Some)
                    .map_err(|e| mesh_error(loader, format!("{semantic:?}: {e}"))),
                None => Ok(None),
            }
        };
    let vec3 = |v: Vec<f32>| v.chunks_exact(3).map(Vec3::from_slice).collect::<Vec<_>>();
    let vec2 = |v: Vec<f32>| v.chunks_exact(2).map(Vec2::from_slice).collect::<Vec<_>>();
    let positions: Vec<Vec3> = floats(loader, gltf::Semantic::Positions)?
        .map(vec3)
        .unwrap_or_default();
    let normals: Option<Vec<Vec3>> = floats(loader, gltf::Semantic::Normals)?.map(vec3);
    let uvs: Option<Vec<Vec2>> = floats(loader, gltf::Semantic::TexCoords(0))?.map(vec2);
    let uvs1: Vec<Vec2> = floats(loader, gltf::Semantic::TexCoords(1))?
        .map(vec2)
        .unwrap_or_default();
    // RGB or RGBA, clamped to [0, 1] (alpha 1 where absent).
    let colors: Vec<Vec4> = match primitive.get(&gltf::Semantic::Colors(0)) {
        Some(a) => {
            let n = components(a.dimensions());
            read_f32(loader, &a)
                .map_err(|e| mesh_error(loader, format!("COLOR_0: {e}")))?
                .chunks_exact(n)
                .map(|c| {
                    let alpha = c.get(3).copied().unwrap_or(1.0);
                    Vec4::new(c[0], c[1], c[2], alpha).clamp(Vec4::ZERO, Vec4::ONE)
                })
                .collect()
        }
        None => Vec::new(),
    };
    let what = format!("mesh {mi} primitive {pi}");
    let (joints, weights) = skin_streams(loader, primitive, n, &what)
        .map_err(|e| mesh_error(loader, e))?
        .unwrap_or_default();
    let tangents: Option<Vec<Vec4>> = floats(loader, gltf::Semantic::Tangents)?
        .map(|v| v.chunks_exact(4).map(Vec4::from_slice).collect());
    let indices: Vec<u32> = match primitive.indices() {
        Some(a) => read_u32(loader, &a).map_err(|e| mesh_error(loader, format!("indices: {e}")))?,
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

    let morph_targets =
        morph_targets(loader, primitive, n, &what).map_err(|e| mesh_error(loader, e))?;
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
        joints,
        weights,
        morph_targets,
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

/// The primitive's morph targets (at most [`MAX_MORPH_TARGETS`]; the rest are dropped with a
/// warning): each stream checked (VEC3, one per vertex) before it is read, sparse ones too.
fn morph_targets(
    loader: &mut Loader,
    primitive: &gltf::Primitive,
    n: usize,
    what: &str,
) -> Result<Vec<MorphTarget>, String> {
    let count = primitive.morph_targets().len();
    if count > MAX_MORPH_TARGETS {
        loader.warn(format!(
            "{what} has {count} morph targets; only the first {MAX_MORPH_TARGETS} are used"
        ));
    }
    let mut targets = Vec::new();
    for (t, target) in primitive
        .morph_targets()
        .take(MAX_MORPH_TARGETS)
        .enumerate()
    {
        let stream = |accessor: Option<gltf::Accessor>, name: &str| -> Result<Vec<Vec3>, String> {
            let Some(a) = accessor else {
                return Ok(Vec::new());
            };
            check_accessor(loader, &a).map_err(|e| e.to_string())?;
            check_use(loader, &a, AccessorUse::MorphOffset).map_err(|e| e.to_string())?;
            if a.count() != n {
                return Err(format!(
                    "morph target {t} {name} has {} elements for {n} vertices",
                    a.count()
                ));
            }
            let values =
                read_f32(loader, &a).map_err(|e| format!("morph target {t} {name}: {e}"))?;
            let offsets: Vec<Vec3> = values.chunks_exact(3).map(Vec3::from_slice).collect();
            if offsets.len() != n || !offsets.iter().all(|d| d.is_finite()) {
                return Err(format!("morph target {t} {name} is not {n} finite offsets"));
            }
            Ok(offsets)
        };
        let positions = stream(target.positions(), "POSITION")?;
        let normals = stream(target.normals(), "NORMAL")?;
        let tangents = stream(target.tangents(), "TANGENT")?;
        targets.push(MorphTarget {
            positions,
            normals,
            tangents,
        });
    }
    Ok(targets)
}

/// `JOINTS_0` and `WEIGHTS_0` (both or neither), the weights normalised to sum 1 and the
/// joints of zero weight set to 0 (so that only real influences count against the skin's
/// size). A vertex of no usable weight follows its first joint alone.
#[allow(clippy::type_complexity)]
fn skin_streams(
    loader: &mut Loader,
    primitive: &gltf::Primitive,
    n: usize,
    what: &str,
) -> Result<Option<(Vec<[u16; 4]>, Vec<Vec4>)>, String> {
    let joints = primitive.get(&gltf::Semantic::Joints(0));
    let weights = primitive.get(&gltf::Semantic::Weights(0));
    let (joints, weights) = match (joints, weights) {
        (Some(j), Some(w)) => (j, w),
        (None, None) => return Ok(None),
        _ => return Err("JOINTS_0 without WEIGHTS_0 or the other way round".into()),
    };
    if primitive.get(&gltf::Semantic::Joints(1)).is_some() {
        loader.warn(format!(
            "{what} has more than four joints per vertex; only JOINTS_0 and WEIGHTS_0 are used"
        ));
    }
    let joint_values = read_f32(loader, &joints).map_err(|e| format!("JOINTS_0: {e}"))?;
    let weight_values = read_f32(loader, &weights).map_err(|e| format!("WEIGHTS_0: {e}"))?;
    if joint_values.len() != n * 4 || weight_values.len() != n * 4 {
        return Err(format!(
            "read {} joint and {} weight values, expected {} of each",
            joint_values.len(),
            weight_values.len(),
            n * 4
        ));
    }
    let mut repaired = 0;
    let mut out_joints = Vec::with_capacity(n);
    let mut out_weights = Vec::with_capacity(n);
    for (j, w) in joint_values
        .chunks_exact(4)
        .zip(weight_values.chunks_exact(4))
    {
        // Integers of at most 16 bits: exact in f32.
        let mut joints = [j[0], j[1], j[2], j[3]].map(|x| x as u16);
        let mut weights = Vec4::from_slice(w);
        if !weights.is_finite() || weights.min_element() < 0.0 {
            weights = weights.max(Vec4::ZERO);
            weights = Vec4::select(weights.cmplt(Vec4::INFINITY), weights, Vec4::ZERO);
            repaired += 1;
        }
        let sum = weights.element_sum();
        if sum > 0.0 {
            weights /= sum;
        } else {
            weights = Vec4::X;
            repaired += 1;
        }
        for k in 0..4 {
            if weights[k] == 0.0 {
                joints[k] = 0;
            }
        }
        out_joints.push(joints);
        out_weights.push(weights);
    }
    if repaired > 0 {
        loader.warn(format!(
            "{what}: {repaired} vertices with negative, non-finite or zero skin weights repaired"
        ));
    }
    Ok(Some((out_joints, out_weights)))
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
/// Morph targets split with them; their normal offsets are dropped (a face normal of the base
/// mesh plus an offset is no face normal of the morphed one).
pub(super) fn flat_normals(mesh: &mut MeshData, keep_tangents: bool) {
    let old = std::mem::take(mesh);
    mesh.morph_targets = old
        .morph_targets
        .iter()
        .map(|_| glint_scene::MorphTarget::default())
        .collect();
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
            mesh.joints.extend(old.joints.get(v));
            mesh.weights.extend(old.weights.get(v));
            if keep_tangents {
                mesh.tangents.push(old.tangents[v]);
            }
            for (to, from) in mesh.morph_targets.iter_mut().zip(&old.morph_targets) {
                to.positions.extend(from.positions.get(v));
                if keep_tangents {
                    to.tangents.extend(from.tangents.get(v));
                }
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
