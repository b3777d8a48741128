//! Triangle meshes: [`MeshData`] (vertex streams and indices, with a cube, a UV sphere and
//! a plane built in) and the shared [`Mesh`] handle that drawable entities carry.

use std::f32::consts::PI;
use std::fmt;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use glam::{Vec2, Vec3, Vec4};

/// Vertex and index data of a triangle mesh. Tangents carry their handedness in `w`
/// (bitangent = cross(normal, tangent.xyz) × w, as in glTF and MikkTSpace).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MeshData {
    /// Vertex positions in model space.
    pub positions: Vec<Vec3>,
    /// Vertex normals in model space, one per vertex.
    pub normals: Vec<Vec3>,
    /// Texture coordinates (glTF `TEXCOORD_0`), one per vertex; v = 0 is the image's top row.
    pub uvs: Vec<Vec2>,
    /// Model-space tangents (xyz) with the bitangent sign in `w`, one per vertex.
    pub tangents: Vec<Vec4>,
    /// Triangle list: three vertex indices per triangle, counter-clockwise seen from the front.
    pub indices: Vec<u32>,
    /// A second set of texture coordinates (glTF `TEXCOORD_1`), for the maps that ask for it;
    /// empty where the mesh has none.
    pub uvs1: Vec<Vec2>,
    /// Linear RGBA per vertex (glTF `COLOR_0`), multiplying the base colour and opacity;
    /// empty where the mesh has none.
    pub colors: Vec<Vec4>,
    /// Up to four joints per vertex (glTF `JOINTS_0`), indices into the matrices of the
    /// entity's [`Skin`](crate::Skin); empty where the mesh is not skinned.
    pub joints: Vec<[u16; 4]>,
    /// The joints' weights (glTF `WEIGHTS_0`), non-negative and summing to 1; one per vertex
    /// with `joints`, empty without.
    pub weights: Vec<Vec4>,
    /// Morph targets (glTF's): per target, offsets added to the vertices in proportion to the
    /// entity's [`MorphWeights`](crate::MorphWeights), before skinning. At most
    /// [`MAX_MORPH_TARGETS`].
    pub morph_targets: Vec<MorphTarget>,
}

/// The most morph targets a mesh may have (a mesh with more is refused by
/// [`MeshData::validate`]; the glTF loader keeps the first ones with a warning).
pub const MAX_MORPH_TARGETS: usize = 64;

/// One morph target: per-vertex offsets of the position, normal and tangent (glTF `POSITION`,
/// `NORMAL`, `TANGENT` of a target). Each stream is empty (no offset) or one per vertex.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MorphTarget {
    /// Position offsets in model space.
    pub positions: Vec<Vec3>,
    /// Normal offsets (the blended normal is renormalised).
    pub normals: Vec<Vec3>,
    /// Tangent offsets (xyz; the handedness stays the base tangent's).
    pub tangents: Vec<Vec3>,
}

impl MorphTarget {
    /// The longest position offset (0 for none): how far the target can move a vertex at
    /// weight 1.
    pub fn reach(&self) -> f32 {
        self.positions
            .iter()
            .map(|d| d.length())
            .fold(0.0, f32::max)
    }
}

/// What is wrong with a [`MeshData`] that the renderer refuses to upload.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum MeshError {
    /// A per-vertex stream whose length is not the vertex count.
    AttributeLength {
        /// The stream's field name (`"normals"`, `"uvs"`, …).
        attribute: &'static str,
        /// The stream's length.
        len: usize,
        /// The vertex count (the length of `positions`).
        vertices: usize,
    },
    /// The index count, which is not a multiple of 3.
    IndexCount(usize),
    /// An index at or past the vertex count.
    IndexOutOfRange {
        /// The first such index.
        index: u32,
        /// The vertex count.
        vertices: usize,
    },
    /// The index of the first vertex with a NaN or infinite position.
    NonFinitePosition(usize),
    /// Joints without weights or weights without joints.
    SkinStreams {
        /// The length of `joints`.
        joints: usize,
        /// The length of `weights`.
        weights: usize,
    },
    /// A vertex's weights are negative, non-finite or all zero.
    BadWeights(usize),
    /// More morph targets than [`MAX_MORPH_TARGETS`].
    TooManyMorphTargets(usize),
    /// A morph target's stream whose length is neither 0 nor the vertex count, or that holds a
    /// non-finite offset.
    BadMorphTarget {
        /// The target's index.
        target: usize,
        /// The stream (`"positions"`, `"normals"` or `"tangents"`).
        attribute: &'static str,
    },
}

