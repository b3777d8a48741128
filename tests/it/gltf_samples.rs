//! The project's own glTF scene and, where `../shared/gltf-samples/` exists, every sample model
//! there: loaded, rendered headless, and checked for a real picture (not blank, finite HDR). The
//! normal-map samples must change under their normal maps, and the mirrored ones must shade their
//! mirrored cells like the plain ones (the left and right halves of NormalTangentMirrorTest's
//! cells carry mirrored UVs).

use crate::common;

use std::path::{Path, PathBuf};

use common::{assert_hdr_sane, renderer, spread};
use glint::assets::{LoadOptions, load_gltf};
use glint::prelude::*;

/// `../shared/gltf-samples` where it exists. With `GLINT_REQUIRE_SAMPLES` set (CI sets it where
/// the folder is beside the checkout) its absence fails instead of skipping.
fn samples_dir() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/gltf-samples");
    assert!(
        dir.is_dir() || !crate::common::env_flag("GLINT_REQUIRE_SAMPLES"),
        "{} is absent, and GLINT_REQUIRE_SAMPLES is on",
        dir.display()
    );
    dir.is_dir().then_some(dir)
}

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        let p = entry.path();
        if p.is_dir() {
            files(&p, out);
        } else if matches!(p.extension().and_then(|e| e.to_str()), Some("gltf" | "glb")) {
            out.push(p);
        }
    }
}

/// Loads and renders `path`; returns the output image and the world.
fn render_file(r: &mut Renderer, path: &Path, strip_normal_maps: bool) -> image::RgbaImage {
    let mut world = World::new();
    let options = LoadOptions {
        size: UVec2::new(96, 96),
        ..Default::default()
    };
    load_gltf(path, &mut world, &options).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    world.spawn((AmbientLight {
        color: Vec3::ONE,
        intensity: 0.3,
    },));
    for camera in world.query_mut::<&mut Camera>() {
        camera.size = UVec2::new(96, 96);
    }
    if strip_normal_maps {
        for m in world.query_mut::<&mut Material>() {
            m.normal_texture = None;
        }
    }
    let scene = extract(&world, &Time::default());
    let frames = r.render(&scene).unwrap();
    assert_hdr_sane(r, frames[0].camera);
    r.read_output(frames[0].camera).unwrap()
}

#[test]
fn the_projects_own_scene_renders() {
    let mut r = renderer();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/bumps.gltf");
    let with = render_file(&mut r, &path, false);
    let without = render_file(&mut r, &path, true);
    assert!(spread(&with) > 10.0, "blank render");
    let (report, _) = common::compare(&with, &without);
    assert!(
        report.max_abs > 20,
        "the bump map changes nothing: {report:?}"
    );
    common::assert_golden(
        "bumps_gltf_96",
        &with,
        common::Tolerance {
            flip_mean: 0.005,
            flip_p99: 0.1,
            max_abs: 24,
        },
    );
}

#[test]
fn every_shared_sample_loads_and_renders() {
    let Some(dir) = samples_dir() else {
        eprintln!("../shared/gltf-samples is absent: nothing to check");
        return;
    };
    let mut all = Vec::new();
    files(&dir, &mut all);
    all.sort();
    assert!(
        all.len() >= 20,
        "expected the sample set, found {}",
        all.len()
    );
    let mut r = renderer();
    for path in &all {
        let img = render_file(&mut r, path, false);
        let s = spread(&img);
        println!(
            "{}: spread {s:.1}",
            path.strip_prefix(&dir).unwrap().display()
        );
        assert!(s > 2.0, "{} renders blank", path.display());
    }
}

#[test]
fn normal_map_samples_respond_to_their_maps() {
    let Some(dir) = samples_dir() else {
        eprintln!("../shared/gltf-samples is absent: nothing to check");
        return;
    };
    let mut r = renderer();
    for name in ["NormalTangentTest", "NormalTangentMirrorTest"] {
        let path = dir.join(name).join("glTF").join(format!("{name}.gltf"));
        let with = render_file(&mut r, &path, false);
        let without = render_file(&mut r, &path, true);
        let (report, _) = common::compare(&with, &without);
        println!("{name}: with vs without normal maps {report:?}");
        assert!(
            report.flip_mean > 0.01,
            "{name}: normal maps change nothing"
        );
    }
}

