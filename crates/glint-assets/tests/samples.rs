//! Loads every `.gltf` and `.glb` of the Khronos sample models in `../shared/gltf-samples/`
//! (next to the repository; skipped with a note when absent). The files are never copied into
//! the repository.

use std::path::{Path, PathBuf};

use glam::Vec3;
use glint_assets::{LoadOptions, LoadedScene, load_gltf};
use glint_scene::{Material, Mesh, MeshData, Transform, WrapMode};
use hecs::World;

#[path = "../../../tests/it/common/flags.rs"]
mod flags;
use flags::env_flag;

const SAMPLES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/gltf-samples");

/// The samples where they exist. With `GLINT_REQUIRE_SAMPLES` set (CI sets it where the folder is
/// beside the checkout) their absence fails instead of skipping.
fn samples() -> Option<PathBuf> {
    let dir = Path::new(SAMPLES);
    assert!(
        dir.is_dir() || !env_flag("GLINT_REQUIRE_SAMPLES"),
        "{SAMPLES} is absent, and GLINT_REQUIRE_SAMPLES is on"
    );
    if dir.is_dir() {
        Some(dir.to_path_buf())
    } else {
        println!("note: {SAMPLES} is absent; sample-model tests skipped");
        None
    }
}

fn find(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            find(&path, out);
        } else if matches!(
            path.extension().and_then(|e| e.to_str()),
            Some("gltf" | "glb")
        ) {
            out.push(path);
        }
    }
}

fn load(path: &Path) -> (World, LoadedScene) {
    let mut world = World::new();
    let scene =
        load_gltf(path, &mut world, &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    (world, scene)
}

fn meshes(world: &World) -> Vec<(Transform, Mesh, Material)> {
    let mut q = world.query::<(&Transform, &Mesh, &Material)>();
    q.iter()
        .map(|(t, m, mat)| (*t, m.clone(), mat.clone()))
        .collect()
}

fn check_mesh(path: &Path, d: &MeshData) {
    d.validate()
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(d.triangle_count() > 0);
    for (n, t) in d.normals.iter().zip(&d.tangents) {
        assert!(
            n.is_finite() && (n.length() - 1.0).abs() < 1e-3,
            "{}: normal {n}",
            path.display()
        );
        assert!(
            t.is_finite() && (t.w == 1.0 || t.w == -1.0),
            "{}: tangent {t}",
            path.display()
        );
    }
    assert!(d.uvs.iter().all(|uv| uv.is_finite()));
}

#[test]
fn every_sample_loads() {
    let Some(dir) = samples() else { return };
    let mut files = Vec::new();
    find(&dir, &mut files);
    assert!(files.len() >= 20, "found only {} files", files.len());
    for path in &files {
        let (world, scene) = load(path);
        let ms = meshes(&world);
        assert!(
            !ms.is_empty() && scene.counts.primitives == ms.len(),
            "{}",
            path.display()
        );
        assert!(
            scene.counts.materials > 0 && scene.counts.meshes > 0,
            "{}",
            path.display()
        );
        assert!(scene.bounds.is_some());
        for (t, m, mat) in &ms {
            assert!(t.is_finite(), "{}", path.display());
            check_mesh(path, m.data());
            assert!(mat.base_color.is_finite() && mat.shininess >= 1.0);
        }
        println!(
            "{}: {:?}, {} warnings",
            path.strip_prefix(&dir).unwrap().display(),
            scene.counts,
            scene.warnings.len()
        );
        let mut distinct: Vec<&String> = scene.warnings.iter().collect();
        distinct.dedup_by_key(|w| w.split(':').next_back().unwrap_or_default().to_string());
        for w in distinct.iter().take(3) {
            println!("    warning: {w}");
        }
    }
}

#[test]
fn box_textured_containers_agree() {
    let Some(dir) = samples() else { return };
    let variants = [
        "BoxTextured/glTF/BoxTextured.gltf",
        "BoxTextured/glTF-Embedded/BoxTextured.gltf",
        "BoxTextured/glTF-Binary/BoxTextured.glb",
    ];
    let loaded: Vec<_> = variants.iter().map(|v| load(&dir.join(v))).collect();
    let first = &meshes(&loaded[0].0)[0];
    for (world, scene) in &loaded {
        assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
        let (t, m, mat) = &meshes(world)[0];
        assert_eq!(m.data(), first.1.data());
        assert!(t.matrix().abs_diff_eq(first.0.matrix(), 1e-6));
        let tex = mat
            .base_color_texture
            .as_ref()
            .expect("base colour texture")
            .data();
        assert!(
            tex.srgb && tex.width > 8,
            "the real image, not the placeholder"
        );
        assert_eq!(
            tex.rgba8,
            first.2.base_color_texture.as_ref().unwrap().data().rgba8
        );
        assert_eq!(tex.wrap, [WrapMode::Repeat; 2]);
    }
}

#[test]
fn supplied_mirrored_tangents_are_kept() {
    let Some(dir) = samples() else { return };
    let (world, _) = load(&dir.join("NormalTangentMirrorTest/glTF/NormalTangentMirrorTest.gltf"));
    let (_, m, mat) = &meshes(&world)[0];
    assert!(
        mat.normal_texture
            .as_ref()
            .is_some_and(|t| !t.data().srgb && t.data().width == 2048)
    );
    let d = m.data();
    let negative = d.tangents.iter().filter(|t| t.w < 0.0).count();
    assert!(
        negative > 0 && negative < d.tangents.len(),
        "both handedness signs present"
    );
}

/// Generated tangents follow the same convention as supplied ones: bitangent
/// (cross(n, t) × w) along −∂P/∂v, i.e. towards the top of the image.
#[test]
fn generated_tangents_match_the_gltf_convention() {
    let Some(dir) = samples() else { return };
    for file in [
        "NormalTangentTest/glTF/NormalTangentTest.gltf",
        "NormalTangentMirrorTest/glTF/NormalTangentMirrorTest.gltf",
        "DamagedHelmet/glTF-Binary/DamagedHelmet.glb",
    ] {
        let (world, _) = load(&dir.join(file));
        let (mut agree, mut total) = (0, 0);
        for (_, m, _) in meshes(&world) {
            let mut d = m.data().clone();
            glint_assets::generate_tangents(&mut d);
            for tri in d.indices.chunks(3) {
                let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| i as usize);
                let (e1, e2) = (
                    d.positions[b] - d.positions[a],
                    d.positions[c] - d.positions[a],
                );
                let (d1, d2) = (d.uvs[b] - d.uvs[a], d.uvs[c] - d.uvs[a]);
                let det = d1.perp_dot(d2);
                if det.abs() < 1e-9 {
                    continue;
                }
                let dpdv: Vec3 = (e2 * d1.x - e1 * d2.x) / det;
                let t = d.tangents[a];
                let bitangent = d.normals[a].cross(t.truncate()) * t.w;
                total += 1;
                if bitangent.dot(dpdv) < 0.0 {
                    agree += 1;
                }
            }
        }
        assert!(
            agree as f64 > 0.98 * total as f64,
            "{file}: {agree}/{total}"
        );
    }
}

