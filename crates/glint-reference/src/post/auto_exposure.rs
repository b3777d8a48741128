//! Auto exposure in f64: the histogram of log₂ luminance, the mean between its percentiles and
//! the exposure that brings it to middle grey, as `post/auto_exposure/auto_exposure.wgsl`
//! computes them; metering every pixel (stride 1) it is the truth the GPU's sampled histogram
//! is measured against. The adaptation from frame to frame is [`AutoExposure::adapt`], the one
//! closed form both sides apply.

use glint_scene::post::AutoExposure;

use super::{Image, luminance, rgb, sanitize};

/// The histogram of `img`'s log₂ luminance in `a`'s bins, over the centre texel of each
/// `stride` × `stride` cell (stride 1: every pixel).
pub fn exposure_histogram(img: &Image, a: &AutoExposure, stride: u32) -> Vec<f64> {
    let (lo, hi) = a.range();
    let (lo, hi) = (f64::from(lo), f64::from(hi));
    let bins = AutoExposure::BINS;
    let mut hist = vec![0.0; bins];
    let s = stride.max(1);
    let (w, h) = (img.width, img.height);
    for r in 0..h.div_ceil(s) {
        for i in 0..w.div_ceil(s) {
            let (x, y) = ((i * s + s / 2).min(w - 1), (r * s + s / 2).min(h - 1));
            let l = luminance(rgb(sanitize(img.load(x as i64, y as i64))));
            let t = (l.max(1e-30).log2() - lo) / (hi - lo);
            let b = (t * bins as f64).floor().clamp(0.0, (bins - 1) as f64) as usize;
            hist[b] += 1.0;
        }
    }
    hist
}

/// The mean log₂ luminance of the bins between `a`'s percentiles (a bin a percentile cuts
/// counts in part), each bin at its centre.
pub fn metered_mean(hist: &[f64], a: &AutoExposure) -> f64 {
    let (lo_stops, hi_stops) = a.range();
    let (lo_stops, hi_stops) = (f64::from(lo_stops), f64::from(hi_stops));
    let width = (hi_stops - lo_stops) / hist.len() as f64;
    let total: f64 = hist.iter().sum();
    let (p_lo, p_hi) = a.percentiles();
    let (lo, hi) = (f64::from(p_lo) * total, f64::from(p_hi) * total);
    let (mut below, mut weight, mut sum) = (0.0, 0.0, 0.0);
    for (b, &n) in hist.iter().enumerate() {
        let kept = ((below + n).min(hi) - below.max(lo)).max(0.0);
        sum += kept * (lo_stops + (b as f64 + 0.5) * width);
        weight += kept;
        below += n;
    }
    if weight > 0.0 {
        sum / weight
    } else {
        AutoExposure::KEY.log2()
    }
}

/// The exposure in stops that `a` meters for `img` (before adaptation), from the samples the
/// GPU takes (`stride` [`AutoExposure::stride`] of its size) or every pixel (1).
pub fn metered_exposure(img: &Image, a: &AutoExposure, stride: u32) -> f64 {
    a.target(metered_mean(&exposure_histogram(img, a, stride), a))
}

/// A single image has no history: it is exposed as metered, as the GPU's first frame is.
pub fn auto_exposure(img: &Image, a: &AutoExposure) -> Image {
    let stride = AutoExposure::stride(img.width, img.height);
    let scale = metered_exposure(img, a, stride).exp2();
    img.map(|_, _, p| {
        let c = sanitize(p);
        sanitize([c[0] * scale, c[1] * scale, c[2] * scale, c[3]])
    })
}
