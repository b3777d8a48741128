//! Materials: glTF metallic-roughness onto Blinn-Phong, textures and images.

use std::path::PathBuf;

use glam::{Vec3, Vec4};
use glint_scene::{AlphaMode, Material, Texture, TextureData, WrapMode};

use super::pbr::{
    BakeInput, MAX_SHININESS, bake, diffuse_share, roughness_to_shininess, specular_color,
};
use super::{GLTF_AMBIENT, Loader};
use crate::AssetError;
use crate::image_loader::{decode_texture_data, placeholder_texture_data};
use crate::util::decode_data_uri;

pub(super) fn material_for(
    loader: &mut Loader,
    document: &gltf::Document,
    material: gltf::Material,
) -> Material {
    let key = material.index();
    if let Some(m) = loader.materials.get(&key) {
        return m.clone();
    }
    let m = material_from_gltf(loader, document, &material);
    loader.materials.insert(key, m.clone());
    m
}

/// Builds a Blinn-Phong [`Material`] from a glTF material (factors are linear in glTF), by the
/// mapping of [`super::pbr`]:
///
/// * diffuse `base_color` = baseColorFactor.rgb × (1 − metallic × (1 − 0.3)), `specular_color`
///   = mix(F0, baseColorFactor.rgb, metallic), F0 = min(0.04 × specularColorFactor, 1)
///   (specularColorFactor = 1 without `KHR_materials_specular`), `specular_strength` =
///   specularFactor (1 without it), `shininess` from roughness ([`roughness_to_shininess`]);
/// * with a `metallicRoughnessTexture`, or a metal with a `baseColorTexture`, the same per
///   texel, baked into a base colour texture and a specular map ([`super::pbr::bake`]);
///   otherwise `baseColorTexture` (sRGB) multiplies the diffuse;
/// * `occlusionTexture` (R, linear) and its strength scale the ambient term;
/// * `normalTexture` (linear) with its `scale` → `normal_texture`, `normal_scale`;
/// * `emissiveFactor` → `emissive`, `KHR_materials_emissive_strength` → `emissive_strength`,
///   `emissiveTexture` (sRGB) → `emissive_texture` (dropped where the factor is black, since it
///   would multiply nothing);
/// * `alphaMode`, `alphaCutoff`, baseColorFactor.a → `alpha_mode`, `alpha`; `doubleSided`;
/// * `KHR_materials_unlit`: no lighting, the base colour (and texture) as emission;
/// * `ambient` = [`GLTF_AMBIENT`].
///
/// Each texture reads the UV set it names (TEXCOORD_0 or TEXCOORD_1; a higher one is read as
/// TEXCOORD_0 with a warning). `KHR_materials_specular`'s `specularTexture` (A) and
/// `specularColorTexture` (sRGB RGB) are baked with the factors into the specular map
/// ([`super::pbr`]).
pub(super) fn material_from_gltf(
    loader: &mut Loader,
    document: &gltf::Document,
    material: &gltf::Material,
) -> Material {
    let name = match material.index() {
        Some(i) => format!("material {i}"),
        None => "default material".to_string(),
    };
    let pbr = material.pbr_metallic_roughness();
    let base_rgba = Vec4::from(pbr.base_color_factor());
    let base = base_rgba.truncate();
    let metallic = pbr.metallic_factor().clamp(0.0, 1.0);
    let roughness = pbr.roughness_factor().clamp(0.0, 1.0);
    let (specular_factor, specular_color_factor) =
        material.specular().map_or((1.0, Vec3::ONE), |s| {
            (s.specular_factor(), Vec3::from(s.specular_color_factor()))
        });
    let f0 = (specular_color_factor * 0.04).min(Vec3::ONE);
    let mut m = Material {
        base_color: base * diffuse_share(metallic, loader.metal_share),
        ambient: GLTF_AMBIENT,
        specular_color: specular_color(base, metallic, f0),
        specular_strength: specular_factor,
        shininess: roughness_to_shininess(roughness),
        alpha: base_rgba.w,
        alpha_mode: match material.alpha_mode() {
            gltf::material::AlphaMode::Opaque => AlphaMode::Opaque,
            gltf::material::AlphaMode::Mask => AlphaMode::Mask {
                cutoff: material.alpha_cutoff().unwrap_or(AlphaMode::DEFAULT_CUTOFF),
            },
            gltf::material::AlphaMode::Blend => AlphaMode::Blend,
        },
        double_sided: material.double_sided(),
        // COLOR_0 multiplies the base colour, which is also a metal's highlight.
        vertex_color_specular: metallic,
        ..Material::default()
    };
    m.uv_transform = uv_transform(loader, &name, material);
    let base_texture = pbr.base_color_texture().map(|info| {
        m.uv_sets.base_color = uv_set(loader, &name, "baseColorTexture", texcoord(&info));
        texture_for(loader, document, &info.texture(), true)
    });
    if material.unlit() {
        // Unlit: the base colour is all there is, shown as emission; the base texture stays
        // only where its alpha is read.
        m.base_color = Vec3::ZERO;
        m.ambient = 0.0;
        m.specular_strength = 0.0;
        m.emissive = base;
        m.emissive_texture = base_texture.clone();
        m.uv_sets.emissive = m.uv_sets.base_color;
        if m.alpha_mode != AlphaMode::Opaque {
            m.base_color_texture = base_texture;
        }
        return m;
    }
    let metal_rough = pbr.metallic_roughness_texture().and_then(|info| {
        let set = uv_set(loader, &name, "metallicRoughnessTexture", texcoord(&info));
        // Baked together with the base colour, texel by texel: both must read one UV set.
        if base_texture.is_some() && set != m.uv_sets.base_color {
            loader.warn(format!(
                "{name}: metallicRoughnessTexture and baseColorTexture read different UV sets; the metallic-roughness texture is ignored (factors used)"
            ));
            return None;
        }
        m.uv_sets.base_color = set;
        Some(texture_for(loader, document, &info.texture(), false))
    });
    // The specular extension's textures, baked with the rest on the same UV set.
    let baked_set =
        (base_texture.is_some() || metal_rough.is_some()).then_some(m.uv_sets.base_color);
    let mut specular_map = |what: &str, info: Option<gltf::texture::Info>, srgb: bool| {
        let info = info?;
        let set = uv_set(loader, &name, what, texcoord(&info));
        if baked_set.is_some_and(|s| s != set) {
            loader.warn(format!(
                "{name}: {what} reads another UV set than the base colour; it is ignored (factors used)"
            ));
            return None;
        }
        Some((set, texture_for(loader, document, &info.texture(), srgb)))
    };
    let extension = material.specular();
    let specular_texture = specular_map(
        "specularTexture",
        extension.as_ref().and_then(|s| s.specular_texture()),
        false,
    );
    let specular_color_texture = specular_map(
        "specularColorTexture",
        extension.as_ref().and_then(|s| s.specular_color_texture()),
        true,
    );
    let specular_sets: Vec<u8> = [&specular_texture, &specular_color_texture]
        .into_iter()
        .flatten()
        .map(|(set, _)| *set)
        .collect();
    let (specular_texture, specular_color_texture) = match specular_sets[..] {
        [a, b] if a != b => {
            loader.warn(format!(
                "{name}: specularTexture and specularColorTexture read different UV sets; specularColorTexture is ignored"
            ));
            (specular_texture, None)
        }
        _ => (specular_texture, specular_color_texture),
    };
    if let Some(&set) = specular_sets.first()
        && baked_set.is_none()
    {
        m.uv_sets.base_color = set;
    }
    let specular_texture = specular_texture.map(|(_, t)| t);
    let specular_color_texture = specular_color_texture.map(|(_, t)| t);
    if metal_rough.is_some()
        || specular_texture.is_some()
        || specular_color_texture.is_some()
        || (base_texture.is_some() && metallic > 0.0)
    {
        let input = BakeInput {
            base_factor: base,
            metallic_factor: metallic,
            roughness_factor: roughness,
            f0,
            base: base_texture.as_ref().map(Texture::data),
            metal_rough: metal_rough.as_ref().map(Texture::data),
            metal_share: loader.metal_share,
            specular: specular_texture.as_ref().map(Texture::data),
            specular_color: specular_color_texture.as_ref().map(Texture::data),
        };
        if let Some(baked) = bake(&input) {
            m.base_color = base;
            m.base_color_texture = Some(Texture::new(baked.diffuse));
            m.specular_color = Vec3::ONE;
            m.shininess = MAX_SHININESS;
            m.specular_texture = Some(Texture::new(baked.specular));
            m.uv_sets.specular = m.uv_sets.base_color;
        }
    } else {
        m.base_color_texture = base_texture;
    }
    if let Some(info) = material.occlusion_texture() {
        m.uv_sets.occlusion = uv_set(loader, &name, "occlusionTexture", info.tex_coord());
        m.occlusion_texture = Some(texture_for(loader, document, &info.texture(), false));
        m.occlusion_strength = info.strength();
    }
    if let Some(normal) = material.normal_texture() {
        m.uv_sets.normal = uv_set(loader, &name, "normalTexture", normal.tex_coord());
        m.normal_texture = Some(texture_for(loader, document, &normal.texture(), false));
        m.normal_scale = normal.scale();
    }
    m.emissive = Vec3::from(material.emissive_factor());
    m.emissive_strength = material.emissive_strength().unwrap_or(1.0);
    if let Some(info) = material.emissive_texture()
        && m.emission() != Vec3::ZERO
    {
        m.uv_sets.emissive = uv_set(loader, &name, "emissiveTexture", texcoord(&info));
        m.emissive_texture = Some(texture_for(loader, document, &info.texture(), true));
    }
    m
}

