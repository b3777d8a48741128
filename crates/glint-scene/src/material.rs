//! Blinn-Phong [`Material`]s, their [`AlphaMode`], and the [`Texture`] handles they sample.

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use glam::Vec3;

/// A Blinn-Phong material, in linear light.
///
/// ambient = `ambient` × light × albedo; diffuse = max(n·l, 0) × light × albedo;
/// specular = clamp(n·h)^`shininess` × light × `specular_color` × `specular_strength`;
/// emission = `emissive` × `emissive_strength` (× the emissive texture), added after lighting.
///
/// ```
/// use glint_scene::{AlphaMode, Material, glam::Vec3};
///
/// let red_plastic = Material::color(Vec3::new(0.8, 0.1, 0.1)).with_specular(0.5, 64.0);
/// let glass = Material {
///     alpha: 0.25,
///     alpha_mode: AlphaMode::Blend,
///     ..Material::color(Vec3::new(0.7, 0.9, 1.0))
/// };
/// let lamp = Material::color(Vec3::ONE).with_emission(Vec3::new(1.0, 0.9, 0.7), 30.0);
/// assert!(glass.is_blended() && !red_plastic.is_blended());
/// assert_eq!(lamp.emission(), Vec3::new(30.0, 27.0, 21.0)); // linear HDR, far above 1
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// Albedo (linear RGB).
    pub base_color: Vec3,
    /// Fraction of each light's colour, and of the [`crate::AmbientLight`], that reaches every
    /// surface regardless of orientation: a property of the material, not a light (0 leaves a
    /// surface black where no light faces it; [`Material::matte`] has 0).
    pub ambient: f32,
    /// Linear RGB colour of the highlight, scaled by `specular_strength`.
    pub specular_color: Vec3,
    /// Scales `specular_color` (0: no highlight).
    pub specular_strength: f32,
    /// Blinn-Phong exponent; 0 is a flat specular of 1, very large values a pin-point highlight.
    pub shininess: f32,
    /// Multiplies `base_color` (sRGB texels, decoded to linear); its alpha multiplies the opacity.
    pub base_color_texture: Option<Texture>,
    /// Tangent-space normal map (linear, xyz → RGB as in glTF: +X along the tangent, +Y along
    /// the bitangent, +Z out of the surface).
    pub normal_texture: Option<Texture>,
    /// Scales the map's X and Y (glTF `normalTexture.scale`).
    pub normal_scale: f32,
    /// Specular mask (linear): its RGB multiplies the specular colour per texel, so black texels
    /// have no highlight; its alpha is gloss, the texel's shininess being
    /// (1 + `shininess`)^alpha − 1 (an opaque map keeps `shininess`, alpha 0 gives 0).
    pub specular_texture: Option<Texture>,
    /// Light the surface gives off itself, in linear HDR units (so a lamp's value is expected to
    /// lie far above 1), independent of every light; bloom spreads what is bright enough.
    pub emissive: Vec3,
    /// Multiplies `emissive` (glTF `KHR_materials_emissive_strength`).
    pub emissive_strength: f32,
    /// Multiplies the emission per texel (sRGB, decoded to linear; alpha ignored).
    pub emissive_texture: Option<Texture>,
    /// Ambient occlusion (linear, red channel; glTF `occlusionTexture`): the ambient term is
    /// scaled by 1 + `occlusion_strength` × (texel − 1), direct light is not.
    pub occlusion_texture: Option<Texture>,
    /// How much `occlusion_texture` darkens the ambient term, in [0, 1]
    /// (see [`Material::occlusion`]).
    pub occlusion_strength: f32,
    /// Opacity, multiplied by the base colour texture's alpha; read only where `alpha_mode` is
    /// not [`AlphaMode::Opaque`].
    pub alpha: f32,
    /// How the opacity is used: ignored, alpha-tested or blended.
    pub alpha_mode: AlphaMode,
    /// Both faces are drawn, back faces lit with their normal turned toward the viewer.
    pub double_sided: bool,
    /// Which texture coordinates each map reads: 0 the mesh's `uvs`, 1 its `uvs1` (where the
    /// mesh has none, `uvs`).
    pub uv_sets: UvSets,
    /// Applied to the texture coordinates of every map (both sets) before sampling: uv' =
    /// matrix × uv + translation (glTF `KHR_texture_transform`). A non-finite one counts as
    /// the identity.
    pub uv_transform: glam::Affine2,
    /// How far the mesh's vertex colours (RGB) tint the highlight as well as the albedo, in
    /// [0, 1]: the specular colour is multiplied by mix(1, colour, this). 0 (the default): the
    /// albedo only. The glTF loader sets the metallic factor: glTF's `COLOR_0` multiplies the
    /// base colour, which is a metal's highlight (exact for a dielectric and a full metal).
    pub vertex_color_specular: f32,
}