impl fmt::Display for MeshError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::AttributeLength {
                attribute,
                len,
                vertices,
            } => write!(f, "{attribute} has {len} entries for {vertices} vertices"),
            Self::IndexCount(n) => write!(f, "{n} indices is not a whole number of triangles"),
            Self::IndexOutOfRange { index, vertices } => {
                write!(f, "index {index} is past the vertex count {vertices}")
            }
            Self::NonFinitePosition(i) => write!(f, "vertex {i} has a non-finite position"),
            Self::SkinStreams { joints, weights } => write!(
                f,
                "{joints} joint sets and {weights} weight sets (a skinned mesh needs both)"
            ),
            Self::BadWeights(i) => write!(
                f,
                "vertex {i}'s skin weights are negative, non-finite or all zero"
            ),
            Self::TooManyMorphTargets(n) => write!(
                f,
                "{n} morph targets, more than the {MAX_MORPH_TARGETS} a mesh may have"
            ),
            Self::BadMorphTarget { target, attribute } => write!(
                f,
                "morph target {target}'s {attribute} are not one finite offset per vertex"
            ),
        }
    }
}

impl std::error::Error for MeshError {}

impl MeshData {
    /// Number of vertices (the length of `positions`).
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// Number of triangles: the index count / 3, rounded down.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Checks the invariants the renderer relies on; a mesh that fails is skipped with a log line.
    pub fn validate(&self) -> Result<(), MeshError> {
        let vertices = self.positions.len();
        for (attribute, len) in [
            ("normals", self.normals.len()),
            ("uvs", self.uvs.len()),
            ("tangents", self.tangents.len()),
        ] {
            if len != vertices {
                return Err(MeshError::AttributeLength {
                    attribute,
                    len,
                    vertices,
                });
            }
        }
        // The optional streams: absent, or one per vertex.
        for (attribute, len) in [
            ("uvs1", self.uvs1.len()),
            ("colors", self.colors.len()),
            ("joints", self.joints.len()),
            ("weights", self.weights.len()),
        ] {
            if len != 0 && len != vertices {
                return Err(MeshError::AttributeLength {
                    attribute,
                    len,
                    vertices,
                });
            }
        }
        if !self.indices.len().is_multiple_of(3) {
            return Err(MeshError::IndexCount(self.indices.len()));
        }
        if let Some(&index) = self.indices.iter().find(|&&i| i as usize >= vertices) {
            return Err(MeshError::IndexOutOfRange { index, vertices });
        }
        if let Some(i) = self.positions.iter().position(|p| !p.is_finite()) {
            return Err(MeshError::NonFinitePosition(i));
        }
        if self.joints.len() != self.weights.len() {
            return Err(MeshError::SkinStreams {
                joints: self.joints.len(),
                weights: self.weights.len(),
            });
        }
        let bad = |w: &Vec4| !w.is_finite() || w.min_element() < 0.0 || w.element_sum() <= 0.0;
        if let Some(i) = self.weights.iter().position(bad) {
            return Err(MeshError::BadWeights(i));
        }
        if self.morph_targets.len() > MAX_MORPH_TARGETS {
            return Err(MeshError::TooManyMorphTargets(self.morph_targets.len()));
        }
        for (target, t) in self.morph_targets.iter().enumerate() {
            for (attribute, stream) in [
                ("positions", &t.positions),
                ("normals", &t.normals),
                ("tangents", &t.tangents),
            ] {
                let fits = stream.is_empty() || stream.len() == vertices;
                if !fits || !stream.iter().all(|d| d.is_finite()) {
                    return Err(MeshError::BadMorphTarget { target, attribute });
                }
            }
        }
        Ok(())
    }

