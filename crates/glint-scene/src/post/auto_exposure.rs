use super::{EffectSettings, finite_or};

/// Exposure that follows the scene's light, as an eye or a camera adapts: the frame's luminance
/// is metered into a histogram of log₂ luminance ([`AutoExposure::BINS`] bins from `min_stops` to
/// `max_stops`), the mean of the bins between two percentiles is taken as the scene's level, and
/// the exposure moves toward the one that brings that level to middle grey (0.18, plus
/// `compensation` stops), exponentially, at separate speeds up and down. Place it before the
/// tonemap: it scales the HDR colour by 2^exposure.
///
/// It meters the frame it is given in the stack (what the effects before it leave) and is
/// frame-rate independent: each fixed step moves the exposure by `1 − e^(−speed · dt)` of the way,
/// however many steps a render follows (none for a repeated frame). On a camera's first frame and
/// after a camera cut (`Teleported`) the exposure is the metered one; a resize keeps it.
#[derive(Clone, Debug, PartialEq)]
pub struct AutoExposure {
    /// Whether the effect runs; a disabled one costs nothing.
    pub enabled: bool,
    /// The darkest log₂ luminance the histogram tells apart (darker counts as this).
    pub min_stops: f32,
    /// The brightest (brighter counts as this).
    pub max_stops: f32,
    /// The share of the darkest pixels left out of the mean (the shadows)…
    pub low_percentile: f32,
    /// …and the share kept below the top (1 − this of the brightest are left out: highlights, the
    /// sun, a single bright pixel).
    pub high_percentile: f32,
    /// How fast the exposure rises when the scene gets darker, per second (the rate of the
    /// exponential: after 1/speed seconds 63 % of the way).
    pub speed_up: f32,
    /// How fast it falls when the scene gets brighter, per second (eyes adapt to light faster
    /// than to the dark).
    pub speed_down: f32,
    /// Stops added to the metered exposure (positive: brighter than middle grey).
    pub compensation: f32,
}

impl Default for AutoExposure {
    fn default() -> Self {
        Self {
            enabled: true,
            min_stops: -12.0,
            max_stops: 8.0,
            low_percentile: 0.1,
            high_percentile: 0.9,
            speed_up: 1.0,
            speed_down: 3.0,
            compensation: 0.0,
        }
    }
}

impl AutoExposure {
    /// Bins of the histogram.
    pub const BINS: usize = 64;
    /// The most samples the GPU meters: it takes the centre pixel of each s × s cell, with the
    /// smallest s that keeps the count within this ([`AutoExposure::stride`]), so the histogram
    /// costs the same at any resolution. Its f64 twin can meter the same samples or every pixel.
    pub const MAX_SAMPLES: u32 = 16_384;
    /// The luminance metered to middle grey.
    pub const KEY: f64 = 0.18;

    /// The cell size s of the samples metered in a frame of `width` × `height`: the smallest
    /// with ⌈width / s⌉ · ⌈height / s⌉ ≤ [`AutoExposure::MAX_SAMPLES`] (1 at 160 × 90, 8 at
    /// 1280 × 720).
    pub fn stride(width: u32, height: u32) -> u32 {
        let mut s = 1;
        while u64::from(width.div_ceil(s)) * u64::from(height.div_ceil(s))
            > u64::from(Self::MAX_SAMPLES)
        {
            s += 1;
        }
        s
    }

    /// The histogram's range in stops, finite, at least one stop wide, within ±64.
    pub fn range(&self) -> (f32, f32) {
        let lo = finite_or(self.min_stops, -12.0).clamp(-64.0, 63.0);
        let hi = finite_or(self.max_stops, 8.0).clamp(lo + 1.0, 64.0);
        (lo, hi)
    }

    /// The percentiles used: low in [0, 0.98], high in [low + 0.01, 1].
    pub fn percentiles(&self) -> (f32, f32) {
        let lo = finite_or(self.low_percentile, 0.1).clamp(0.0, 0.98);
        let hi = finite_or(self.high_percentile, 0.9).clamp(lo + 0.01, 1.0);
        (lo, hi)
    }

