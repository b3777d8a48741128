//! The f64 reference lookup of a [`Lut3d`], that the GPU's colour grade is checked against.

use glint_scene::Lut3d;

/// The reference lookup, in f64.
///
/// Each channel is mapped through the domain to `t ∈ [0, 1]` (clamped; NaN counts as 0) and
/// then to the grid coordinate `t * (size - 1)`, so input 0 hits entry 0 and input 1 hits
/// entry `size - 1` exactly. The result interpolates trilinearly between the 8 surrounding
/// entries.
///
/// On the GPU the same lookup is a linearly filtered, clamp-to-edge 3D texture sampled at the
/// normalised coordinate `(t * (size - 1) + 0.5) / size`: texel centres sit at
/// `(i + 0.5) / size`, and the half-texel offset lines them up with the grid. Hardware
/// filtering computes its weights at reduced precision (commonly 8 fractional bits), so
/// expect differences of a few thousandths of the step between neighbouring entries.
pub fn sample(lut: &Lut3d, rgb: [f64; 3]) -> [f64; 3] {
    let n = lut.size() as usize;
    let (domain_min, domain_max) = lut.domain();
    let data = lut.data();
    let last = f64::from(lut.size() - 1);
    let mut cell = [0usize; 3];
    let mut frac = [0.0f64; 3];
    for c in 0..3 {
        let (lo, hi) = (f64::from(domain_min[c]), f64::from(domain_max[c]));
        let t = (rgb[c] - lo) / (hi - lo);
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        let coord = t * last;
        // Capping at size - 2 keeps cell + 1 in range; input 1 then lands at frac = 1.
        cell[c] = (coord.floor() as usize).min(n - 2);
        frac[c] = coord - cell[c] as f64;
    }

    let entry = |dr: usize, dg: usize, db: usize| {
        let (r, g, b) = (cell[0] + dr, cell[1] + dg, cell[2] + db);
        data[r + g * n + b * n * n].map(f64::from)
    };
    let along_r = |dg, db| lerp(entry(0, dg, db), entry(1, dg, db), frac[0]);
    let along_g = |db| lerp(along_r(0, db), along_r(1, db), frac[1]);
    lerp(along_g(0), along_g(1), frac[2])
}

// Written as a weighted sum rather than a + (b - a)t so t = 0 and t = 1 return a and b exactly.
fn lerp(a: [f64; 3], b: [f64; 3], t: f64) -> [f64; 3] {
    std::array::from_fn(|k| a[k] * (1.0 - t) + b[k] * t)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic inputs spread over [lo, hi) (a fixed LCG; no rand dependency).
    fn inputs(count: usize, lo: f64, hi: f64) -> Vec<[f64; 3]> {
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = move || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            lo + (hi - lo) * (state >> 11) as f64 / (1u64 << 53) as f64
        };
        (0..count).map(|_| [next(), next(), next()]).collect()
    }

    fn assert_close(a: [f64; 3], b: [f64; 3], tolerance: f64, context: &str) {
        for c in 0..3 {
            assert!(
                (a[c] - b[c]).abs() <= tolerance,
                "{context}: {a:?} vs {b:?} (tolerance {tolerance})"
            );
        }
    }

    #[test]
    fn identity_returns_its_input() {
        for size in [2, 3, 17, 33] {
            let lut = Lut3d::identity(size);
            for rgb in inputs(200, 0.0, 1.0) {
                assert_close(sample(&lut, rgb), rgb, 1e-6, &format!("size {size}"));
            }
            assert_close(
                sample(&lut, [1.0, 0.0, 1.0]),
                [1.0, 0.0, 1.0],
                1e-6,
                "corner",
            );
        }
    }

    #[test]
    fn out_of_range_and_nan_inputs_clamp() {
        let lut = Lut3d::identity(5);
        assert_close(
            sample(&lut, [-3.0, 2.0, 0.5]),
            [0.0, 1.0, 0.5],
            1e-6,
            "clamp",
        );
        let nan = sample(&lut, [f64::NAN, 0.25, 1.0]);
        assert_close(nan, [0.0, 0.25, 1.0], 1e-6, "nan");
    }

    #[test]
    fn trilinear_is_exact_for_affine_maps() {
        // Coefficients exact in f32, so the stored corners are exact and only f64 rounding remains.
        let affine = |[r, g, b]: [f64; 3]| {
            [
                0.5 * r - 0.25 * g + 0.125 * b + 0.0625,
                -0.75 * r + 1.5 * g + 0.25,
                2.0 * b - r * 0.5 - 0.5,
            ]
        };
        let lut = Lut3d::from_fn(2, affine);
        for rgb in inputs(500, 0.0, 1.0) {
            assert_close(sample(&lut, rgb), affine(rgb), 1e-12, "affine");
        }
    }

    #[test]
    fn interpolates_between_entries_not_nearest() {
        // Entries of x² at 0, 0.5 and 1; halfway between the first two is their mean, not 0.0625.
        let lut = Lut3d::from_fn(3, |rgb| rgb.map(|v| v * v));
        assert_close(sample(&lut, [0.25; 3]), [0.125; 3], 1e-12, "midpoint");
        assert_close(sample(&lut, [0.75; 3]), [0.625; 3], 1e-12, "midpoint");
    }

    #[test]
    fn a_domain_maps_its_corners_to_the_corner_entries() {
        let data = vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 1.0],
            [0.0, 1.0, 1.0],
            [0.5, 0.25, 0.125],
        ];
        let lut = Lut3d::from_table(2, data, [0.0, -1.0, 0.0], [1.0, 1.0, 2.0]).unwrap();
        assert_close(sample(&lut, [0.0, -1.0, 0.0]), [0.0; 3], 0.0, "min corner");
        let max = sample(&lut, [1.0, 1.0, 2.0]);
        assert_close(max, [0.5, 0.25, 0.125], 0.0, "max corner");
        assert_close(
            sample(&lut, [1.0, -1.0, 0.0]),
            [1.0, 0.0, 0.0],
            0.0,
            "red corner",
        );
        // Green 0 is the middle of [-1, 1] and blue 1 the middle of [0, 2], so this is the
        // centre of the cell: every entry weighs 1/8 and the result is their mean.
        let mean = [3.5 / 8.0, 3.25 / 8.0, 3.125 / 8.0];
        assert_close(sample(&lut, [0.5, 0.0, 1.0]), mean, 1e-12, "centre");
    }
}
