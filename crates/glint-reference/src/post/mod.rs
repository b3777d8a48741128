//! Every post effect on the CPU in f64, term for term what the WGSL computes, on an image (and a
//! depth image where the effect reads depth). [`run_stack`] applies a whole stack through each
//! effect's [`CpuEffect`]; the per-pixel ones are in `color`, the neighbourhood ones here.

mod auto_exposure;
mod color;
mod effect;
mod fxaa;
mod kawase;
mod lift_gamma_gain;
mod smaa;

use glam::DVec3;
use glint_scene::post::*;
use glint_scene::{Camera, HdrImage};

pub use auto_exposure::{auto_exposure, exposure_histogram, metered_exposure, metered_mean};
pub use effect::{CpuContext, CpuEffect, CpuPixel, PixelAt, cpu};
pub use fxaa::fxaa;
pub use smaa::smaa;

/// One RGBA pixel in f64.
pub type Px = [f64; 4];

/// The CPU version of a custom effect: (settings, colour, uv) → colour.
pub type CustomFn<'a> = &'a dyn Fn(&CustomEffect, Px, (f64, f64)) -> Px;

/// A working image in f64.
#[derive(Clone, Debug)]
pub struct Image {
    /// Width, in pixels.
    pub width: u32,
    /// Height, in pixels.
    pub height: u32,
    /// `width × height` linear HDR RGBA pixels, row-major, top row first.
    pub pixels: Vec<Px>,
}

impl Image {
    /// Widens an f32 [`HdrImage`] to f64.
    pub fn from_hdr(hdr: &HdrImage) -> Self {
        Self {
            width: hdr.width,
            height: hdr.height,
            pixels: hdr.pixels.iter().map(|p| p.map(|v| v as f64)).collect(),
        }
    }

    /// Narrows to an f32 [`HdrImage`].
    pub fn to_hdr(&self) -> HdrImage {
        HdrImage {
            width: self.width,
            height: self.height,
            pixels: self.pixels.iter().map(|p| p.map(|v| v as f32)).collect(),
        }
    }

    fn new(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            pixels: vec![[0.0; 4]; (width * height) as usize],
        }
    }

    /// Clamp-to-edge load.
    pub fn load(&self, x: i64, y: i64) -> Px {
        let x = x.clamp(0, self.width as i64 - 1) as u32;
        let y = y.clamp(0, self.height as i64 - 1) as u32;
        self.pixels[(y * self.width + x) as usize]
    }

    fn map(&self, f: impl Fn(u32, u32, Px) -> Px) -> Self {
        let mut out = Self::new(self.width, self.height);
        for y in 0..self.height {
            for x in 0..self.width {
                let i = (y * self.width + x) as usize;
                out.pixels[i] = f(x, y, self.pixels[i]);
            }
        }
        out
    }

    /// Bilinear sample at continuous texel coordinate (texel centres at +0.5), clamp to edge.
    fn bilinear(&self, x: f64, y: f64) -> Px {
        let (gx, gy) = (x - 0.5, y - 0.5);
        let (ix, iy) = (gx.floor() as i64, gy.floor() as i64);
        let (fx, fy) = (gx - gx.floor(), gy - gy.floor());
        let lerp = |a: Px, b: Px, t: f64| std::array::from_fn(|i| a[i] + (b[i] - a[i]) * t);
        let a = lerp(self.load(ix, iy), self.load(ix + 1, iy), fx);
        let b = lerp(self.load(ix, iy + 1), self.load(ix + 1, iy + 1), fx);
        lerp(a, b, fy)
    }
}

/// Rec. 709 luminance of linear RGB.
pub fn luminance(c: DVec3) -> f64 {
    c.dot(DVec3::new(0.2126, 0.7152, 0.0722))
}

/// NaN → 0, ±Inf and values past f16 → ±65504.
pub fn sanitize(c: Px) -> Px {
    c.map(|v| {
        if v.is_nan() {
            0.0
        } else {
            v.clamp(-65504.0, 65504.0)
        }
    })
}

fn rgb(c: Px) -> DVec3 {
    DVec3::new(c[0], c[1], c[2])
}

