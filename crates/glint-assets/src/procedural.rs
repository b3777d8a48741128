//! Procedural textures made by the project, and its own small glTF scene.
//!
//! Everything here is deterministic code. [`write_procedural_assets`] writes the textures as
//! PNGs into `assets/textures/` and the scene into `assets/scenes/`; a test regenerates them and
//! checks they match the committed files byte for byte (`GLINT_BLESS_ASSETS=1` rewrites them).
//!
//! # Normal-map convention (glTF)
//!
//! Tangent space: +X along +u (the tangent), **+Y towards decreasing v**, i.e. "up" in the
//! image (glTF: "+X is right and +Y is up"; glTF's UV (0, 0) is the image's top-left), +Z out of
//! the surface. For a height field h(u, v) (in the same units as u and v) the normal is
//!
//! ```text
//! n = normalize(−∂h/∂u, +∂h/∂v, 1)
//! ```
//!
//! (+∂h/∂v because +Y = −v), encoded as `rgb = round((n × 0.5 + 0.5) × 255)`, alpha 255. That is
//! the convention of the tangents glTF files ship and of [`crate::generate_tangents`]
//! (bitangent = cross(n, t) × w = −∂P/∂v).

use std::path::{Path, PathBuf};

use glam::{DVec3, Quat, Vec3};
use glint_scene::{MeshData, TextureData, Transform};

use crate::AssetError;
use crate::image_loader::encode_png;

/// Side of every procedural texture, in texels.
pub const TEXTURE_SIZE: u32 = 256;

/// Bumps per side of the bump texture (the pattern tiles).
pub const BUMP_CELLS: f64 = 4.0;
/// Radius of a bump as a fraction of its cell.
pub const BUMP_RADIUS: f64 = 0.4;
/// Height of a bump, in UV units.
pub const BUMP_HEIGHT: f64 = 0.03;

fn texture(
    width: u32,
    height: u32,
    srgb: bool,
    mut texel: impl FnMut(u32, u32) -> [u8; 4],
) -> TextureData {
    let mut rgba = Vec::with_capacity((width * height * 4) as usize);
    for y in 0..height {
        for x in 0..width {
            rgba.extend(texel(x, y));
        }
    }
    TextureData::new(width, height, rgba, srgb).expect("size matches")
}

/// Texel centre (x, y) → (u, v).
fn uv(x: u32, y: u32, size: u32) -> (f64, f64) {
    (
        (x as f64 + 0.5) / size as f64,
        (y as f64 + 0.5) / size as f64,
    )
}

/// An 8×8 checker of warm white and slate blue (sRGB), 256² texels.
pub fn checker_albedo() -> TextureData {
    let cell = TEXTURE_SIZE / 8;
    texture(TEXTURE_SIZE, TEXTURE_SIZE, true, |x, y| {
        if (x / cell + y / cell).is_multiple_of(2) {
            [230, 220, 200, 255]
        } else {
            [60, 90, 150, 255]
        }
    })
}

/// The bump height field at (u, v): a tiling grid of [`BUMP_CELLS`]² round bumps,
/// h = [`BUMP_HEIGHT`] × (1 − (r/R)²)² inside radius R = [`BUMP_RADIUS`] / [`BUMP_CELLS`] of each
/// cell centre (r in UV units), 0 outside. C¹-continuous.
pub fn height_bumps(u: f64, v: f64) -> f64 {
    let (du, dv) = bump_offset(u, v);
    let r2 = (du * du + dv * dv) / bump_radius().powi(2);
    if r2 < 1.0 {
        BUMP_HEIGHT * (1.0 - r2).powi(2)
    } else {
        0.0
    }
}

fn bump_radius() -> f64 {
    BUMP_RADIUS / BUMP_CELLS
}

/// Offset from the nearest bump centre, in UV units.
fn bump_offset(u: f64, v: f64) -> (f64, f64) {
    let f = |t: f64| ((t * BUMP_CELLS).rem_euclid(1.0) - 0.5) / BUMP_CELLS;
    (f(u), f(v))
}

/// The exact tangent-space normal of [`height_bumps`] at (u, v), in the convention of the module
/// docs: normalize(−∂h/∂u, +∂h/∂v, 1).
pub fn bump_normal(u: f64, v: f64) -> DVec3 {
    let (du, dv) = bump_offset(u, v);
    let r = bump_radius();
    let s2 = (du * du + dv * dv) / (r * r);
    let (hu, hv) = if s2 < 1.0 {
        let k = -4.0 * BUMP_HEIGHT * (1.0 - s2) / (r * r);
        (k * du, k * dv)
    } else {
        (0.0, 0.0)
    };
    DVec3::new(-hu, hv, 1.0).normalize()
}

/// Encodes a unit tangent-space normal as RGBA8: round((n × 0.5 + 0.5) × 255).
pub fn encode_normal(n: DVec3) -> [u8; 4] {
    let c = |x: f64| ((x * 0.5 + 0.5) * 255.0).round().clamp(0.0, 255.0) as u8;
    [c(n.x), c(n.y), c(n.z), 255]
}

/// The bump normal map (linear), [`bump_normal`] at every texel centre.
pub fn bumps_normal_map() -> TextureData {
    texture(TEXTURE_SIZE, TEXTURE_SIZE, false, |x, y| {
        let (u, v) = uv(x, y, TEXTURE_SIZE);
        encode_normal(bump_normal(u, v))
    })
}