fn luminance(img: &image::RgbaImage, x: u32, y: u32) -> f64 {
    let p = img.get_pixel(x, y);
    p[0] as f64 * 0.2126 + p[1] as f64 * 0.7152 + p[2] as f64 * 0.0722
}

/// Bounding boxes (x0, y0, x1, y1) of the bright connected regions of `img`.
fn regions(img: &image::RgbaImage) -> Vec<(u32, u32, u32, u32)> {
    let (w, h) = img.dimensions();
    let mut seen = vec![false; (w * h) as usize];
    let mut out = Vec::new();
    for start in 0..w * h {
        if seen[start as usize] || luminance(img, start % w, start / w) < 20.0 {
            continue;
        }
        let mut stack = vec![start];
        seen[start as usize] = true;
        let (mut x0, mut y0, mut x1, mut y1, mut area) = (w, h, 0, 0, 0);
        while let Some(i) = stack.pop() {
            let (x, y) = (i % w, i / w);
            (x0, y0, x1, y1, area) = (x0.min(x), y0.min(y), x1.max(x), y1.max(y), area + 1);
            for (dx, dy) in [(1i32, 0i32), (-1, 0), (0, 1), (0, -1)] {
                let (nx, ny) = (x as i32 + dx, y as i32 + dy);
                if nx >= 0 && ny >= 0 && (nx as u32) < w && (ny as u32) < h {
                    let j = ny as u32 * w + nx as u32;
                    if !seen[j as usize] && luminance(img, nx as u32, ny as u32) >= 20.0 {
                        seen[j as usize] = true;
                        stack.push(j);
                    }
                }
            }
        }
        if area > 60 {
            out.push((x0, y0, x1, y1));
        }
    }
    out
}

/// A cell's luminance resampled to 8×8, normalised to zero mean.
fn pattern(img: &image::RgbaImage, (x0, y0, x1, y1): (u32, u32, u32, u32)) -> Vec<f64> {
    let mut v: Vec<f64> = (0..64)
        .map(|k| {
            let (i, j) = (k % 8, k / 8);
            let x = x0 + ((x1 - x0) as f64 * (i as f64 + 0.5) / 8.0) as u32;
            let y = y0 + ((y1 - y0) as f64 * (j as f64 + 0.5) / 8.0) as u32;
            luminance(img, x, y)
        })
        .collect();
    let mean = v.iter().sum::<f64>() / 64.0;
    v.iter_mut().for_each(|x| *x -= mean);
    v
}