fn with_rgb(v: DVec3, a: f64) -> Px {
    [v.x, v.y, v.z, a]
}

fn smoothstep(e0: f64, e1: f64, x: f64) -> f64 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// The PCG-style integer hash the shaders use.
pub fn hash_u32(v: u32) -> u32 {
    let state = v.wrapping_mul(747796405).wrapping_add(2891336453);
    let word = ((state >> ((state >> 28) + 4)) ^ state).wrapping_mul(277803737);
    (word >> 22) ^ word
}

/// The shaders' 3D hash: [`hash_u32`] nested over `z`, `y`, then `x`.
pub fn hash3(x: u32, y: u32, z: u32) -> u32 {
    hash_u32(x ^ hash_u32(y ^ hash_u32(z)))
}

/// The tonemapping curves; output in [0, 1].
pub fn tonemap(op: TonemapOperator, white: f64, c: DVec3) -> DVec3 {
    let x = c.max(DVec3::ZERO);
    let o = match op {
        TonemapOperator::None => x,
        TonemapOperator::Reinhard => x / (DVec3::ONE + x),
        TonemapOperator::ReinhardExtended => {
            let l = luminance(x);
            if l > 0.0 {
                let w2 = white.max(1e-3).powi(2);
                x * ((l * (1.0 + l / w2) / (1.0 + l)) / l)
            } else {
                x
            }
        }
        TonemapOperator::AcesFilmic => {
            let a = x * 0.6;
            (a * (a * 2.51 + 0.03)) / (a * (a * 2.43 + 0.59) + 0.14)
        }
        TonemapOperator::PbrNeutral => pbr_neutral(x),
        TonemapOperator::AgX => agx(x),
    };
    o.clamp(DVec3::ZERO, DVec3::ONE)
}

/// Khronos PBR Neutral, from its specification (KhronosGroup/ToneMapping, 2024): the black
/// offset, then above the compression start 0.8 − 0.04 the peak's rational roll-off to 1 and a
/// desaturation of 0.15 toward it.
pub fn pbr_neutral(x: DVec3) -> DVec3 {
    const START: f64 = 0.8 - 0.04;
    const DESATURATION: f64 = 0.15;
    let low = x.min_element();
    let offset = if low < 0.08 {
        low - 6.25 * low * low
    } else {
        0.04
    };
    let c = x - DVec3::splat(offset);
    let peak = c.max_element();
    if peak < START {
        return c;
    }
    let d = 1.0 - START;
    let new_peak = 1.0 - d * d / (peak + d - START);
    let g = 1.0 - 1.0 / (DESATURATION * (peak - new_peak) + 1.0);
    (c * (new_peak / peak)).lerp(DVec3::splat(new_peak), g)
}

/// AgX's base look in linear sRGB (Sobotka's definition, as Blender ships it): the inset matrix,
/// a log2 encoding over [−12.47393, 4.026069] stops, the contrast sigmoid — here its published
/// sixth-order polynomial fit (Wrensch 2023), the curve itself being a LUT — and the outset
/// matrix. The result is a display-encoded value; it is decoded with the sRGB curve so that
/// the stack's closing sRGB encode writes exactly that value.
pub fn agx(x: DVec3) -> DVec3 {
    const MIN_EV: f64 = -12.47393;
    const MAX_EV: f64 = 4.026069;
    let inset = glam::DMat3::from_cols(
        DVec3::new(0.842479062253094, 0.0423282422610123, 0.0423756549057051),
        DVec3::new(0.0784335999999992, 0.878468636469772, 0.0784336),
        DVec3::new(0.0792237451477643, 0.0791661274605434, 0.879142973793104),
    );
    let outset = glam::DMat3::from_cols(
        DVec3::new(1.19687900512017, -0.0528968517574562, -0.0529716355144438),
        DVec3::new(-0.0980208811401368, 1.15190312990417, -0.0980434501171241),
        DVec3::new(-0.0990297440797205, -0.0989611768448433, 1.15107367264116),
    );
    let encode = |v: f64| (v.max(1e-10).log2().clamp(MIN_EV, MAX_EV) - MIN_EV) / (MAX_EV - MIN_EV);
    let sigmoid = |e: f64| {
        [15.5, -40.14, 31.96, -6.868, 0.4298, 0.1191, -0.00232]
            .iter()
            .fold(0.0, |acc, k| acc * e + k)
    };
    let v = inset * x;
    let s = DVec3::new(
        sigmoid(encode(v.x)),
        sigmoid(encode(v.y)),
        sigmoid(encode(v.z)),
    );
    let display = (outset * s).clamp(DVec3::ZERO, DVec3::ONE);
    let decode = |v: f64| {
        if v <= 0.04045 {
            v / 12.92
        } else {
            ((v + 0.055) / 1.055).powf(2.4)
        }
    };
    DVec3::new(decode(display.x), decode(display.y), decode(display.z))
}