/// The brick height field: 4 bricks across and 8 rows down per tile, odd rows offset by half a
/// brick; mortar grooves of depth 0.01 (UV units) with a smooth bevel.
pub fn height_bricks(u: f64, v: f64) -> f64 {
    let (bw, bh) = (0.25, 0.125);
    let row = (v / bh).floor();
    let shift = if (row as i64).rem_euclid(2) == 1 {
        0.5 * bw
    } else {
        0.0
    };
    let fx = ((u + shift) / bw).rem_euclid(1.0) * bw;
    let fy = (v / bh).rem_euclid(1.0) * bh;
    let d = fx.min(bw - fx).min(fy).min(bh - fy);
    let (mortar, bevel) = (0.006, 0.012);
    let t = ((d - mortar) / bevel).clamp(0.0, 1.0);
    0.01 * t * t * (3.0 - 2.0 * t)
}

/// The brick normal map (linear), from [`height_bricks`] by central differences of half a texel.
pub fn bricks_normal_map() -> TextureData {
    let e = 0.5 / TEXTURE_SIZE as f64;
    texture(TEXTURE_SIZE, TEXTURE_SIZE, false, |x, y| {
        let (u, v) = uv(x, y, TEXTURE_SIZE);
        let hu = (height_bricks(u + e, v) - height_bricks(u - e, v)) / (2.0 * e);
        let hv = (height_bricks(u, v + e) - height_bricks(u, v - e)) / (2.0 * e);
        encode_normal(DVec3::new(-hu, hv, 1.0).normalize())
    })
}

/// A specular mask (linear): horizontal white stripes 16 texels tall every 64 on black.
pub fn specular_stripes() -> TextureData {
    texture(TEXTURE_SIZE, TEXTURE_SIZE, false, |_, y| {
        if y % 64 < 16 {
            [255, 255, 255, 255]
        } else {
            [0, 0, 0, 255]
        }
    })
}

/// The procedural textures and the file names they are written under in `assets/textures/`.
pub fn procedural_textures() -> Vec<(&'static str, TextureData)> {
    vec![
        ("checker.png", checker_albedo()),
        ("bumps_normal.png", bumps_normal_map()),
        ("bricks_normal.png", bricks_normal_map()),
        ("specular_stripes.png", specular_stripes()),
    ]
}

fn write(path: PathBuf, bytes: &[u8]) -> Result<PathBuf, AssetError> {
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).map_err(|source| AssetError::Io {
            path: parent.to_path_buf(),
            source,
        })?;
    }
    std::fs::write(&path, bytes).map_err(|source| AssetError::Io {
        path: path.clone(),
        source,
    })?;
    Ok(path)
}

/// Writes `textures/*.png` and the scenes `bumps`, `animated`, `skinned` and `morph` (each a
/// `.gltf` and its `.bin`) under `dir` (the repository's `assets/`), returning the files written.
pub fn write_procedural_assets(dir: &Path) -> Result<Vec<PathBuf>, AssetError> {
    let mut written = Vec::new();
    for (name, t) in procedural_textures() {
        let png = encode_png(t.width, t.height, &t.rgba8)?;
        written.push(write(dir.join("textures").join(name), &png)?);
    }
    let (json, bin) = bumps_scene();
    written.push(write(dir.join("scenes/bumps.bin"), &bin)?);
    written.push(write(dir.join("scenes/bumps.gltf"), json.as_bytes())?);
    let (json, bin) = animated_scene();
    written.push(write(dir.join("scenes/animated.bin"), &bin)?);
    written.push(write(dir.join("scenes/animated.gltf"), json.as_bytes())?);
    let (json, bin) = skinned_scene();
    written.push(write(dir.join("scenes/skinned.bin"), &bin)?);
    written.push(write(dir.join("scenes/skinned.gltf"), json.as_bytes())?);
    let (json, bin) = morph_scene();
    written.push(write(dir.join("scenes/morph.bin"), &bin)?);
    written.push(write(dir.join("scenes/morph.gltf"), json.as_bytes())?);
    Ok(written)
}

/// A quaternion as a JSON array (x, y, z, w).
fn json_quat(q: Quat) -> String {
    format!("[{},{},{},{}]", q.x, q.y, q.z, q.w)
}

fn json_vec3(v: Vec3) -> String {
    format!("[{},{},{}]", v.x, v.y, v.z)
}

/// A glTF binary buffer under construction, with its bufferViews and accessors as JSON.
#[derive(Default)]
struct GltfBuffer {
    bin: Vec<u8>,
    views: Vec<String>,
    accessors: Vec<String>,
}

