//! SMAA 1× in f64, term for term what `post/smaa/smaa.wgsl` computes: edges, blending weights
//! (stored in 8 bits, as the GPU's weights target), the neighbourhood blend.

use glam::DVec3;
use glint_scene::post::Smaa;

use super::{Image, Px, luminance, rgb, sanitize, with_rgb};

/// sqrt of the luminance, NaN as 0, clamped to [0, 1] (FXAA's luma).
fn luma(c: Px) -> f64 {
    let l = luminance(rgb(c));
    (if l.is_nan() { 0.0 } else { l }).clamp(0.0, 1.0).sqrt()
}

/// Edge flags per pixel: (an edge at its left side, one at its top).
struct Edges {
    width: i64,
    height: i64,
    flags: Vec<(bool, bool)>,
}

impl Edges {
    /// The flags at (x, y) as (along, crossing) for a run along rows (`rows`: top, left) or
    /// columns (left, top); none outside the image.
    fn at(&self, x: i64, y: i64, rows: bool) -> (bool, bool) {
        if x < 0 || y < 0 || x >= self.width || y >= self.height {
            return (false, false);
        }
        let (left, top) = self.flags[(y * self.width + x) as usize];
        if rows { (top, left) } else { (left, top) }
    }
}

fn edges(img: &Image, s: &Smaa) -> Edges {
    let (threshold, contrast) = (s.threshold() as f64, s.local_contrast() as f64);
    let at = |x: i64, y: i64| luma(img.load(x, y));
    let mut flags = Vec::with_capacity(img.pixels.len());
    for y in 0..img.height as i64 {
        for x in 0..img.width as i64 {
            let l = at(x, y);
            let (left, top) = (at(x - 1, y), at(x, y - 1));
            let (dl, dt) = ((l - left).abs(), (l - top).abs());
            let strongest = [
                dl,
                dt,
                (l - at(x + 1, y)).abs(),
                (l - at(x, y + 1)).abs(),
                (left - at(x - 2, y)).abs(),
                (top - at(x, y - 2)).abs(),
            ]
            .into_iter()
            .fold(0.0, f64::max);
            let edge = |d: f64| d >= threshold && d * contrast >= strongest;
            flags.push((edge(dl), edge(dt)));
        }
    }
    Edges {
        width: img.width as i64,
        height: img.height as i64,
        flags,
    }
}

/// -1/2 where the step goes into the pixel's own side, +1/2 across, 0 both ways or neither.
fn end_height(own: bool, across: bool) -> f64 {
    match (own, across) {
        (true, false) => -0.5,
        (false, true) => 0.5,
        _ => 0.0,
    }
}

/// The run's extent from (x, y) one way (`dir` ±1) along `along`, with `n` pointing across
/// the edge from the row or column across to the pixel's: (distance, the line's end height).
fn search(
    e: &Edges,
    p: (i64, i64),
    dir: i64,
    along: (i64, i64),
    n: (i64, i64),
    rows: bool,
    steps: u32,
) -> (f64, f64) {
    let (mut d, mut h) = (0, 0.0);
    for i in 0..=i64::from(steps) {
        let q = (p.0 + dir * along.0 * i, p.1 + dir * along.1 * i);
        if dir < 0 {
            let own = e.at(q.0, q.1, rows);
            if !own.0 {
                break;
            }
            d = i;
            let across = e.at(q.0 - n.0, q.1 - n.1, rows).1;
            if own.1 || across {
                h = end_height(own.1, across);
                break;
            }
        } else {
            d = i;
            let next = e.at(q.0 + along.0, q.1 + along.1, rows);
            let across = e.at(q.0 + along.0 - n.0, q.1 + along.1 - n.1, rows).1;
            if next.1 || across {
                h = end_height(next.1, across);
                break;
            }
            if !next.0 {
                break;
            }
        }
    }
    (d as f64, h)
}

/// E[max(h + u, 0)] for u uniform in [-s, s], s > 0.
fn expected_pos(h: f64, s: f64) -> f64 {
    let c = (h + s).clamp(0.0, 2.0 * s);
    c * c / (4.0 * s) + (h - s).max(0.0)
}

/// An antiderivative of [`expected_pos`] in h.
fn expected_pos_integral(h: f64, s: f64) -> f64 {
    let c = (h + s).clamp(0.0, 2.0 * s);
    let m = h.max(s);
    c * c * c / (12.0 * s) + 0.5 * (m * m - s * s)
}

/// (∫ E max(h, 0), ∫ E max(-h, 0)) over a segment of width `w` along which the line's height
/// runs linearly from a to b, uncertain by ±s.
fn expected_areas(a: f64, b: f64, w: f64, s: f64) -> (f64, f64) {
    if (b - a).abs() < 1e-4 {
        let m = 0.5 * (a + b);
        return (expected_pos(m, s) * w, expected_pos(-m, s) * w);
    }
    let g = |h: f64| expected_pos_integral(h, s);
    ((g(b) - g(a)) / (b - a) * w, (g(-b) - g(-a)) / (a - b) * w)
}

fn line_height(t: f64, h0: f64, h1: f64, len: f64) -> f64 {
    if h0 != 0.0 && h1 != 0.0 {
        let mid = 0.5 * len;
        return if t <= mid {
            h0 * (mid - t) / mid
        } else {
            h1 * (t - mid) / mid
        };
    }
    h0 + (h1 - h0) * t / len
}