fn separable(img: &Image, weights: &[f64], horizontal: bool) -> Image {
    let r = (weights.len() / 2) as i64;
    img.map(|x, y, _| {
        let mut acc = [0.0; 4];
        for (k, w) in weights.iter().enumerate() {
            let o = k as i64 - r;
            let s = if horizontal {
                img.load(x as i64 + o, y as i64)
            } else {
                img.load(x as i64, y as i64 + o)
            };
            let s = sanitize(s);
            for c in 0..4 {
                acc[c] += s[c] * w;
            }
        }
        acc
    })
}

/// Normalised Gaussian weights out to `radius` taps.
pub fn gaussian_weights(sigma: f64, radius: u32) -> Vec<f64> {
    if radius == 0 || sigma <= 0.0 {
        return vec![1.0];
    }
    let r = radius as i64;
    let w: Vec<f64> = (-r..=r)
        .map(|i| (-0.5 * (i * i) as f64 / (sigma * sigma)).exp())
        .collect();
    let sum: f64 = w.iter().sum();
    w.into_iter().map(|x| x / sum).collect()
}

/// Separable Gaussian blur (standard deviation `sigma` and `radius` taps each side, both in
/// pixels), clamp to edge, on sanitized input.
pub fn gaussian_blur(img: &Image, sigma: f64, radius: u32) -> Image {
    let w = gaussian_weights(sigma, radius);
    separable(&separable(img, &w, true), &w, false)
}

/// The 4-sample box: four bilinear taps at (±½, ±½) texel, i.e. the 3×3 kernel
/// `[1 2 1]ᵀ[1 2 1] / 16`, clamp to edge, on sanitized input.
pub fn box4(img: &Image) -> Image {
    img.map(|x, y, _| {
        let mut acc = [0.0; 4];
        for dy in -1i64..=1 {
            for dx in -1i64..=1 {
                let w = ((2 - dx.abs()) * (2 - dy.abs())) as f64 / 16.0;
                let s = sanitize(img.load(x as i64 + dx, y as i64 + dy));
                for c in 0..4 {
                    acc[c] += s[c] * w;
                }
            }
        }
        acc
    })
}

/// Separable `(2 × radius + 1)`-pixel box blur, clamp to edge, on sanitized input.
pub fn box_blur(img: &Image, radius: u32) -> Image {
    let w = vec![1.0 / (2 * radius + 1) as f64; (2 * radius + 1) as usize];
    separable(&separable(img, &w, true), &w, false)
}

/// Linear view depth from reverse-Z depth.
pub fn linear_depth(d: f64, near: f64, far: f64) -> f64 {
    near * far / (d * (far - near) + near)
}

fn sobel(s: &[f64; 9]) -> f64 {
    let gx = (s[2] + 2.0 * s[5] + s[8]) - (s[0] + 2.0 * s[3] + s[6]);
    let gy = (s[6] + 2.0 * s[7] + s[8]) - (s[0] + 2.0 * s[1] + s[2]);
    (gx * gx + gy * gy).sqrt()
}