#[test]
fn texture_settings_wrap_modes() {
    let Some(dir) = samples() else { return };
    let (world, _) = load(&dir.join("TextureSettingsTest/glTF/TextureSettingsTest.gltf"));
    let mut wraps: Vec<[WrapMode; 2]> = meshes(&world)
        .iter()
        .filter_map(|(_, _, m)| m.base_color_texture.as_ref().map(|t| t.data().wrap))
        .collect();
    wraps.sort_by_key(|w| format!("{w:?}"));
    wraps.dedup();
    for mode in [
        WrapMode::Repeat,
        WrapMode::ClampToEdge,
        WrapMode::MirroredRepeat,
    ] {
        assert!(
            wraps.iter().any(|w| w.contains(&mode)),
            "{mode:?} missing from {wraps:?}"
        );
    }
}

#[test]
fn metal_rough_sweep_and_specular_extension() {
    let Some(dir) = samples() else { return };
    let (world, scene) =
        load(&dir.join("MetalRoughSpheresNoTextures/glTF/MetalRoughSpheresNoTextures.gltf"));
    assert!(scene.counts.materials >= 50, "{:?}", scene.counts);
    let shininess: Vec<f32> = meshes(&world).iter().map(|(_, _, m)| m.shininess).collect();
    let (lo, hi) = shininess
        .iter()
        .fold((f32::MAX, 0f32), |(a, b), &s| (a.min(s), b.max(s)));
    assert!(
        lo <= 2.0 && hi >= 100.0,
        "roughness sweep maps to a shininess range: {lo}..{hi}"
    );

    let (world, _) = load(&dir.join("SpecularTest/glTF/SpecularTest.gltf"));
    let strengths: Vec<f32> = meshes(&world)
        .iter()
        .map(|(_, _, m)| m.specular_strength)
        .collect();
    assert!(
        strengths.iter().any(|&s| s < 0.99),
        "specularFactor read: {strengths:?}"
    );
}
