//! A brute-force f64 ray caster over the snapshot's triangles: for each pixel centre, the nearest
//! front-facing triangle hit, with the normal interpolated the way the rasteriser does
//! (perspective-correct barycentrics of the transformed vertex normals).

use glam::{DMat3, DVec3};
use glint_scene::skin::blend;
use glint_scene::{AlphaMode, CameraView, HdrImage, RenderScene};
use hecs::Entity;

use crate::shading::{LightIndex, SurfacePoint, opacity, shade_visible};

/// What a ray hit.
#[derive(Clone, Copy, Debug)]
pub struct Hit {
    /// The entity of the draw hit.
    pub entity: Entity,
    /// Index of the draw hit in `RenderScene::draws`.
    pub draw: usize,
    /// Distance along the (unit) ray to the hit, in world units.
    pub t: f64,
    /// World-space hit point.
    pub position: DVec3,
    /// World-space vertex normal interpolated at the hit, not normalised; negated on a back face.
    pub normal: DVec3,
    /// First UV set interpolated at the hit.
    pub uv: glam::DVec2,
    /// The second UV set (the first where the mesh has none) and the vertex colour (white
    /// where it has none).
    pub uv1: glam::DVec2,
    /// Vertex colour (RGBA) interpolated at the hit.
    pub color: glam::DVec4,
    /// World tangent (xyz) and bitangent sign (w, including the model's mirroring).
    pub tangent: glam::DVec4,
    /// The unit normal of the triangle hit, on the side the ray came from.
    pub geometric_normal: DVec3,
}

/// A draw's mesh in world space (f64), with its bounding sphere.
pub struct WorldMesh {
    positions: Vec<DVec3>,
    normals: Vec<DVec3>,
    uvs: Vec<glam::DVec2>,
    uvs1: Vec<glam::DVec2>,
    colors: Vec<glam::DVec4>,
    tangents: Vec<glam::DVec4>,
    indices: Vec<u32>,
    centre: DVec3,
    radius: f64,
}

/// Every draw of `scene` in world space, in the order of its draws (skinned ones posed).
pub fn world_meshes(scene: &RenderScene) -> Vec<WorldMesh> {
    scene
        .draws
        .iter()
        .map(|d| {
            let data = d.mesh.data();
            // Per vertex: the model, after the vertex's blended joint matrix where skinned
            // (linear blend skinning, as the GPU does it).
            let vertex_model = |i: usize| match &d.skin {
                Some(skin) => d.model * blend(&skin.joints, data.joints[i], data.weights[i]),
                None => d.model,
            };
            let models: Vec<glam::DMat4> = match &d.skin {
                Some(_) => (0..data.vertex_count()).map(vertex_model).collect(),
                None => Vec::new(),
            };
            let model_of = |i: usize| models.get(i).unwrap_or(&d.model);
            // Morph targets first (glTF: targets, then skinning), in the model's space.
            let morphed: Vec<(DVec3, DVec3, DVec3)> = match &d.morph {
                Some(m) => (0..data.vertex_count())
                    .map(|i| glint_scene::morph::morph_vertex(data, &m.weights, i))
                    .collect(),
                None => Vec::new(),
            };
            let base = |i: usize| {
                morphed.get(i).copied().unwrap_or_else(|| {
                    let t = data
                        .tangents
                        .get(i)
                        .map_or(glam::Vec3::ZERO, |t| t.truncate());
                    (
                        data.positions[i].as_dvec3(),
                        data.normals.get(i).map_or(DVec3::ZERO, |n| n.as_dvec3()),
                        t.as_dvec3(),
                    )
                })
            };
            let positions: Vec<DVec3> = (0..data.vertex_count())
                .map(|i| model_of(i).transform_point3(base(i).0))
                .collect();
            // The GPU's normal matrix (cofactor, sign- and scale-corrected): directions match.
            let normals = (0..data.normals.len())
                .map(|i| glint_scene::normal_matrix(model_of(i)) * base(i).1)
                .collect();
            let det_sign = |i: usize| {
                if DMat3::from_mat4(*model_of(i)).determinant() < 0.0 {
                    -1.0
                } else {
                    1.0
                }
            };
            let uvs: Vec<glam::DVec2> = data.uvs.iter().map(|uv| uv.as_dvec2()).collect();
            let uvs1 = if data.uvs1.is_empty() {
                uvs.clone()
            } else {
                data.uvs1.iter().map(|uv| uv.as_dvec2()).collect()
            };
            let colors = if data.colors.is_empty() {
                vec![glam::DVec4::ONE; uvs.len()]
            } else {
                data.colors.iter().map(|c| c.as_dvec4()).collect()
            };
            let tangents = data
                .tangents
                .iter()
                .enumerate()
                .map(|(i, t)| {
                    let model3 = DMat3::from_mat4(*model_of(i));
                    (model3 * base(i).2).extend(t.w as f64 * det_sign(i))
                })
                .collect();
            let (lo, hi) = positions.iter().fold(
                (DVec3::splat(f64::MAX), DVec3::splat(f64::MIN)),
                |(lo, hi), &p| (lo.min(p), hi.max(p)),
            );
            let centre = (lo + hi) * 0.5;
            let radius = positions
                .iter()
                .map(|p| (*p - centre).length())
                .fold(0.0, f64::max);
            WorldMesh {
                positions,
                normals,
                uvs,
                uvs1,
                colors,
                tangents,
                indices: data.indices.clone(),
                centre,
                radius,
            }
        })
        .collect()
}

