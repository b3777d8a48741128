//! MikkTSpace tangent generation (via `bevy_mikktspace`) in the glTF tangent-space convention.
//!
//! # Convention
//!
//! Glint's [`MeshData`] tangents are `xyz` = tangent, `w` = handedness, and the bitangent is
//! `cross(normal, tangent.xyz) × w` (glTF and MikkTSpace agree on that formula). The normal map's
//! +X runs along the tangent and its +Y (green) along the bitangent.
//!
//! glTF's normal textures have +Y pointing "up" in the image (the spec: "+X is right and +Y is
//! up"), and glTF's UV (0, 0) is the image's top-left, so "up" is towards **decreasing v**. Tangents
//! shipped in glTF files follow that: in NormalTangentMirrorTest every supplied bitangent points
//! along −∂P/∂v (checked on all 5240 triangles). So [`generate_tangents`] runs MikkTSpace on
//! (u, 1 − v): the tangent is ∂P/∂u and the bitangent ∂P/∂(1 − v) = −∂P/∂v, matching the files.
//! (MikkTSpace on the raw (u, v) would flip every `w`.)
//!
//! Degenerate input never gives NaN: a vertex whose triangles all have zero UV area, or whose
//! normal is zero or not finite, gets a stable orthonormal basis built from its normal alone
//! (`Vec3::any_orthonormal_vector`, w = +1; a zero normal becomes +Z), and the mesh logs one
//! warning.

use bevy_mikktspace::{Geometry, TangentSpace};
use glam::{Vec2, Vec3, Vec4};
use glint_scene::MeshData;

/// What [`generate_tangents`] had to make up.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TangentReport {
    /// Vertices that got the fallback basis (degenerate UVs or a zero/non-finite normal).
    pub fallback_vertices: usize,
    /// Vertices duplicated because triangles sharing them need different tangents (a UV mirror
    /// seam welded into one vertex).
    pub split_vertices: usize,
}

struct Corners<'a> {
    mesh: &'a MeshData,
    out: Vec<Option<TangentSpace>>,
}

impl Geometry for Corners<'_> {
    fn num_faces(&self) -> usize {
        self.mesh.indices.len() / 3
    }
    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }
    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.mesh.positions[self.mesh.indices[face * 3 + vert] as usize].to_array()
    }
    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        let n = self.mesh.normals[self.mesh.indices[face * 3 + vert] as usize];
        safe_normal(n).to_array()
    }
    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        let uv = self.mesh.uvs[self.mesh.indices[face * 3 + vert] as usize];
        // glTF convention: the bitangent points towards decreasing v (see the module docs).
        [uv.x, 1.0 - uv.y]
    }
    fn set_tangent(&mut self, tangent_space: Option<TangentSpace>, face: usize, vert: usize) {
        self.out[face * 3 + vert] = tangent_space;
    }
}

fn safe_normal(n: Vec3) -> Vec3 {
    if n.is_finite() {
        n.normalize_or(Vec3::Z)
    } else {
        Vec3::Z
    }
}

/// The stable fallback frame for a normal: any orthonormal tangent, w = +1.
pub fn fallback_tangent(normal: Vec3) -> Vec4 {
    safe_normal(normal).any_orthonormal_vector().extend(1.0)
}

