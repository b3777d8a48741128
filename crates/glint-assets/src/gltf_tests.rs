//! glTF loader tests on small files built here, in code (a data-URI buffer, a .glb, external
//! files in a temp folder), then broken on purpose.

use std::path::PathBuf;

use glam::{Mat4, Quat, Vec2, Vec3};
use glint_scene::{Camera, DirectionalLight, Material, Mesh, PointLight, Transform, WrapMode};
use hecs::World;

use crate::image_loader::encode_png;
use crate::{AssetError, LoadOptions, base64_encode, load_gltf, load_gltf_slice};

/// Accumulates a binary buffer with its bufferViews and accessors, and writes the glTF JSON.
#[derive(Clone, Default)]
struct Builder {
    bin: Vec<u8>,
    views: Vec<String>,
    accessors: Vec<String>,
}

impl Builder {
    fn view(&mut self, bytes: &[u8]) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.views.push(format!(
            r#"{{"buffer":0,"byteOffset":{offset},"byteLength":{}}}"#,
            bytes.len()
        ));
        self.views.len() - 1
    }

    fn accessor(
        &mut self,
        bytes: &[u8],
        component: u32,
        ty: &str,
        count: usize,
        extra: &str,
    ) -> usize {
        let view = self.view(bytes);
        self.accessors.push(format!(
            r#"{{"bufferView":{view},"componentType":{component},"count":{count},"type":"{ty}"{extra}}}"#
        ));
        self.accessors.len() - 1
    }

    fn vec3(&mut self, v: &[Vec3], with_bounds: bool) -> usize {
        let bytes: Vec<u8> = v
            .iter()
            .flat_map(|p| p.to_array())
            .flat_map(f32::to_le_bytes)
            .collect();
        let extra = if with_bounds {
            let lo = v.iter().fold(Vec3::INFINITY, |a, &b| a.min(b));
            let hi = v.iter().fold(Vec3::NEG_INFINITY, |a, &b| a.max(b));
            format!(
                r#","min":[{},{},{}],"max":[{},{},{}]"#,
                lo.x, lo.y, lo.z, hi.x, hi.y, hi.z
            )
        } else {
            String::new()
        };
        self.accessor(&bytes, 5126, "VEC3", v.len(), &extra)
    }

    fn vec2(&mut self, v: &[Vec2]) -> usize {
        let bytes: Vec<u8> = v
            .iter()
            .flat_map(|p| p.to_array())
            .flat_map(f32::to_le_bytes)
            .collect();
        self.accessor(&bytes, 5126, "VEC2", v.len(), "")
    }

    fn indices(&mut self, indices: &[u32], component: u32) -> usize {
        let bytes: Vec<u8> = match component {
            5121 => indices.iter().map(|&i| i as u8).collect(),
            5123 => indices
                .iter()
                .flat_map(|&i| (i as u16).to_le_bytes())
                .collect(),
            _ => indices.iter().flat_map(|&i| i.to_le_bytes()).collect(),
        };
        self.accessor(&bytes, component, "SCALAR", indices.len(), "")
    }

    /// The JSON with the buffer given by `buffer_uri` (`None`: a GLB's BIN chunk). `rest` holds
    /// the other top-level members (meshes, nodes, scenes, …), without a leading comma.
    fn json(&self, buffer_uri: Option<&str>, rest: &str) -> String {
        let uri = buffer_uri
            .map(|u| format!(r#","uri":"{u}""#))
            .unwrap_or_default();
        format!(
            r#"{{"asset":{{"version":"2.0"}},"buffers":[{{"byteLength":{}{uri}}}],"bufferViews":[{}],"accessors":[{}],{rest}}}"#,
            self.bin.len(),
            self.views.join(","),
            self.accessors.join(",")
        )
    }

    /// Where bufferView `view` starts in the buffer.
    fn views_offset(&self, view: usize) -> usize {
        let v = &self.views[view];
        let start = v.find("byteOffset\":").unwrap() + "byteOffset\":".len();
        v[start..].split(',').next().unwrap().parse().unwrap()
    }

    fn data_uri(&self) -> String {
        format!(
            "data:application/octet-stream;base64,{}",
            base64_encode(&self.bin)
        )
    }

    fn embedded(&self, rest: &str) -> String {
        self.json(Some(&self.data_uri()), rest)
    }

    fn glb(&self, rest: &str) -> Vec<u8> {
        let mut json = self.json(None, rest).into_bytes();
        while !json.len().is_multiple_of(4) {
            json.push(b' ');
        }
        let mut bin = self.bin.clone();
        while !bin.len().is_multiple_of(4) {
            bin.push(0);
        }
        let total = 12 + 8 + json.len() + 8 + bin.len();
        let mut out = Vec::new();
        out.extend(b"glTF");
        out.extend(2u32.to_le_bytes());
        out.extend((total as u32).to_le_bytes());
        out.extend((json.len() as u32).to_le_bytes());
        out.extend(0x4E4F_534Au32.to_le_bytes());
        out.extend(json);
        out.extend((bin.len() as u32).to_le_bytes());
        out.extend(0x004E_4942u32.to_le_bytes());
        out.extend(bin);
        out
    }
}

/// A unit quad in the XY plane facing +Z (4 vertices, 2 triangles), glTF UVs (v down).
fn quad() -> (Vec<Vec3>, Vec<Vec3>, Vec<Vec2>, Vec<u32>) {
    (
        vec![
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
        ],
        vec![Vec3::Z; 4],
        vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(0.0, 1.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(1.0, 0.0),
        ],
        vec![0, 1, 2, 0, 2, 3],
    )
}

/// A builder holding the quad with u16 indices, and the JSON members of one mesh on one node.
fn quad_file(material: &str) -> (Builder, String) {
    let (p, n, uv, idx) = quad();
    let mut b = Builder::default();
    let (pa, na, ta) = (b.vec3(&p, true), b.vec3(&n, false), b.vec2(&uv));
    let ia = b.indices(&idx, 5123);
    let mat_ref = if material.is_empty() {
        String::new()
    } else {
        r#","material":0"#.into()
    };
    let mats = if material.is_empty() {
        String::new()
    } else {
        format!(r#""materials":[{material}],"#)
    };
    let rest = format!(
        r#"{mats}"meshes":[{{"primitives":[{{"attributes":{{"POSITION":{pa},"NORMAL":{na},"TEXCOORD_0":{ta}}},"indices":{ia}{mat_ref}}}]}}],"nodes":[{{"mesh":0}}],"scenes":[{{"nodes":[0]}}],"scene":0"#
    );
    (b, rest)
}

fn no_defaults() -> LoadOptions {
    LoadOptions {
        add_defaults: false,
        ..LoadOptions::default()
    }
}

fn load_str(json: &str) -> Result<(World, crate::LoadedScene), AssetError> {
    let mut world = World::new();
    let scene = load_gltf_slice(json.as_bytes(), None, &mut world, &no_defaults())?;
    Ok((world, scene))
}

/// Where an entity is in the world: its global transform where it is in the scene graph (every
/// loaded node is), decomposed; else its own.
fn placed(world: &World, entity: hecs::Entity) -> Transform {
    match world.get::<&glint_scene::GlobalTransform>(entity) {
        Ok(g) => {
            let (scale, rotation, translation) = g.matrix().to_scale_rotation_translation();
            Transform {
                translation: translation.as_vec3(),
                rotation: rotation.as_quat(),
                scale: scale.as_vec3(),
            }
        }
        Err(_) => *world.get::<&Transform>(entity).unwrap(),
    }
}

/// Every mesh entity with its world placement.
fn meshes(world: &World) -> Vec<(Transform, Mesh, Material)> {
    let mut q = world.query::<(hecs::Entity, &Mesh, &Material)>();
    q.iter()
        .map(|(e, m, mat)| (placed(world, e), m.clone(), mat.clone()))
        .collect()
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("glint-assets-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn embedded_external_and_glb_load_the_same_mesh() {
    let (b, rest) = quad_file("");
    let (world, scene) = load_str(&b.embedded(&rest)).unwrap();
    let embedded = meshes(&world);
    assert_eq!(embedded.len(), 1);
    assert_eq!(scene.counts.primitives, 1);
    assert_eq!(scene.counts.meshes, 1);
    assert_eq!(scene.bounds, Some((Vec3::ZERO, Vec3::new(1.0, 1.0, 0.0))));
    let data = embedded[0].1.data().clone();
    data.validate().unwrap();
    assert_eq!(data.indices, vec![0, 1, 2, 0, 2, 3]);
    // UVs as stored: no V flip.
    assert_eq!(data.uvs[1], Vec2::new(0.0, 1.0));

    let mut world = World::new();
    load_gltf_slice(&b.glb(&rest), None, &mut world, &no_defaults()).unwrap();
    assert_eq!(meshes(&world)[0].1.data(), &data);

    let dir = temp_dir("external");
    std::fs::write(dir.join("quad data.bin"), &b.bin).unwrap();
    std::fs::write(
        dir.join("quad.gltf"),
        b.json(Some("quad%20data.bin"), &rest),
    )
    .unwrap();
    let mut world = World::new();
    load_gltf(&dir.join("quad.gltf"), &mut world, &no_defaults()).unwrap();
    assert_eq!(meshes(&world)[0].1.data(), &data);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn index_widths_and_no_indices() {
    let (p, n, uv, idx) = quad();
    let mut reference = None;
    for component in [5121, 5123, 5125, 0] {
        let mut b = Builder::default();
        let (pa, na, ta) = (b.vec3(&p, true), b.vec3(&n, false), b.vec2(&uv));
        let indices = if component == 0 {
            // Unindexed: the 6 corners spelled out.
            String::new()
        } else {
            format!(r#","indices":{}"#, b.indices(&idx, component))
        };
        let (pa, na, ta) = if component == 0 {
            let mut b2 = Builder::default();
            let pick = |v: &[Vec3]| idx.iter().map(|&i| v[i as usize]).collect::<Vec<_>>();
            let uvs: Vec<Vec2> = idx.iter().map(|&i| uv[i as usize]).collect();
            let r = (
                b2.vec3(&pick(&p), true),
                b2.vec3(&pick(&n), false),
                b2.vec2(&uvs),
            );
            b = b2;
            r
        } else {
            (pa, na, ta)
        };
        let rest = format!(
            r#""meshes":[{{"primitives":[{{"attributes":{{"POSITION":{pa},"NORMAL":{na},"TEXCOORD_0":{ta}}}{indices}}}]}}],"nodes":[{{"mesh":0}}]"#
        );
        let (world, _) = load_str(&b.embedded(&rest)).unwrap();
        let data = meshes(&world)[0].1.data().clone();
        data.validate().unwrap();
        if component == 0 {
            assert_eq!(data.indices, vec![0, 1, 2, 3, 4, 5]);
        } else {
            assert_eq!(data.indices, idx, "component type {component}");
            match &reference {
                None => reference = Some(data),
                Some(r) => assert_eq!(r, &data),
            }
        }
    }
}

#[test]
fn accessors_of_the_wrong_type_for_their_use_are_clear_errors() {
    // Float indices made the `gltf` crate reach `unreachable!()`; u32 positions are allowed
    // neither by glTF nor by KHR_mesh_quantization.
    let (p, n, uv, idx) = quad();
    for (what, float_indices) in [("float indices", true), ("u32 positions", false)] {
        let mut b = Builder::default();
        let pa = if float_indices {
            b.vec3(&p, true)
        } else {
            b.accessor(&[0; 48], 5125, "VEC3", 4, r#","min":[0,0,0],"max":[0,0,0]"#)
        };
        let (na, ta) = (b.vec3(&n, false), b.vec2(&uv));
        let ia = if float_indices {
            let bytes: Vec<u8> = idx.iter().flat_map(|&i| (i as f32).to_le_bytes()).collect();
            b.accessor(&bytes, 5126, "SCALAR", idx.len(), "")
        } else {
            b.indices(&idx, 5123)
        };
        let rest = format!(
            r#""meshes":[{{"primitives":[{{"attributes":{{"POSITION":{pa},"NORMAL":{na},"TEXCOORD_0":{ta}}},"indices":{ia}}}]}}],"nodes":[{{"mesh":0}}]"#
        );
        match load_str(&b.embedded(&rest)) {
            Err(AssetError::Accessor { message, .. }) => {
                println!("{what}: {message}");
                let used_as = if float_indices { "Indices" } else { "Position" };
                assert!(message.contains(used_as), "{what}: {message}");
            }
            other => panic!("{what}: {:?}", other.map(|_| ())),
        }
    }
}

#[test]
fn missing_normals_become_flat_normals() {
    // A bent quad (two triangles at 90°) without NORMAL.
    let p = [
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::new(0.0, 0.0, -1.0),
    ];
    let mut b = Builder::default();
    let pa = b.vec3(&p, true);
    let ia = b.indices(&[0, 1, 2, 0, 3, 1], 5123);
    let rest = format!(
        r#""meshes":[{{"primitives":[{{"attributes":{{"POSITION":{pa}}},"indices":{ia}}}]}}],"nodes":[{{"mesh":0}}]"#
    );
    let (world, _) = load_str(&b.embedded(&rest)).unwrap();
    let data = meshes(&world)[0].1.data().clone();
    data.validate().unwrap();
    assert_eq!(data.vertex_count(), 6, "split per triangle");
    for (i, n) in data.normals.iter().enumerate() {
        let expected = if i < 3 { Vec3::Z } else { Vec3::NEG_Y };
        assert!(n.abs_diff_eq(expected, 1e-6), "{i}: {n}");
    }
    assert!(
        data.uvs.iter().all(|uv| *uv == Vec2::ZERO),
        "missing UVs are zeros"
    );
    assert!(data.tangents.iter().all(|t| t.is_finite()));
}

#[test]
fn morph_targets_survive_flat_normals_and_load_with_their_weights() {
    // The bent quad without NORMAL again, with a target lifting every vertex by its index and
    // default weights on the mesh: the split vertices keep their own offsets.
    let p = [
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::new(0.0, 0.0, -1.0),
    ];
    let lift: Vec<Vec3> = (0..4).map(|i| Vec3::Y * i as f32).collect();
    let mut b = Builder::default();
    let pa = b.vec3(&p, true);
    let ta = b.vec3(&lift, true);
    let ia = b.indices(&[0, 1, 2, 0, 3, 1], 5123);
    let rest = format!(
        r#""meshes":[{{"primitives":[{{"attributes":{{"POSITION":{pa}}},"indices":{ia},"targets":[{{"POSITION":{ta}}}]}}],"weights":[0.75]}}],"nodes":[{{"mesh":0}}]"#
    );
    let (world, _) = load_str(&b.embedded(&rest)).unwrap();
    let (entity, mesh) = {
        let mut q = world.query::<(hecs::Entity, &Mesh)>();
        let (e, m) = q.iter().next().unwrap();
        (e, m.clone())
    };
    let data = mesh.data();
    data.validate().unwrap();
    assert_eq!(data.morph_targets.len(), 1);
    for (i, q) in data.positions.iter().enumerate() {
        let original = p.iter().position(|o| o == q).unwrap();
        assert_eq!(data.morph_targets[0].positions[i], lift[original], "{i}");
    }
    let weights = world.get::<&glint_scene::MorphWeights>(entity).unwrap();
    assert_eq!(weights.weights, vec![0.75]);
}

#[test]
fn hierarchy_composes_a_rotated_scaled_parent() {
    let (b, _) = quad_file("");
    let parent_r = Quat::from_rotation_y(std::f32::consts::FRAC_PI_2);
    let child_r = Quat::from_rotation_x(0.3);
    let rest = format!(
        r#""meshes":[{{"primitives":[{{"attributes":{{"POSITION":0,"NORMAL":1,"TEXCOORD_0":2}},"indices":3}}]}}],
        "nodes":[
          {{"children":[1],"translation":[1,0,0],"rotation":[{},{},{},{}],"scale":[2,2,2]}},
          {{"mesh":0,"translation":[0,0,1],"rotation":[{},{},{},{}],"scale":[1,3,1]}}],
        "scenes":[{{"nodes":[0]}}]"#,
        parent_r.x, parent_r.y, parent_r.z, parent_r.w, child_r.x, child_r.y, child_r.z, child_r.w
    );
    let (world, scene) = load_str(&b.embedded(&rest)).unwrap();
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    let (t, ..) = meshes(&world)[0];
    let expected = Mat4::from_scale_rotation_translation(Vec3::splat(2.0), parent_r, Vec3::X)
        * Mat4::from_scale_rotation_translation(Vec3::new(1.0, 3.0, 1.0), child_r, Vec3::Z);
    assert!(t.matrix().abs_diff_eq(expected, 1e-5), "{t:?}");
    assert!(t.translation.abs_diff_eq(Vec3::new(3.0, 0.0, 0.0), 1e-5));
    assert!(t.scale.abs_diff_eq(Vec3::new(2.0, 6.0, 2.0), 1e-5));

    // A non-uniformly scaled parent over a rotated child shears its world matrix: the scene
    // graph composes the two exactly (no Transform has to hold the shear), silently.
    let rest = r#""meshes":[{"primitives":[{"attributes":{"POSITION":0,"NORMAL":1,"TEXCOORD_0":2},"indices":3}]}],
        "nodes":[{"children":[1,2],"scale":[3,1,1]},
                 {"mesh":0,"rotation":[0,0,0.38268343,0.9238795]},
                 {"mesh":0,"rotation":[0,0,0.38268343,0.9238795]}],
        "scenes":[{"nodes":[0]}]"#;
    let (world, scene) = load_str(&b.embedded(rest)).unwrap();
    assert_eq!(meshes(&world).len(), 2);
    assert_eq!(scene.counts.meshes, 1, "one mesh instanced twice");
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    let expected = glam::DMat4::from_scale(glam::DVec3::new(3.0, 1.0, 1.0))
        * glam::DMat4::from_quat(glam::DQuat::from_rotation_z(std::f64::consts::FRAC_PI_4));
    for (e, _) in world.query::<(hecs::Entity, &Mesh)>().iter() {
        let got = world
            .get::<&glint_scene::GlobalTransform>(e)
            .unwrap()
            .matrix();
        assert!(got.abs_diff_eq(expected, 1e-6), "{got} against {expected}");
    }
}

#[test]
fn a_node_matrix_with_shear_survives_loading() {
    // A node `matrix` no translation, rotation and scale can express: x' = x + 0.5 y.
    let (b, _) = quad_file("");
    let sheared = [
        1.0, 0.0, 0.0, 0.0, 0.5, 1.0, 0.0, 0.0, 0.0, 0.0, 2.0, 0.0, 1.0, 2.0, 3.0, 1.0f64,
    ];
    let parent = glam::DMat4::from_rotation_y(0.4);
    let rest = format!(
        r#""meshes":[{{"primitives":[{{"attributes":{{"POSITION":0,"NORMAL":1,"TEXCOORD_0":2}},"indices":3}}]}}],
        "nodes":[{{"children":[1],"rotation":[0,{},0,{}]}},{{"mesh":0,"matrix":{sheared:?}}}],
        "scenes":[{{"nodes":[0]}}]"#,
        (0.2f64).sin(),
        (0.2f64).cos()
    );
    let (world, scene) = load_str(&b.embedded(&rest)).unwrap();
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    let file = parent * glam::DMat4::from_cols_array(&sheared);
    let draws = glint_scene::extract(&world, &glint_scene::Time::default()).draws;
    assert_eq!(draws.len(), 1);
    // Every vertex where the file's matrices put it.
    for p in &draws[0].mesh.data().positions {
        let p = p.as_dvec3();
        let (got, want) = (draws[0].model.transform_point3(p), file.transform_point3(p));
        assert!((got - want).length() < 1e-6, "{p}: {got} against {want}");
    }
    let node = world
        .query::<(hecs::Entity, &glint_scene::Name)>()
        .iter()
        .find(|(_, n)| n.0 == "node 1")
        .map(|(e, _)| e)
        .unwrap();
    assert!(
        world.get::<&glint_scene::LocalMatrix>(node).is_ok(),
        "kept whole"
    );
}

#[test]
fn matrix_nodes_and_negative_scale() {
    let (b, _) = quad_file("");
    let m = Mat4::from_scale_rotation_translation(
        Vec3::new(-1.0, 2.0, 1.0),
        Quat::from_rotation_z(0.5),
        Vec3::new(0.0, 0.0, 5.0),
    );
    let cols: Vec<String> = m.to_cols_array().iter().map(|v| v.to_string()).collect();
    let rest = format!(
        r#""meshes":[{{"primitives":[{{"attributes":{{"POSITION":0,"NORMAL":1,"TEXCOORD_0":2}},"indices":3}}]}}],"nodes":[{{"mesh":0,"matrix":[{}]}}]"#,
        cols.join(",")
    );
    let (world, _) = load_str(&b.embedded(&rest)).unwrap();
    let (t, ..) = meshes(&world)[0];
    assert!(t.matrix().abs_diff_eq(m, 1e-5), "{t:?}");
}

#[test]
fn materials_map_to_blinn_phong_with_textures_and_wraps() {
    let png = encode_png(2, 2, &[255; 16]).unwrap();
    let (b, rest) = quad_file(
        r#"{"pbrMetallicRoughness":{"baseColorFactor":[0.5,0.25,1.0,1.0],"metallicFactor":0.25,"roughnessFactor":0.5,
            "baseColorTexture":{"index":0}},"normalTexture":{"index":1,"scale":0.5}}"#,
    );
    let img_uri = format!("data:image/png;base64,{}", base64_encode(&png));
    let rest = format!(
        r#"{rest},"images":[{{"uri":"{img_uri}"}}],"samplers":[{{"wrapS":33071,"wrapT":33648}}],
        "textures":[{{"source":0,"sampler":0}},{{"source":0}}]"#
    );
    let (world, scene) = load_str(&b.embedded(&rest)).unwrap();
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    assert_eq!((scene.counts.materials, scene.counts.textures), (1, 2));
    let (_, _, m) = &meshes(&world)[0];
    // A metal with a base colour texture: converted per texel. The white texture's diffuse
    // keeps 1 − 0.25 × 0.7 of it, its specular map holds mix(F0, base, 0.25) and the gloss of
    // roughness 0.5 (shininess 30) under the material's 4096.
    let base = Vec3::new(0.5, 0.25, 1.0);
    assert_eq!(m.base_color, base);
    assert_eq!(m.specular_color, Vec3::ONE);
    assert_eq!(m.specular_strength, 1.0);
    assert_eq!(m.shininess, 4096.0);
    assert_eq!(m.ambient, crate::GLTF_AMBIENT);
    let bc = m.base_color_texture.as_ref().unwrap().data();
    assert!(bc.srgb);
    assert_eq!(bc.wrap, [WrapMode::ClampToEdge, WrapMode::MirroredRepeat]);
    let diffuse = srgb_decode(bc.texel(0, 0)[0]);
    assert!((diffuse - 0.825).abs() < 0.005, "{diffuse}");
    let sm = m.specular_texture.as_ref().unwrap().data();
    assert!(!sm.srgb);
    let want = Vec3::splat(0.04).lerp(base, 0.25);
    let texel = sm.texel(1, 1);
    for c in 0..3 {
        assert!(
            (texel[c] - want[c]).abs() <= 0.5 / 255.0,
            "{texel:?} {want}"
        );
    }
    let shininess = 4097f32.powf(texel[3]) - 1.0;
    assert!(
        (shininess - (2.0 / 0.0625 - 2.0)).abs() < 1.5,
        "{shininess}"
    );
    let nt = m.normal_texture.as_ref().unwrap().data();
    assert!(!nt.srgb);
    assert_eq!(nt.wrap, [WrapMode::Repeat; 2], "no sampler → repeat");
    assert_eq!(m.normal_scale, 0.5);

    // Roughness 0 and 1 stay in range; KHR_materials_specular sets strength and colour.
    assert_eq!(crate::roughness_to_shininess(0.0), 4096.0);
    assert_eq!(crate::roughness_to_shininess(1.0), 1.0);
    let (b, rest) = quad_file(
        r#"{"pbrMetallicRoughness":{"metallicFactor":0.0},"extensions":{"KHR_materials_specular":{"specularFactor":0.5,"specularColorFactor":[10,5,0]}}}"#,
    );
    let rest = format!(r#"{rest},"extensionsUsed":["KHR_materials_specular"]"#);
    let (world, _) = load_str(&b.embedded(&rest)).unwrap();
    let (_, _, m) = &meshes(&world)[0];
    assert_eq!(m.specular_strength, 0.5);
    assert!(m.specular_color.abs_diff_eq(Vec3::new(0.4, 0.2, 0.0), 1e-6));
    assert!(
        m.base_color.abs_diff_eq(Vec3::ONE, 1e-6),
        "glTF default base colour is white"
    );
}

#[test]
fn emissive_factor_strength_and_texture() {
    let png = encode_png(2, 2, &[200; 16]).unwrap();
    let img_uri = format!("data:image/png;base64,{}", base64_encode(&png));
    let (b, rest) = quad_file(
        r#"{"emissiveFactor":[1.0,0.5,0.25],"emissiveTexture":{"index":0},
            "extensions":{"KHR_materials_emissive_strength":{"emissiveStrength":40.0}}}"#,
    );
    let rest = format!(
        r#"{rest},"images":[{{"uri":"{img_uri}"}}],"textures":[{{"source":0}}],
        "extensionsUsed":["KHR_materials_emissive_strength"],
        "extensionsRequired":["KHR_materials_emissive_strength"]"#
    );
    let (world, scene) = load_str(&b.embedded(&rest)).unwrap();
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    let (_, _, m) = &meshes(&world)[0];
    assert_eq!(m.emissive, Vec3::new(1.0, 0.5, 0.25));
    assert_eq!(m.emissive_strength, 40.0);
    assert_eq!(m.emission(), Vec3::new(40.0, 20.0, 10.0));
    assert!(m.emissive_texture.as_ref().unwrap().data().srgb);

    // A black factor emits nothing: its texture is not kept (no map path for nothing).
    let (b, rest) = quad_file(r#"{"emissiveTexture":{"index":0}}"#);
    let rest = format!(r#"{rest},"images":[{{"uri":"{img_uri}"}}],"textures":[{{"source":0}}]"#);
    let (world, _) = load_str(&b.embedded(&rest)).unwrap();
    let (_, _, m) = &meshes(&world)[0];
    assert_eq!(m.emission(), Vec3::ZERO);
    assert!(m.emissive_texture.is_none());
}

#[test]
fn missing_and_oversized_images_fall_back_to_the_placeholder() {
    let wide = encode_png(16385, 1, &vec![128; 16385 * 4]).unwrap();
    let (b, rest) = quad_file(
        r#"{"pbrMetallicRoughness":{"baseColorTexture":{"index":0},"metallicFactor":0},"normalTexture":{"index":1}}"#,
    );
    let rest = format!(
        r#"{rest},"images":[{{"uri":"no_such_image.png"}},{{"uri":"data:image/png;base64,{}"}}],"textures":[{{"source":0}},{{"source":1}}]"#,
        base64_encode(&wide)
    );
    let dir = temp_dir("images");
    std::fs::write(dir.join("scene.gltf"), b.embedded(&rest)).unwrap();
    let mut world = World::new();
    let scene = load_gltf(&dir.join("scene.gltf"), &mut world, &no_defaults()).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(scene.warnings.len(), 2, "{:?}", scene.warnings);
    assert!(
        scene.warnings[0].contains("no_such_image.png"),
        "{}",
        scene.warnings[0]
    );
    assert!(scene.warnings[1].contains("16385"), "{}", scene.warnings[1]);
    let (_, _, m) = &meshes(&world)[0];
    let placeholder = crate::placeholder_texture_data(true);
    assert_eq!(
        m.base_color_texture.as_ref().unwrap().data().rgba8,
        placeholder.rgba8
    );
    assert!(m.base_color_texture.as_ref().unwrap().data().srgb);
    let normal = m.normal_texture.as_ref().unwrap().data();
    assert_eq!((normal.width, normal.srgb), (8, false));
}

#[test]
fn degenerate_uvs_warn_once_and_give_no_nan() {
    let (p, n, _, idx) = quad();
    let mut b = Builder::default();
    let (pa, na, ta) = (
        b.vec3(&p, true),
        b.vec3(&n, false),
        b.vec2(&[Vec2::splat(0.5); 4]),
    );
    let ia = b.indices(&idx, 5123);
    // A second primitive with zero normals and good UVs.
    let (pb, nb, tb) = (
        b.vec3(&p, true),
        b.vec3(&[Vec3::ZERO; 4], false),
        b.vec2(&quad().2),
    );
    let rest = format!(
        r#""meshes":[{{"primitives":[{{"attributes":{{"POSITION":{pa},"NORMAL":{na},"TEXCOORD_0":{ta}}},"indices":{ia}}},
            {{"attributes":{{"POSITION":{pb},"NORMAL":{nb},"TEXCOORD_0":{tb}}},"indices":{ia}}}]}}],"nodes":[{{"mesh":0}}]"#
    );
    let (world, scene) = load_str(&b.embedded(&rest)).unwrap();
    let degenerate: Vec<_> = scene
        .warnings
        .iter()
        .filter(|w| w.contains("degenerate"))
        .collect();
    assert_eq!(degenerate.len(), 1, "{:?}", scene.warnings);
    assert!(
        scene
            .warnings
            .iter()
            .any(|w| w.contains("zero or non-finite normals"))
    );
    for (_, mesh, _) in meshes(&world) {
        let d = mesh.data();
        d.validate().unwrap();
        assert!(
            d.normals
                .iter()
                .all(|n| n.is_finite() && (n.length() - 1.0).abs() < 1e-5)
        );
        assert!(
            d.tangents
                .iter()
                .all(|t| t.is_finite() && t.truncate().dot(Vec3::Z).abs() < 1e-5)
        );
    }
}

#[test]
fn lights_and_cameras() {
    let (b, _) = quad_file("");
    let down = Quat::from_rotation_x(-std::f32::consts::FRAC_PI_2);
    let rest = format!(
        r#""extensionsUsed":["KHR_lights_punctual"],
        "extensions":{{"KHR_lights_punctual":{{"lights":[
            {{"type":"directional","color":[1,0.5,0.25],"intensity":3}},
            {{"type":"point","intensity":20,"range":7}},
            {{"type":"point"}},
            {{"type":"spot","intensity":5,"spot":{{"innerConeAngle":0.2,"outerConeAngle":0.6}}}}]}}}},
        "cameras":[{{"type":"perspective","perspective":{{"yfov":0.8,"znear":0.05}}}},
                   {{"type":"orthographic","orthographic":{{"xmag":1,"ymag":1,"znear":0.1,"zfar":10}}}}],
        "meshes":[{{"primitives":[{{"attributes":{{"POSITION":0,"NORMAL":1,"TEXCOORD_0":2}},"indices":3}}]}}],
        "nodes":[{{"mesh":0}},
          {{"rotation":[{},{},{},{}],"extensions":{{"KHR_lights_punctual":{{"light":0}}}}}},
          {{"translation":[1,2,3],"extensions":{{"KHR_lights_punctual":{{"light":1}}}}}},
          {{"extensions":{{"KHR_lights_punctual":{{"light":2}}}}}},
          {{"rotation":[{},{},{},{}],"extensions":{{"KHR_lights_punctual":{{"light":3}}}}}},
          {{"translation":[0,1,5],"scale":[2,2,2],"camera":0}},
          {{"camera":1}}],
        "scenes":[{{"nodes":[0,1,2,3,4,5,6]}}]"#,
        down.x, down.y, down.z, down.w, down.x, down.y, down.z, down.w
    );
    let mut world = World::new();
    let options = LoadOptions {
        size: glam::UVec2::new(320, 200),
        ..LoadOptions::default()
    };
    let scene = load_gltf_slice(b.embedded(&rest).as_bytes(), None, &mut world, &options).unwrap();
    assert_eq!((scene.counts.lights, scene.counts.cameras), (4, 1));
    assert!(scene.default_light.is_none() && scene.default_camera.is_none());
    assert_eq!(
        scene.warnings.len(),
        1,
        "the orthographic camera: {:?}",
        scene.warnings
    );

    let dirs: Vec<DirectionalLight> = world.query::<&DirectionalLight>().iter().copied().collect();
    assert_eq!(dirs.len(), 1);
    assert!(
        dirs[0].direction.abs_diff_eq(Vec3::NEG_Y, 1e-6),
        "node −Z rotated down: {:?}",
        dirs[0]
    );
    assert_eq!(
        (dirs[0].color, dirs[0].intensity),
        (Vec3::new(1.0, 0.5, 0.25), 3.0)
    );

    let mut points: Vec<(Transform, PointLight)> = world
        .query::<(hecs::Entity, &PointLight)>()
        .iter()
        .map(|(e, l)| (placed(&world, e), *l))
        .collect();
    points.sort_by(|a, b| b.1.intensity.total_cmp(&a.1.intensity));
    assert_eq!(points.len(), 2);
    // The spot keeps its cone and shines along its node's −Z (turned down).
    let spots = glint_scene::extract(&world, &glint_scene::Time::default()).spot_lights;
    assert_eq!(spots.len(), 1);
    assert_eq!(
        (
            spots[0].light.inner_angle,
            spots[0].light.outer_angle,
            spots[0].light.intensity
        ),
        (0.2, 0.6, 5.0)
    );
    assert!(
        spots[0].direction.abs_diff_eq(glam::DVec3::NEG_Y, 1e-6),
        "{:?}",
        spots[0]
    );
    assert_eq!(points[0].0.translation, Vec3::new(1.0, 2.0, 3.0));
    assert_eq!((points[0].1.intensity, points[0].1.range), (20.0, 7.0));
    assert_eq!(
        (points[1].1.intensity, points[1].1.range),
        (1.0, f32::INFINITY)
    );

    // The camera hangs below its (scaled) node; the view takes the rigid part.
    let views = glint_scene::extract(&world, &glint_scene::Time::default()).cameras;
    assert_eq!(views.len(), 1);
    let c = &views[0].camera;
    assert_eq!((c.fov_y, c.near, c.far), (0.8, 0.05, 1000.0));
    assert_eq!(c.size, glam::UVec2::new(320, 200));
    assert_eq!(views[0].position, glam::DVec3::new(0.0, 1.0, 5.0));
    assert!(views[0].rotation.abs_diff_eq(glam::DQuat::IDENTITY, 1e-12));
}

#[test]
fn defaults_frame_the_scene() {
    let (b, _) = quad_file("");
    let rest = r#""meshes":[{"primitives":[{"attributes":{"POSITION":0,"NORMAL":1,"TEXCOORD_0":2},"indices":3}]}],
        "nodes":[{"mesh":0,"translation":[10,0,0],"scale":[4,2,1]}]"#;
    let mut world = World::new();
    let scene = load_gltf_slice(
        b.embedded(rest).as_bytes(),
        None,
        &mut world,
        &LoadOptions::default(),
    )
    .unwrap();
    let (lo, hi) = scene.bounds.unwrap();
    assert!(
        lo.abs_diff_eq(Vec3::new(10.0, 0.0, 0.0), 1e-6)
            && hi.abs_diff_eq(Vec3::new(14.0, 2.0, 0.0), 1e-6)
    );
    assert!(
        world
            .get::<&DirectionalLight>(scene.default_light.unwrap())
            .is_ok()
    );
    let cam = scene.default_camera.unwrap();
    let camera = world.get::<&Camera>(cam).unwrap().clone();
    let t = *world.get::<&Transform>(cam).unwrap();
    assert_eq!(camera.size, LoadOptions::default().size);
    let centre = (lo + hi) * 0.5;
    let radius = (hi - lo).length() * 0.5;
    let forward = t.rotation * Vec3::NEG_Z;
    let to_centre = centre - t.translation;
    assert!(
        forward.dot(to_centre.normalize()) > 0.9999,
        "looks at the centre"
    );
    assert!(
        t.translation.y > centre.y && t.translation.z > centre.z,
        "front-above"
    );
    let distance = to_centre.length();
    assert!(
        radius / distance < (camera.fov_y * 0.5).sin(),
        "sphere fits vertically"
    );
    assert!(camera.near < distance - radius && camera.far > distance + radius);
    // The node, its primitive, the default light and camera.
    assert_eq!(scene.entities.len(), 4);
}

#[test]
fn errors_name_the_problem() {
    let (b, rest) = quad_file("");
    let good = b.embedded(&rest);
    assert!(load_str(&good).is_ok());

    // JSON error.
    let err = load_str(&good[..good.len() - 5]).err().unwrap();
    assert!(matches!(err, AssetError::Json { .. }), "{err}");
    assert!(err.to_string().contains("<memory>"), "{err}");

    // Truncated .glb, at several cut points.
    let glb = b.glb(&rest);
    let mut world = World::new();
    assert!(load_gltf_slice(&glb, None, &mut world, &no_defaults()).is_ok());
    for cut in [4, 11, 20, glb.len() / 2, glb.len() - 3] {
        let err = load_gltf_slice(&glb[..cut], None, &mut world, &no_defaults()).unwrap_err();
        assert!(
            matches!(err, AssetError::Glb { .. } | AssetError::Json { .. }),
            "cut {cut}: {err}"
        );
    }

    // Missing .bin (named in the error), and a .bin shorter than byteLength.
    let dir = temp_dir("errors");
    let path = dir.join("scene.gltf");
    std::fs::write(&path, b.json(Some("scene.bin"), &rest)).unwrap();
    let err = load_gltf(&path, &mut world, &no_defaults()).unwrap_err();
    assert!(matches!(err, AssetError::Buffer { index: 0, .. }), "{err}");
    assert!(
        err.to_string().contains("scene.bin") && err.to_string().contains("scene.gltf"),
        "{err}"
    );
    std::fs::write(dir.join("scene.bin"), &b.bin[..10]).unwrap();
    let err = load_gltf(&path, &mut world, &no_defaults()).unwrap_err();
    assert!(err.to_string().contains("byteLength"), "{err}");
    let err = load_gltf(&dir.join("absent.gltf"), &mut world, &no_defaults()).unwrap_err();
    assert!(matches!(err, AssetError::Io { .. }), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();

    // Accessor out of range: POSITION claims 40 vertices (normals too, to stay consistent).
    let mut b2 = b.clone();
    b2.accessors[0] = b2.accessors[0].replace(r#""count":4"#, r#""count":40"#);
    let err = load_str(&b2.embedded(&rest)).err().unwrap();
    assert!(
        matches!(err, AssetError::Accessor { index: 0, .. }),
        "{err}"
    );

    // A bufferView past its buffer.
    let mut b3 = b.clone();
    b3.views[0] = b3.views[0].replace(r#""byteLength":48"#, r#""byteLength":4800"#);
    let err = load_str(&b3.embedded(&rest)).err().unwrap();
    assert!(matches!(err, AssetError::Invalid { .. }), "{err}");

    // An index past the vertex count.
    let (p, n, uv, _) = quad();
    let mut b4 = Builder::default();
    let (pa, na, ta) = (b4.vec3(&p, true), b4.vec3(&n, false), b4.vec2(&uv));
    let ia = b4.indices(&[0, 1, 2, 0, 2, 9], 5123);
    let rest4 = format!(
        r#""meshes":[{{"primitives":[{{"attributes":{{"POSITION":{pa},"NORMAL":{na},"TEXCOORD_0":{ta}}},"indices":{ia}}}]}}],"nodes":[{{"mesh":0}}]"#
    );
    let err = load_str(&b4.embedded(&rest4)).err().unwrap();
    assert!(
        matches!(
            err,
            AssetError::Mesh {
                mesh: 0,
                primitive: 0,
                ..
            }
        ),
        "{err}"
    );
    assert!(err.to_string().contains("index 9"), "{err}");

    // Unsupported required extension.
    let draco = format!(
        r#"{rest},"extensionsUsed":["KHR_draco_mesh_compression"],"extensionsRequired":["KHR_draco_mesh_compression"]"#
    );
    let err = load_str(&b.embedded(&draco)).err().unwrap();
    assert!(
        matches!(&err, AssetError::UnsupportedExtension { extension, .. } if extension == "KHR_draco_mesh_compression"),
        "{err}"
    );

    // Schema error: a mesh referring to accessor 99.
    let bad_ref = rest.replace(r#""POSITION":0"#, r#""POSITION":99"#);
    let err = load_str(&b.embedded(&bad_ref)).err().unwrap();
    assert!(matches!(err, AssetError::Invalid { .. }), "{err}");

    // An external buffer without a base folder.
    let err = load_str(&b.json(Some("scene.bin"), &rest)).err().unwrap();
    assert!(matches!(err, AssetError::Buffer { .. }), "{err}");

    // A GLB whose buffer has no BIN chunk.
    let json_only = b.json(None, &rest);
    let err = load_str(&json_only).err().unwrap();
    assert!(matches!(err, AssetError::Buffer { .. }), "{err}");
}

#[test]
fn strips_and_fans_become_lists_in_their_winding() {
    // The quad: 0 top-left, 1 bottom-left, 2 bottom-right, 3 top-right (counter-clockwise seen
    // from +Z). As a strip 0 1 3 2 and as a fan 0 1 2 3 it is the same two front faces.
    for (mode, order, want) in [
        (5, [0u32, 1, 3, 2], [0u32, 1, 3, 1, 2, 3]),
        (6, [0, 1, 2, 3], [1, 2, 0, 2, 3, 0]),
    ] {
        let (p, n, uv, _) = quad();
        let mut b = Builder::default();
        let (pa, na, ta) = (b.vec3(&p, true), b.vec3(&n, false), b.vec2(&uv));
        let ia = b.indices(&order, 5125);
        let rest = format!(
            r#""meshes":[{{"primitives":[{{"attributes":{{"POSITION":{pa},"NORMAL":{na},"TEXCOORD_0":{ta}}},"indices":{ia},"mode":{mode}}}]}}],"nodes":[{{"mesh":0}}]"#
        );
        let (world, scene) = load_str(&b.embedded(&rest)).unwrap();
        assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
        let data = meshes(&world)[0].1.data().clone();
        assert_eq!(data.indices, want, "mode {mode}");
        for tri in data.indices.chunks_exact(3) {
            let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| data.positions[i as usize]);
            assert!(
                (b - a).cross(c - a).z > 0.0,
                "mode {mode}: {tri:?} faces away"
            );
        }
    }
    // Two indices make no triangle: the primitive is skipped with a warning, not an error.
    let (p, n, uv, _) = quad();
    let mut b = Builder::default();
    let (pa, na, ta) = (b.vec3(&p, true), b.vec3(&n, false), b.vec2(&uv));
    let ia = b.indices(&[0, 1], 5125);
    let rest = format!(
        r#""meshes":[{{"primitives":[{{"attributes":{{"POSITION":{pa},"NORMAL":{na},"TEXCOORD_0":{ta}}},"indices":{ia},"mode":6}}]}}],"nodes":[{{"mesh":0}}]"#
    );
    let (world, scene) = load_str(&b.embedded(&rest)).unwrap();
    assert!(meshes(&world).is_empty());
    assert_eq!(scene.warnings.len(), 1, "{:?}", scene.warnings);
}

#[test]
fn non_triangle_primitives_are_skipped() {
    let (b, _) = quad_file("");
    let rest = r#""meshes":[{"primitives":[{"attributes":{"POSITION":0},"mode":1},
        {"attributes":{"POSITION":0,"NORMAL":1,"TEXCOORD_0":2},"indices":3}]}],"nodes":[{"mesh":0}]"#;
    let (world, scene) = load_str(&b.embedded(rest)).unwrap();
    assert_eq!(meshes(&world).len(), 1);
    assert_eq!(scene.warnings.len(), 1, "{:?}", scene.warnings);
}

fn srgb_decode(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

#[test]
fn animations_play_the_files_keys_exactly_and_interpolate_between() {
    use glint_scene::{AnimationPlayer, Time, play_animations};
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes/animated.gltf");
    let mut world = World::new();
    let scene = load_gltf(&path, &mut world, &no_defaults()).unwrap();
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    assert_eq!(scene.counts.animations, 1);
    assert_eq!(world.query::<&AnimationPlayer>().iter().count(), 1);
    // The cubes, by where they rest: the bouncer at x = 1.5, the blinker at x = −1.5.
    let entity_at = |world: &World, x: f32| {
        world
            .query::<(hecs::Entity, &Mesh)>()
            .iter()
            .map(|(e, _)| e)
            .find(|&e| (placed(world, e).translation.x - x).abs() < 1e-6)
            .unwrap()
    };
    let (bouncer, blinker) = (entity_at(&world, 1.5), entity_at(&world, -1.5));
    // The file's data (see `procedural::animated_scene`): turntable angle linear in quarter
    // turns a second; bounce a Hermite spline through y = 0.5, 1.6, 0.5 with slopes 2.2, 0,
    // −2.2; blink scale 0.8 and 0.4 held a second each.
    let hermite = |s: f32, p0: f32, m0: f32, p1: f32, m1: f32| {
        let (s2, s3) = (s * s, s * s * s);
        (2.0 * s3 - 3.0 * s2 + 1.0) * p0
            + (s3 - 2.0 * s2 + s) * m0
            + (-2.0 * s3 + 3.0 * s2) * p1
            + (s3 - s2) * m1
    };
    let bounce_y = |t: f32| {
        if t <= 1.0 {
            hermite(t, 0.5, 2.2, 1.6, 0.0)
        } else {
            hermite(t - 1.0, 1.6, 0.0, 0.5, -2.2)
        }
    };
    let time = Time::with_step(0.25);
    for frame in 0..=16u64 {
        let t = frame as f32 * 0.25;
        let mut at = time;
        at.frame = frame;
        play_animations(&mut world, &at);
        // The channels write the nodes' local transforms; the tree places the meshes.
        glint_scene::propagate_transforms(&mut world);
        let turn = Quat::from_rotation_y(t % 4.0 * std::f32::consts::FRAC_PI_2);
        let local = Vec3::new(1.5, bounce_y(t % 2.0), 0.0);
        let want = turn * local;
        let got = placed(&world, bouncer).translation;
        assert!(
            got.abs_diff_eq(want, 1e-5),
            "t = {t}: bouncer at {got}, want {want}"
        );
        let got_rotation = placed(&world, bouncer).rotation;
        assert!(
            got_rotation.dot(turn).abs() > 1.0 - 1e-6,
            "t = {t}: {got_rotation}"
        );
        let scale = if ((t % 4.0).floor() as u32).is_multiple_of(2) {
            0.8
        } else {
            0.4
        };
        let got = placed(&world, blinker).scale;
        assert!(
            got.abs_diff_eq(Vec3::splat(scale), 1e-6),
            "t = {t}: blinker scale {got}"
        );
    }
}

#[test]
fn broken_animation_channels_are_skipped_and_the_model_still_loads() {
    // One good channel and three broken ones: a float index accessor used as key times is
    // fine, but u16 key times, counts that disagree and decreasing times are not.
    let (mut b, _) = quad_file("");
    let f = |v: &[f32]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
    let good_t = b.accessor(
        &f(&[0.0, 1.0]),
        5126,
        "SCALAR",
        2,
        r#","min":[0],"max":[1]"#,
    );
    let good_v = b.vec3(&[Vec3::ZERO, Vec3::Y], false);
    let u16_t = b.accessor(&[0, 0, 1, 0], 5123, "SCALAR", 2, "");
    let three_v = b.vec3(&[Vec3::ZERO, Vec3::Y, Vec3::X], false);
    let down_t = b.accessor(
        &f(&[1.0, 0.5]),
        5126,
        "SCALAR",
        2,
        r#","min":[0.5],"max":[1]"#,
    );
    let rest = format!(
        r#""meshes":[{{"primitives":[{{"attributes":{{"POSITION":0,"NORMAL":1,"TEXCOORD_0":2}},"indices":3}}]}}],
        "nodes":[{{"mesh":0}}],"scenes":[{{"nodes":[0]}}],
        "animations":[{{"samplers":[
            {{"input":{good_t},"output":{good_v}}},
            {{"input":{u16_t},"output":{good_v}}},
            {{"input":{good_t},"output":{three_v}}},
            {{"input":{down_t},"output":{good_v}}}],
          "channels":[
            {{"sampler":0,"target":{{"node":0,"path":"translation"}}}},
            {{"sampler":1,"target":{{"node":0,"path":"scale"}}}},
            {{"sampler":2,"target":{{"node":0,"path":"scale"}}}},
            {{"sampler":3,"target":{{"node":0,"path":"scale"}}}},
            {{"sampler":0,"target":{{"node":0,"path":"bogus"}}}},
            {{"sampler":0,"target":{{"node":99,"path":"scale"}}}}]}}]"#
    );
    // (The last two found by fuzzing: gltf-json leaves a channel's target unvalidated.)
    let (_, scene) = load_str(&b.embedded(&rest)).unwrap();
    assert_eq!(scene.counts.animations, 1);
    let skipped: Vec<_> = scene
        .warnings
        .iter()
        .filter(|w| w.contains("skipped"))
        .collect();
    assert_eq!(skipped.len(), 5, "{:?}", scene.warnings);
}

#[test]
fn quantized_attributes_and_sparse_accessors_load() {
    // KHR_mesh_quantization: u16 positions (not normalised, scaled by the node), i8 normalised
    // normals, u16 normalised UVs; the positions accessor overrides vertex 2 sparsely.
    let mut b = Builder::default();
    let u16s = |v: &[u16]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
    let pa_view = u16s(&[0, 0, 0, 100, 0, 0, 7, 7, 7, 0, 100, 0]);
    let pa = b.accessor(
        &pa_view,
        5123,
        "VEC3",
        4,
        r#","min":[0,0,0],"max":[100,100,0]"#,
    );
    let sparse_indices = b.view(&[2]);
    let sparse_values = b.view(&u16s(&[100, 100, 0]));
    b.accessors[pa] = b.accessors[pa].trim_end_matches('}').to_string()
        + &format!(
            r#","sparse":{{"count":1,"indices":{{"bufferView":{sparse_indices},"componentType":5121}},"values":{{"bufferView":{sparse_values}}}}}}}"#
        );
    let na = b.accessor(
        &[0, 0, 127, 0, 0, 127, 0, 0, 127, 0, 0, 127],
        5120,
        "VEC3",
        4,
        r#","normalized":true"#,
    );
    let ta = b.accessor(
        &u16s(&[0, 0, 65535, 0, 65535, 65535, 0, 65535]),
        5123,
        "VEC2",
        4,
        r#","normalized":true"#,
    );
    let ia = b.indices(&[0, 1, 2, 0, 2, 3], 5121);
    let rest = format!(
        r#""extensionsUsed":["KHR_mesh_quantization"],"extensionsRequired":["KHR_mesh_quantization"],
        "meshes":[{{"primitives":[{{"attributes":{{"POSITION":{pa},"NORMAL":{na},"TEXCOORD_0":{ta}}},"indices":{ia}}}]}}],
        "nodes":[{{"mesh":0,"scale":[0.01,0.01,0.01]}}]"#
    );
    let (world, scene) = load_str(&b.embedded(&rest)).unwrap();
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    let (t, mesh, _) = &meshes(&world)[0];
    let data = mesh.data();
    assert_eq!(
        data.positions,
        [
            Vec3::ZERO,
            Vec3::new(100.0, 0.0, 0.0),
            Vec3::new(100.0, 100.0, 0.0),
            Vec3::new(0.0, 100.0, 0.0)
        ]
    );
    assert!(t.scale.abs_diff_eq(Vec3::splat(0.01), 1e-7));
    assert!(data.normals.iter().all(|n| *n == Vec3::Z));
    assert_eq!(data.uvs[2], Vec2::new(1.0, 1.0));

    // A sparse index past the count is a clear error, not a panic.
    let mut b2 = b.clone();
    let at = b2.views_offset(sparse_indices);
    b2.bin[at] = 9;
    match load_str(&b2.embedded(&rest)) {
        Err(e) => assert!(e.to_string().contains("past the count"), "{e}"),
        Ok(_) => panic!("a sparse index of 9 for 4 elements loaded"),
    }
}

#[test]
fn texture_transforms_compose_as_the_extension_says() {
    let png = encode_png(2, 2, &[255; 16]).unwrap();
    let (b, rest) = quad_file(
        r#"{"pbrMetallicRoughness":{"metallicFactor":0,"baseColorTexture":{"index":0,
            "extensions":{"KHR_texture_transform":{"offset":[0.5,0.25],"rotation":1.5707964,"scale":[2,3],"texCoord":1}}}}}"#,
    );
    let uri = format!("data:image/png;base64,{}", base64_encode(&png));
    let rest = format!(
        r#"{rest},"extensionsUsed":["KHR_texture_transform"],"images":[{{"uri":"{uri}"}}],"textures":[{{"source":0}}]"#
    );
    let (world, scene) = load_str(&b.embedded(&rest)).unwrap();
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    let (_, _, m) = &meshes(&world)[0];
    // translation × rotation × scale: (u, v) → (0.5 − 3v, 0.25 + 2u) for a quarter turn.
    let t = m.uv_transform;
    assert!(
        t.transform_point2(Vec2::ZERO)
            .abs_diff_eq(Vec2::new(0.5, 0.25), 1e-6)
    );
    assert!(
        t.transform_point2(Vec2::X)
            .abs_diff_eq(Vec2::new(0.5, 2.25), 1e-6),
        "{t}"
    );
    assert!(
        t.transform_point2(Vec2::Y)
            .abs_diff_eq(Vec2::new(-2.5, 0.25), 1e-6),
        "{t}"
    );
    assert_eq!(m.uv_sets.base_color, 1, "the extension's texCoord wins");
}