/// Sobel edges on luminance, and with `e.use_depth` and a `depth` image (reverse-Z, one value
/// per pixel) on linear depth relative to the centre's; an edge blends the RGB towards `e.color`.
pub fn edge_detect(img: &Image, depth: Option<&[f32]>, e: &EdgeDetect, camera: &Camera) -> Image {
    let ramp = |t: f64, g: f64| smoothstep(t, t * 1.25 + 1e-6, g);
    let (w, h) = (img.width as i64, img.height as i64);
    img.map(|x, y, c| {
        let mut lum = [0.0; 9];
        let mut dep = [0.0; 9];
        for i in 0..9i64 {
            let (qx, qy) = (x as i64 + i % 3 - 1, y as i64 + i / 3 - 1);
            lum[i as usize] = luminance(rgb(sanitize(img.load(qx, qy))));
            if let (true, Some(d)) = (e.use_depth, depth) {
                let (cx, cy) = (qx.clamp(0, w - 1), qy.clamp(0, h - 1));
                dep[i as usize] = linear_depth(
                    d[(cy * w + cx) as usize] as f64,
                    camera.near as f64,
                    camera.far as f64,
                );
            }
        }
        let mut wgt = ramp(e.threshold() as f64, sobel(&lum));
        if e.use_depth && depth.is_some() {
            wgt = wgt.max(ramp(
                e.depth_threshold() as f64,
                sobel(&dep) / dep[4].max(1e-6),
            ));
        }
        let c = sanitize(c);
        with_rgb(rgb(c).lerp(e.color.as_dvec3(), wgt), c[3])
    })
}

fn bright_pass(c: DVec3, threshold: f64, knee_fraction: f64) -> DVec3 {
    let knee = threshold * knee_fraction;
    let brightness = c.max_element();
    let mut soft = (brightness - threshold + knee).clamp(0.0, 2.0 * knee);
    soft = soft * soft / (4.0 * knee + 1e-5);
    let contribution = soft.max(brightness - threshold) / brightness.max(1e-5);
    c * contribution.max(0.0)
}

/// The 13-tap downsample as weights over the 6×6 source texels around a destination texel: half
/// a 4×4 box, half the 4×4 box spread by ±1 texel diagonally (the WGSL has the same table).
fn down13_weight(i: usize, j: usize) -> f64 {
    const INNER: [f64; 6] = [0.0, 0.25, 0.25, 0.25, 0.25, 0.0];
    const WIDE: [f64; 6] = [0.125, 0.125, 0.25, 0.25, 0.125, 0.125];
    0.5 * INNER[i] * INNER[j] + 0.5 * WIDE[i] * WIDE[j]
}