/// Möller–Trumbore: (t, u, v) and the determinant, whose sign tells the face (positive: counter-
/// clockwise seen from the ray); none for a degenerate triangle or a miss.
fn intersect_any(o: DVec3, d: DVec3, a: DVec3, b: DVec3, c: DVec3) -> Option<(f64, f64, f64, f64)> {
    let e1 = b - a;
    let e2 = c - a;
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det.abs() <= 1e-300 {
        return None;
    }
    let inv = 1.0 / det;
    let s = o - a;
    let u = s.dot(p) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = d.dot(q) * inv;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    Some((e2.dot(q) * inv, u, v, det))
}

/// The hits of the ray on draw `i`'s triangles ahead of it, as the GPU rasterises them: front
/// faces (back faces too where the material is double-sided, with their tangent frame flipped),
/// without the fragments an alpha mask discards.
fn hits_on<'a>(
    scene: &'a RenderScene,
    meshes: &'a [WorldMesh],
    i: usize,
    o: DVec3,
    d: DVec3,
) -> impl Iterator<Item = Hit> + 'a {
    let mesh = &meshes[i];
    let draw = &scene.draws[i];
    // Skip meshes whose bounding sphere the ray misses.
    let oc = mesh.centre - o;
    let along = oc.dot(d);
    let missed =
        oc.length_squared() - along * along > mesh.radius * mesh.radius * (1.0 + 1e-9) + 1e-12;
    let triangles = if missed { &[][..] } else { &mesh.indices[..] };
    // A mirrored model's triangles wind the other way; the GPU flips its front face.
    let mirrored = draw.model.determinant() < 0.0;
    let material = &draw.material;
    triangles.chunks_exact(3).filter_map(move |tri| {
        let [ia, ib, ic] = [tri[0], tri[1], tri[2]].map(|k| k as usize);
        let (b, c) = if mirrored { (ic, ib) } else { (ib, ic) };
        let (t, u, v, det) = intersect_any(
            o,
            d,
            mesh.positions[ia],
            mesh.positions[b],
            mesh.positions[c],
        )?;
        let front = det > 0.0;
        if t <= 0.0 || !(front || material.double_sided) {
            return None;
        }
        let w = 1.0 - u - v;
        let uv = mesh.uvs[ia] * w + mesh.uvs[b] * u + mesh.uvs[c] * v;
        let uv1 = mesh.uvs1[ia] * w + mesh.uvs1[b] * u + mesh.uvs1[c] * v;
        let color = mesh.colors[ia] * w + mesh.colors[b] * u + mesh.colors[c] * v;
        let point = SurfacePoint {
            uv,
            uv1,
            color,
            ..SurfacePoint::at_rest(material)
        };
        if let AlphaMode::Mask { .. } = material.alpha_mode
            && opacity(&point) < material.alpha_mode.cutoff() as f64
        {
            return None;
        }
        let normal = mesh.normals[ia] * w + mesh.normals[b] * u + mesh.normals[c] * v;
        let tangent = mesh.tangents[ia] * w + mesh.tangents[b] * u + mesh.tangents[c] * v;
        let facing = if front { 1.0 } else { -1.0 };
        let face = (mesh.positions[b] - mesh.positions[ia])
            .cross(mesh.positions[c] - mesh.positions[ia])
            .normalize_or_zero();
        let geometric_normal = if face.dot(d) > 0.0 { -face } else { face };
        Some(Hit {
            geometric_normal,
            entity: draw.entity,
            draw: i,
            t,
            position: o + d * t,
            normal: normal * facing,
            uv,
            uv1,
            color,
            tangent: tangent * facing,
        })
    })
}

