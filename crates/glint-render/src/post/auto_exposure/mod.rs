//! Auto exposure: a histogram of the frame's log₂ luminance, the exposure it meters adapted
//! from last frame's, and a per-pixel scale by 2^exposure that leads the fused pass after it
//! (so `AutoExposure, Tonemap` costs the tonemap's pass plus three small ones).
//!
//! All fragment passes, so the effect is a stack effect like any other and its history a plan
//! target: the histogram pass draws one fragment per (four bins, slice of sample rows), each
//! counting its slice's samples into its four bins (32-bit floats count exactly); the adapt pass
//! is one fragment that sums the slices, takes the mean between the percentiles and steps the
//! exposure from the history toward it; a store pass keeps the result as next frame's history
//! (a pass cannot read the target it writes). `auto_exposure` in glint-reference is the same in
//! f64, and meters every pixel for the truth.

use glam::UVec2;
use glint_scene::post::AutoExposure;

use super::params::post_params;
use super::{Composer, ParamContext, PassEffect, Shader};

/// The owner name of its private targets: the histogram (0), this frame's exposure (1) and the
/// history (2).
pub const TARGETS: &str = "auto exposure";

/// The target holding the exposure a frame applied, in stops (one `R32Float` texel): what a
/// test or a tool reads back with `Renderer::read_target`.
pub const EXPOSURE: crate::TargetRole = crate::TargetRole::Private {
    effect: TARGETS,
    slot: 1,
};

/// Slices of sample rows the histogram pass splits the frame into (its target's height).
pub const SLICES: u32 = 32;

/// Counts, four bins a texel.
pub const HISTOGRAM_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;
/// The exposure in stops, one texel: 32 bits, so that a small step of adaptation is not lost to
/// rounding.
pub const EXPOSURE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Float;

const AUTO_EXPOSURE: Shader = Shader {
    name: "auto exposure",
    wgsl: include_str!("auto_exposure.wgsl"),
};

post_params! {
    /// [`AutoExposure`]'s parameters (every pass reads the same).
    pub struct AutoExposureParams {
        /// The histogram's darkest stop…
        min_stops: f32,
        /// …and its brightest.
        max_stops: f32,
        /// The percentile the mean starts at…
        low_percentile: f32,
        /// …and the one it ends at.
        high_percentile: f32,
        /// The adaptation's rate per second where the exposure rises…
        speed_up: f32,
        /// …and where it falls.
        speed_down: f32,
        /// Stops added to the metered exposure.
        compensation: f32,
        /// Seconds of fixed steps since the camera's last frame.
        dt: f32,
        /// The history holds last frame's exposure.
        history_valid: bool,
        /// The cell of the samples metered, in pixels each way.
        stride: u32,
    }
}

impl PassEffect for AutoExposure {
    type Params = AutoExposureParams;

    fn plan(&self, index: usize, c: &mut Composer) {
        let input = c.current;
        let bins = AutoExposure::BINS as u32;
        let histogram_size = UVec2::new(bins / 4, SLICES);
        let histogram = c.private_in(
            TARGETS,
            0,
            "exposure histogram",
            HISTOGRAM_FORMAT,
            histogram_size,
        );
        let one = UVec2::ONE;
        let exposure = c.private_in(TARGETS, 1, "exposure", EXPOSURE_FORMAT, one);
        let history = c.persistent_in(TARGETS, 2, "exposure history", EXPOSURE_FORMAT, one);
        let pass = |entry| (AUTO_EXPOSURE, entry);
        c.fixed(
            "exposure histogram",
            index,
            pass("fs_histogram"),
            0,
            vec![input],
            histogram,
        );
        c.fixed(
            "exposure adapt",
            index,
            pass("fs_adapt"),
            0,
            vec![histogram, history],
            exposure,
        );
        c.fixed(
            "exposure store",
            index,
            pass("fs_store"),
            0,
            vec![exposure],
            history,
        );
        c.current = input;
        c.per_pixel_tail(
            "auto exposure",
            index,
            pass("auto_exposed"),
            0,
            vec![input, exposure],
        );
    }

    fn uniforms(&self, _: u8, cx: &ParamContext) -> AutoExposureParams {
        let (min_stops, max_stops) = self.range();
        let (low_percentile, high_percentile) = self.percentiles();
        let (speed_up, speed_down) = self.speeds();
        AutoExposureParams {
            min_stops,
            max_stops,
            low_percentile,
            high_percentile,
            speed_up,
            speed_down,
            compensation: self.compensation(),
            dt: if cx.dt.is_finite() {
                cx.dt.max(0.0) as f32
            } else {
                0.0
            },
            history_valid: cx.history_valid,
            stride: AutoExposure::stride(cx.in_size.x, cx.in_size.y),
        }
    }
}