    /// Whether the mesh has a second UV set or vertex colours (the lit pass then reads a
    /// second vertex stream).
    pub fn has_extra_stream(&self) -> bool {
        !self.uvs1.is_empty() || !self.colors.is_empty()
    }

    /// Whether the mesh has morph targets (it follows its entity's
    /// [`MorphWeights`](crate::MorphWeights)).
    pub fn is_morphed(&self) -> bool {
        !self.morph_targets.is_empty()
    }

    /// Whether the mesh has joints and weights (it follows a [`Skin`](crate::Skin) where its
    /// entity has one).
    pub fn is_skinned(&self) -> bool {
        !self.joints.is_empty()
    }

    /// Axis-aligned bounds of the positions, or `None` for an empty mesh.
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        let first = *self.positions.first()?;
        Some(
            self.positions
                .iter()
                .fold((first, first), |(lo, hi), &p| (lo.min(p), hi.max(p))),
        )
    }

    /// The unit cube with every vertex weighted half to joint 0 and half to joint 1 (tests).
    #[cfg(test)]
    pub(crate) fn two_joint_cube() -> Self {
        Self {
            joints: vec![[0, 1, 0, 0]; 24],
            weights: vec![glam::Vec4::new(0.5, 0.5, 0.0, 0.0); 24],
            ..Self::cube()
        }
    }

    /// A unit cube centred on the origin: 24 vertices (flat normals), 12 triangles, each face's
    /// UVs running from its top-left corner (0,0) to bottom-right (1,1), seen from outside.
    pub fn cube() -> Self {
        let mut mesh = Self::default();
        // (outward normal, the face's "up" seen from outside); right = up × normal.
        let faces = [
            (Vec3::X, Vec3::Y),
            (Vec3::NEG_X, Vec3::Y),
            (Vec3::Z, Vec3::Y),
            (Vec3::NEG_Z, Vec3::Y),
            (Vec3::Y, Vec3::NEG_Z),
            (Vec3::NEG_Y, Vec3::Z),
        ];
        for (normal, up) in faces {
            let right = up.cross(normal);
            let base = mesh.positions.len() as u32;
            for (u, v) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
                let p = normal * 0.5 + right * (u - 0.5) + up * (0.5 - v);
                mesh.push_vertex(p, normal, Vec2::new(u, v), right, -up);
            }
            // Corners 0 TL, 1 TR, 2 BR, 3 BL: counter-clockwise seen from outside.
            mesh.indices
                .extend([base, base + 3, base + 2, base, base + 2, base + 1]);
        }
        mesh
    }

    /// A UV sphere of the given radius, `segments` around and `rings` from pole to pole. The seam
    /// vertices are duplicated so UVs run 0..1; the poles' zero-area triangles are left out.
    pub fn uv_sphere(radius: f32, segments: u32, rings: u32) -> Self {
        let segments = segments.max(3);
        let rings = rings.max(2);
        let mut mesh = Self::default();
        for i in 0..=rings {
            let v = i as f32 / rings as f32;
            let theta = v * PI;
            for j in 0..=segments {
                let u = j as f32 / segments as f32;
                let phi = u * 2.0 * PI;
                let (st, ct) = theta.sin_cos();
                let (sp, cp) = phi.sin_cos();
                let normal = Vec3::new(st * sp, ct, st * cp);
                // dP/du and dP/dv directions (without the sin θ factor, so poles stay defined).
                let du = Vec3::new(cp, 0.0, -sp);
                let dv = Vec3::new(ct * sp, -st, ct * cp);
                mesh.push_vertex(normal * radius, normal, Vec2::new(u, v), du, dv);
            }
        }
        let stride = segments + 1;
        for i in 0..rings {
            for j in 0..segments {
                let tl = i * stride + j;
                let (tr, bl, br) = (tl + 1, tl + stride, tl + stride + 1);
                if i != rings - 1 {
                    mesh.indices.extend([tl, bl, br]);
                }
                if i != 0 {
                    mesh.indices.extend([tl, br, tr]);
                }
            }
        }
        mesh
    }

    /// A square of side `size` in the XZ plane facing +Y, split into `subdivisions`² quads, with
    /// UVs 0..1 (u along +X, v along +Z).
    pub fn plane(size: f32, subdivisions: u32) -> Self {
        let n = subdivisions.max(1);
        let mut mesh = Self::default();
        for i in 0..=n {
            let v = i as f32 / n as f32;
            for j in 0..=n {
                let u = j as f32 / n as f32;
                let p = Vec3::new((u - 0.5) * size, 0.0, (v - 0.5) * size);
                mesh.push_vertex(p, Vec3::Y, Vec2::new(u, v), Vec3::X, Vec3::Z);
            }
        }
        let stride = n + 1;
        for i in 0..n {
            for j in 0..n {
                let tl = i * stride + j;
                let (tr, bl, br) = (tl + 1, tl + stride, tl + stride + 1);
                mesh.indices.extend([tl, bl, br, tl, br, tr]);
            }
        }
        mesh
    }

    /// Appends a vertex whose tangent frame comes from the surface derivatives dP/du and dP/dv,
    /// in glTF's convention: the tangent runs along +u and the bitangent cross(n, t) × w points
    /// towards decreasing v (up in the image, whose row 0 is v = 0), so
    /// w = sign(dot(cross(n, dP/du), −dP/dv)).
    fn push_vertex(&mut self, position: Vec3, normal: Vec3, uv: Vec2, dp_du: Vec3, dp_dv: Vec3) {
        let tangent =
            (dp_du - normal * normal.dot(dp_du)).normalize_or(normal.any_orthonormal_vector());
        let w = if normal.cross(tangent).dot(-dp_dv) < 0.0 {
            -1.0
        } else {
            1.0
        };
        self.positions.push(position);
        self.normals.push(normal);
        self.uvs.push(uv);
        self.tangents.push(tangent.extend(w));
    }
}