impl GltfBuffer {
    /// Appends `bytes` (4-byte aligned) as a bufferView and an accessor over it; its index.
    fn add(
        &mut self,
        bytes: Vec<u8>,
        component: u32,
        ty: &str,
        count: usize,
        bounds: String,
    ) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        self.views.push(format!(
            r#"{{"buffer":0,"byteOffset":{},"byteLength":{}}}"#,
            self.bin.len(),
            bytes.len()
        ));
        self.bin.extend(bytes);
        self.accessors.push(format!(
            r#"{{"bufferView":{},"componentType":{component},"count":{count},"type":"{ty}"{bounds}}}"#,
            self.views.len() - 1
        ));
        self.accessors.len() - 1
    }

    /// f32 values as an accessor of `ty` (`count` elements).
    fn floats(&mut self, values: &[f32], ty: &str, count: usize, bounds: String) -> usize {
        let bytes = values.iter().flat_map(|x| x.to_le_bytes()).collect();
        self.add(bytes, 5126, ty, count, bounds)
    }

    /// A mesh's positions, normals, UVs and u16 indices; the mesh's JSON (one primitive).
    fn primitive(&mut self, mesh: &MeshData, material: usize) -> String {
        let (lo, hi) = mesh.bounds().expect("mesh has vertices");
        let bounds = format!(
            r#","min":[{},{},{}],"max":[{},{},{}]"#,
            lo.x, lo.y, lo.z, hi.x, hi.y, hi.z
        );
        let n = mesh.vertex_count();
        let flat3 = |v: &[Vec3]| v.iter().flat_map(|v| v.to_array()).collect::<Vec<_>>();
        let p = self.floats(&flat3(&mesh.positions), "VEC3", n, bounds);
        let nn = self.floats(&flat3(&mesh.normals), "VEC3", n, String::new());
        let uvs: Vec<f32> = mesh.uvs.iter().flat_map(|v| v.to_array()).collect();
        let t = self.floats(&uvs, "VEC2", n, String::new());
        let i = self.add(
            mesh.indices
                .iter()
                .flat_map(|&i| (i as u16).to_le_bytes())
                .collect(),
            5123,
            "SCALAR",
            mesh.indices.len(),
            String::new(),
        );
        format!(
            r#"{{"primitives":[{{"attributes":{{"POSITION":{p},"NORMAL":{nn},"TEXCOORD_0":{t}}},"indices":{i},"material":{material}}}]}}"#
        )
    }
}

/// The `bumps` scene as (glTF JSON, its `bumps.bin`): a 4 × 4 plane with the bump normal map, a
/// unit cube with the checker, a point light and a camera. Images are referenced as
/// `../textures/*.png`. No tangents are stored: the loader generates them.
pub fn bumps_scene() -> (String, Vec<u8>) {
    let mut buffer = GltfBuffer::default();
    let plane = buffer.primitive(&MeshData::plane(4.0, 1), 0);
    let cube = buffer.primitive(&MeshData::cube(), 1);
    let GltfBuffer {
        bin,
        views,
        accessors,
    } = buffer;
    let (q, v3) = (json_quat, json_vec3);
    let cube_rotation = Quat::from_rotation_y(30f32.to_radians());
    let camera = Transform::looking_at(Vec3::new(0.0, 3.0, 6.0), Vec3::new(0.0, 0.3, 0.0), Vec3::Y);
    let json = format!(
        r#"{{
  "asset": {{"version": "2.0", "generator": "glint-assets procedural::bumps_scene"}},
  "extensionsUsed": ["KHR_lights_punctual"],
  "extensions": {{"KHR_lights_punctual": {{"lights": [
    {{"name": "key", "type": "point", "color": [1, 0.95, 0.9], "intensity": 15, "range": 20}}
  ]}}}},
  "scene": 0,
  "scenes": [{{"name": "bumps", "nodes": [0, 1, 2, 3]}}],
  "nodes": [
    {{"name": "plane", "mesh": 0}},
    {{"name": "cube", "mesh": 1, "translation": [0.8, 0.5, -0.3], "rotation": {cube_rot}}},
    {{"name": "light", "translation": [0, 2.5, 1.5], "extensions": {{"KHR_lights_punctual": {{"light": 0}}}}}},
    {{"name": "camera", "camera": 0, "translation": {cam_t}, "rotation": {cam_r}}}
  ],
  "cameras": [{{"type": "perspective", "perspective": {{"yfov": 0.8, "znear": 0.05, "zfar": 100}}}}],
  "meshes": [{plane}, {cube}],
  "materials": [
    {{"name": "bumpy", "pbrMetallicRoughness": {{"baseColorFactor": [0.8, 0.8, 0.8, 1], "metallicFactor": 0, "roughnessFactor": 0.4}},
     "normalTexture": {{"index": 0, "scale": 1}}}},
    {{"name": "checker", "pbrMetallicRoughness": {{"baseColorTexture": {{"index": 1}}, "metallicFactor": 0, "roughnessFactor": 0.6}}}}
  ],
  "samplers": [{{"wrapS": 10497, "wrapT": 10497}}],
  "textures": [{{"source": 0, "sampler": 0}}, {{"source": 1, "sampler": 0}}],
  "images": [{{"uri": "../textures/bumps_normal.png"}}, {{"uri": "../textures/checker.png"}}],
  "buffers": [{{"uri": "bumps.bin", "byteLength": {len}}}],
  "bufferViews": [{views}],
  "accessors": [{accessors}]
}}
"#,
        cube_rot = q(cube_rotation),
        cam_t = v3(camera.translation),
        cam_r = q(camera.rotation),
        len = bin.len(),
        views = views.join(", "),
        accessors = accessors.join(", "),
    );
    (json, bin)
}