/// Bloom exactly as the GPU chain computes it: the bright-pass with a Karis average per 2×2 block
/// (½ size), a tent over 4×4 blocks (¼ size), 13-tap downsamples, per-level make-up blur, bilinear upsample sum,
/// composite.
pub fn bloom(img: &Image, b: &Bloom) -> Image {
    let levels = b.levels() as usize;
    let (threshold, knee) = (b.threshold() as f64, b.knee() as f64);
    // ½ size: the Karis average of each 2×2 block.
    let mut blocks = Image::new(half_extent(img.width), half_extent(img.height));
    for y in 0..blocks.height {
        for x in 0..blocks.width {
            let mut acc = DVec3::ZERO;
            let mut wsum = 0.0;
            for i in 0..4 {
                let s = sanitize(img.load(2 * x as i64 + i % 2, 2 * y as i64 + i / 2));
                let c = bright_pass(rgb(s).max(DVec3::ZERO), threshold, knee);
                let w = 1.0 / (1.0 + luminance(c));
                acc += c * w;
                wsum += w;
            }
            blocks.pixels[(y * blocks.width + x) as usize] = with_rgb(acc / wsum, 1.0);
        }
    }
    // ¼ size: a [1,3,3,1]² tent over the 4×4 blocks around each texel.
    const TENT: [f64; 4] = [0.125, 0.375, 0.375, 0.125];
    let mut first = Image::new(half_extent(blocks.width), half_extent(blocks.height));
    for y in 0..first.height {
        for x in 0..first.width {
            let mut acc = [0.0; 4];
            for (j, wy) in TENT.iter().enumerate() {
                for (i, wx) in TENT.iter().enumerate() {
                    let s = blocks.load(2 * x as i64 - 1 + i as i64, 2 * y as i64 - 1 + j as i64);
                    for c in 0..4 {
                        acc[c] += s[c] * (wx * wy);
                    }
                }
            }
            first.pixels[(y * first.width + x) as usize] = acc;
        }
    }
    let mut down = vec![first];
    for l in 1..levels {
        let src = &down[l - 1];
        let mut m = Image::new(half_extent(src.width), half_extent(src.height));
        for y in 0..m.height {
            for x in 0..m.width {
                let mut acc = [0.0; 4];
                for j in 0..6 {
                    for i in 0..6 {
                        let w = down13_weight(i, j);
                        let s = src.load(2 * x as i64 - 2 + i as i64, 2 * y as i64 - 2 + j as i64);
                        for c in 0..4 {
                            acc[c] += w * s[c];
                        }
                    }
                }
                m.pixels[(y * m.width + x) as usize] = acc;
            }
        }
        down.push(m);
    }
    // Up: U_l = blur_l(D_l) + bilinear(U_{l+1}).
    let mut below: Option<Image> = None;
    for l in (0..levels).rev() {
        let level = &down[l];
        let (a, spacing) = b.level_blur(l as u32);
        let w = [a, 1.0 - 2.0 * a, a];
        let up = level.map(|x, y, c| {
            let (cx, cy) = (x as f64 + 0.5, y as f64 + 0.5);
            let mut acc = if a > 0.0 {
                let mut acc = [0.0; 4];
                for j in 0..3 {
                    for i in 0..3 {
                        let s = i64::from(spacing);
                        let (dx, dy) = ((i as i64 - 1) * s, (j as i64 - 1) * s);
                        let p = level.load(x as i64 + dx, y as i64 + dy);
                        for k in 0..4 {
                            acc[k] += w[i] * w[j] * p[k];
                        }
                    }
                }
                acc
            } else {
                c
            };
            if let Some(below) = &below {
                let (sx, sy) = (
                    below.width as f64 / level.width as f64,
                    below.height as f64 / level.height as f64,
                );
                let u = below.bilinear(cx * sx, cy * sy);
                for k in 0..4 {
                    acc[k] += u[k];
                }
            }
            acc
        });
        below = Some(up);
    }
    let below = below.expect("at least one level");
    let (sx, sy) = (
        below.width as f64 / img.width as f64,
        below.height as f64 / img.height as f64,
    );
    let intensity = b.intensity() as f64;
    img.map(|x, y, c| {
        let scene = sanitize(c);
        let bl = rgb(below.bilinear((x as f64 + 0.5) * sx, (y as f64 + 0.5) * sy)) / levels as f64;
        let out = match b.blend {
            BloomBlend::Additive => rgb(scene) + bl * intensity,
            BloomBlend::EnergyPreserving => rgb(scene).lerp(bl, intensity),
        };
        with_rgb(out, scene[3])
    })
}

/// Rounds to the nearest f16 (what a value stored in an Rgba16Float target becomes).
fn half_round(v: f64) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let e = v.abs().log2().floor().max(-14.0);
    let ulp = (e - 10.0).exp2();
    (v / ulp).round() * ulp
}

/// The bloom the mip chain approximates (the ground truth it is measured against), computed at
/// full resolution: the bright-pass per pixel, then the average over levels l of a Gaussian of
/// the blur level l has accumulated in full-resolution pixels, σ_l² = Σ_{k ≤ l} (σ · 2^(k+1))², then the same blend.
pub fn bloom_ideal(img: &Image, b: &Bloom) -> Image {
    let levels = b.levels();
    let (threshold, knee) = (b.threshold() as f64, b.knee() as f64);
    let bright = img.map(|_, _, c| {
        with_rgb(
            bright_pass(rgb(sanitize(c)).max(DVec3::ZERO), threshold, knee),
            1.0,
        )
    });
    let mut sum = Image::new(img.width, img.height);
    let mut variance = 0.0;
    for l in 0..levels {
        variance += (b.sigma as f64 * 2f64.powi(l as i32 + 1)).powi(2);
        let sigma = variance.sqrt();
        let blurred = gaussian_blur(&bright, sigma, (sigma * 4.0).ceil() as u32);
        for (acc, p) in sum.pixels.iter_mut().zip(&blurred.pixels) {
            for c in 0..3 {
                acc[c] += p[c] / levels as f64;
            }
        }
    }
    let intensity = b.intensity() as f64;
    img.map(|x, y, c| {
        let scene = sanitize(c);
        let bl = rgb(sum.pixels[(y * img.width + x) as usize]);
        let out = match b.blend {
            BloomBlend::Additive => rgb(scene) + bl * intensity,
            BloomBlend::EnergyPreserving => rgb(scene).lerp(bl, intensity),
        };
        with_rgb(out, scene[3])
    })
}