static NEXT_MESH_ID: AtomicU64 = AtomicU64::new(1);

/// A shared handle to mesh data: the component on drawable entities. Cloning shares the data and
/// the GPU upload; the renderer keys its cache by [`Mesh::id`].
#[derive(Clone, Debug)]
pub struct Mesh {
    id: u64,
    data: Arc<MeshData>,
    /// One more than the largest joint index (0 for a mesh without joints).
    joints_needed: usize,
}

impl Mesh {
    /// A handle to `data` with a fresh id (clones share the id, the data and the GPU upload).
    pub fn new(data: MeshData) -> Self {
        let joints_needed = data
            .joints
            .iter()
            .flatten()
            .max()
            .map_or(0, |&j| usize::from(j) + 1);
        Self {
            id: NEXT_MESH_ID.fetch_add(1, Ordering::Relaxed),
            data: Arc::new(data),
            joints_needed,
        }
    }

    /// How many joint matrices a [`Skin`](crate::Skin) needs for this mesh: one more than its
    /// largest joint index (0 for a mesh without joints).
    pub fn joints_needed(&self) -> usize {
        self.joints_needed
    }

    /// The id the renderer keys its cache by: unique per [`Mesh::new`], shared by clones.
    pub fn id(&self) -> u64 {
        self.id
    }

    /// The vertex and index data behind the handle.
    pub fn data(&self) -> &MeshData {
        &self.data
    }
}