/// The set a texture reads: its `KHR_texture_transform`'s `texCoord` where it has one.
fn texcoord(info: &gltf::texture::Info) -> u32 {
    info.texture_transform()
        .and_then(|t| t.tex_coord())
        .unwrap_or(info.tex_coord())
}

/// The material's UV transform (`KHR_texture_transform`: translation × rotation × scale, as
/// the extension composes them): Glint has one per material, applied to every map, so it is
/// the first transform among the base colour, emissive and metallic-roughness textures, with a
/// warning where another differs. (The `gltf` crate does not read the extension on normal and
/// occlusion textures; they take the material's.)
fn uv_transform(loader: &mut Loader, name: &str, material: &gltf::Material) -> glam::Affine2 {
    let pbr = material.pbr_metallic_roughness();
    let transforms: Vec<glam::Affine2> = [
        pbr.base_color_texture(),
        material.emissive_texture(),
        pbr.metallic_roughness_texture(),
    ]
    .into_iter()
    .flatten()
    .map(|info| {
        info.texture_transform()
            .map_or(glam::Affine2::IDENTITY, |t| {
                // The extension's matrix, column by column: (cos, sin), (−sin, cos).
                let (sin, cos) = t.rotation().sin_cos();
                let rotation =
                    glam::Mat2::from_cols(glam::Vec2::new(cos, sin), glam::Vec2::new(-sin, cos));
                let scale = glam::Mat2::from_diagonal(glam::Vec2::from(t.scale()));
                glam::Affine2::from_mat2_translation(rotation * scale, glam::Vec2::from(t.offset()))
            })
    })
    .collect();
    let first = transforms
        .first()
        .copied()
        .unwrap_or(glam::Affine2::IDENTITY);
    if transforms.iter().any(|t| !t.abs_diff_eq(first, 1e-6)) {
        loader.warn(format!(
            "{name}: its textures have different KHR_texture_transforms; the first is used for all"
        ));
    }
    if first.is_finite() {
        first
    } else {
        glam::Affine2::IDENTITY
    }
}