/// NormalTangentMirrorTest, seen from the front with light from above: each row holds a cell of
/// real bump geometry and three normal-mapped ones (plain, V-mirrored, U-mirrored), which must
/// light alike (the sample's README). The cells are found in the render without normal maps
/// (the geometry cells are the ones that still show a bump); each normal-mapped cell's shading
/// pattern is compared with the geometry cell of its row. Flipping the maps' green channel (the
/// README's "incorrect flipped Y") must make them differ: the check can fail.
#[test]
fn normal_tangent_mirror_test_lights_like_its_geometry() {
    let Some(dir) = samples_dir() else {
        eprintln!("../shared/gltf-samples is absent: nothing to check");
        return;
    };
    let path = dir.join("NormalTangentMirrorTest/glTF/NormalTangentMirrorTest.gltf");
    let mut r = renderer();
    let mut render = |mode: &str| {
        let mut world = World::new();
        let options = LoadOptions {
            add_defaults: false,
            size: UVec2::new(192, 192),
            ..Default::default()
        };
        let loaded = load_gltf(&path, &mut world, &options).unwrap();
        let (lo, hi) = loaded.bounds.unwrap();
        let centre = (lo + hi) * 0.5;
        let radius = (hi - lo).length() * 0.5;
        let fov = 40f32.to_radians();
        world.spawn((
            Camera {
                fov_y: fov,
                clear_color: Vec3::ZERO,
                ..Camera::default().with_size(192, 192)
            },
            Transform::looking_at(
                centre + Vec3::Z * (radius / (fov * 0.5).tan()),
                centre,
                Vec3::Y,
            ),
        ));
        world.spawn((DirectionalLight {
            direction: Vec3::new(0.0, -1.0, -0.6),
            color: Vec3::ONE,
            intensity: 1.0,
            shadows: None,
        },));
        for m in world.query_mut::<&mut Material>() {
            m.specular_strength = 0.0;
            m.base_color_texture = None; // the labels' edges would add gradients of their own
            match mode {
                "none" => m.normal_texture = None,
                "flipped" => {
                    if let Some(t) = &m.normal_texture {
                        let mut data = t.data().clone();
                        for px in data.rgba8.chunks_exact_mut(4) {
                            px[1] = 255 - px[1];
                        }
                        m.normal_texture = Some(Texture::new(data));
                    }
                }
                _ => {}
            }
        }
        let frames = r.render(&extract(&world, &Time::default())).unwrap();
        r.read_output(frames[0].camera).unwrap()
    };
    let (correct, plain, flipped) = (render("correct"), render("none"), render("flipped"));
    let cells: Vec<_> = regions(&plain)
        .into_iter()
        .filter(|&(x0, y0, x1, y1)| {
            let (w, h) = (x1 - x0, y1 - y0);
            w > 6 && h > 6 && (w as f64 / h as f64 - 1.0).abs() < 0.4
        })
        .collect();
    let bumpy = |c: &(u32, u32, u32, u32)| {
        pattern(&plain, *c).iter().map(|v| v * v).sum::<f64>() > 64.0 * 4.0
    };
    type Cell = (u32, u32, u32, u32);
    let (geometry, mapped): (Vec<&Cell>, Vec<&Cell>) = cells.iter().partition(|c| bumpy(c));
    assert!(
        geometry.len() >= 8 && mapped.len() >= 24,
        "found {} geometry and {} mapped cells",
        geometry.len(),
        mapped.len()
    );
    let mismatch = |img: &image::RgbaImage| {
        let mut total = 0.0;
        for cell in &mapped {
            let row = geometry
                .iter()
                .min_by_key(|g: &&&Cell| ((g.1 + g.3) as i64 - (cell.1 + cell.3) as i64).abs())
                .unwrap();
            let (a, b) = (pattern(img, **cell), pattern(img, **row));
            total += a.iter().zip(&b).map(|(x, y)| (x - y).abs()).sum::<f64>() / 64.0;
        }
        total / mapped.len() as f64
    };
    let (good, bad) = (mismatch(&correct), mismatch(&flipped));
    println!(
        "{} geometry and {} normal-mapped cells; mean difference from their row's geometry cell: {good:.2} (flipped green: {bad:.2})",
        geometry.len(),
        mapped.len()
    );
    // Measured on lavapipe: 6.4 (8-bit levels per pixel; the maps are an 8-bit approximation of
    // the bump) against 25.4 with the green channel flipped.
    assert!(
        good < 10.0,
        "normal-mapped cells shade unlike the geometry ({good:.2} per pixel)"
    );
    assert!(
        bad > good * 2.5,
        "flipping the green channel changed too little: the check could not fail"
    );
}

/// Of the pixels that are not the background (`clear`, the top-left pixel), the share that
/// `keep` keeps.
fn share_of_object(img: &image::RgbaImage, keep: impl Fn(&image::Rgba<u8>) -> bool) -> f64 {
    let clear = *img.get_pixel(0, 0);
    let object: Vec<&image::Rgba<u8>> = img
        .pixels()
        .filter(|p| (0..3).any(|c| (p[c] as i32 - clear[c] as i32).abs() > 12))
        .collect();
    assert!(object.len() > 200, "{} object pixels", object.len());
    object.iter().filter(|p| keep(p)).count() as f64 / object.len() as f64
}