/// How much a sample of circle of confusion `coc` (px) covers a pixel `r` px away, per unit of
/// its disc's area (as `cover` in `dof.wgsl`).
fn cover(coc: f64, r: f64) -> f64 {
    (coc.abs() - r + 0.5).clamp(0.0, 1.0) / (coc * coc).max(0.25)
}

/// Sample `i` of `n` on a disc of `radius`: a golden-angle spiral turned by `rotation`, rounded
/// to whole pixels (as `disc_offset` in `dof.wgsl`).
fn disc_offset(i: u32, n: u32, radius: f64, rotation: f64) -> (f64, f64) {
    let r = radius * ((f64::from(i) + 0.5) / f64::from(n)).sqrt();
    let a = f64::from(i) * 2.39996323 + rotation;
    ((a.cos() * r).round(), (a.sin() * r).round())
}

/// The depth of field gather as the GPU computes it (same samples and weights), in f64.
pub fn depth_of_field(img: &Image, depth: &[f32], d: &DepthOfField, camera: &Camera) -> Image {
    let max_radius = d.max_radius() as f64;
    let focus = d.focus_distance() as f64;
    let tan = ((camera.fov_y * 0.5) as f64).tan().max(1e-6);
    let scale = 0.5 * d.aperture.max(0.0) as f64 * img.height as f64 / (2.0 * focus * tan);
    let w = img.width as usize;
    let coc_img = img.map(|x, y, c| {
        let dist = linear_depth(
            depth[y as usize * w + x as usize] as f64,
            camera.near as f64,
            camera.far as f64,
        );
        let coc = (scale * (dist - focus) / dist).clamp(-max_radius, max_radius);
        let c = sanitize(c);
        // Stored as f16 on the GPU; the reference keeps f64.
        [c[0], c[1], c[2], coc]
    });
    // Largest |CoC| per 8×8 tile, then over each tile's 3×3 neighbourhood.
    const TILE: u32 = DepthOfField::TILE;
    let (tw, th) = (img.width.div_ceil(TILE), img.height.div_ceil(TILE));
    let mut tiles = Image::new(tw, th);
    for ty in 0..th {
        for tx in 0..tw {
            let mut m: f64 = 0.0;
            for y in 0..TILE {
                for x in 0..TILE {
                    m = m
                        .max(coc_img.load((tx * TILE + x) as i64, (ty * TILE + y) as i64)[3].abs());
                }
            }
            tiles.pixels[(ty * tw + tx) as usize] = [m, 0.0, 0.0, 1.0];
        }
    }
    let neighbours = tiles.map(|x, y, _| {
        let mut m: f64 = 0.0;
        for i in 0..9i64 {
            m = m.max(tiles.load(x as i64 + i % 3 - 1, y as i64 + i / 3 - 1)[0]);
        }
        [m, 0.0, 0.0, 1.0]
    });
    if d.half_resolution {
        return half_resolution_dof(&coc_img, &neighbours, d);
    }
    coc_img.map(|x, y, centre| {
        let mut wsum = cover(centre[3], 0.0);
        let mut acc = rgb(centre) * wsum;
        let rotation = (hash3(x, y, 7) >> 8) as f64 / 16777216.0 * std::f64::consts::TAU;
        // The GPU stores tile maxima in f16.
        let tile = half_round(neighbours.load((x / TILE) as i64, (y / TILE) as i64)[0]);
        let radius = max_radius.min(tile);
        let n = d.samples_for_radius(radius);
        for i in 0..n {
            let (ox, oy) = disc_offset(i, n, radius, rotation);
            let s = coc_img.load(x as i64 + ox as i64, y as i64 + oy as i64);
            let dist = (ox * ox + oy * oy).sqrt();
            let cw = if s[3] < centre[3] {
                cover(s[3], dist)
            } else {
                cover(centre[3], dist)
            };
            acc += rgb(s) * cw;
            wsum += cw;
        }
        with_rgb(acc / wsum, 1.0)
    })
}

