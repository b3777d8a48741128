//! Formats and target descriptions: the leaf that the plan, the lit pass and the effects all
//! import (it imports nothing of the crate), so the plan's types form no import circle.

use glam::UVec2;

/// Formats of the scene targets.
pub const HDR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// The scene depth's format (reverse-Z: 1 at near, 0 at far).
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// The output's format: 8-bit RGBA, sRGB-encoded.
pub const OUTPUT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
/// The output's bytes without the sRGB decode: a view format of every output texture.
pub const OUTPUT_BYTES_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// The velocity target: screen motion in pixels per frame (x, y) and the inverse view depth
/// (z, 1 / world units; 0 where nothing was drawn, the background being infinitely far), so that
/// motion blur's gather fetches a sample's motion and depth together. f16 keeps 1/z to 2^-11
/// relative within 16,384 units of the camera, and to under 1 % within 10^5 (subnormals), under
/// the gather's 1–3 % depth tests.
pub const VELOCITY_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// The formats the lit pass renders multisampled with MSAA.
pub const MSAA_FORMATS: [wgpu::TextureFormat; 3] = [HDR_FORMAT, DEPTH_FORMAT, VELOCITY_FORMAT];

/// What a target holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TargetRole {
    /// Linear HDR colour written by the lit pass.
    SceneColor,
    /// Reverse-Z depth written by the lit pass.
    SceneDepth,
    /// Screen-space velocity in pixels per frame, written by the lit pass only for motion blur.
    Velocity,
    /// The camera's final 8-bit sRGB image.
    Output,
    /// The shadow-casting light's cascades side by side (standard depth, not reverse-Z).
    ShadowMap,
    /// The lit pass's multisampled colour, depth and velocity, where the camera asks for MSAA:
    /// the colour resolves into [`TargetRole::SceneColor`] at the end of the lit pass, depth and
    /// velocity into [`TargetRole::SceneDepth`] and [`TargetRole::Velocity`] by the resolve pass
    /// (only where an effect reads them).
    MultisampledColor,
    /// The lit pass's multisampled depth, with MSAA.
    MultisampledDepth,
    /// The lit pass's multisampled velocity, with MSAA where an effect reads velocity.
    MultisampledVelocity,
    /// The depth prepass's reverse-Z depth of the opaque and masked surfaces, which ambient
    /// occlusion reads before the lit pass.
    PrepassDepth,
    /// Ambient occlusion's horizon search, before its denoise.
    OcclusionRaw,
    /// Ambient occlusion: the visibility of the light from around, which the lit pass reads.
    Occlusion,
    /// The composer's ping-pong targets (HDR, full size).
    Ping(u8),
    /// A target of an effect's own (bloom's mip chain, depth of field's CoC, motion blur's
    /// tiles, afterimage's history…), numbered by the effect. Effects of one kind share them.
    Private {
        /// The effect's name.
        effect: &'static str,
        /// The target's number among the effect's.
        slot: u8,
    },
}

/// One texture the frame allocates.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TargetDesc {
    /// What it holds.
    pub role: TargetRole,
    /// Its name: the texture's label and its row in the plan's table.
    pub name: &'static str,
    /// Its texel format.
    pub format: wgpu::TextureFormat,
    /// Its size in texels.
    pub size: UVec2,
    /// Read by a later pass as a texture (the depth target only when an effect reads depth).
    pub sampled: bool,
    /// Keeps its contents from one frame to the next (a history): cleared when (re)created.
    pub persistent: bool,
    /// Samples per texel: 1, or the camera's MSAA count for the multisampled targets.
    pub samples: u32,
}

impl TargetDesc {
    /// Its memory in bytes: texels × bytes per texel × samples.
    pub fn bytes(&self) -> u64 {
        let texel = self.format.block_copy_size(None).unwrap_or(4) as u64;
        self.size.x as u64 * self.size.y as u64 * texel * u64::from(self.samples.max(1))
    }

    /// A single-sample target that no frame keeps.
    pub fn new(
        role: TargetRole,
        name: &'static str,
        format: wgpu::TextureFormat,
        size: UVec2,
        sampled: bool,
    ) -> Self {
        Self {
            role,
            name,
            format,
            size,
            sampled,
            persistent: false,
            samples: 1,
        }
    }
}