/// Fills `mesh.tangents` with MikkTSpace tangents (glTF convention, see the module docs),
/// replacing any there. Missing or short `uvs`/`normals` are treated as zeros/fallbacks; where
/// triangles sharing one vertex need different tangents the vertex is split, so `positions`,
/// `normals`, `uvs` and `indices` may grow. Logs one warning when any vertex needs the fallback
/// basis. Never produces NaN.
pub fn generate_tangents(mesh: &mut MeshData) -> TangentReport {
    let n = mesh.positions.len();
    mesh.normals.resize(n, Vec3::ZERO);
    mesh.uvs.resize(n, Vec2::ZERO);
    mesh.indices.truncate(mesh.indices.len() / 3 * 3);
    let mut report = TangentReport::default();
    if mesh.indices.iter().any(|&i| i as usize >= n) {
        // Not a valid mesh; give every vertex a fallback rather than index out of bounds.
        mesh.tangents = mesh
            .normals
            .iter()
            .map(|&nn| fallback_tangent(nn))
            .collect();
        report.fallback_vertices = n;
        log::warn!("generate_tangents: indices past the vertex count; fallback tangents used");
        return report;
    }

    // Which vertices have at least one triangle with a usable UV area and a usable normal.
    let mut good_uv = vec![false; n];
    for tri in mesh.indices.chunks_exact(3) {
        let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| i as usize);
        let (d1, d2) = (mesh.uvs[b] - mesh.uvs[a], mesh.uvs[c] - mesh.uvs[a]);
        let area = d1.perp_dot(d2);
        let scale = d1.length_squared().max(d2.length_squared());
        if area.is_finite() && area.abs() > 1e-7 * scale && scale > 1e-20 {
            for v in [a, b, c] {
                good_uv[v] = true;
            }
        }
    }

    let mut corners = Corners {
        mesh,
        out: vec![None; mesh.indices.len()],
    };
    // The error type has no variants: generation cannot fail.
    let _ = bevy_mikktspace::generate_tangents(&mut corners);
    let results = corners.out;

    let mut tangents: Vec<Option<Vec4>> = vec![None; n];
    // Per original vertex: the alternative copies made for conflicting tangents.
    let mut copies: Vec<Vec<(Vec4, u32)>> = vec![Vec::new(); n];
    for (corner, ts) in results.into_iter().enumerate() {
        let v = mesh.indices[corner] as usize;
        let normal = mesh.normals[v];
        let usable = good_uv[v] && normal.is_finite() && normal.length_squared() > 1e-12;
        let t = ts.filter(|_| usable).and_then(|ts| {
            let e = ts.tangent_encoded();
            let nn = safe_normal(normal);
            let t = Vec3::new(e[0], e[1], e[2]);
            let t = t - nn * nn.dot(t);
            let w = if e[3] < 0.0 { -1.0 } else { 1.0 };
            (t.is_finite() && t.length_squared() > 1e-12).then(|| t.normalize().extend(w))
        });
        let t = match t {
            Some(t) => t,
            None => {
                if tangents[v].is_none() {
                    report.fallback_vertices += 1;
                }
                tangents[v].unwrap_or_else(|| fallback_tangent(normal))
            }
        };
        match tangents[v] {
            None => tangents[v] = Some(t),
            Some(existing) if compatible(existing, t) => {}
            Some(_) => {
                let index = match copies[v].iter().find(|(c, _)| compatible(*c, t)) {
                    Some(&(_, index)) => index,
                    None => {
                        let index = mesh.positions.len() as u32;
                        mesh.positions.push(mesh.positions[v]);
                        mesh.normals.push(mesh.normals[v]);
                        mesh.uvs.push(mesh.uvs[v]);
                        // The optional streams, where the mesh has them, split with it.
                        if let Some(&uv1) = mesh.uvs1.get(v) {
                            mesh.uvs1.push(uv1);
                        }
                        if let Some(&color) = mesh.colors.get(v) {
                            mesh.colors.push(color);
                        }
                        if let Some(&joints) = mesh.joints.get(v) {
                            mesh.joints.push(joints);
                            mesh.weights.push(mesh.weights[v]);
                        }
                        for target in &mut mesh.morph_targets {
                            for stream in [
                                &mut target.positions,
                                &mut target.normals,
                                &mut target.tangents,
                            ] {
                                if let Some(&d) = stream.get(v) {
                                    stream.push(d);
                                }
                            }
                        }
                        tangents.push(Some(t));
                        copies[v].push((t, index));
                        report.split_vertices += 1;
                        index
                    }
                };
                mesh.indices[corner] = index;
            }
        }
    }
    // Vertices no triangle uses still need a tangent.
    mesh.tangents = tangents
        .into_iter()
        .zip(&mesh.normals)
        .map(|(t, &nn)| t.unwrap_or_else(|| fallback_tangent(nn)))
        .collect();
    if report.fallback_vertices > 0 {
        log::warn!(
            "generate_tangents: {} of {} vertices have degenerate UVs or normals; used a fallback basis from the normal",
            report.fallback_vertices,
            n
        );
    }
    report
}