#[test]
fn metals_keep_their_color_and_are_not_black() {
    let Some(dir) = samples_dir() else {
        eprintln!("../shared/gltf-samples is absent: nothing to check");
        return;
    };
    let mut r = renderer();
    let path = |name: &str| dir.join(name).join("glTF").join(format!("{name}.gltf"));
    // MultiUVTest is a metal (the default metallic 1) with a base colour texture: its faces
    // must show the texture's colours, not a uniform grey.
    let cube = render_file(&mut r, &path("MultiUVTest"), false);
    let colored = share_of_object(&cube, |p| {
        let (hi, lo) = (p[0].max(p[1]).max(p[2]), p[0].min(p[1]).min(p[2]));
        hi - lo > 40
    });
    // MetalRoughSpheresNoTextures: half its spheres are metals; none may be black.
    let spheres = render_file(&mut r, &path("MetalRoughSpheresNoTextures"), false);
    let black = share_of_object(&spheres, |p| luminance_of(p) < 20.0);
    println!("MultiUVTest: {colored:.2} of the cube coloured; spheres: {black:.3} black");
    assert!(colored > 0.3, "MultiUVTest is grey: {colored:.2} coloured");
    assert!(black < 0.05, "{black:.3} of the spheres are black");
}

fn luminance_of(p: &image::Rgba<u8>) -> f64 {
    p[0] as f64 * 0.2126 + p[1] as f64 * 0.7152 + p[2] as f64 * 0.0722
}

#[test]
fn alpha_blend_mode_test_loads_its_four_modes() {
    let Some(dir) = samples_dir() else {
        eprintln!("../shared/gltf-samples is absent: nothing to check");
        return;
    };
    let path = dir.join("AlphaBlendModeTest/glTF/AlphaBlendModeTest.gltf");
    let mut world = World::new();
    load_gltf(&path, &mut world, &LoadOptions::default()).unwrap();
    let mut modes: Vec<String> = world
        .query::<&Material>()
        .iter()
        .map(|m| format!("{:?} {}", m.alpha_mode, m.double_sided))
        .collect();
    modes.sort();
    modes.dedup();
    assert_eq!(
        modes,
        [
            "Blend true",
            "Mask { cutoff: 0.25 } true",
            "Mask { cutoff: 0.5 } true",
            "Mask { cutoff: 0.75 } true",
            "Opaque false",
            "Opaque true",
        ],
    );
    // Rendered, the masks cut their panels at different heights and the blend shows the wall
    // through it; the plan has the blended variant and no lit closing.
    let mut r = renderer();
    for camera in world.query_mut::<&mut Camera>() {
        camera.size = UVec2::new(96, 96);
    }
    let frames = r.render(&extract(&world, &Time::default())).unwrap();
    let plan = frames[0].plan.to_string();
    assert!(
        plan.contains("+blend") && plan.contains("+alpha mask"),
        "{plan}"
    );
}

#[test]
fn metals_under_the_sky_reflect_it_without_a_diffuse_share() {
    let Some(dir) = samples_dir() else {
        eprintln!("../shared/gltf-samples is absent: nothing to check");
        return;
    };
    let path = dir.join("MetalRoughSpheresNoTextures/glTF/MetalRoughSpheresNoTextures.gltf");
    let mut r = renderer();
    // Metals keeping none of their base colour as diffuse, under an ambient light or a sky.
    let mut render = |sky: bool| {
        let mut world = World::new();
        let options = LoadOptions {
            size: UVec2::new(96, 96),
            metal_diffuse_share: 0.0,
            ..Default::default()
        };
        load_gltf(&path, &mut world, &options).unwrap();
        if sky {
            world.spawn((Environment::sky(Sky::default()),));
        } else {
            world.spawn((AmbientLight {
                color: Vec3::ONE,
                intensity: 0.3,
            },));
        }
        let scene = extract(&world, &Time::default());
        let frames = r.render(&scene).unwrap();
        assert_hdr_sane(&r, frames[0].camera);
        r.read_output(frames[0].camera).unwrap()
    };
    let lit = render(false);
    let sky = render(true);
    // The object's pixels: those of the render without a sky that differ from its
    // background (the clear colour in the corner); the same pixels under the sky.
    let corner = *lit.get_pixel(0, 0);
    let object: Vec<(u32, u32)> = lit
        .enumerate_pixels()
        .filter(|(_, _, p)| **p != corner)
        .map(|(x, y, _)| (x, y))
        .collect();
    assert!(object.len() > 1000, "{} object pixels", object.len());
    let black = |img: &image::RgbaImage| {
        let dark = object
            .iter()
            .filter(|&&(x, y)| luminance_of(img.get_pixel(x, y)) < 20.0);
        dark.count() as f64 / object.len() as f64
    };
    let (without, with) = (black(&lit), black(&sky));
    println!("metals with no diffuse share: {without:.3} black without a sky, {with:.3} under it");
    assert!(
        without > 0.1,
        "without a sky such metals are black: {without:.3}"
    );
    assert!(
        with < 0.02,
        "under the sky {with:.3} of the spheres are black"
    );
}

