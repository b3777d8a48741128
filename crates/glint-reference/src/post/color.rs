//! The per-pixel effects in f64, term for term as their WGSL functions, with the clamps of the
//! settings' own accessors (the GPU side calls the same ones).

use glam::DVec3;
use glint_scene::post::*;

use super::{CpuPixel, PixelAt, Px, hash3, luminance, rgb, smoothstep, tonemap, with_rgb};

impl CpuPixel for Exposure {
    fn pixel(&self, c: Px, _: &PixelAt) -> Px {
        with_rgb(rgb(c) * (self.stops() as f64).exp2(), c[3])
    }
}

impl CpuPixel for Tonemap {
    fn pixel(&self, c: Px, _: &PixelAt) -> Px {
        with_rgb(tonemap(self.operator, self.white() as f64, rgb(c)), c[3])
    }
}

impl CpuPixel for ColorCorrection {
    fn pixel(&self, c: Px, _: &PixelAt) -> Px {
        let mut x = rgb(c) + DVec3::splat(self.brightness as f64);
        x = (x - DVec3::splat(0.18)) * self.contrast as f64 + DVec3::splat(0.18);
        let l = luminance(x);
        x = DVec3::splat(l) + (x - DVec3::splat(l)) * self.saturation as f64;
        let k = DVec3::splat(1.0 / 3f64.sqrt());
        let (sn, cs) = (self.hue as f64).sin_cos();
        x = x * cs + k.cross(x) * sn + k * k.dot(x) * (1.0 - cs);
        let h = x.extend(1.0);
        let m = self.matrix.map(|r| r.as_dvec4());
        [m[0].dot(h), m[1].dot(h), m[2].dot(h), c[3]]
    }
}

impl CpuPixel for ColorGrade {
    fn pixel(&self, c: Px, _: &PixelAt) -> Px {
        let v = rgb(c);
        let graded = crate::lut::sample(&self.lut, [v.x, v.y, v.z]);
        with_rgb(v.lerp(DVec3::from(graded), self.strength() as f64), c[3])
    }
}

impl CpuPixel for Greyscale {
    fn pixel(&self, c: Px, _: &PixelAt) -> Px {
        let v = rgb(c);
        with_rgb(v.lerp(DVec3::splat(luminance(v)), self.amount as f64), c[3])
    }
}

impl CpuPixel for Sepia {
    fn pixel(&self, c: Px, _: &PixelAt) -> Px {
        let v = rgb(c);
        let sepia = DVec3::new(
            v.dot(DVec3::new(0.393, 0.769, 0.189)),
            v.dot(DVec3::new(0.349, 0.686, 0.168)),
            v.dot(DVec3::new(0.272, 0.534, 0.131)),
        );
        with_rgb(v.lerp(sepia, self.amount as f64), c[3])
    }
}

impl CpuPixel for ColorReplace {
    fn pixel(&self, c: Px, _: &PixelAt) -> Px {
        let v = rgb(c);
        let d = v.distance(self.source.as_dvec3());
        let (tol, soft) = (self.tolerance() as f64, self.softness() as f64);
        let weight = if soft > 0.0 {
            1.0 - smoothstep(tol, tol + soft, d)
        } else if d <= tol {
            1.0
        } else {
            0.0
        };
        with_rgb(v.lerp(self.replacement.as_dvec3(), weight), c[3])
    }
}

impl CpuPixel for Vignette {
    fn pixel(&self, c: Px, at: &PixelAt) -> Px {
        let (w, h) = (at.width, at.height);
        let aspect = w.max(1) as f64 / h.max(1) as f64;
        let uv = (
            (at.x as f64 + 0.5) / w as f64,
            (at.y as f64 + 0.5) / h as f64,
        );
        let q = ((uv.0 - 0.5) * 2.0 * aspect, (uv.1 - 0.5) * 2.0);
        let r = (q.0 * q.0 + q.1 * q.1).sqrt() / (aspect * aspect + 1.0).sqrt();
        let (radius, soft) = (self.radius as f64, self.softness() as f64);
        let edge = if soft > 0.0 {
            smoothstep(radius, radius + soft, r)
        } else if r > radius {
            1.0
        } else {
            0.0
        };
        with_rgb(rgb(c) * (1.0 - self.intensity as f64 * edge), c[3])
    }
}

impl CpuPixel for FilmGrain {
    fn pixel(&self, c: Px, at: &PixelAt) -> Px {
        let hash = hash3(at.x, at.y, at.frame as u32 ^ self.seed);
        let n = (hash >> 8) as f64 / 16777216.0;
        with_rgb(
            rgb(c) + DVec3::splat((n - 0.5) * self.intensity as f64),
            c[3],
        )
    }
}