/// The `animated` scene as (glTF JSON, its `animated.bin`): a turntable node turning once in
/// 4 s (LINEAR rotation, five keys) carrying a cube that bounces (CUBICSPLINE translation,
/// twice) and a cube that blinks between two sizes (STEP scale, a key a second), over a ground,
/// with a sun and a camera. One clip, "show", 4 s long.
pub fn animated_scene() -> (String, Vec<u8>) {
    let mut buffer = GltfBuffer::default();
    let ground = buffer.primitive(&MeshData::plane(6.0, 1), 0);
    let cube = buffer.primitive(&MeshData::cube(), 1);
    let gold = buffer.primitive(&MeshData::cube(), 2);
    let times = |b: &mut GltfBuffer, t: &[f32]| {
        let bounds = format!(r#","min":[{}],"max":[{}]"#, t[0], t[t.len() - 1]);
        b.floats(t, "SCALAR", t.len(), bounds)
    };
    // Turntable: 0°, 90°, 180°, 270°, 360° about +Y.
    let turn_t = times(&mut buffer, &[0.0, 1.0, 2.0, 3.0, 4.0]);
    let turn: Vec<f32> = (0..5)
        .flat_map(|k| Quat::from_rotation_y(k as f32 * std::f32::consts::FRAC_PI_2).to_array())
        .collect();
    let turn_v = buffer.floats(&turn, "VEC4", 5, String::new());
    // Bounce twice: y 0.5 → 1.6 → 0.5 → 1.6 → 0.5, leaving the ground at 2.2 units/s and
    // landing at −2.2; per key: in-tangent, value, out-tangent.
    let bounce_t = times(&mut buffer, &[0.0, 1.0, 2.0, 3.0, 4.0]);
    let ground_key = [[0.0, -2.2, 0.0], [1.5, 0.5, 0.0], [0.0, 2.2, 0.0]];
    let top_key = [[0.0, 0.0, 0.0], [1.5, 1.6, 0.0], [0.0, 0.0, 0.0]];
    let bounce: Vec<f32> = [ground_key, top_key, ground_key, top_key, ground_key]
        .iter()
        .flatten()
        .flatten()
        .copied()
        .collect();
    let bounce_v = buffer.floats(&bounce, "VEC3", 15, String::new());
    // Blink: full size, half, full, half.
    let blink_t = times(&mut buffer, &[0.0, 1.0, 2.0, 3.0]);
    let blink: Vec<f32> = [1.0, 0.5, 1.0, 0.5]
        .iter()
        .flat_map(|&s| [s * 0.8, s * 0.8, s * 0.8])
        .collect();
    let blink_v = buffer.floats(&blink, "VEC3", 4, String::new());
    let GltfBuffer {
        bin,
        views,
        accessors,
    } = buffer;
    let (q, v3) = (json_quat, json_vec3);
    let camera = Transform::looking_at(Vec3::new(0.0, 3.5, 6.5), Vec3::new(0.0, 0.6, 0.0), Vec3::Y);
    let sun = Transform::looking_at(Vec3::ZERO, Vec3::new(-0.4, -1.0, -0.5), Vec3::Y);
    let json = format!(
        r#"{{
  "asset": {{"version": "2.0", "generator": "glint-assets procedural::animated_scene"}},
  "extensionsUsed": ["KHR_lights_punctual"],
  "extensions": {{"KHR_lights_punctual": {{"lights": [
    {{"name": "sun", "type": "directional", "color": [1, 0.96, 0.9], "intensity": 1.4}}
  ]}}}},
  "scene": 0,
  "scenes": [{{"name": "animated", "nodes": [0, 1, 4, 5]}}],
  "nodes": [
    {{"name": "ground", "mesh": 0}},
    {{"name": "turntable", "children": [2, 3]}},
    {{"name": "bouncer", "mesh": 1, "translation": [1.5, 0.5, 0]}},
    {{"name": "blinker", "mesh": 2, "translation": [-1.5, 0.5, 0], "scale": [0.8, 0.8, 0.8]}},
    {{"name": "sun", "rotation": {sun_r}, "extensions": {{"KHR_lights_punctual": {{"light": 0}}}}}},
    {{"name": "camera", "camera": 0, "translation": {cam_t}, "rotation": {cam_r}}}
  ],
  "cameras": [{{"type": "perspective", "perspective": {{"yfov": 0.8, "znear": 0.05, "zfar": 100}}}}],
  "meshes": [{ground}, {cube}, {gold}],
  "materials": [
    {{"name": "ground", "pbrMetallicRoughness": {{"baseColorFactor": [0.5, 0.5, 0.55, 1], "metallicFactor": 0, "roughnessFactor": 0.8}}}},
    {{"name": "red", "pbrMetallicRoughness": {{"baseColorFactor": [0.8, 0.15, 0.1, 1], "metallicFactor": 0, "roughnessFactor": 0.4}}}},
    {{"name": "gold", "pbrMetallicRoughness": {{"baseColorFactor": [1.0, 0.75, 0.3, 1], "metallicFactor": 1, "roughnessFactor": 0.35}}}}
  ],
  "animations": [{{"name": "show",
    "samplers": [
      {{"input": {turn_t}, "output": {turn_v}, "interpolation": "LINEAR"}},
      {{"input": {bounce_t}, "output": {bounce_v}, "interpolation": "CUBICSPLINE"}},
      {{"input": {blink_t}, "output": {blink_v}, "interpolation": "STEP"}}
    ],
    "channels": [
      {{"sampler": 0, "target": {{"node": 1, "path": "rotation"}}}},
      {{"sampler": 1, "target": {{"node": 2, "path": "translation"}}}},
      {{"sampler": 2, "target": {{"node": 3, "path": "scale"}}}}
    ]}}],
  "buffers": [{{"uri": "animated.bin", "byteLength": {len}}}],
  "bufferViews": [{views}],
  "accessors": [{accessors}]
}}
"#,
        sun_r = q(sun.rotation),
        cam_t = v3(camera.translation),
        cam_r = q(camera.rotation),
        len = bin.len(),
        views = views.join(", "),
        accessors = accessors.join(", "),
    );
    (json, bin)
}

