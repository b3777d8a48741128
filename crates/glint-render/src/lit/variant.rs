//! The lit shader variant a draw needs, and its WGSL source.

use std::fmt;

use glint_scene::{AlphaMode, DrawItem, Material, MeshData};

use super::lights::LightSlots;
use super::preprocess::preprocess;
use crate::texture_cache::MaterialMaps;

/// How a variant treats opacity (the material's [`AlphaMode`], without its cutoff, which is a
/// material parameter).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Opacity {
    /// Drawn opaque, whatever its alpha.
    #[default]
    Opaque,
    /// Fragments below the cutoff are discarded.
    Mask,
    /// Blended over what is behind, after the opaque draws, without depth writes.
    Blend,
}

/// What of a material, besides its maps, decides its shader variant and pipeline.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Shading {
    /// It glows (emission or an emissive map).
    pub emissive: bool,
    /// How it treats opacity.
    pub opacity: Opacity,
    /// Drawn without back-face culling.
    pub double_sided: bool,
    /// The mesh has a second UV set or vertex colours.
    pub extra_stream: bool,
    /// The material transforms its texture coordinates.
    pub uv_transform: bool,
    /// The mesh follows its draw's joints.
    pub skinned: bool,
    /// The mesh follows its draw's morph weights.
    pub morphed: bool,
}

impl Shading {
    /// `skinned`: the draw has joint matrices (its mesh has joints and its entity a skin);
    /// `morphed`: it has morph weights (its mesh has targets).
    pub fn of(m: &Material, mesh: &MeshData, skinned: bool, morphed: bool) -> Self {
        Self {
            skinned: skinned && mesh.is_skinned(),
            morphed: morphed && mesh.is_morphed(),
            extra_stream: mesh.has_extra_stream(),
            uv_transform: m.uv_transform() != glam::Affine2::IDENTITY,
            emissive: m.emission() != glam::Vec3::ZERO || m.emissive_texture.is_some(),
            opacity: match m.alpha_mode {
                AlphaMode::Opaque => Opacity::Opaque,
                AlphaMode::Mask { .. } => Opacity::Mask,
                AlphaMode::Blend => Opacity::Blend,
            },
            double_sided: m.double_sided,
        }
    }
}

/// The shader variant a draw needs. Variants are cached pipelines; a scene pays only for those
/// it uses. The materials work adds normal- and specular-map features here.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct LitVariant {
    /// Negative determinant: the winding flips, so the front face is clockwise.
    pub mirrored: bool,
    /// Also writes screen-space velocity (only for cameras whose stack has motion blur).
    pub velocity: bool,
    /// The material's maps: each adds its shader path only where it is used.
    pub base_map: bool,
    /// Samples a normal map.
    pub normal_map: bool,
    /// Samples a specular map.
    pub specular_map: bool,
    /// The material glows: emission is added after lighting (and read from a map where
    /// `emissive_map` is set too).
    pub emissive: bool,
    /// Reads the emission from an emissive map.
    pub emissive_map: bool,
    /// The ambient term is scaled by an occlusion map.
    pub occlusion_map: bool,
    /// How it treats opacity (which also sets its pipeline's blending and depth writes).
    pub opacity: Opacity,
    /// Drawn without culling, back faces lit with their normal flipped.
    pub double_sided: bool,
    /// Reads the mesh's second stream (second UV set, vertex colours).
    pub extra_stream: bool,
    /// Transforms the texture coordinates in the vertex stage.
    pub uv_transform: bool,
    /// Blends each vertex's four joint matrices before its model (the mesh's third stream).
    pub skinned: bool,
    /// Adds the mesh's morph targets' offsets, weighted, before skinning.
    pub morphed: bool,
}

impl LitVariant {
    /// The opaque, single-sided variant binding `maps`, emissive exactly where it has an emissive
    /// map.
    pub fn with_maps(mirrored: bool, velocity: bool, maps: &MaterialMaps) -> Self {
        Self {
            mirrored,
            velocity,
            base_map: maps.base_color.is_some(),
            normal_map: maps.normal.is_some(),
            specular_map: maps.specular.is_some(),
            emissive: maps.emissive.is_some(),
            emissive_map: maps.emissive.is_some(),
            occlusion_map: maps.occlusion.is_some(),
            opacity: Opacity::Opaque,
            double_sided: false,
            extra_stream: false,
            uv_transform: false,
            skinned: false,
            morphed: false,
        }
    }

