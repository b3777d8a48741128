//! Metallic-roughness onto Blinn-Phong, per factor and per texel.
//!
//! Glint shades with Blinn-Phong. Under an `Environment` a metal reflects the sky with its
//! specular colour; without one, a metal converted literally (no diffuse, the base colour as
//! specular colour) would be black wherever no highlight falls, so a metal keeps
//! [`METAL_DIFFUSE_SHARE`] of its base colour as diffuse, which stands in for the reflected
//! surroundings (kept in both cases: the loader cannot know whether the scene has a sky).
//!
//! | glTF (linear)                       | Glint                                                     |
//! |-------------------------------------|-----------------------------------------------------------|
//! | base b, metallic m                  | diffuse = b × (1 − m (1 − share))                         |
//! | dielectric F0 = 0.04 × specularColor | specular colour = mix(F0, b, m), strength = specularFactor |
//! | roughness r                         | shininess = clamp(2 / max(r⁴, 1e-4) − 2, 1, 4096)         |
//!
//! With a metallic-roughness texture, or a metal with a base colour texture, the conversion is
//! made per texel at load time ([`bake`]): a new base colour texture holds the diffuse (sRGB,
//! the base texture's alpha kept), and a specular map holds mix(F0, b, m) in RGB and the
//! shininess as gloss in alpha (`Material::specular_texture`: shininess = 4097^a − 1 under a
//! material shininess of 4096). `KHR_materials_specular`'s textures join the same bake: the
//! dielectric F0 per texel is min(0.04 × specularColorFactor × specularColorTexture.rgb, 1) ×
//! specularTexture.a. Nothing is left for the shader to do per frame.

use glam::{Vec2, Vec3, Vec4};
use glint_scene::{TextureData, WrapMode};

/// The part of a metal's base colour it keeps as diffuse.
pub const METAL_DIFFUSE_SHARE: f32 = 0.3;

/// The shininess of roughness 0, the largest the conversion gives; baked gloss is relative to it.
pub const MAX_SHININESS: f32 = 4096.0;

/// Roughness → Blinn-Phong shininess: `2 / max(roughness⁴, 1e-4) − 2`, clamped to [1, 4096]
/// (the Beckmann/Blinn-Phong equivalence with α = roughness²).
pub fn roughness_to_shininess(roughness: f32) -> f32 {
    let a2 = roughness.clamp(0.0, 1.0).powi(4).max(1e-4);
    (2.0 / a2 - 2.0).clamp(1.0, MAX_SHININESS)
}

/// The diffuse factor of a base colour at metalness `metallic`, a full metal keeping `share`
/// of it ([`METAL_DIFFUSE_SHARE`] by default, `LoadOptions::metal_diffuse_share`).
pub fn diffuse_share(metallic: f32, share: f32) -> f32 {
    let share = if share.is_finite() {
        share.clamp(0.0, 1.0)
    } else {
        METAL_DIFFUSE_SHARE
    };
    1.0 - metallic.clamp(0.0, 1.0) * (1.0 - share)
}

/// The specular colour of base colour `base` (linear) at metalness `metallic` over the
/// dielectric reflectance `f0`.
pub fn specular_color(base: Vec3, metallic: f32, f0: Vec3) -> Vec3 {
    f0.lerp(base, metallic.clamp(0.0, 1.0))
}

/// Gloss (a specular map's alpha) of `shininess` under a material shininess of
/// [`MAX_SHININESS`]: the inverse of `(1 + MAX)^a − 1`.
pub fn gloss(shininess: f32) -> f32 {
    ((1.0 + shininess.max(0.0)).ln() / (1.0 + MAX_SHININESS).ln()).clamp(0.0, 1.0)
}

/// What [`bake`] converts: the material's factors and its two textures (either may be absent).
pub struct BakeInput<'a> {
    /// `baseColorFactor` RGB (linear), multiplied into the base texels for the specular colour.
    pub base_factor: Vec3,
    /// `metallicFactor`, in [0, 1], multiplied by the texture's B channel.
    pub metallic_factor: f32,
    /// `roughnessFactor`, in [0, 1], multiplied by the texture's G channel.
    pub roughness_factor: f32,
    /// Dielectric reflectance F0 (linear RGB): 0.04 × `specularColorFactor`, at most 1.
    pub f0: Vec3,
    /// sRGB base colour texels.
    pub base: Option<&'a TextureData>,
    /// Linear metallic-roughness texels (G roughness, B metalness, as glTF stores them).
    pub metal_rough: Option<&'a TextureData>,
    /// `KHR_materials_specular`'s `specularTexture` (linear; A scales the dielectric
    /// reflectance, on top of `specularFactor`, which is the material's specular strength).
    pub specular: Option<&'a TextureData>,
    /// `KHR_materials_specular`'s `specularColorTexture` (sRGB RGB multiplies `f0`).
    pub specular_color: Option<&'a TextureData>,
    /// The part of a full metal's base colour kept as diffuse ([`diffuse_share`]).
    pub metal_share: f32,
}

