//! FXAA in f64, term for term what `post/fxaa/fxaa.wgsl` computes.

use glam::DVec3;
use glint_scene::post::Fxaa;

use super::{Image, Px, luminance, rgb, sanitize, with_rgb};

/// sqrt of the luminance, NaN as 0, clamped to [0, 1] (no sanitising needed).
fn luma(c: Px) -> f64 {
    let l = luminance(rgb(c));
    (if l.is_nan() { 0.0 } else { l }).clamp(0.0, 1.0).sqrt()
}

fn luma_at(img: &Image, x: i64, y: i64) -> f64 {
    luma(img.load(x, y))
}

fn fxaa_pixel(img: &Image, x: i64, y: i64, f: &Fxaa) -> Px {
    let c = sanitize(img.load(x, y));
    let m = luma(img.load(x, y));
    let at = |dx: i64, dy: i64| luma_at(img, x + dx, y + dy);
    let (n, s, e, w) = (at(0, -1), at(0, 1), at(1, 0), at(-1, 0));
    let lo = m.min(n.min(s).min(e.min(w)));
    let hi = m.max(n.max(s).max(e.max(w)));
    let range = hi - lo;
    if range < (f.edge_threshold_min() as f64).max(hi * f.edge_threshold() as f64) {
        return c;
    }
    let (nw, ne, sw, se) = (at(-1, -1), at(1, -1), at(-1, 1), at(1, 1));
    let across_rows =
        (nw - 2.0 * w + sw).abs() + 2.0 * (n - 2.0 * m + s).abs() + (ne - 2.0 * e + se).abs();
    let across_cols =
        (nw - 2.0 * n + ne).abs() + 2.0 * (w - 2.0 * m + e).abs() + (sw - 2.0 * s + se).abs();
    let horizontal = across_rows >= across_cols;
    let (l1, l2) = if horizontal { (n, s) } else { (w, e) };
    let (g1, g2) = ((l1 - m).abs(), (l2 - m).abs());
    let toward_1 = g1 >= g2;
    let gradient = 0.25 * g1.max(g2);
    let average = 0.5 * (m + if toward_1 { l1 } else { l2 });
    let (across, along) = if horizontal {
        ((0, 1), (1, 0))
    } else {
        ((1, 0), (0, 1))
    };
    let side = if toward_1 { -1 } else { 1 };
    let beside = (across.0 * side, across.1 * side);
    // Halfway between the texel `d` along the edge and its neighbour across.
    let sample = |d: i64| {
        let (qx, qy) = (x + along.0 * d, y + along.1 * d);
        0.5 * (luma_at(img, qx, qy) + luma_at(img, qx + beside.0, qy + beside.1)) - average
    };
    let (mut d_neg, mut d_pos, mut end_neg, mut end_pos) = (0i64, 0i64, 0.0, 0.0);
    let (mut done_neg, mut done_pos) = (false, false);
    for i in 0..f.search_steps() {
        let step = i64::from(Fxaa::step_length(i));
        if !done_neg {
            d_neg += step;
            end_neg = sample(-d_neg);
            done_neg = end_neg.abs() >= gradient;
        }
        if !done_pos {
            d_pos += step;
            end_pos = sample(d_pos);
            done_pos = end_pos.abs() >= gradient;
        }
        if done_neg && done_pos {
            break;
        }
    }
    let nearer_neg = d_neg < d_pos;
    let edge_offset = 0.5 - d_neg.min(d_pos) as f64 / (d_neg + d_pos) as f64;
    let end = if nearer_neg { end_neg } else { end_pos };
    let sloped = (end < 0.0) != (m < average);
    let around = (2.0 * (n + s + e + w) + nw + ne + sw + se) / 12.0;
    let speck = ((around - m).abs() / range).clamp(0.0, 1.0);
    let smooth_speck = (3.0 - 2.0 * speck) * speck * speck;
    let offset = (if sloped { edge_offset } else { 0.0 })
        .max(smooth_speck * smooth_speck * f.subpixel() as f64);
    let other = sanitize(img.load(x + beside.0, y + beside.1));
    let mixed: DVec3 = rgb(c).lerp(rgb(other), offset);
    with_rgb(mixed, c[3])
}

/// FXAA of a whole image.
pub fn fxaa(img: &Image, f: &Fxaa) -> Image {
    img.map(|x, y, _| fxaa_pixel(img, x as i64, y as i64, f))
}