/// The morphing blob of the `morph` scene: a sphere of radius 0.7 with two targets, 0 pushing
/// its upper half out along its normals (by up to 0.35) and 1 shearing it (x += 0.5 y, its
/// normals tilting the other way).
pub fn morph_blob() -> MeshData {
    let mut mesh = MeshData::uv_sphere(0.7, 24, 12);
    let inflate = glint_scene::MorphTarget {
        positions: mesh
            .positions
            .iter()
            .map(|p| *p * 0.5 * p.y.max(0.0))
            .collect(),
        ..Default::default()
    };
    let shear = glint_scene::MorphTarget {
        positions: mesh
            .positions
            .iter()
            .map(|p| Vec3::new(0.5 * p.y, 0.0, 0.0))
            .collect(),
        normals: mesh
            .normals
            .iter()
            .map(|n| Vec3::new(0.0, -0.5 * n.x, 0.0))
            .collect(),
        tangents: Vec::new(),
    };
    mesh.morph_targets = vec![inflate, shear];
    mesh
}

/// The `morph` scene as (glTF JSON, its `morph.bin`): three copies of [`morph_blob`] in a row
/// over a ground, their weights animated by one clip, "morph", 2 s long, with the same keys
/// (inflate, then shear, then back) under STEP (left), LINEAR (middle) and CUBICSPLINE (right,
/// zero tangents), the mesh's default weights (0.25, 0) and the right node's own (0, 0.5).
pub fn morph_scene() -> (String, Vec<u8>) {
    let mut buffer = GltfBuffer::default();
    let ground = buffer.primitive(&MeshData::plane(6.0, 1), 0);
    let blob = morph_blob();
    let blob_json = buffer.primitive(&blob, 1);
    let n = blob.vertex_count();
    let flat3 = |v: &[Vec3]| v.iter().flat_map(|v| v.to_array()).collect::<Vec<_>>();
    let targets: Vec<String> = blob
        .morph_targets
        .iter()
        .map(|t| {
            let mut streams = Vec::new();
            if !t.positions.is_empty() {
                let (lo, hi) = t.positions.iter().fold(
                    (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
                    |(lo, hi), &p| (lo.min(p), hi.max(p)),
                );
                let bounds = format!(
                    r#","min":[{},{},{}],"max":[{},{},{}]"#,
                    lo.x, lo.y, lo.z, hi.x, hi.y, hi.z
                );
                let a = buffer.floats(&flat3(&t.positions), "VEC3", n, bounds);
                streams.push(format!(r#""POSITION":{a}"#));
            }
            if !t.normals.is_empty() {
                let a = buffer.floats(&flat3(&t.normals), "VEC3", n, String::new());
                streams.push(format!(r#""NORMAL":{a}"#));
            }
            format!("{{{}}}", streams.join(","))
        })
        .collect();
    let blob_json = blob_json.replace(
        r#","material":1}]}"#,
        &format!(
            r#","material":1,"targets":[{}]}}],"weights":[0.25,0]}}"#,
            targets.join(",")
        ),
    );
    let times = [0.0f32, 0.5, 1.0, 1.5, 2.0];
    let bounds = format!(r#","min":[{}],"max":[{}]"#, times[0], times[4]);
    let keys = buffer.floats(&times, "SCALAR", 5, bounds);
    let values: [[f32; 2]; 5] = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0]];
    let flat: Vec<f32> = values.iter().flatten().copied().collect();
    let plain = buffer.floats(&flat, "SCALAR", 10, String::new());
    // Per key: in-tangents, values, out-tangents (two weights each), the tangents zero.
    let cubic: Vec<f32> = values
        .iter()
        .flat_map(|v| [0.0, 0.0, v[0], v[1], 0.0, 0.0])
        .collect();
    let cubic = buffer.floats(&cubic, "SCALAR", 30, String::new());
    let GltfBuffer {
        bin,
        views,
        accessors,
    } = buffer;
    let (q, v3) = (json_quat, json_vec3);
    let camera = Transform::looking_at(Vec3::new(0.0, 2.2, 5.5), Vec3::new(0.0, 0.7, 0.0), Vec3::Y);
    let sun = Transform::looking_at(Vec3::ZERO, Vec3::new(-0.5, -1.0, -0.4), Vec3::Y);
    let json = format!(
        r#"{{
  "asset": {{"version": "2.0", "generator": "glint-assets procedural::morph_scene"}},
  "extensionsUsed": ["KHR_lights_punctual"],
  "extensions": {{"KHR_lights_punctual": {{"lights": [
    {{"name": "sun", "type": "directional", "color": [1, 0.96, 0.9], "intensity": 1.4}}
  ]}}}},
  "scene": 0,
  "scenes": [{{"name": "morph", "nodes": [0, 1, 2, 3, 4, 5]}}],
  "nodes": [
    {{"name": "ground", "mesh": 0}},
    {{"name": "step", "mesh": 1, "translation": [-1.8, 0.8, 0]}},
    {{"name": "linear", "mesh": 1, "translation": [0, 0.8, 0]}},
    {{"name": "cubic", "mesh": 1, "translation": [1.8, 0.8, 0], "weights": [0, 0.5]}},
    {{"name": "sun", "rotation": {sun_r}, "extensions": {{"KHR_lights_punctual": {{"light": 0}}}}}},
    {{"name": "camera", "camera": 0, "translation": {cam_t}, "rotation": {cam_r}}}
  ],
  "cameras": [{{"type": "perspective", "perspective": {{"yfov": 0.8, "znear": 0.05, "zfar": 100}}}}],
  "meshes": [{ground}, {blob_json}],
  "materials": [
    {{"name": "ground", "pbrMetallicRoughness": {{"baseColorFactor": [0.5, 0.5, 0.55, 1], "metallicFactor": 0, "roughnessFactor": 0.8}}}},
    {{"name": "blob", "pbrMetallicRoughness": {{"baseColorFactor": [0.2, 0.6, 0.9, 1], "metallicFactor": 0, "roughnessFactor": 0.4}}}}
  ],
  "animations": [{{"name": "morph",
    "samplers": [
      {{"input": {keys}, "output": {plain}, "interpolation": "STEP"}},
      {{"input": {keys}, "output": {plain}, "interpolation": "LINEAR"}},
      {{"input": {keys}, "output": {cubic}, "interpolation": "CUBICSPLINE"}}
    ],
    "channels": [
      {{"sampler": 0, "target": {{"node": 1, "path": "weights"}}}},
      {{"sampler": 1, "target": {{"node": 2, "path": "weights"}}}},
      {{"sampler": 2, "target": {{"node": 3, "path": "weights"}}}}
    ]}}],
  "buffers": [{{"uri": "morph.bin", "byteLength": {len}}}],
  "bufferViews": [{views}],
  "accessors": [{accessors}]
}}
"#,
        sun_r = q(sun.rotation),
        cam_t = v3(camera.translation),
        cam_r = q(camera.rotation),
        len = bin.len(),
        views = views.join(", "),
        accessors = accessors.join(", "),
    );
    (json, bin)
}

/// The skinned arm: a square column `ARM_WIDTH` wide and 2 tall standing on the origin, in
/// `ARM_SEGMENTS` rings, bound to two joints, a shoulder at the origin and an elbow at y = 1
/// (inverse binds: identity and a translation by −1 in y). A vertex's elbow weight rises
/// smoothly from 0 at y = 0.7 to 1 at y = 1.3; the rest is the shoulder's.
pub const ARM_WIDTH: f32 = 0.4;
/// Quads along the arm's height on each side (`ARM_SEGMENTS + 1` rows of vertices).
pub const ARM_SEGMENTS: u32 = 12;

/// The elbow weight of a vertex at height `y` of the arm.
pub fn elbow_weight(y: f32) -> f32 {
    let s = ((y - 0.7) / 0.6).clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

/// The arm's mesh (its four sides and two caps) with its joints and weights.
pub fn arm_mesh() -> MeshData {
    let mut m = MeshData::default();
    let h = ARM_WIDTH * 0.5;
    let quad_strip = |m: &mut MeshData, corner: Vec3, across: Vec3, up: Vec3, rows: u32| {
        let normal = across.cross(up).normalize();
        let base = m.positions.len() as u32;
        for r in 0..=rows {
            for c in 0..2 {
                let p = corner + across * c as f32 + up * (r as f32 / rows as f32);
                m.positions.push(p);
                m.normals.push(normal);
                m.uvs
                    .push(glam::Vec2::new(c as f32, 1.0 - r as f32 / rows as f32));
                m.tangents.push(across.normalize().extend(1.0));
                let w = elbow_weight(p.y);
                m.joints.push([0, 1, 0, 0]);
                m.weights.push(glam::Vec4::new(1.0 - w, w, 0.0, 0.0));
            }
        }
        for r in 0..rows {
            let (a, b) = (base + r * 2, base + r * 2 + 1);
            let (c, d) = (a + 2, b + 2);
            m.indices.extend([a, b, d, a, d, c]);
        }
    };
    let up = Vec3::Y * 2.0;
    // Sides, counter-clockwise seen from outside: +Z, +X, −Z, −X.
    quad_strip(
        &mut m,
        Vec3::new(-h, 0.0, h),
        Vec3::X * ARM_WIDTH,
        up,
        ARM_SEGMENTS,
    );
    quad_strip(
        &mut m,
        Vec3::new(h, 0.0, h),
        Vec3::NEG_Z * ARM_WIDTH,
        up,
        ARM_SEGMENTS,
    );
    quad_strip(
        &mut m,
        Vec3::new(h, 0.0, -h),
        Vec3::NEG_X * ARM_WIDTH,
        up,
        ARM_SEGMENTS,
    );
    quad_strip(
        &mut m,
        Vec3::new(-h, 0.0, -h),
        Vec3::Z * ARM_WIDTH,
        up,
        ARM_SEGMENTS,
    );
    // Caps: the top (+Y) and the bottom (−Y).
    quad_strip(
        &mut m,
        Vec3::new(-h, 2.0, h),
        Vec3::X * ARM_WIDTH,
        Vec3::NEG_Z * ARM_WIDTH,
        1,
    );
    quad_strip(
        &mut m,
        Vec3::new(-h, 0.0, -h),
        Vec3::X * ARM_WIDTH,
        Vec3::Z * ARM_WIDTH,
        1,
    );
    m
}

/// The `skinned` scene as (glTF JSON, its `skinned.bin`): the arm of [`arm_mesh`] on a ground,
/// with a sun and a camera. One clip, "wave", 2 s long: the elbow bends about Z by 0°, 70°,
/// 0°, −70°, 0° at t = 0, 0.5, 1, 1.5, 2 (LINEAR) and the shoulder turns about Y by 0°, 45°,
/// 0°, −45°, 0° at the same times (LINEAR too). Joints are stored as unsigned
/// bytes, weights as floats.
pub fn skinned_scene() -> (String, Vec<u8>) {
    let mut buffer = GltfBuffer::default();
    let ground = buffer.primitive(&MeshData::plane(6.0, 1), 0);
    let arm = arm_mesh();
    let arm_json = buffer.primitive(&arm, 1);
    let n = arm.vertex_count();
    let joints = buffer.add(
        arm.joints.iter().flatten().map(|&j| j as u8).collect(),
        5121,
        "VEC4",
        n,
        String::new(),
    );
    let weights: Vec<f32> = arm.weights.iter().flat_map(|w| w.to_array()).collect();
    let weights = buffer.floats(&weights, "VEC4", n, String::new());
    // The primitive's attributes gain the skin streams.
    let arm_json = arm_json.replace(
        r#""TEXCOORD_0""#,
        &format!(r#""JOINTS_0":{joints},"WEIGHTS_0":{weights},"TEXCOORD_0""#),
    );
    let inverse_bind: Vec<f32> = [
        glam::Mat4::IDENTITY,
        glam::Mat4::from_translation(Vec3::NEG_Y),
    ]
    .iter()
    .flat_map(|m| m.to_cols_array())
    .collect();
    let inverse_bind = buffer.floats(&inverse_bind, "MAT4", 2, String::new());
    let keys = [0.0, 0.5, 1.0, 1.5, 2.0];
    let bounds = r#","min":[0],"max":[2]"#.to_string();
    let times = buffer.floats(&keys, "SCALAR", 5, bounds);
    let rotations = |axis: Vec3, degrees: f32| -> Vec<f32> {
        [0.0, degrees, 0.0, -degrees, 0.0]
            .iter()
            .flat_map(|d: &f32| Quat::from_axis_angle(axis, d.to_radians()).to_array())
            .collect()
    };
    let elbow = buffer.floats(&rotations(Vec3::Z, 70.0), "VEC4", 5, String::new());
    let shoulder = buffer.floats(&rotations(Vec3::Y, 45.0), "VEC4", 5, String::new());
    let GltfBuffer {
        bin,
        views,
        accessors,
    } = buffer;
    let (q, v3) = (json_quat, json_vec3);
    let camera = Transform::looking_at(Vec3::new(0.0, 2.2, 5.0), Vec3::new(0.0, 1.1, 0.0), Vec3::Y);
    let sun = Transform::looking_at(Vec3::ZERO, Vec3::new(-0.5, -1.0, -0.6), Vec3::Y);
    let json = format!(
        r#"{{
  "asset": {{"version": "2.0", "generator": "glint-assets procedural::skinned_scene"}},
  "extensionsUsed": ["KHR_lights_punctual"],
  "extensions": {{"KHR_lights_punctual": {{"lights": [
    {{"name": "sun", "type": "directional", "color": [1, 0.96, 0.9], "intensity": 1.4}}
  ]}}}},
  "scene": 0,
  "scenes": [{{"name": "skinned", "nodes": [0, 1, 2, 4, 5]}}],
  "nodes": [
    {{"name": "ground", "mesh": 0}},
    {{"name": "arm", "mesh": 1, "skin": 0}},
    {{"name": "shoulder", "children": [3]}},
    {{"name": "elbow", "translation": [0, 1, 0]}},
    {{"name": "sun", "rotation": {sun_r}, "extensions": {{"KHR_lights_punctual": {{"light": 0}}}}}},
    {{"name": "camera", "camera": 0, "translation": {cam_t}, "rotation": {cam_r}}}
  ],
  "skins": [{{"name": "arm", "joints": [2, 3], "skeleton": 2, "inverseBindMatrices": {inverse_bind}}}],
  "cameras": [{{"type": "perspective", "perspective": {{"yfov": 0.8, "znear": 0.05, "zfar": 100}}}}],
  "meshes": [{ground}, {arm_json}],
  "materials": [
    {{"name": "ground", "pbrMetallicRoughness": {{"baseColorFactor": [0.5, 0.5, 0.55, 1], "metallicFactor": 0, "roughnessFactor": 0.8}}}},
    {{"name": "arm", "pbrMetallicRoughness": {{"baseColorFactor": [0.2, 0.45, 0.85, 1], "metallicFactor": 0, "roughnessFactor": 0.4}}}}
  ],
  "animations": [{{"name": "wave",
    "samplers": [
      {{"input": {times}, "output": {elbow}, "interpolation": "LINEAR"}},
      {{"input": {times}, "output": {shoulder}, "interpolation": "LINEAR"}}
    ],
    "channels": [
      {{"sampler": 0, "target": {{"node": 3, "path": "rotation"}}}},
      {{"sampler": 1, "target": {{"node": 2, "path": "rotation"}}}}
    ]}}],
  "buffers": [{{"uri": "skinned.bin", "byteLength": {len}}}],
  "bufferViews": [{views}],
  "accessors": [{accessors}]
}}
"#,
        sun_r = q(sun.rotation),
        cam_t = v3(camera.translation),
        cam_r = q(camera.rotation),
        len = bin.len(),
        views = views.join(", "),
        accessors = accessors.join(", "),
    );
    (json, bin)
}

#[cfg(test)]
mod tests {
    use super::*;

    const ASSETS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets");

    #[test]
    fn committed_assets_match_the_generators() {
        let dir =
            std::env::temp_dir().join(format!("glint-assets-procedural-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        if std::env::var_os("GLINT_BLESS_ASSETS").is_some() {
            write_procedural_assets(Path::new(ASSETS)).unwrap();
        }
        let written = write_procedural_assets(&dir).unwrap();
        assert_eq!(written.len(), 12);
        for path in written {
            let relative = path.strip_prefix(&dir).unwrap();
            let committed = Path::new(ASSETS).join(relative);
            let expected = std::fs::read(&committed).unwrap_or_else(|e| {
                panic!(
                    "{}: {e} (run with GLINT_BLESS_ASSETS=1)",
                    committed.display()
                )
            });
            assert!(
                std::fs::read(&path).unwrap() == expected,
                "{} differs from its generator",
                committed.display()
            );
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn bump_normals_follow_the_height_field() {
        let map = bumps_normal_map();
        assert!(!map.srgb);
        // Finite differences of the exposed height field agree with the exact normal.
        let e = 1e-6;
        for &(u, v) in &[
            (0.1, 0.1),
            (0.16, 0.09),
            (0.12, 0.2),
            (0.37, 0.62),
            (0.5, 0.5),
        ] {
            let hu = (height_bumps(u + e, v) - height_bumps(u - e, v)) / (2.0 * e);
            let hv = (height_bumps(u, v + e) - height_bumps(u, v - e)) / (2.0 * e);
            let fd = DVec3::new(-hu, hv, 1.0).normalize();
            assert!((fd - bump_normal(u, v)).length() < 1e-6, "{u},{v}");
        }
        // Right of a bump's centre the surface faces +X (+u); below it in the image (larger v)
        // it faces −Y, because +Y is image-up.
        let (cu, cv) = (0.125, 0.125);
        assert!(bump_normal(cu + 0.05, cv).x > 0.2);
        assert!(bump_normal(cu, cv + 0.05).y < -0.2);
        assert!(bump_normal(cu, cv - 0.05).y > 0.2);
        // The encoded texel matches the f64 normal at its centre.
        let (x, y) = (20u32, 40u32);
        let n = bump_normal((x as f64 + 0.5) / 256.0, (y as f64 + 0.5) / 256.0);
        let t = map.texel(x as i64, y as i64);
        for (c, expected) in [t[0], t[1], t[2]].iter().zip([n.x, n.y, n.z]) {
            assert!((*c as f64 * 2.0 - 1.0 - expected).abs() < 1.0 / 255.0 + 1e-9);
        }
        // Flat between bumps.
        assert_eq!(encode_normal(bump_normal(0.0, 0.0)), [128, 128, 255, 255]);
    }

    #[test]
    fn other_textures() {
        let c = checker_albedo();
        assert!(c.srgb);
        assert_ne!(c.texel(0, 0), c.texel(32, 0));
        assert_eq!(c.texel(0, 0), c.texel(32, 32));
        let s = specular_stripes();
        assert_eq!(s.texel(5, 0)[0], 1.0);
        assert_eq!(s.texel(5, 20)[0], 0.0);
        let b = bricks_normal_map();
        // Brick faces are flat; the bevel next to a vertical mortar line tilts the normal.
        assert_eq!(b.texel(32, 8), [128.0 / 255.0, 128.0 / 255.0, 1.0, 1.0]);
        let left_edge = b.texel(65, 8);
        assert!(
            left_edge[0] < 0.45,
            "a bevel rising to the right (+u) faces −X: {left_edge:?}"
        );
    }

    #[test]
    fn bumps_scene_loads() {
        let mut world = hecs::World::new();
        let path = Path::new(ASSETS).join("scenes/bumps.gltf");
        let scene = crate::load_gltf(&path, &mut world, &crate::LoadOptions::default()).unwrap();
        assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
        assert_eq!(scene.counts.primitives, 2);
        assert_eq!(
            (
                scene.counts.lights,
                scene.counts.cameras,
                scene.counts.textures
            ),
            (1, 1, 2)
        );
        let mut q = world.query::<(&glint_scene::Mesh, &glint_scene::Material)>();
        let mats: Vec<_> = q.iter().map(|(_, m)| m.clone()).collect();
        let normal = mats[0].normal_texture.as_ref().unwrap().data();
        assert_eq!(normal.rgba8, bumps_normal_map().rgba8);
        let albedo = mats[1].base_color_texture.as_ref().unwrap().data();
        assert!(albedo.srgb && albedo.rgba8 == checker_albedo().rgba8);
    }
}