/// The texture coordinate set (0 or 1) of each of a material's maps.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct UvSets {
    /// UV set of [`Material::base_color_texture`].
    pub base_color: u8,
    /// UV set of [`Material::normal_texture`].
    pub normal: u8,
    /// UV set of [`Material::specular_texture`].
    pub specular: u8,
    /// UV set of [`Material::emissive_texture`].
    pub emissive: u8,
    /// UV set of [`Material::occlusion_texture`].
    pub occlusion: u8,
}

impl UvSets {
    /// One bit per map reading set 1: base colour 1, normal 2, specular 4, emissive 8,
    /// occlusion 16 (as the lit shader reads them).
    pub fn bits(&self) -> u32 {
        [
            self.base_color,
            self.normal,
            self.specular,
            self.emissive,
            self.occlusion,
        ]
        .iter()
        .enumerate()
        .map(|(i, &set)| u32::from(set == 1) << i)
        .sum()
    }
}

/// How a material's opacity (`alpha` × the base texture's alpha) is used.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum AlphaMode {
    /// Opacity is ignored: the surface is fully opaque.
    #[default]
    Opaque,
    /// Fragments whose opacity is below `cutoff` are discarded, the rest drawn opaque.
    Mask {
        /// Opacity below which fragments are discarded (see [`AlphaMode::cutoff`]).
        cutoff: f32,
    },
    /// Blended over what lies behind (colour × opacity + behind × (1 − opacity)), drawn after
    /// the opaque surfaces, back to front, without writing depth.
    Blend,
}

impl AlphaMode {
    /// glTF's default cutoff.
    pub const DEFAULT_CUTOFF: f32 = 0.5;

    /// The cutoff a mask uses: in [0, 1], NaN as the default.
    pub fn cutoff(&self) -> f32 {
        match *self {
            AlphaMode::Mask { cutoff } if cutoff.is_nan() => Self::DEFAULT_CUTOFF,
            AlphaMode::Mask { cutoff } => cutoff.clamp(0.0, 1.0),
            _ => 0.0,
        }
    }
}

impl Default for Material {
    fn default() -> Self {
        Self {
            base_color: Vec3::splat(0.8),
            ambient: 0.05,
            specular_color: Vec3::ONE,
            specular_strength: 0.5,
            shininess: 32.0,
            base_color_texture: None,
            normal_texture: None,
            normal_scale: 1.0,
            specular_texture: None,
            emissive: Vec3::ZERO,
            emissive_strength: 1.0,
            emissive_texture: None,
            occlusion_texture: None,
            occlusion_strength: 1.0,
            alpha: 1.0,
            alpha_mode: AlphaMode::Opaque,
            double_sided: false,
            uv_sets: UvSets::default(),
            uv_transform: glam::Affine2::IDENTITY,
            vertex_color_specular: 0.0,
        }
    }
}

impl Material {
    /// [`Material::vertex_color_specular`], in [0, 1] (0 where it is not finite).
    pub fn vertex_color_specular(&self) -> f32 {
        if self.vertex_color_specular.is_finite() {
            self.vertex_color_specular.clamp(0.0, 1.0)
        } else {
            0.0
        }
    }

    /// The default material with albedo `base_color` (linear RGB).
    pub fn color(base_color: Vec3) -> Self {
        Self {
            base_color,
            ..Self::default()
        }
    }

    /// A diffuse-only (Lambertian) material of albedo `base_color`: no highlight and no ambient
    /// share, so a light adds exactly max(n·l, 0) × light × albedo, and a sky its irradiance ×
    /// albedo (no reflection). What a reference scene or a chalk-like surface wants.
    ///
    /// ```
    /// use glint_scene::{Material, glam::Vec3};
    ///
    /// let chalk = Material::matte(Vec3::splat(0.8));
    /// assert_eq!((chalk.specular_strength, chalk.ambient), (0.0, 0.0));
    /// ```
    pub fn matte(base_color: Vec3) -> Self {
        Self {
            base_color,
            ambient: 0.0,
            specular_strength: 0.0,
            ..Self::default()
        }
    }

    /// A material that glows with `color` × `strength` (linear HDR) on top of its lighting.
    pub fn with_emission(mut self, color: Vec3, strength: f32) -> Self {
        self.emissive = color;
        self.emissive_strength = strength;
        self
    }

    /// The emission the renderer and the reference add: `emissive × emissive_strength` per
    /// channel, with NaN and negative values as 0 and the rest at most [`Material::MAX_EMISSION`]
    /// (finite, so that no texel of 0 makes a NaN of it; the lit pass then clamps the sum to the
    /// f16 range as it does lighting).
    pub fn emission(&self) -> Vec3 {
        let e = self.emissive * self.emissive_strength;
        Vec3::from_array(e.to_array().map(|c| {
            if c > 0.0 {
                c.min(Self::MAX_EMISSION)
            } else {
                0.0
            }
        }))
    }