impl PartialEq for Mesh {
    fn eq(&self, other: &Self) -> bool {
        self.id == other.id
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every triangle's geometric normal must agree with its vertex normals (winding is CCW from
    /// outside) and every tangent frame must be orthonormal with dP/du along the tangent.
    fn check_frames(mesh: &MeshData) {
        mesh.validate().unwrap();
        for tri in mesh.indices.chunks(3) {
            let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| i as usize);
            let (pa, pb, pc) = (mesh.positions[a], mesh.positions[b], mesh.positions[c]);
            let face = (pb - pa).cross(pc - pa);
            assert!(face.length() > 1e-9, "zero-area triangle {tri:?}");
            let n = mesh.normals[a] + mesh.normals[b] + mesh.normals[c];
            assert!(face.dot(n) > 0.0, "triangle {tri:?} winds clockwise");
            // dP/du from the triangle's UVs must point along the tangent.
            let (ua, ub, uc) = (mesh.uvs[a], mesh.uvs[b], mesh.uvs[c]);
            let (e1, e2) = (pb - pa, pc - pa);
            let (d1, d2) = (ub - ua, uc - ua);
            let det = d1.x * d2.y - d2.x * d1.y;
            if det.abs() > 1e-9 && !(ua.x == 1.0 || ub.x == 1.0 || uc.x == 1.0) {
                let dpdu = (e1 * d2.y - e2 * d1.y) / det;
                let dpdv = (e2 * d1.x - e1 * d2.x) / det;
                let t = mesh.tangents[a];
                assert!(
                    dpdu.normalize().dot(t.truncate()) > 0.9,
                    "tangent off dP/du"
                );
                // glTF: the bitangent points towards decreasing v.
                let bitangent = mesh.normals[a].cross(t.truncate()) * t.w;
                assert!(bitangent.dot(dpdv) < 0.0, "handedness wrong");
            }
        }
        for (n, t) in mesh.normals.iter().zip(&mesh.tangents) {
            assert!((n.length() - 1.0).abs() < 1e-5);
            assert!((t.truncate().length() - 1.0).abs() < 1e-5);
            assert!(n.dot(t.truncate()).abs() < 1e-5);
        }
    }

    #[test]
    fn cube_is_consistent() {
        let cube = MeshData::cube();
        assert_eq!((cube.vertex_count(), cube.triangle_count()), (24, 12));
        check_frames(&cube);
        assert_eq!(cube.bounds(), Some((Vec3::splat(-0.5), Vec3::splat(0.5))));
    }

    #[test]
    fn sphere_is_consistent() {
        let sphere = MeshData::uv_sphere(2.0, 24, 12);
        check_frames(&sphere);
        for (p, n) in sphere.positions.iter().zip(&sphere.normals) {
            assert!((p.length() - 2.0).abs() < 1e-5);
            assert!(p.normalize().dot(*n) > 0.9999);
        }
    }

    #[test]
    fn plane_is_consistent() {
        let plane = MeshData::plane(4.0, 3);
        assert_eq!(plane.triangle_count(), 18);
        check_frames(&plane);
    }

    #[test]
    fn validate_reports_bad_meshes() {
        let mut mesh = MeshData::cube();
        mesh.indices[5] = 99;
        assert_eq!(
            mesh.validate(),
            Err(MeshError::IndexOutOfRange {
                index: 99,
                vertices: 24
            })
        );
        let mut mesh = MeshData::cube();
        mesh.uvs.pop();
        assert!(matches!(
            mesh.validate(),
            Err(MeshError::AttributeLength { .. })
        ));
        let mut mesh = MeshData::cube();
        mesh.positions[3].x = f32::NAN;
        assert_eq!(mesh.validate(), Err(MeshError::NonFinitePosition(3)));
        let mut mesh = MeshData::cube();
        mesh.joints = vec![[0, 1, 0, 0]; 24];
        assert!(matches!(
            mesh.validate(),
            Err(MeshError::SkinStreams { .. })
        ));
        mesh.weights = vec![Vec4::X; 24];
        assert_eq!(mesh.validate(), Ok(()));
        mesh.weights[7] = Vec4::new(1.0, -0.5, 0.0, 0.0);
        assert_eq!(mesh.validate(), Err(MeshError::BadWeights(7)));
        mesh.weights[7] = Vec4::ZERO;
        assert_eq!(mesh.validate(), Err(MeshError::BadWeights(7)));
        mesh.weights[7] = Vec4::X;
        assert_eq!(Mesh::new(mesh).joints_needed(), 2);
    }
}