/// The nearest hit on a surface that is not blended.
fn cast(scene: &RenderScene, meshes: &[WorldMesh], o: DVec3, d: DVec3) -> Option<Hit> {
    let mut best: Option<Hit> = None;
    for i in 0..meshes.len() {
        if scene.draws[i].material.is_blended() {
            continue;
        }
        for hit in hits_on(scene, meshes, i, o, d) {
            if best.is_none_or(|h| hit.t < h.t) {
                best = Some(hit);
            }
        }
    }
    best
}

/// The hits on blended surfaces nearer than `max_t`, farthest first (the order they blend in).
pub fn blended_hits(
    scene: &RenderScene,
    meshes: &[WorldMesh],
    o: DVec3,
    d: DVec3,
    max_t: f64,
) -> Vec<Hit> {
    let mut hits: Vec<Hit> = (0..meshes.len())
        .filter(|&i| scene.draws[i].material.is_blended())
        .flat_map(|i| hits_on(scene, meshes, i, o, d))
        .filter(|h| h.t < max_t)
        .collect();
    hits.sort_by(|a, b| b.t.total_cmp(&a.t));
    hits
}

/// Whether anything that casts shadows lies on the ray from `o` along unit `d` before `max_t`
/// (either face of a triangle, as the shadow pass draws both), past a start offset relative to
/// `o`'s magnitude.
pub fn occluded(scene: &RenderScene, meshes: &[WorldMesh], o: DVec3, d: DVec3, max_t: f64) -> bool {
    let start = 1e-7 * o.abs().max_element().max(1.0);
    meshes.iter().enumerate().any(|(i, mesh)| {
        if !scene.draws[i].casts_shadows {
            return false;
        }
        let oc = mesh.centre - o;
        let along = oc.dot(d);
        let r2 = mesh.radius * mesh.radius * (1.0 + 1e-9) + 1e-12;
        if along < -mesh.radius || oc.length_squared() - along * along > r2 {
            return false;
        }
        let material = &scene.draws[i].material;
        // A mask casts where its base map (first UV set, as the GPU's shadow pass reads it)
        // reaches the cutoff.
        let masked = matches!(material.alpha_mode, AlphaMode::Mask { .. });
        mesh.indices.chunks_exact(3).any(|tri| {
            let [ia, ib, ic] = [tri[0], tri[1], tri[2]].map(|k| k as usize);
            let [a, b, c] = [ia, ib, ic].map(|k| mesh.positions[k]);
            intersect_any(o, d, a, b, c).is_some_and(|(t, u, v, _)| {
                if !(t > start && t < max_t) {
                    return false;
                }
                if !masked {
                    return true;
                }
                let w = 1.0 - u - v;
                let point = SurfacePoint {
                    uv: mesh.uvs[ia] * w + mesh.uvs[ib] * u + mesh.uvs[ic] * v,
                    ..SurfacePoint::at_rest(material)
                };
                opacity(&point) >= material.alpha_mode.cutoff() as f64
            })
        })
    })
}