/// The baked maps: diffuse (sRGB; multiply by the base factor) and specular (linear RGB
/// colour, alpha gloss).
pub struct Baked {
    /// New base colour texture: sRGB diffuse RGB, the base texture's alpha (1 without one).
    pub diffuse: TextureData,
    /// Specular map: linear specular colour mix(F0, b, m) in RGB, gloss (see [`gloss`]) in alpha.
    pub specular: TextureData,
}

/// Converts per texel at the larger of the two textures' sizes (each sampled bilinearly at the
/// output texel's centre, with its own wrapping), on up to one thread per core. `None` when
/// neither texture is given.
pub fn bake(input: &BakeInput) -> Option<Baked> {
    let maps = [
        input.base,
        input.metal_rough,
        input.specular,
        input.specular_color,
    ];
    let (w, h) = maps
        .iter()
        .flatten()
        .map(|t| (t.width, t.height))
        .reduce(|a, b| (a.0.max(b.0), a.1.max(b.1)))?;
    let srgb = srgb_table();
    let texel = |x: u32, y: u32| -> ([u8; 4], [u8; 4]) {
        let uv = Vec2::new((x as f32 + 0.5) / w as f32, (y as f32 + 0.5) / h as f32);
        let base_texel = input
            .base
            .map_or(Vec4::ONE, |t| bilinear(t, uv, Some(&srgb)));
        let mr = input
            .metal_rough
            .map_or(Vec4::ONE, |t| bilinear(t, uv, None));
        let metallic = (input.metallic_factor * mr.z).clamp(0.0, 1.0);
        let roughness = (input.roughness_factor * mr.y).clamp(0.0, 1.0);
        let diffuse = base_texel.truncate() * diffuse_share(metallic, input.metal_share);
        // The extension's textures scale the dielectric reflectance only: a metal's is its base.
        let strength = input.specular.map_or(1.0, |t| bilinear(t, uv, None).w);
        let tint = input
            .specular_color
            .map_or(Vec3::ONE, |t| bilinear(t, uv, Some(&srgb)).truncate());
        let specular = specular_color(
            input.base_factor * base_texel.truncate(),
            metallic,
            (input.f0 * tint).min(Vec3::ONE) * strength,
        );
        let to_byte = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
        (
            [
                encode_srgb(diffuse.x),
                encode_srgb(diffuse.y),
                encode_srgb(diffuse.z),
                to_byte(base_texel.w),
            ],
            [
                to_byte(specular.x),
                to_byte(specular.y),
                to_byte(specular.z),
                to_byte(gloss(roughness_to_shininess(roughness))),
            ],
        )
    };
    let mut diffuse = vec![0u8; (w * h * 4) as usize];
    let mut specular = vec![0u8; (w * h * 4) as usize];
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(h as usize)
        .max(1);
    let rows = (h as usize).div_ceil(threads);
    let row_bytes = w as usize * 4;
    std::thread::scope(|scope| {
        for (chunk, (d, s)) in diffuse
            .chunks_mut(rows * row_bytes)
            .zip(specular.chunks_mut(rows * row_bytes))
            .enumerate()
        {
            let texel = &texel;
            scope.spawn(move || {
                for (i, (dp, sp)) in d.chunks_exact_mut(4).zip(s.chunks_exact_mut(4)).enumerate() {
                    let x = (i % w as usize) as u32;
                    let y = (chunk * rows + i / w as usize) as u32;
                    let (a, b) = texel(x, y);
                    dp.copy_from_slice(&a);
                    sp.copy_from_slice(&b);
                }
            });
        }
    });
    let wrap = maps
        .iter()
        .flatten()
        .next()
        .map_or([WrapMode::Repeat; 2], |t| t.wrap);
    let made = |rgba8, srgb| {
        let mut t = TextureData::new(w, h, rgba8, srgb).expect("sized to w × h");
        t.wrap = wrap;
        t
    };
    Some(Baked {
        diffuse: made(diffuse, true),
        specular: made(specular, false),
    })
}

fn srgb_table() -> [f32; 256] {
    std::array::from_fn(|i| {
        let c = i as f32 / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    })
}

fn encode_srgb(c: f32) -> u8 {
    let c = c.clamp(0.0, 1.0);
    let v = if c <= 0.003_130_8 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    };
    (v * 255.0).round() as u8
}