/// (own takes from across, across takes from own) for the edge along `along` at p's side
/// facing -n.
fn edge_weights(
    e: &Edges,
    p: (i64, i64),
    along: (i64, i64),
    n: (i64, i64),
    rows: bool,
    steps: u32,
) -> (f64, f64) {
    let (d0, h0) = search(e, p, -1, along, n, rows, steps);
    let (d1, h1) = search(e, p, 1, along, n, rows, steps);
    let len = d0 + d1 + 1.0;
    let s = uncertainty(h0, h1, len);
    let (a, b, mid) = (d0, d0 + 1.0, 0.5 * len);
    let (ha, hb) = (line_height(a, h0, h1, len), line_height(b, h0, h1, len));
    let (across, own) = if h0 != 0.0 && h1 != 0.0 && a < mid && mid < b {
        let (p0, n0) = expected_areas(ha, 0.0, mid - a, s);
        let (p1, n1) = expected_areas(0.0, hb, b - mid, s);
        (p0 + p1, n0 + n1)
    } else {
        expected_areas(ha, hb, 1.0, s)
    };
    (own, across)
}

/// How far (±) the true line may lie from the reconstructed one: half a pixel where nothing
/// pins its height (a flat run; the apex of a U), half a pixel over the run's length where its
/// steps pin it (Z, L: each step is known to half a pixel along the edge).
fn uncertainty(h0: f64, h1: f64, len: f64) -> f64 {
    if h0 == h1 { 0.5 } else { 0.5 / len }
}

/// A weight as the 8-bit unorm weights target holds it.
fn unorm8(v: f64) -> f64 {
    (v.clamp(0.0, 1.0) * 255.0).round() / 255.0
}

/// SMAA 1× of a whole image.
pub fn smaa(img: &Image, s: &Smaa) -> Image {
    let e = edges(img, s);
    let steps = s.search_steps();
    // Per pixel: (own from top, top from own, own from left, left from own).
    let weights: Vec<[f64; 4]> = (0..img.pixels.len() as i64)
        .map(|i| {
            let p = (i % e.width, i / e.width);
            let (left, top) = e.flags[i as usize];
            let mut w = [0.0; 4];
            if top {
                let (a, b) = edge_weights(&e, p, (1, 0), (0, 1), true, steps);
                w[0] = a;
                w[1] = b;
            }
            if left {
                let (a, b) = edge_weights(&e, p, (0, 1), (1, 0), false, steps);
                w[2] = a;
                w[3] = b;
            }
            w.map(unorm8)
        })
        .collect();
    let weight = |x: i64, y: i64, k: usize| {
        let (x, y) = (x.clamp(0, e.width - 1), y.clamp(0, e.height - 1));
        weights[(y * e.width + x) as usize][k]
    };
    img.map(|x, y, _| {
        let (x, y) = (x as i64, y as i64);
        let c = sanitize(img.load(x, y));
        let here = rgb(c);
        let (top, left) = (weight(x, y, 0), weight(x, y, 2));
        let (bottom, right) = (weight(x, y + 1, 1), weight(x + 1, y, 3));
        // One axis only, the one whose edges weigh more.
        let ((w_neg, w_pos), step) = if top.max(bottom) >= left.max(right) {
            ((top, bottom), (0, 1))
        } else {
            ((left, right), (1, 0))
        };
        let k = 1.0 / (w_neg + w_pos).max(1.0);
        let neighbour = |s: i64| rgb(sanitize(img.load(x + s * step.0, y + s * step.1))) - here;
        let mixed: DVec3 = here + k * (w_neg * neighbour(-1) + w_pos * neighbour(1));
        with_rgb(mixed, c[3])
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A half-plane at `angle` (degrees from the x axis) through the image's centre: white on
    /// one side, black on the other, each pixel either sampled at its centre (aliased) or
    /// covered in 32 × 32 sub-samples (the truth).
    fn half_plane(angle: f64, size: u32, samples: u32) -> Image {
        let (s, c) = angle.to_radians().sin_cos();
        let mut img = Image::new(size, size);
        let m = size as f64 / 2.0 + 0.3;
        for y in 0..size {
            for x in 0..size {
                let mut covered = 0.0;
                for j in 0..samples {
                    for i in 0..samples {
                        let px = x as f64 + (i as f64 + 0.5) / samples as f64 - m;
                        let py = y as f64 + (j as f64 + 0.5) / samples as f64 - m;
                        covered += f64::from(u8::from(px * s - py * c > 0.0));
                    }
                }
                let v = covered / (samples * samples) as f64;
                img.pixels[(y * size + x) as usize] = [v, v, v, 1.0];
            }
        }
        img
    }

    fn rmse(a: &Image, b: &Image) -> f64 {
        let sum: f64 = a
            .pixels
            .iter()
            .zip(&b.pixels)
            .map(|(p, q)| (p[0] - q[0]).powi(2))
            .sum();
        (sum / a.pixels.len() as f64).sqrt()
    }

    #[test]
    fn smaa_brings_a_sloped_edge_toward_its_coverage() {
        for angle in [
            3.0, 10.0, 20.0, 35.0, 55.0, 70.0, 80.0, 100.0, 125.0, 160.0, 200.0, 290.0,
        ] {
            let aliased = half_plane(angle, 48, 1);
            let truth = half_plane(angle, 48, 32);
            let out = smaa(&aliased, &Smaa::default());
            let (before, after) = (rmse(&aliased, &truth), rmse(&out, &truth));
            let fxaa = rmse(&crate::post::fxaa(&aliased, &Default::default()), &truth);
            println!(
                "{angle:>5}°: RMSE {before:.4} aliased, {after:.4} after SMAA, {fxaa:.4} FXAA"
            );
            // Stated margins, from the table this prints: at least half the aliased error
            // goes at every angle, and more than FXAA takes.
            assert!(
                after < 0.5 * before,
                "{angle}°: {after} against {before} aliased"
            );
            assert!(after < fxaa, "{angle}°: {after} against FXAA's {fxaa}");
        }
    }
}