/// The vertex-colour boxes (`assets/scenes/vertex_colors.gltf`): an RGB cube without a material
/// (glTF's default, a rough full metal; float RGB colours) and one with a white dielectric (u8
/// RGBA colours), seen corner-on under a sun and an ambient light.
fn vertex_color_boxes(size: u32) -> World {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/vertex_colors.gltf");
    let mut world = World::new();
    let options = LoadOptions {
        add_defaults: false,
        ..Default::default()
    };
    let loaded = load_gltf(&path, &mut world, &options).unwrap();
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    world.spawn((
        Camera {
            clear_color: Vec3::ZERO,
            ..Camera::default().with_size(size * 2, size)
        },
        Transform::looking_at(Vec3::new(0.9, 1.2, 2.3), Vec3::ZERO, Vec3::Y),
    ));
    world.spawn((
        DirectionalLight {
            direction: Vec3::new(-0.4, -1.0, -0.6),
            intensity: 2.0,
            ..Default::default()
        },
        Transform::default(),
    ));
    world.spawn((AmbientLight {
        color: Vec3::ONE,
        intensity: 0.6,
    },));
    world
}

/// Mean chroma (max − min of the 8-bit channels) and count of the pixels not black.
fn chroma_of(img: &image::RgbaImage, x0: u32, x1: u32) -> (f64, usize) {
    let (mut sum, mut n) = (0.0, 0);
    for y in 0..img.height() {
        for x in x0..x1 {
            let p = img.get_pixel(x, y);
            let (hi, lo) = (p[0].max(p[1]).max(p[2]), p[0].min(p[1]).min(p[2]));
            if hi > 8 {
                sum += (hi - lo) as f64;
                n += 1;
            }
        }
    }
    (sum / n.max(1) as f64, n)
}

#[test]
fn vertex_colors_show_with_and_without_a_material() {
    // Against the f64 reference, which interpolates the colours as the GPU does (1/255 in the
    // output, 0.15 % in HDR, as every reference-shading test), then as a golden; and each box
    // must be visibly coloured, the one without a material too (it rendered plain white).
    let world = vertex_color_boxes(96);
    let mut r = renderer();
    let report = common::compare_with_reference(&mut r, &world);
    println!("vertex-colour boxes against the reference: {report:?}");
    assert!(report.compared > 1500, "{report:?}");
    assert!(report.max_output_error <= 1, "{report:?}");
    assert!(report.max_hdr_relative <= 0.0015, "{report:?}");
    let camera = world
        .query::<(Entity, &Camera)>()
        .iter()
        .map(|(e, _)| e)
        .next()
        .unwrap();
    let image = r.read_output(camera).unwrap();
    common::assert_golden(
        "vertex_colors_192x96",
        &image,
        common::Tolerance {
            flip_mean: 0.005,
            flip_p99: 0.1,
            max_abs: 24,
        },
    );
    for (name, (x0, x1)) in [("no material", (0, 96)), ("white material", (96, 192))] {
        let (chroma, pixels) = chroma_of(&image, x0, x1);
        println!("{name}: mean chroma {chroma:.1} over {pixels} pixels");
        assert!(pixels > 1000, "{name}: the box is missing");
        assert!(
            chroma > 60.0,
            "{name}: its colours do not show ({chroma:.1})"
        );
    }
}