/// The UV set a texture reads: 0 or 1; a higher one is read as 0, with a warning.
fn uv_set(loader: &mut Loader, name: &str, texture: &str, set: u32) -> u8 {
    if set > 1 {
        loader.warn(format!(
            "{name}: {texture} uses TEXCOORD_{set}; TEXCOORD_0 used instead"
        ));
        return 0;
    }
    set as u8
}

/// Decodes every image a material reads (base colour, metallic-roughness, normal, occlusion,
/// emissive, specular) ahead of the materials, on up to one thread per core (DamagedHelmet, three 2048² JPEGs, loads in 205 ms
/// on two cores against 232 ms pinned to one; the rest is mostly its mesh and tangents). A
/// thread that fails leaves its images to be decoded when their texture is made.
pub(super) fn decode_images(loader: &mut Loader, document: &gltf::Document) {
    let mut wanted: Vec<gltf::Image> = Vec::new();
    for m in document.materials() {
        let textures = [
            m.pbr_metallic_roughness()
                .base_color_texture()
                .map(|t| t.texture()),
            m.pbr_metallic_roughness()
                .metallic_roughness_texture()
                .map(|t| t.texture()),
            m.normal_texture().map(|t| t.texture()),
            m.occlusion_texture().map(|t| t.texture()),
            m.emissive_texture().map(|t| t.texture()),
            m.specular()
                .and_then(|s| s.specular_texture())
                .map(|t| t.texture()),
            m.specular()
                .and_then(|s| s.specular_color_texture())
                .map(|t| t.texture()),
        ];
        for image in textures.into_iter().flatten().map(|t| t.source()) {
            if !wanted.iter().any(|w| w.index() == image.index()) {
                wanted.push(image);
            }
        }
    }
    if wanted.is_empty() {
        return;
    }
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(wanted.len());
    let shared: &Loader = loader;
    // Each worker takes the next image not yet taken, so a large image does not hold up a queue.
    let next = std::sync::atomic::AtomicUsize::new(0);
    let (wanted, next) = (&wanted, &next);
    let decoded: Vec<(usize, Result<TextureData, String>)> = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(move || {
                    let mut done = Vec::new();
                    loop {
                        let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        let Some(image) = wanted.get(i) else { break };
                        let data = image_data(shared, image, false).map_err(|e| e.to_string());
                        done.push((image.index(), data));
                    }
                    done
                })
            })
            .collect();
        workers
            .into_iter()
            .flat_map(|w| w.join().unwrap_or_default())
            .collect()
    });
    loader.images.extend(decoded);
}