/// The half-resolution path of [`depth_of_field`], as the GPU computes it: the CoC-aware 2×2
/// downsample, the gather at half size (radii in half-size pixels, alpha = the share of samples
/// clearly in front), the CoC-weighted bilinear upsample and the mix with the sharp pixel.
fn half_resolution_dof(coc_img: &Image, neighbours: &Image, d: &DepthOfField) -> Image {
    const TILE: u32 = DepthOfField::TILE;
    let max_radius = d.max_radius() as f64;
    let mut down = Image::new(coc_img.width.div_ceil(2), coc_img.height.div_ceil(2));
    down = down.map(|x, y, _| {
        let s: Vec<Px> = (0..4i64)
            .map(|i| coc_img.load(2 * x as i64 + i % 2, 2 * y as i64 + i / 2))
            .collect();
        let nearest = s.iter().map(|p| p[3]).fold(f64::INFINITY, f64::min);
        let kept: Vec<&Px> = s.iter().filter(|p| p[3] - nearest <= 1.0).collect();
        let mut m = [0.0; 4];
        for p in &kept {
            for c in 0..4 {
                m[c] += p[c] / kept.len() as f64;
            }
        }
        // Stored in f16 on the GPU; the comparisons below see the rounded CoC.
        m[3] = half_round(m[3]);
        m
    });
    let blur = down.map(|x, y, centre| {
        let coc = centre[3] * 0.5;
        let tile = half_round(neighbours.load((x / (TILE / 2)) as i64, (y / (TILE / 2)) as i64)[0]);
        let radius = max_radius.min(tile) * 0.5;
        let n = d.samples_for_radius(radius);
        let mut wsum = cover(coc, 0.0);
        let mut acc = rgb(centre) * wsum;
        let mut front = 0.0;
        let rotation = (hash3(x, y, 7) >> 8) as f64 / 16777216.0 * std::f64::consts::TAU;
        for i in 0..n {
            let (ox, oy) = disc_offset(i, n, radius, rotation);
            let s = down.load(x as i64 + ox as i64, y as i64 + oy as i64);
            let dist = (ox * ox + oy * oy).sqrt();
            let cw = if s[3] < centre[3] {
                cover(s[3] * 0.5, dist)
            } else {
                cover(coc, dist)
            };
            acc += rgb(s) * cw;
            wsum += cw;
            if s[3] < centre[3] - 1.0 {
                front += cw;
            }
        }
        with_rgb(acc / wsum, front / wsum)
    });
    coc_img.map(|x, y, full| {
        let fx = (x as f64 + 0.5) * 0.5 - 0.5;
        let fy = (y as f64 + 0.5) * 0.5 - 0.5;
        let (ix, iy) = (fx.floor(), fy.floor());
        let (tx, ty) = (fx - ix, fy - iy);
        let mut acc = [0.0; 4];
        let mut wsum = 0.0;
        for k in 0..4i64 {
            let (ox, oy) = (k % 2, k / 2);
            let bw = if ox == 1 { tx } else { 1.0 - tx } * if oy == 1 { ty } else { 1.0 - ty };
            let (qx, qy) = (ix as i64 + ox, iy as i64 + oy);
            let sw = bw / (1.0 + (down.load(qx, qy)[3] - full[3]).abs());
            let b = blur.load(qx, qy);
            for c in 0..4 {
                acc[c] += b[c] * sw;
            }
            wsum += sw;
        }
        let b = acc.map(|v| v / wsum.max(1e-6));
        let e = ((full[3].abs() - 0.5) / 1.5).clamp(0.0, 1.0);
        // FOREGROUND_GAIN in dof.wgsl.
        let t = (e * e * (3.0 - 2.0 * e)).max((b[3] * 8.0).clamp(0.0, 1.0));
        with_rgb(rgb(full).lerp(rgb(b), t), 1.0)
    })
}