/// The distance along unit `d` from `o` to the nearest surface the depth prepass draws (any
/// face of a draw that is not blended, past a mask's cut-outs) before `max_t`, past a start
/// offset relative to `o`'s magnitude: what occludes the light from around.
pub fn nearest_surface(
    scene: &RenderScene,
    meshes: &[WorldMesh],
    o: DVec3,
    d: DVec3,
    max_t: f64,
) -> Option<f64> {
    let start = 1e-7 * o.abs().max_element().max(1.0);
    let mut best = max_t;
    let mut found = false;
    for (i, mesh) in meshes.iter().enumerate() {
        let material = &scene.draws[i].material;
        if material.is_blended() {
            continue;
        }
        let oc = mesh.centre - o;
        let along = oc.dot(d);
        let r2 = mesh.radius * mesh.radius * (1.0 + 1e-9) + 1e-12;
        if along < -mesh.radius
            || along - mesh.radius > best
            || oc.length_squared() - along * along > r2
        {
            continue;
        }
        let masked = matches!(material.alpha_mode, AlphaMode::Mask { .. });
        for tri in mesh.indices.chunks_exact(3) {
            let [ia, ib, ic] = [tri[0], tri[1], tri[2]].map(|k| k as usize);
            let [a, b, c] = [ia, ib, ic].map(|k| mesh.positions[k]);
            let Some((t, u, v, _)) = intersect_any(o, d, a, b, c) else {
                continue;
            };
            if !(t > start && t < best) {
                continue;
            }
            if masked {
                let w = 1.0 - u - v;
                let point = SurfacePoint {
                    uv: mesh.uvs[ia] * w + mesh.uvs[ib] * u + mesh.uvs[ic] * v,
                    color: mesh.colors[ia] * w + mesh.colors[ib] * u + mesh.colors[ic] * v,
                    ..SurfacePoint::at_rest(material)
                };
                if opacity(&point) < material.alpha_mode.cutoff() as f64 {
                    continue;
                }
            }
            best = t;
            found = true;
        }
    }
    found.then_some(best)
}

/// Whether the camera's depth range keeps `h`, a hit of a ray from `o`.
fn in_depth_range(camera: &CameraView, o: DVec3, h: &Hit) -> bool {
    let depth = (h.position - o).dot(camera.rotation * DVec3::NEG_Z);
    depth >= camera.camera.near as f64 && depth <= camera.camera.far as f64
}

/// The hit through each pixel centre of `camera`, rows top to bottom.
pub fn raycast(scene: &RenderScene, camera: &CameraView) -> Vec<Option<Hit>> {
    let meshes = world_meshes(scene);
    let size = camera.camera.size;
    let mut hits = Vec::with_capacity((size.x * size.y) as usize);
    for y in 0..size.y {
        for x in 0..size.x {
            let (o, d) = camera.ray(x as f64 + 0.5, y as f64 + 0.5);
            let hit = cast(scene, &meshes, o, d).filter(|h| in_depth_range(camera, o, h));
            hits.push(hit);
        }
    }
    hits
}

/// What a pixel `i` that no surface covers shows: the environment's sky where it draws one,
/// else the camera's clear colour.
fn background(scene: &RenderScene, camera: &CameraView, i: usize) -> DVec3 {
    match &scene.environment {
        Some(environment) if environment.skybox => {
            let width = camera.camera.size.x.max(1) as usize;
            let (x, y) = ((i % width) as f64 + 0.5, (i / width) as f64 + 0.5);
            environment.radiance(camera.ray(x, y).1)
        }
        _ => camera.camera.clear_color.as_dvec3(),
    }
}