pub(super) fn wrap_mode(mode: gltf::texture::WrappingMode) -> WrapMode {
    match mode {
        gltf::texture::WrappingMode::ClampToEdge => WrapMode::ClampToEdge,
        gltf::texture::WrappingMode::MirroredRepeat => WrapMode::MirroredRepeat,
        gltf::texture::WrappingMode::Repeat => WrapMode::Repeat,
    }
}

pub(super) fn texture_for(
    loader: &mut Loader,
    _document: &gltf::Document,
    texture: &gltf::Texture,
    srgb: bool,
) -> Texture {
    let key = (texture.index(), srgb);
    if let Some(t) = loader.textures.get(&key) {
        return t.clone();
    }
    let image = texture.source();
    let decoded = match loader.images.get(&image.index()) {
        Some(done) => done.clone(),
        None => image_data(loader, &image, srgb).map_err(|e| e.to_string()),
    };
    let mut data = match decoded {
        Ok(mut data) => {
            data.srgb = srgb;
            data
        }
        Err(e) => {
            loader.warn(format!("{e}; using the placeholder texture"));
            placeholder_texture_data(srgb)
        }
    };
    let sampler = texture.sampler();
    data.wrap = [wrap_mode(sampler.wrap_s()), wrap_mode(sampler.wrap_t())];
    let t = Texture::new(data);
    loader.textures.insert(key, t.clone());
    t
}

pub(super) fn image_data(
    loader: &Loader,
    image: &gltf::Image,
    srgb: bool,
) -> Result<TextureData, AssetError> {
    let described = |what: String| {
        format!(
            "{} image {} ({what})",
            loader.label.display(),
            image.index()
        )
    };
    match image.source() {
        gltf::image::Source::View { view, .. } => {
            let buffer = &loader.buffers[view.buffer().index()];
            let bytes = &buffer[view.offset()..view.offset() + view.length()];
            decode_texture_data(
                bytes,
                srgb,
                &described(format!("bufferView {}", view.index())),
            )
        }
        gltf::image::Source::Uri { uri, .. } => match decode_data_uri(uri) {
            Some(decoded) => {
                let bytes = decoded.map_err(|message| AssetError::Image {
                    path: PathBuf::from(described("data URI".into())),
                    message,
                })?;
                decode_texture_data(&bytes, srgb, &described("data URI".into()))
            }
            None => {
                let path = loader.resolve(uri).ok_or_else(|| AssetError::Image {
                    path: PathBuf::from(uri),
                    message: "external image, but no base folder to find it in".into(),
                })?;
                let bytes = std::fs::read(&path).map_err(|source| AssetError::Io {
                    path: path.clone(),
                    source,
                })?;
                decode_texture_data(&bytes, srgb, &path.display().to_string())
            }
        },
    }
}