#[test]
fn images_the_gltf_crate_would_unwrap_are_errors_or_repaired() {
    // Found by fuzzing: an image in a bufferView without a mimeType made the `gltf` crate
    // unwrap `None` (in a decoding thread, then again on the main one).
    let png = encode_png(2, 2, &[255; 16]).unwrap();
    for (what, image, ok) in [
        ("no mimeType", r#"{"bufferView":VIEW}"#, true),
        ("neither uri nor bufferView", r#"{}"#, false),
        (
            "bufferView out of range",
            r#"{"bufferView":99,"mimeType":"image/png"}"#,
            false,
        ),
    ] {
        let (mut b, rest) = quad_file(
            r#"{"pbrMetallicRoughness":{"metallicFactor":0,"baseColorTexture":{"index":0}}}"#,
        );
        let view = b.view(&png);
        let image = image.replace("VIEW", &view.to_string());
        let rest = format!(r#"{rest},"images":[{image}],"textures":[{{"source":0}}]"#);
        match load_str(&b.embedded(&rest)) {
            Ok((world, scene)) => {
                assert!(ok, "{what}: loaded");
                assert!(scene.warnings.is_empty(), "{what}: {:?}", scene.warnings);
                let (_, _, m) = &meshes(&world)[0];
                let t = m.base_color_texture.as_ref().unwrap().data();
                assert_eq!((t.width, t.height), (2, 2), "{what}: the image is decoded");
            }
            Err(e) => {
                assert!(!ok, "{what}: {e}");
                assert!(e.to_string().contains("image 0"), "{what}: {e}");
            }
        }
    }
}

#[test]
fn skins_load_and_follow_the_files_joints_at_and_between_keys() {
    use crate::procedural::elbow_weight;
    use glint_scene::skin::blend;
    use glint_scene::{AnimationPlayer, Skin, Time, play_animations};
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes/skinned.gltf");
    let mut world = World::new();
    let scene = load_gltf(&path, &mut world, &no_defaults()).unwrap();
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    assert_eq!((scene.counts.animations, scene.counts.skins), (1, 1));
    assert_eq!(world.query::<&AnimationPlayer>().iter().count(), 1);
    let (arm, mesh) = world
        .query::<(hecs::Entity, &Mesh, &Skin)>()
        .iter()
        .map(|(e, m, _)| (e, m.clone()))
        .next()
        .expect("the arm has a Skin");
    let data = mesh.data();
    assert!(data.is_skinned());
    assert_eq!(mesh.joints_needed(), 2);
    // The weights as the file stores them (unsigned-byte joints, float weights).
    for (p, (j, w)) in data
        .positions
        .iter()
        .zip(data.joints.iter().zip(&data.weights))
    {
        let e = elbow_weight(p.y);
        let want = if e == 0.0 { [0, 0, 0, 0] } else { [0, 1, 0, 0] };
        let want = if e == 1.0 { [0, 1, 0, 0] } else { want };
        assert_eq!(j[1], want[1], "{p}");
        assert!((w.y - e).abs() < 1e-6 && (w.x + w.y - 1.0).abs() < 1e-6);
    }
    // At rest (before any step) the skin is the identity: the bind pose.
    let rest = Skin::clone(&world.get::<&Skin>(arm).unwrap());
    for m in &rest.joints {
        assert!(m.abs_diff_eq(Mat4::IDENTITY, 1e-6), "{m}");
    }
    // The file's keys: elbow about Z 0, 70, 0, −70, 0 degrees, shoulder about Y 0, 45, 0, −45,
    // 0, a key every 0.5 s, linear (slerp of a single-axis rotation is linear in its angle).
    let angle = |t: f32, peak: f32| {
        let keys = [0.0, peak, 0.0, -peak, 0.0];
        let k = ((t / 0.5).floor() as usize).min(3);
        let s = t / 0.5 - k as f32;
        (keys[k] + (keys[k + 1] - keys[k]) * s).to_radians()
    };
    let time = Time::with_step(0.125);
    for frame in 0..=16u64 {
        let t = frame as f32 * 0.125;
        let mut at = time;
        at.frame = frame;
        play_animations(&mut world, &at);
        let shoulder = Mat4::from_rotation_y(angle(t, 45.0));
        let elbow = shoulder
            * Mat4::from_translation(Vec3::Y)
            * Mat4::from_rotation_z(angle(t, 70.0))
            * Mat4::from_translation(Vec3::NEG_Y);
        let skin = Skin::clone(&world.get::<&Skin>(arm).unwrap());
        assert!(skin.joints[0].abs_diff_eq(shoulder, 1e-5), "t = {t}");
        assert!(skin.joints[1].abs_diff_eq(elbow, 1e-5), "t = {t}");
        // The arm's tip follows the elbow alone.
        let tip = data.positions.iter().position(|p| p.y == 2.0).unwrap();
        let got = blend(&skin.joints, data.joints[tip], data.weights[tip]);
        let want = elbow.transform_point3(data.positions[tip]);
        assert!(
            got.transform_point3(data.positions[tip].as_dvec3())
                .as_vec3()
                .abs_diff_eq(want, 1e-5)
        );
    }
}

#[test]
fn broken_skins_leave_their_meshes_unskinned_with_a_warning() {
    use glint_scene::Skin;
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes/skinned.gltf");
    let json = std::fs::read_to_string(&path).unwrap();
    let dir = path.parent().unwrap();
    let load = |json: &str| {
        let mut world = World::new();
        let options = no_defaults();
        let scene =
            crate::load_gltf_slice(json.as_bytes(), Some(dir), &mut world, &options).unwrap();
        let skinned = world.query::<&Skin>().iter().count();
        (scene.warnings, skinned)
    };
    // Well formed: one skinned mesh.
    assert_eq!(load(&json), (Vec::new(), 1));
    // A skin of one joint for a mesh using two.
    let (warnings, skinned) = load(&json.replace(r#""joints": [2, 3]"#, r#""joints": [2]"#));
    assert_eq!(skinned, 0);
    assert!(
        warnings.iter().any(|w| w.contains("needs 2 joints")),
        "{warnings:?}"
    );
    // Inverse bind matrices of the wrong type (the joints accessor, VEC4 of bytes).
    let broken = json.replace(
        r#""inverseBindMatrices": 10"#,
        r#""inverseBindMatrices": 8"#,
    );
    assert_ne!(
        broken, json,
        "the test expects accessor 10 to hold the matrices"
    );
    let (warnings, skinned) = load(&broken);
    assert_eq!(skinned, 0);
    assert!(
        warnings.iter().any(|w| w.contains("skin 0 is not used")),
        "{warnings:?}"
    );
}

#[test]
fn vertex_colors_load_in_every_encoding_with_or_without_a_material() {
    // RGB and RGBA, float and normalised u8/u16: the same four corner colours each time.
    let want = [
        glam::Vec4::new(1.0, 0.0, 0.0, 1.0),
        glam::Vec4::new(0.0, 1.0, 0.0, 1.0),
        glam::Vec4::new(0.0, 0.0, 1.0, 0.5),
        glam::Vec4::new(1.0, 1.0, 1.0, 1.0),
    ];
    let floats = |n: usize| -> Vec<u8> {
        want.iter()
            .flat_map(|c| c.to_array()[..n].to_vec())
            .flat_map(f32::to_le_bytes)
            .collect()
    };
    let u8s = |n: usize| -> Vec<u8> {
        want.iter()
            .flat_map(|c| c.to_array()[..n].to_vec())
            .map(|v| (v * 255.0).round() as u8)
            .collect()
    };
    let u16s = |n: usize| -> Vec<u8> {
        want.iter()
            .flat_map(|c| c.to_array()[..n].to_vec())
            .flat_map(|v| ((v * 65535.0).round() as u16).to_le_bytes())
            .collect()
    };
    let cases: [(&str, Vec<u8>, u32, &str, bool); 5] = [
        ("f32 RGB", floats(3), 5126, "VEC3", false),
        ("f32 RGBA", floats(4), 5126, "VEC4", true),
        ("u8 RGBA", u8s(4), 5121, "VEC4", true),
        ("u8 RGB", u8s(3), 5121, "VEC3", false),
        ("u16 RGB", u16s(3), 5123, "VEC3", false),
    ];
    for (name, bytes, component, ty, has_alpha) in cases {
        for material in ["", r#"{"pbrMetallicRoughness":{"metallicFactor":0.25}}"#] {
            let (mut b, rest) = quad_file(material);
            let normalized = if component == 5126 {
                ""
            } else {
                r#","normalized":true"#
            };
            let ca = b.accessor(&bytes, component, ty, 4, normalized);
            let rest = rest.replace(
                r#""TEXCOORD_0""#,
                &format!(r#""COLOR_0":{ca},"TEXCOORD_0""#),
            );
            let (world, scene) = load_str(&b.embedded(&rest)).unwrap();
            assert!(scene.warnings.is_empty(), "{name}: {:?}", scene.warnings);
            let (_, mesh, m) = &meshes(&world)[0];
            let colors = &mesh.data().colors;
            assert_eq!(colors.len(), 4, "{name}");
            for (got, w) in colors.iter().zip(want) {
                let w = if has_alpha {
                    w
                } else {
                    w.truncate().extend(1.0)
                };
                // Within the encoding's step (0.5 → 128/255 in u8).
                assert!(got.abs_diff_eq(w, 0.51 / 255.0), "{name}: {got} for {w}");
            }
            // COLOR_0 multiplies the base colour, which is also a metal's highlight: the
            // default material (no `material`) is a full metal, glTF says.
            let metallic = if material.is_empty() { 1.0 } else { 0.25 };
            assert_eq!(m.vertex_color_specular, metallic, "{name} {material}");
        }
    }
}

#[test]
fn specular_extension_textures_are_baked_into_the_specular_map() {
    // specularTexture A = 128 (× specularFactor 1) and specularColorTexture sRGB 188 (0.5029
    // linear) under specularColorFactor 10: F0 = min(0.04 × 10 × 0.5029, 1) × 128/255.
    let strength_png = encode_png(2, 2, &[0, 0, 0, 128].repeat(4)).unwrap();
    let color_png = encode_png(2, 2, &[188, 188, 0, 255].repeat(4)).unwrap();
    let uri = |png: &[u8]| format!("data:image/png;base64,{}", base64_encode(png));
    let (b, rest) = quad_file(
        r#"{"pbrMetallicRoughness":{"metallicFactor":0.0,"roughnessFactor":0.5},
            "extensions":{"KHR_materials_specular":{"specularColorFactor":[10,10,10],
            "specularTexture":{"index":0},"specularColorTexture":{"index":1}}}}"#,
    );
    let rest = format!(
        r#"{rest},"images":[{{"uri":"{}"}},{{"uri":"{}"}}],"textures":[{{"source":0}},{{"source":1}}],
        "extensionsUsed":["KHR_materials_specular"]"#,
        uri(&strength_png),
        uri(&color_png)
    );
    let (world, scene) = load_str(&b.embedded(&rest)).unwrap();
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    let (_, _, m) = &meshes(&world)[0];
    let map = m
        .specular_texture
        .as_ref()
        .expect("a baked specular map")
        .data();
    let decoded = (188.0f32 / 255.0 + 0.055).powf(2.4) / 1.055f32.powf(2.4);
    let f0 = (0.4 * decoded).min(1.0) * 128.0 / 255.0;
    let texel = map.texel(0, 0);
    assert!((texel[0] - f0).abs() <= 0.5 / 255.0, "{texel:?}, want {f0}");
    assert!((texel[1] - f0).abs() <= 0.5 / 255.0, "{texel:?}, want {f0}");
    assert!(
        texel[2].abs() <= 0.5 / 255.0,
        "blue is not in the colour: {texel:?}"
    );
    assert_eq!(m.specular_color, Vec3::ONE, "the map holds the colour");
}
