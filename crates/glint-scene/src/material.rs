use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use glam::Vec3;

/// A Blinn-Phong material, in linear light.
///
/// ambient = `ambient` × light × albedo; diffuse = max(n·l, 0) × light × albedo;
/// specular = clamp(n·h)^`shininess` × light × `specular_color` × `specular_strength`.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// Albedo (linear RGB).
    pub base_color: Vec3,
    /// Fraction of each light's colour that reaches every surface regardless of orientation.
    pub ambient: f32,
    pub specular_color: Vec3,
    pub specular_strength: f32,
    /// Blinn-Phong exponent; 0 is a flat specular of 1, very large values a pin-point highlight.
    pub shininess: f32,
    /// Multiplies `base_color` (sRGB texels, decoded to linear). Filled by the materials work.
    pub base_color_texture: Option<Texture>,
    /// Tangent-space normal map (linear). Filled by the materials work.
    pub normal_texture: Option<Texture>,
    pub normal_scale: f32,
    /// Scales the specular term per texel (linear). Filled by the materials work.
    pub specular_texture: Option<Texture>,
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
        }
    }
}

impl Material {
    pub fn color(base_color: Vec3) -> Self {
        Self {
            base_color,
            ..Self::default()
        }
    }

    pub fn with_specular(mut self, strength: f32, shininess: f32) -> Self {
        self.specular_strength = strength;
        self.shininess = shininess;
        self
    }
}

/// Texel data of a 2D texture: tightly packed RGBA8 rows.
#[derive(Clone, Debug, PartialEq)]
pub struct TextureData {
    pub width: u32,
    pub height: u32,
    pub rgba8: Vec<u8>,
    /// True for colour textures stored in sRGB (decoded to linear when sampled).
    pub srgb: bool,
}

static NEXT_TEXTURE_ID: AtomicU64 = AtomicU64::new(1);

/// A shared handle to texture data; the renderer keys its cache by [`Texture::id`].
#[derive(Clone, Debug)]
pub struct Texture {
    id: u64,
    data: Arc<TextureData>,
}

impl Texture {
    pub fn new(data: TextureData) -> Self {
        Self {
            id: NEXT_TEXTURE_ID.fetch_add(1, Ordering::Relaxed),
            data: Arc::new(data),
        }
    }

    pub fn id(&self) -> u64 {
        self.id
    }

    pub fn data(&self) -> &TextureData {
        &self.data
    }
}

impl PartialEq for Texture {
    fn eq(&self, other: &Self) -> bool {
        self.id == other.id
    }
}
