//! How far an image is from its ground truth: the figures every error-against-run-time report
//! and accuracy test states.

use glint_scene::HdrImage;

/// Error over the RGB channels of two images of one size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImageError {
    /// Root-mean-square difference over every RGB channel value, in the images' linear units;
    /// infinite when the sizes differ.
    pub rmse: f64,
    /// Largest absolute difference of one channel value; infinite when the sizes differ.
    pub max: f64,
}

impl ImageError {
    /// PSNR in dB with a peak of 1 (linear values); infinite for identical images.
    pub fn psnr(&self) -> f64 {
        if self.rmse == 0.0 {
            f64::INFINITY
        } else {
            -20.0 * self.rmse.log10()
        }
    }
}

/// RMSE and largest absolute difference over RGB (alpha ignored). Images of different sizes
/// are infinitely far apart (every bound then fails), rather than compared on a prefix.
pub fn image_error(a: &HdrImage, b: &HdrImage) -> ImageError {
    if (a.width, a.height) != (b.width, b.height) || a.pixels.len() != b.pixels.len() {
        return ImageError {
            rmse: f64::INFINITY,
            max: f64::INFINITY,
        };
    }
    let (mut sq, mut max, mut n) = (0.0, 0.0f64, 0.0);
    for (p, q) in a.pixels.iter().zip(&b.pixels) {
        for c in 0..3 {
            let d = (p[c] as f64 - q[c] as f64).abs();
            sq += d * d;
            max = max.max(d);
            n += 1.0;
        }
    }
    ImageError {
        rmse: if n > 0.0 { (sq / n).sqrt() } else { 0.0 },
        max,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_of_a_known_difference() {
        let a = HdrImage::new(2, 1);
        let mut b = HdrImage::new(2, 1);
        b.set(0, 0, [0.3, 0.0, 0.0, 1.0]);
        let e = image_error(&a, &b);
        assert!((e.max - 0.3).abs() < 1e-7);
        assert!((e.rmse - (0.09f64 / 6.0).sqrt()).abs() < 1e-7);
        assert_eq!(image_error(&a, &a).psnr(), f64::INFINITY);
        // A smaller image is not compared on a prefix.
        let small = HdrImage {
            width: 1,
            height: 1,
            pixels: vec![a.pixels[0]],
        };
        assert_eq!(image_error(&a, &small).rmse, f64::INFINITY);
    }
}