/// The whole stack on `color` (and `depth`, reverse-Z, where an effect needs it), ending like the
/// GPU's last pass: sanitised and clamped to [0, 1] (linear; encode with `linear_to_srgb`).
/// `custom` evaluates custom effects; without it they are an error.
pub fn run_stack(
    stack: &PostStack,
    camera: &Camera,
    color: &HdrImage,
    depth: Option<&[f32]>,
    frame: u64,
    custom: Option<CustomFn>,
) -> Result<HdrImage, String> {
    let cx = CpuContext {
        camera,
        depth,
        frame,
        custom,
    };
    let mut img = Image::from_hdr(color).map(|_, _, c| sanitize(c));
    for (_, effect) in stack.enabled() {
        img = cpu(effect).apply(&img, &cx)?;
    }
    Ok(img
        .map(|_, _, c| {
            let c = sanitize(c);
            [
                c[0].clamp(0.0, 1.0),
                c[1].clamp(0.0, 1.0),
                c[2].clamp(0.0, 1.0),
                1.0,
            ]
        })
        .to_hdr())
}

#[cfg(test)]
mod tonemap_tests {
    use super::*;

    #[test]
    fn pbr_neutral_keeps_base_colors_and_rolls_highlights_to_white() {
        // Under the knee a colour loses only the 0.04 black offset (less where it is darker).
        let c = pbr_neutral(DVec3::new(0.6, 0.3, 0.1));
        assert!(
            (c - DVec3::new(0.56, 0.26, 0.06)).abs().max_element() < 1e-12,
            "{c}"
        );
        assert_eq!(pbr_neutral(DVec3::ZERO), DVec3::ZERO);
        // Above it the peak approaches 1 and the colour goes toward white.
        let bright = pbr_neutral(DVec3::new(65504.0, 1.0, 0.0));
        assert!(bright.x <= 1.0 && bright.x > 0.999, "{bright}");
        assert!(bright.z > 0.99, "not desaturated: {bright}");
        // Monotonic on grey, and continuous at the knee.
        let mut last = -1.0;
        for i in 0..=4000 {
            let g = pbr_neutral(DVec3::splat(i as f64 * 1e-3)).x;
            assert!(g >= last, "not monotonic at {i}");
            assert!(g - last < 2e-3 || i == 0, "a jump at {i}");
            last = g;
        }
    }

    #[test]
    fn agx_maps_black_grey_and_white_as_its_definition_says() {
        // Black to (near) black; middle grey 0.18 sits at 0.61 of the log range, which the
        // sigmoid takes to about half the display's range; the f16 ceiling to white; a bright
        // saturated red toward white with its hue kept.
        assert!(agx(DVec3::ZERO).max_element() < 1e-3);
        let grey = agx(DVec3::splat(0.18));
        let encoded = linear_to_srgb_f64(grey.x);
        assert!((encoded - 0.5).abs() < 0.02, "0.18 → {encoded}");
        assert!(
            (grey.x - grey.z).abs() < 1e-3,
            "grey is not neutral: {grey}"
        );
        let top = agx(DVec3::splat(65504.0));
        assert!(top.min_element() > 0.97, "{top}");
        let red = agx(DVec3::new(20.0, 0.5, 0.5));
        assert!(red.x > red.y && red.y > 0.2, "{red}");
        let mut last = -1.0;
        for i in 0..=2000 {
            let g = agx(DVec3::splat((i as f64 * 0.01 - 14.0).exp2())).x;
            assert!(g >= last - 1e-12, "not monotonic at {i}");
            last = g;
        }
    }

    fn linear_to_srgb_f64(v: f64) -> f64 {
        if v <= 0.0031308 {
            v * 12.92
        } else {
            1.055 * v.powf(1.0 / 2.4) - 0.055
        }
    }
}