    /// The variant of a batch's draws.
    pub fn of_batch(batch: &super::DrawBatch, velocity: bool) -> Self {
        Self {
            emissive: batch.shading.emissive,
            opacity: batch.shading.opacity,
            double_sided: batch.shading.double_sided,
            extra_stream: batch.shading.extra_stream,
            uv_transform: batch.shading.uv_transform,
            skinned: batch.shading.skinned,
            morphed: batch.shading.morphed,
            ..Self::with_maps(batch.mirrored, velocity, &batch.maps)
        }
    }

    #[cfg(test)]
    fn has_maps(&self) -> bool {
        self.base_map
            || self.normal_map
            || self.specular_map
            || self.emissive_map
            || self.occlusion_map
    }

    /// Whether its draws blend over what is behind them.
    pub fn blends(&self) -> bool {
        self.opacity == Opacity::Blend
    }

    /// `lit.wgsl` compiled for `lights`, with the `//#if FEATURE … //#else … //#endif` blocks
    /// chosen for this variant (see `preprocess`; a test runs every variant through it).
    pub fn source(&self, lights: LightSlots) -> String {
        self.source_closing(lights, None)
    }

    /// [`LitVariant::source`], closing the frame with `closing` (a fused program's
    /// `close_pixel` function, [`crate::post::FusedProgram::pixel_function`]) where given.
    pub fn source_closing(&self, lights: LightSlots, closing: Option<&str>) -> String {
        let features = [
            ("BASE_MAP", self.base_map),
            ("NORMAL_MAP", self.normal_map),
            ("SPECULAR_MAP", self.specular_map),
            ("EMISSIVE", self.emissive || self.emissive_map),
            ("EMISSIVE_MAP", self.emissive_map),
            (
                "MATERIAL_PARAMS",
                self.normal_map || self.emissive || self.emissive_map,
            ),
            ("OCCLUSION_MAP", self.occlusion_map),
            ("ALPHA", self.opacity != Opacity::Opaque),
            ("ALPHA_MASK", self.opacity == Opacity::Mask),
            ("ALPHA_BLEND", self.opacity == Opacity::Blend),
            (
                "MATERIAL_EXTRA",
                self.occlusion_map || self.opacity != Opacity::Opaque || self.extra_stream,
            ),
            ("VERTEX_EXTRA", self.extra_stream),
            ("UV_TRANSFORM", self.uv_transform),
            ("SKINNED", self.skinned),
            ("MORPHED", self.morphed),
            ("DOUBLE_SIDED", self.double_sided),
            ("VELOCITY", self.velocity),
            ("UNIFORM_LIGHTS", lights.uniform()),
            ("CLOSING", closing.is_some()),
            ("SHADOWS", lights.shadow.is_some()),
            ("SPOT_LIGHTS", lights.spot > 0),
            ("CLUSTERED", lights.clusters.is_some()),
            ("ENVIRONMENT", lights.environment.is_some()),
            ("SKYBOX", lights.environment.is_some_and(|e| e.skybox)),
            ("AMBIENT_OCCLUSION", lights.ambient_occlusion),
        ];
        let body = preprocess(include_str!("lit.wgsl"), &features)
            .unwrap_or_else(|e| panic!("lit.wgsl does not preprocess: {e}"));
        let skinning = if self.skinned {
            include_str!("skinning.wgsl")
        } else {
            ""
        };
        let shadow_filter = match lights.shadow {
            Some(s) => preprocess(include_str!("shadow_filter.wgsl"), &s.filter_features())
                .unwrap_or_else(|e| panic!("shadow_filter.wgsl does not preprocess: {e}")),
            None => String::new(),
        };
        let morphing = if self.morphed {
            include_str!("morphing.wgsl")
        } else {
            ""
        };
        format!(
            "{}\n{body}\n{shadow_filter}\n{skinning}\n{morphing}\n{}",
            lights.wgsl_constants(),
            closing.unwrap_or_default()
        )
    }

    /// Every variant there is.
    pub fn all() -> impl Iterator<Item = Self> {
        (0..128u32 * 192).map(|bits| Self {
            mirrored: bits & 1 != 0,
            velocity: bits & 2 != 0,
            base_map: bits & 4 != 0,
            normal_map: bits & 8 != 0,
            specular_map: bits & 16 != 0,
            emissive_map: bits & 32 != 0,
            emissive: bits & 64 != 0,
            occlusion_map: (bits >> 7) & 1 != 0,
            double_sided: (bits >> 8) & 1 != 0,
            opacity: [Opacity::Opaque, Opacity::Mask, Opacity::Blend][(bits >> 9) as usize % 3],
            extra_stream: (bits / (128 * 12)) % 2 == 1,
            uv_transform: (bits / (128 * 24)) % 2 == 1,
            skinned: (bits / (128 * 48)) % 2 == 1,
            morphed: bits / (128 * 96) == 1,
        })
    }
}

