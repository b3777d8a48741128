//! The dual-filter Kawase blur in f64: the GPU's passes, tap for tap, at the same sizes.

use glint_scene::post::{KawaseBlur, half_extent};

use super::{CpuContext, CpuEffect, Image, Px, sanitize};

/// `src` resampled to `width × height`: each output pixel's centre mapped into `src`'s texel
/// coordinates, then `taps` (offset in texels, weight) summed and divided by their total weight.
fn resample(src: &Image, width: u32, height: u32, taps: &[(f64, f64, f64)]) -> Image {
    let mut out = Image::new(width, height);
    let (sx, sy) = (
        src.width as f64 / width as f64,
        src.height as f64 / height as f64,
    );
    let total: f64 = taps.iter().map(|t| t.2).sum();
    for y in 0..height {
        for x in 0..width {
            let (cx, cy) = ((x as f64 + 0.5) * sx, (y as f64 + 0.5) * sy);
            let mut acc: Px = [0.0; 4];
            for &(dx, dy, w) in taps {
                let s = src.bilinear(cx + dx, cy + dy);
                for i in 0..4 {
                    acc[i] += s[i] * w;
                }
            }
            out.pixels[(y * width + x) as usize] = acc.map(|v| v / total);
        }
    }
    out
}

impl CpuEffect for KawaseBlur {
    fn apply(&self, img: &Image, _: &CpuContext) -> Result<Image, String> {
        let o = self.offset() as f64;
        let down = [
            (0.0, 0.0, 4.0),
            (-o, -o, 1.0),
            (o, -o, 1.0),
            (-o, o, 1.0),
            (o, o, 1.0),
        ];
        let up = [
            (-2.0 * o, 0.0, 1.0),
            (2.0 * o, 0.0, 1.0),
            (0.0, -2.0 * o, 1.0),
            (0.0, 2.0 * o, 1.0),
            (-o, -o, 2.0),
            (o, -o, 2.0),
            (-o, o, 2.0),
            (o, o, 2.0),
        ];
        // Level 0 is the input (sanitised, as every GPU tap is); levels 1..=n the downsamples.
        let mut levels = vec![img.map(|_, _, c| sanitize(c))];
        for _ in 0..self.iterations() {
            let prev = levels.last().expect("level 0 exists");
            let (w, h) = (half_extent(prev.width), half_extent(prev.height));
            levels.push(resample(prev, w, h, &down));
        }
        let mut current = levels.pop().expect("one downsample at least");
        for level in levels.iter().rev() {
            current = resample(&current, level.width, level.height, &up);
        }
        Ok(current)
    }
}