/// `path` as `gltf_viewer` renders it by default (`glint::viewer`), and the same without its
/// meshes: the model's pixels are where the two differ.
fn viewer_render(r: &mut Renderer, path: &Path, size: UVec2) -> glint::viewer::ColorStats {
    let mut render = |with_model: bool| {
        let mut world = World::new();
        let options = LoadOptions {
            size,
            metal_diffuse_share: 0.0,
            ..Default::default()
        };
        let loaded = load_gltf(path, &mut world, &options).unwrap();
        glint::viewer::ViewerLighting::default().apply(&mut world, loaded.default_light);
        if !with_model {
            glint::viewer::remove_meshes(&mut world);
        }
        let frames = r.render(&extract(&world, &Time::default())).unwrap();
        assert_hdr_sane(r, frames[0].camera);
        r.read_output(frames[0].camera).unwrap()
    };
    let (with, without) = (render(true), render(false));
    glint::viewer::ColorStats::of_render(&with, &without)
}

#[test]
fn the_viewer_shows_colors_as_authored() {
    // Mean chroma (max − min of the 8-bit channels) over the model's pixels under the viewer's
    // defaults: the vertex-colour boxes, and MultiUVTest, whose colours the sky and the extra sun
    // washed out (its measured values are in docs/materials.md).
    let mut r = renderer();
    let size = UVec2::new(160, 120);
    let boxes = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/vertex_colors.gltf");
    let stats = viewer_render(&mut r, &boxes, size);
    println!("vertex-colour boxes in the viewer: {stats:?}");
    assert!(stats.pixels > 2000 && stats.chroma >= 30.0, "{stats:?}");
    let Some(dir) = samples_dir() else {
        eprintln!("../shared/gltf-samples is absent: MultiUVTest not checked");
        return;
    };
    let stats = viewer_render(&mut r, &dir.join("MultiUVTest/glTF/MultiUVTest.gltf"), size);
    println!("MultiUVTest in the viewer: {stats:?}");
    assert!(stats.pixels > 1000 && stats.chroma >= 30.0, "{stats:?}");
    // The model the old lighting (the sky and a sun) washed out most: its green bars at mean
    // chroma 9.3, against 22.2 under the studio alone and 27.5 in its screenshot (320 px wide).
    let path = dir.join("AlphaBlendModeTest/glTF/AlphaBlendModeTest.gltf");
    let stats = viewer_render(&mut r, &path, size);
    println!("AlphaBlendModeTest in the viewer: {stats:?}");
    assert!(stats.pixels > 500 && stats.chroma >= 15.0, "{stats:?}");
}

#[test]
fn a_white_surface_facing_up_reflects_the_viewers_calibrated_level() {
    // A white, highlight-free plane seen from above under each viewer environment: its HDR value
    // is WHITE_FACING_UP (0.8) in luminance, within the f16 target's rounding.
    use glint::viewer::{ViewerEnvironment, ViewerLighting, WHITE_FACING_UP};
    let mut r = renderer();
    for environment in [ViewerEnvironment::Studio, ViewerEnvironment::Sky] {
        let mut world = World::new();
        world.spawn((
            Camera::default().with_size(32, 32),
            Transform::looking_at(Vec3::new(0.0, 3.0, 0.01), Vec3::ZERO, Vec3::Y),
        ));
        world.spawn((
            Transform::default(),
            Mesh::new(MeshData::plane(20.0, 1)),
            Material::matte(Vec3::ONE),
        ));
        let lighting = ViewerLighting {
            environment: environment.clone(),
            tonemap: TonemapOperator::None,
            ..Default::default()
        };
        lighting.apply(&mut world, None);
        let frames = r.render(&extract(&world, &Time::default())).unwrap();
        let hdr = r.read_scene_color(frames[0].camera).unwrap();
        let p = hdr.get(16, 16);
        let y = 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
        println!("{environment:?}: white facing up reflects {p:?}, luminance {y:.4}");
        assert!(
            (y as f64 - WHITE_FACING_UP).abs() < 0.01,
            "{environment:?}: {y} instead of {WHITE_FACING_UP}"
        );
    }
}
