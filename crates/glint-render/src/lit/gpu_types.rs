//! The lit pass's GPU structs, laid out as `lit.wgsl` reads them.

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec4};
use glint_scene::Material;

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub(crate) struct FrameUniforms {
    pub(crate) view_proj: Mat4,
    pub(crate) prev_view_proj: Mat4,
    pub(crate) ambient: Vec4,
    // rgb: the background (clear colour × exposure).
    pub(crate) clear: Vec4,
    // xy: viewport size in pixels.
    pub(crate) viewport: Vec4,
    // The light clusters' placement (`clusters::ClusterUniforms`; zero without clusters).
    pub(crate) cluster_view: Vec4,
    pub(crate) cluster_grid: Vec4,
    pub(crate) cluster_tile: Vec4,
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub(crate) struct GpuDirectionalLight {
    pub(crate) to_light: Vec4,
    pub(crate) radiance: Vec4,
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub(crate) struct GpuPointLight {
    /// xyz: camera-relative position, w: 1 / range².
    pub(crate) position_inv_range2: Vec4,
    pub(crate) radiance: Vec4,
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub(crate) struct GpuSpotLight {
    /// xyz: camera-relative position, w: 1 / range².
    pub(crate) position_inv_range2: Vec4,
    /// rgb: colour × intensity, w: 1 / (cos inner − cos outer).
    pub(crate) radiance_cone: Vec4,
    /// xyz: unit direction the light shines along, w: cos outer.
    pub(crate) direction_cos_outer: Vec4,
}

/// One instance: camera-relative model matrices as the three rows of their affine form (the
/// shader works out the normal matrix), 112 bytes.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub(crate) struct GpuObject {
    pub(crate) model: [Vec4; 3],
    pub(crate) prev_model: [Vec4; 3],
    /// x: material index, y: bit 0 set where the model mirrors, its morph row + 1 above it
    /// (morphed objects), z: 1 where shadows fall on it, w: the first of its joints in the
    /// joint table (skinned objects).
    pub(crate) material: [u32; 4],
}

impl GpuObject {
    /// An object from its camera-relative model matrices (affine: the last row is dropped).
    pub(crate) fn new(model: &Mat4, prev_model: &Mat4, mirrored: bool, material: u32) -> Self {
        let rows = |m: &Mat4| [m.row(0), m.row(1), m.row(2)];
        Self {
            model: rows(model),
            prev_model: rows(prev_model),
            material: [material, u32::from(mirrored), 1, 0],
        }
    }

    /// This object with its morph row `row_plus_one` (0: none) in the high bits of `y`.
    pub(crate) fn with_morph(mut self, row_plus_one: u32) -> Self {
        self.material[1] = (self.material[1] & 1) | (row_plus_one << 1);
        self
    }

    /// This object with its joints starting at `offset` of the joint table.
    pub(crate) fn with_joints(mut self, offset: u32) -> Self {
        self.material[3] = offset;
        self
    }

    /// This object with shadows falling on it or not.
    pub(crate) fn receiving_shadows(mut self, on: bool) -> Self {
        self.material[2] = u32::from(on);
        self
    }
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable, PartialEq)]
pub(crate) struct GpuMaterial {
    pub(crate) base_ambient: Vec4,
    pub(crate) specular_shininess: Vec4,
    /// x: normal map scale, yzw: emission (linear HDR).
    pub(crate) params: Vec4,
    /// x: occlusion strength, y: opacity, z: alpha cutoff (a mask's; 0 otherwise), w: the maps
    /// that read the second UV set ([`glint_scene::UvSets::bits`]).
    pub(crate) extra: Vec4,
    /// The UV transform's rows: uv' = (dot(row0.xyz, (uv, 1)), dot(row1.xyz, (uv, 1))); row0.w:
    /// the specular strength, the environment's reflectance at grazing views; row1.w: how far
    /// vertex colours tint the highlight.
    pub(crate) uv_rows: [Vec4; 2],
}

impl GpuMaterial {
    pub(crate) fn of(m: &Material) -> Self {
        let finite = |v: f32, fallback: f32| if v.is_finite() { v } else { fallback };
        let base = m.base_color.max(glam::Vec3::ZERO);
        let specular = (m.specular_color * m.specular_strength).max(glam::Vec3::ZERO);
        let emission = m.emission();
        Self {
            base_ambient: base.extend(finite(m.ambient, 0.0).max(0.0)),
            specular_shininess: specular.extend(finite(m.shininess, 0.0).max(0.0)),
            params: Vec4::new(
                finite(m.normal_scale, 1.0),
                emission.x,
                emission.y,
                emission.z,
            ),
            extra: Vec4::new(
                m.occlusion(),
                m.opacity(),
                m.alpha_mode.cutoff(),
                m.uv_sets.bits() as f32,
            ),
            uv_rows: {
                let t = m.uv_transform();
                [
                    Vec4::new(
                        t.matrix2.x_axis.x,
                        t.matrix2.y_axis.x,
                        t.translation.x,
                        finite(m.specular_strength, 0.0).max(0.0),
                    ),
                    Vec4::new(
                        t.matrix2.x_axis.y,
                        t.matrix2.y_axis.y,
                        t.translation.y,
                        m.vertex_color_specular(),
                    ),
                ]
            },
        }
    }
}