fn compatible(a: Vec4, b: Vec4) -> bool {
    a.w == b.w && a.truncate().dot(b.truncate()) > 0.999
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad(uvs: [Vec2; 4]) -> MeshData {
        // A unit quad in the XY plane facing +Z, CCW: 0 (0,1) TL, 1 (0,0) BL, 2 (1,0) BR, 3 (1,1) TR.
        MeshData {
            positions: vec![
                Vec3::new(0.0, 1.0, 0.0),
                Vec3::new(0.0, 0.0, 0.0),
                Vec3::new(1.0, 0.0, 0.0),
                Vec3::new(1.0, 1.0, 0.0),
            ],
            normals: vec![Vec3::Z; 4],
            uvs: uvs.to_vec(),
            tangents: vec![],
            indices: vec![0, 1, 2, 0, 2, 3],
            ..MeshData::default()
        }
    }

    fn check_finite_orthonormal(mesh: &MeshData) {
        mesh.validate().unwrap();
        for (n, t) in mesh.normals.iter().zip(&mesh.tangents) {
            assert!(t.is_finite(), "NaN tangent {t}");
            assert!(t.w == 1.0 || t.w == -1.0);
            assert!((t.truncate().length() - 1.0).abs() < 1e-4);
            assert!(safe_normal(*n).dot(t.truncate()).abs() < 1e-4);
        }
    }

    #[test]
    fn standard_gltf_quad_has_w_plus_one_and_bitangent_up_the_image() {
        // glTF UVs: top-left of the quad is (0,0), v grows downwards (−Y).
        let mut m = quad([
            Vec2::new(0.0, 0.0),
            Vec2::new(0.0, 1.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(1.0, 0.0),
        ]);
        let r = generate_tangents(&mut m);
        assert_eq!(r, TangentReport::default());
        check_finite_orthonormal(&m);
        for t in &m.tangents {
            assert!(
                t.truncate().dot(Vec3::X) > 0.999,
                "tangent along +u = +X: {t}"
            );
            assert_eq!(t.w, 1.0);
            let bitangent = Vec3::Z.cross(t.truncate()) * t.w;
            assert!(
                bitangent.dot(Vec3::Y) > 0.999,
                "bitangent = image up = −v = +Y"
            );
        }
    }

    #[test]
    fn mirrored_uvs_flip_handedness() {
        // Two quads side by side sharing the middle edge's vertices; the right one's U is
        // mirrored (u runs back from 1 to 0), as in a symmetric model's UV layout.
        let mut m = MeshData::default();
        let mut push = |p: Vec3, uv: Vec2| {
            m.positions.push(p);
            m.normals.push(Vec3::Z);
            m.uvs.push(uv);
        };
        // Columns x = 0, 1, 2; rows y = 1 (v = 0) and y = 0 (v = 1). u: 0, 1, 0 (mirror at x = 1).
        for (x, u) in [(0.0, 0.0), (1.0, 1.0), (2.0, 0.0)] {
            push(Vec3::new(x, 1.0, 0.0), Vec2::new(u, 0.0));
            push(Vec3::new(x, 0.0, 0.0), Vec2::new(u, 1.0));
        }
        // Vertex 2k = top of column k, 2k+1 = bottom.
        m.indices = vec![0, 1, 3, 0, 3, 2, 2, 3, 5, 2, 5, 4];
        // The optional streams, each vertex's own value, split with their vertices.
        m.uvs1 = m.uvs.iter().map(|uv| *uv * 2.0).collect();
        m.colors = m.positions.iter().map(|p| p.extend(1.0)).collect();
        m.joints = (0..6).map(|i| [i as u16, 0, 0, 0]).collect();
        m.weights = vec![glam::Vec4::X; 6];
        m.morph_targets = vec![glint_scene::MorphTarget {
            positions: m.positions.iter().map(|p| *p * 0.5).collect(),
            ..Default::default()
        }];
        let r = generate_tangents(&mut m);
        check_finite_orthonormal(&m);
        m.validate().unwrap();
        for (i, p) in m.positions.iter().enumerate() {
            let original = [0, 1, 2, 3, 4, 5]
                .into_iter()
                .find(|&k| m.positions[k] == *p)
                .unwrap();
            assert_eq!(m.uvs1[i], m.uvs1[original]);
            assert_eq!(m.colors[i], p.extend(1.0));
            assert_eq!(m.joints[i], [original as u16, 0, 0, 0]);
            assert_eq!(m.morph_targets[0].positions[i], *p * 0.5);
        }
        assert_eq!(r.fallback_vertices, 0);
        assert!(r.split_vertices >= 2, "the seam vertices are split: {r:?}");
        for (face, tri) in m.indices.chunks(3).enumerate() {
            for &i in tri {
                let t = m.tangents[i as usize];
                if face < 2 {
                    assert_eq!(t.w, 1.0, "left quad");
                    assert!(t.truncate().dot(Vec3::X) > 0.99);
                } else {
                    assert_eq!(t.w, -1.0, "mirrored quad flips w");
                    assert!(t.truncate().dot(Vec3::NEG_X) > 0.99);
                }
                // Either way the bitangent points image-up (+Y here).
                assert!((Vec3::Z.cross(t.truncate()) * t.w).dot(Vec3::Y) > 0.99);
            }
        }
    }

    #[test]
    fn degenerate_uvs_and_zero_normals_fall_back_without_nan() {
        let mut m = quad([Vec2::splat(0.5); 4]);
        let r = generate_tangents(&mut m);
        assert_eq!(r.fallback_vertices, 4);
        check_finite_orthonormal(&m);

        let mut m = quad([
            Vec2::new(0.0, 0.0),
            Vec2::new(0.0, 1.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(1.0, 0.0),
        ]);
        m.normals = vec![Vec3::ZERO, Vec3::Z, Vec3::new(f32::NAN, 0.0, 0.0), Vec3::Z];
        let r = generate_tangents(&mut m);
        assert_eq!(r.fallback_vertices, 2);
        assert!(m.tangents.iter().all(|t| t.is_finite()));

        // Zero-area UV triangles next to good ones borrow nothing bad either.
        let mut m = MeshData::cube();
        for uv in m.uvs.iter_mut().take(4) {
            *uv = Vec2::ZERO;
        }
        generate_tangents(&mut m);
        check_finite_orthonormal(&m);
    }

    #[test]
    fn works_on_builtin_meshes() {
        for mut m in [
            MeshData::uv_sphere(1.0, 16, 8),
            MeshData::plane(2.0, 3),
            MeshData::cube(),
        ] {
            let before = m.clone();
            generate_tangents(&mut m);
            check_finite_orthonormal(&m);
            // Same tangent direction as the built-in frames (their w uses the opposite V sign).
            for (i, t) in m.tangents.iter().enumerate().take(before.positions.len()) {
                if before.positions[i].y.abs() < 0.99 {
                    assert!(t.truncate().dot(before.tangents[i].truncate()) > 0.9);
                }
            }
        }
    }
}