/// The scene shaded in f64 through `camera`: linear HDR, clear colour where nothing is hit,
/// before exposure and output. Also returns the hits, so tests can mask silhouettes. The lights
/// that cast shadows on the GPU (the first directional light with shadows, the first four point
/// lights with shadows and a range) cast them here by shadow rays: a point is lit by a light
/// when no caster lies between it and the light (receivers marked `NotShadowReceiver` are
/// always lit).
pub fn render_reference(scene: &RenderScene, camera: &CameraView) -> (HdrImage, Vec<Option<Hit>>) {
    render_reference_occluded(scene, camera, None)
}

/// [`render_reference`] with the camera's ambient occlusion: `occlusion[i]` darkens the light
/// from around at pixel i's surface (see [`crate::SurfacePoint::ambient_occlusion`]), e.g.
/// [`crate::ambient_occlusion::ray_traced`]'s truth.
pub fn render_reference_occluded(
    scene: &RenderScene,
    camera: &CameraView,
    occlusion: Option<&[Option<f64>]>,
) -> (HdrImage, Vec<Option<Hit>>) {
    let hits = raycast(scene, camera);
    let meshes = world_meshes(scene);
    let shadow_light = scene
        .directional_lights
        .iter()
        .position(|l| l.shadows.is_some());
    let point_shadows: Vec<usize> = scene
        .point_lights
        .iter()
        .enumerate()
        .filter(|(_, p)| p.light.shadows.is_some() && p.light.range > 0.0)
        .map(|(i, _)| i)
        .take(glint_scene::MAX_POINT_SHADOWS)
        .collect();
    let spot_shadows: Vec<usize> = scene
        .spot_lights
        .iter()
        .enumerate()
        .filter(|(_, s)| s.light.shadows.is_some() && s.light.range > 0.0)
        .map(|(i, _)| i)
        .take(glint_scene::MAX_SPOT_SHADOWS)
        .collect();
    let size = camera.camera.size;
    let mut image = HdrImage::new(size.x, size.y);
    let shade_hit = |h: &Hit, ao: Option<f64>| {
        let p = SurfacePoint {
            ambient_occlusion: ao,
            ..SurfacePoint::at_hit(h, &scene.draws[h.draw].material)
        };
        let receives = scene.draws[h.draw].receives_shadows;
        let visible = |light: LightIndex, l: DVec3, distance: f64| {
            let casts = match light {
                LightIndex::Directional(i) => Some(i) == shadow_light,
                LightIndex::Point(i) => point_shadows.contains(&i),
                LightIndex::Spot(i) => spot_shadows.contains(&i),
            };
            let shadowed = receives && casts && occluded(scene, &meshes, h.position, l, distance);
            if shadowed { 0.0 } else { 1.0 }
        };
        shade_visible(scene, &p, camera.position, &visible)
    };
    let any_blended = scene.draws.iter().any(|d| d.material.is_blended());
    for (i, hit) in hits.iter().enumerate() {
        let mut c = match hit {
            Some(h) => shade_hit(h, occlusion.and_then(|o| o[i])),
            None => background(scene, camera, i),
        };
        if any_blended {
            // Blended surfaces in front, farthest first, each over what is behind it.
            let (x, y) = (i as u32 % size.x, i as u32 / size.x);
            let (o, d) = camera.ray(x as f64 + 0.5, y as f64 + 0.5);
            let max_t = hit.map_or(f64::INFINITY, |h| h.t);
            for b in blended_hits(scene, &meshes, o, d, max_t) {
                if !in_depth_range(camera, o, &b) {
                    continue;
                }
                let a = opacity(&SurfacePoint::at_hit(&b, &scene.draws[b.draw].material));
                c = shade_hit(&b, None) * a + c * (1.0 - a);
            }
        }
        image.pixels[i] = [c.x as f32, c.y as f32, c.z as f32, 1.0];
    }
    (image, hits)
}