/// `t` at `uv`, bilinear with its wrapping, RGB decoded through `srgb` where given.
fn bilinear(t: &TextureData, uv: Vec2, srgb: Option<&[f32; 256]>) -> Vec4 {
    let x = uv.x * t.width as f32 - 0.5;
    let y = uv.y * t.height as f32 - 0.5;
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    let at = |dx: i64, dy: i64| {
        let p = t.texel(x0 as i64 + dx, y0 as i64 + dy);
        let c = |v: f32| match srgb {
            Some(table) => table[(v * 255.0).round() as usize],
            None => v,
        };
        Vec4::new(c(p[0]), c(p[1]), c(p[2]), p[3])
    };
    let a = at(0, 0).lerp(at(1, 0), fx);
    let b = at(0, 1).lerp(at(1, 1), fx);
    a.lerp(b, fy)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn texture(w: u32, h: u32, f: impl Fn(u32, u32) -> [u8; 4], srgb: bool) -> TextureData {
        let rgba = (0..h)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .flat_map(|(x, y)| f(x, y))
            .collect();
        TextureData::new(w, h, rgba, srgb).unwrap()
    }

    #[test]
    fn gloss_inverts_the_shaders_shininess() {
        for s in [0.0f32, 1.0, 8.0, 30.0, 500.0, 4096.0] {
            let a = gloss(s);
            let back = (1.0 + MAX_SHININESS).powf(a) - 1.0;
            assert!((back - s).abs() <= 1e-3 * (1.0 + s), "{s}: {back}");
        }
    }

    #[test]
    fn a_metal_keeps_its_share_and_tints_its_highlight() {
        let base = Vec3::new(1.0, 0.5, 0.2);
        assert_eq!(diffuse_share(0.0, METAL_DIFFUSE_SHARE), 1.0);
        assert!((diffuse_share(1.0, METAL_DIFFUSE_SHARE) - METAL_DIFFUSE_SHARE).abs() < 1e-6);
        // Under a sky a metal may keep none: it reflects instead.
        assert_eq!(diffuse_share(1.0, 0.0), 0.0);
        assert_eq!(
            diffuse_share(0.5, f32::NAN),
            diffuse_share(0.5, METAL_DIFFUSE_SHARE)
        );
        assert_eq!(specular_color(base, 1.0, Vec3::splat(0.04)), base);
        assert_eq!(
            specular_color(base, 0.0, Vec3::splat(0.04)),
            Vec3::splat(0.04)
        );
    }

    #[test]
    fn baking_follows_the_metal_rough_texels() {
        // Left column dielectric and rough, right column metal and smooth.
        let base = texture(2, 2, |_, _| [255, 128, 0, 200], true);
        let mr = texture(
            2,
            2,
            |x, _| {
                if x == 0 {
                    [0, 255, 0, 255]
                } else {
                    [0, 0, 255, 255]
                }
            },
            false,
        );
        let baked = bake(&BakeInput {
            base_factor: Vec3::ONE,
            metallic_factor: 1.0,
            roughness_factor: 1.0,
            f0: Vec3::splat(0.04),
            base: Some(&base),
            metal_rough: Some(&mr),
            metal_share: METAL_DIFFUSE_SHARE,
            specular: None,
            specular_color: None,
        })
        .unwrap();
        let d = |x: i64| baked.diffuse.texel(x, 0);
        let s = |x: i64| baked.specular.texel(x, 0);
        // Dielectric: diffuse is the base texel, specular F0, shininess 1 (gloss ln 2 / ln 4097).
        assert_eq!(d(0), base.texel(0, 0));
        assert!((s(0)[0] - 10.0 / 255.0).abs() < 1e-6, "{:?}", s(0));
        assert!((s(0)[3] - gloss(1.0)).abs() < 1.0 / 255.0);
        // Metal: the base colour (linear 1, 0.216, 0) as specular, its share as diffuse, full
        // gloss, the base alpha kept.
        assert_eq!(s(1)[0], 1.0);
        assert!((s(1)[1] - 0.216).abs() < 2.0 / 255.0, "{:?}", s(1));
        assert_eq!(s(1)[3], 1.0);
        let share = encode_srgb(METAL_DIFFUSE_SHARE) as f32 / 255.0;
        assert!((d(1)[0] - share).abs() < 1e-6, "{:?}", d(1));
        assert_eq!(d(1)[3], 200.0 / 255.0);
    }

    #[test]
    fn textures_of_different_sizes_bake_at_the_larger() {
        let base = texture(4, 2, |_, _| [255, 255, 255, 255], true);
        let mr = texture(1, 8, |_, _| [0, 255, 0, 255], false);
        let mut input = BakeInput {
            base_factor: Vec3::ONE,
            metallic_factor: 0.0,
            roughness_factor: 1.0,
            f0: Vec3::splat(0.04),
            base: Some(&base),
            metal_rough: Some(&mr),
            metal_share: METAL_DIFFUSE_SHARE,
            specular: None,
            specular_color: None,
        };
        let baked = bake(&input).unwrap();
        assert_eq!((baked.diffuse.width, baked.diffuse.height), (4, 8));
        assert_eq!((baked.specular.width, baked.specular.height), (4, 8));
        (input.base, input.metal_rough) = (None, None);
        assert!(bake(&input).is_none());
    }
}