    /// The largest emission a channel keeps (1e30: far past f16, far from f32's overflow).
    pub const MAX_EMISSION: f32 = 1e30;

    /// The opacity the renderer and the reference use: `alpha` in [0, 1], NaN as 1.
    pub fn opacity(&self) -> f32 {
        if self.alpha.is_nan() {
            1.0
        } else {
            self.alpha.clamp(0.0, 1.0)
        }
    }

    /// The occlusion strength used: in [0, 1], NaN as 1.
    pub fn occlusion(&self) -> f32 {
        if self.occlusion_strength.is_nan() {
            1.0
        } else {
            self.occlusion_strength.clamp(0.0, 1.0)
        }
    }

    /// The UV transform used: `uv_transform`, or the identity where it is not finite.
    pub fn uv_transform(&self) -> glam::Affine2 {
        if self.uv_transform.is_finite() {
            self.uv_transform
        } else {
            glam::Affine2::IDENTITY
        }
    }

    /// Whether the material is blended over what lies behind it.
    pub fn is_blended(&self) -> bool {
        self.alpha_mode == AlphaMode::Blend
    }

    /// This material with `specular_strength` = `strength` and Blinn-Phong exponent `shininess`.
    pub fn with_specular(mut self, strength: f32, shininess: f32) -> Self {
        self.specular_strength = strength;
        self.shininess = shininess;
        self
    }
}

/// How texture coordinates outside [0, 1] wrap.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum WrapMode {
    /// Tiles the texture: the coordinate's fractional part is used.
    #[default]
    Repeat,
    /// Holds the edge texel beyond the edge.
    ClampToEdge,
    /// Tiles the texture, mirrored on every other repeat.
    MirroredRepeat,
}

/// Texel data of a 2D texture: tightly packed RGBA8 rows, top row first, with how it wraps.
#[derive(Clone, Debug, PartialEq)]
pub struct TextureData {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// RGBA8 texels, 4 bytes each, row by row from the top (`width × height × 4` bytes).
    pub rgba8: Vec<u8>,
    /// True for colour textures stored in sRGB (decoded to linear when sampled).
    pub srgb: bool,
    /// Wrapping along U and V.
    pub wrap: [WrapMode; 2],
}

impl TextureData {
    /// A `width × height` texture from RGBA8 texels (repeat wrapping), or `None` when the
    /// length does not match.
    pub fn new(width: u32, height: u32, rgba8: Vec<u8>, srgb: bool) -> Option<Self> {
        (rgba8.len() as u64 == width as u64 * height as u64 * 4 && width > 0 && height > 0)
            .then_some(Self {
                width,
                height,
                rgba8,
                srgb,
                wrap: [WrapMode::Repeat; 2],
            })
    }

    /// The texel at integer coordinates (wrapped), as 0..1 floats (no sRGB decoding).
    pub fn texel(&self, x: i64, y: i64) -> [f32; 4] {
        let wrap = |v: i64, n: u32, mode: WrapMode| -> u32 {
            let n = n as i64;
            (match mode {
                WrapMode::Repeat => v.rem_euclid(n),
                WrapMode::ClampToEdge => v.clamp(0, n - 1),
                WrapMode::MirroredRepeat => {
                    let m = v.rem_euclid(2 * n);
                    if m < n { m } else { 2 * n - 1 - m }
                }
            }) as u32
        };
        let (x, y) = (
            wrap(x, self.width, self.wrap[0]),
            wrap(y, self.height, self.wrap[1]),
        );
        let i = ((y * self.width + x) * 4) as usize;
        std::array::from_fn(|c| self.rgba8[i + c] as f32 / 255.0)
    }
}

static NEXT_TEXTURE_ID: AtomicU64 = AtomicU64::new(1);

/// A shared handle to texture data; the renderer keys its cache by [`Texture::id`].
#[derive(Clone, Debug)]
pub struct Texture {
    id: u64,
    data: Arc<TextureData>,
}

impl Texture {
    /// A handle to `data` with a fresh id (clones share the id and the data).
    pub fn new(data: TextureData) -> Self {
        Self {
            id: NEXT_TEXTURE_ID.fetch_add(1, Ordering::Relaxed),
            data: Arc::new(data),
        }
    }

    /// The id: unique per [`Texture::new`], shared by clones.
    pub fn id(&self) -> u64 {
        self.id
    }

    /// The texel data behind the handle.
    pub fn data(&self) -> &TextureData {
        &self.data
    }
}

impl PartialEq for Texture {
    fn eq(&self, other: &Self) -> bool {
        self.id == other.id
    }
}