/// Whether `draw`'s model has a negative determinant (it mirrors, so its winding flips).
pub fn is_mirrored(draw: &DrawItem) -> bool {
    draw.is_mirrored()
}

impl fmt::Display for LitVariant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(if self.mirrored { "mirrored" } else { "plain" })?;
        for (on, name) in [
            (self.base_map, "+base map"),
            (self.normal_map, "+normal map"),
            (self.specular_map, "+specular map"),
            (self.emissive && !self.emissive_map, "+emissive"),
            (self.emissive_map, "+emissive map"),
            (self.occlusion_map, "+occlusion map"),
            (self.opacity == Opacity::Mask, "+alpha mask"),
            (self.opacity == Opacity::Blend, "+blend"),
            (self.double_sided, "+double-sided"),
            (self.extra_stream, "+uv1/colours"),
            (self.uv_transform, "+uv transform"),
            (self.skinned, "+skinned"),
            (self.morphed, "+morphed"),
            (self.velocity, "+velocity"),
        ] {
            if on {
                f.write_str(name)?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_variant_preprocesses_and_differs_by_its_features() {
        let lights = LightSlots::default();
        let plain = LitVariant::all().next().unwrap().source(lights);
        for v in LitVariant::all() {
            let src = v.source(lights);
            let directive = src.lines().any(|l| l.trim_start().starts_with("//#"));
            assert!(!directive, "{v}: a directive is left");
            assert_eq!(src.contains("var base_map"), v.base_map, "{v}");
            if v.has_maps() || v.velocity {
                assert!(src.len() > plain.len(), "{v} adds nothing");
            }
        }
    }

    #[test]
    fn every_variant_is_valid_wgsl() {
        use super::super::lights::MAX_UNIFORM_LIGHTS;
        // Every distinct source of up to three features and of all of them (the blocks nest at
        // most in pairs, so this meets every combination that can interact), with and without
        // shadows and for many lights (storage arrays): parsed and validated as wgpu would at
        // pipeline creation. (All 9216 take minutes; these a few seconds.)
        let shadowed = LightSlots {
            directional: 1,
            point: 1,
            spot: 2,
            shadow: Some(crate::frame_lights::ShadowShader {
                cascades: 4,
                points: 1,
                spots: 2,
                filter: glint_scene::ShadowFilter::Pcf3x3,
            }),
            environment: None,
            clusters: None,
            ambient_occlusion: false,
        };
        let many = LightSlots {
            directional: MAX_UNIFORM_LIGHTS + 8,
            point: MAX_UNIFORM_LIGHTS + 8,
            spot: MAX_UNIFORM_LIGHTS + 8,
            shadow: None,
            environment: None,
            clusters: None,
            ambient_occlusion: false,
        };
        // With the environment, the ambient occlusion too.
        let sky = LightSlots {
            environment: Some(super::super::lights::EnvironmentShader { skybox: true }),
            ambient_occlusion: true,
            ..shadowed
        };
        // Clustered, with and without shadows and spot lights.
        let clustered = LightSlots {
            clusters: Some(super::super::ClusterGrid::default()),
            ..sky
        };
        let clustered_plain = LightSlots {
            directional: 0,
            point: 1,
            spot: 0,
            shadow: None,
            environment: None,
            clusters: Some(super::super::ClusterGrid::default()),
            ambient_occlusion: true,
        };
        assert!(!many.uniform());
        assert!(!clustered.uniform());
        let mut seen = std::collections::HashSet::new();
        let features = |v: &LitVariant| {
            [
                v.velocity,
                v.base_map,
                v.normal_map,
                v.specular_map,
                v.emissive,
                v.emissive_map,
                v.occlusion_map,
                v.double_sided,
                v.extra_stream,
                v.uv_transform,
                v.skinned,
                v.morphed,
                v.opacity != Opacity::Opaque,
            ]
            .into_iter()
            .filter(|&on| on)
            .count()
        };
        let chosen = LitVariant::all().filter(|v| features(v) <= 3 || features(v) >= 13);
        for v in chosen {
            for lights in [
                LightSlots::default(),
                shadowed,
                many,
                sky,
                clustered,
                clustered_plain,
            ] {
                let src = v.source(lights);
                if !seen.insert(src.clone()) {
                    continue;
                }
                crate::validate_wgsl(&v.to_string(), &src);
            }
        }
        println!("{} distinct lit sources validated", seen.len());
    }
}