    /// The speeds used (up, down), per second: finite, in [0, 1000].
    pub fn speeds(&self) -> (f32, f32) {
        let s = |v: f32, d: f32| finite_or(v, d).clamp(0.0, 1000.0);
        (s(self.speed_up, 1.0), s(self.speed_down, 3.0))
    }

    /// The compensation used, in stops: finite, within ±16.
    pub fn compensation(&self) -> f32 {
        finite_or(self.compensation, 0.0).clamp(-16.0, 16.0)
    }

    /// The exposure in stops that brings a scene whose metered mean log₂ luminance is `mean` to
    /// middle grey, plus the compensation.
    pub fn target(&self, mean: f64) -> f64 {
        Self::KEY.log2() - mean + f64::from(self.compensation())
    }

    /// One fixed step `dt` of adaptation from `exposure` toward `target` (both in stops): the
    /// closed form that the GPU and the reference both apply.
    pub fn adapt(&self, exposure: f64, target: f64, dt: f64) -> f64 {
        let (up, down) = self.speeds();
        let speed = f64::from(if target > exposure { up } else { down });
        let dt = if dt.is_finite() { dt.max(0.0) } else { 0.0 };
        exposure + (target - exposure) * (1.0 - (-speed * dt).exp())
    }

    /// The frames a headless run renders before the one it writes so that the exposure has
    /// forgotten where it started (the fewest k with e^(−k · speed · dt) < 2^-20, at the slower
    /// speed): the adaptation is exponential, as an afterimage's history is.
    pub fn warm_up_frames(&self, dt: f64) -> u64 {
        let (up, down) = self.speeds();
        let rate = f64::from(up.min(down)) * dt;
        if rate.is_nan() || rate <= 0.0 || rate.is_infinite() {
            return 0;
        }
        (20.0 * std::f64::consts::LN_2 / rate).floor() as u64 + 1
    }
}

impl EffectSettings for AutoExposure {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_stride_keeps_the_samples_within_the_most() {
        assert_eq!(AutoExposure::stride(160, 90), 1);
        assert_eq!(AutoExposure::stride(1280, 720), 8);
        assert_eq!(AutoExposure::stride(0, 0), 1);
        assert_eq!(AutoExposure::stride(1, 1), 1);
        let s = AutoExposure::stride(3840, 2160);
        assert!(3840u32.div_ceil(s) * 2160u32.div_ceil(s) <= AutoExposure::MAX_SAMPLES);
        assert!(3840u32.div_ceil(s - 1) * 2160u32.div_ceil(s - 1) > AutoExposure::MAX_SAMPLES);
    }

    #[test]
    fn adaptation_is_exponential_and_still_at_a_step_of_zero() {
        let a = AutoExposure::default();
        assert_eq!(a.adapt(1.0, 5.0, 0.0), 1.0);
        assert_eq!(a.adapt(1.0, 5.0, f64::NAN), 1.0);
        // Rising at 1/s: after one second 1 − 1/e of the way.
        let up = a.adapt(1.0, 5.0, 1.0);
        assert!((up - (1.0 + 4.0 * (1.0 - (-1.0f64).exp()))).abs() < 1e-12);
        // Falling at 3/s.
        let down = a.adapt(5.0, 1.0, 1.0 / 3.0);
        assert!((down - (5.0 - 4.0 * (1.0 - (-1.0f64).exp()))).abs() < 1e-12);
        // Two half steps are one whole step.
        let half = a.adapt(a.adapt(1.0, 5.0, 0.5), 5.0, 0.5);
        assert!((half - up).abs() < 1e-12);
        assert_eq!(a.warm_up_frames(1.0 / 60.0), 832);
        assert_eq!(a.warm_up_frames(0.0), 0);
    }
}
