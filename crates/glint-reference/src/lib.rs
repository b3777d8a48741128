//! Glint's ground truth: the CPU versions, in f64, of what the GPU computes. They take the same
//! inputs as the GPU path (a [`RenderScene`](glint_scene::RenderScene)) and return the same types.
#![warn(missing_docs)]

pub mod ambient_occlusion;
pub mod environment;
pub mod lut;
pub mod metrics;
pub mod post;
pub mod raycast;
pub mod shading;

pub use metrics::{ImageError, image_error};
pub use raycast::{
    Hit, nearest_surface, occluded, raycast, render_reference, render_reference_occluded,
    world_meshes,
};
pub use shading::{LightIndex, SurfacePoint, shade, shade_visible};

/// Linear → sRGB transfer (IEC 61966-2-1), on one channel in [0, 1].
pub fn linear_to_srgb(c: f64) -> f64 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.0031308 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// sRGB → linear transfer, on one channel in [0, 1].
pub fn srgb_to_linear(c: f64) -> f64 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_round_trips() {
        for i in 0..=100 {
            let x = i as f64 / 100.0;
            assert!((srgb_to_linear(linear_to_srgb(x)) - x).abs() < 1e-12);
        }
        assert!((linear_to_srgb(2.0) - 1.0).abs() < 1e-12);
        assert_eq!(linear_to_srgb(-1.0), 0.0);
    }
}
