//! 3D colour lookup tables: the [`Lut3d`] type the colour grade holds. Reading `.cube` files
//! and PNG strips is glint-assets' (`glint_assets::lut`); the f64 reference lookup is
//! glint-reference's (`glint_reference::lut::sample`).

use std::sync::atomic::{AtomicU64, Ordering};

/// The largest edge length accepted. 256³ entries is already 200 MB of `f32` RGB; anything
/// bigger in a file is far more likely corrupt than intended.
pub const MAX_SIZE: u32 = 256;

static NEXT_LUT_ID: AtomicU64 = AtomicU64::new(1);

/// A 3D colour lookup table: `size³` RGB entries on a regular grid over the input domain.
///
/// Entry `(r, g, b)` is at index `r + g*size + b*size*size` (red fastest), which is also the
/// texel order of a `size × size × size` 3D texture (x = red, y = green, z = blue), so
/// [`data`](Self::data) can be uploaded as is. The entries are output colours in whatever
/// space the LUT was authored for; nothing here converts them.
///
/// Every constructor assigns a fresh [`id`](Self::id) so a renderer can cache the GPU texture by
/// it. A LUT cannot be modified after construction, so a clone keeps the id: it describes the
/// same texture.
#[derive(Clone, Debug)]
pub struct Lut3d {
    id: u64,
    size: u32,
    data: Vec<[f32; 3]>,
    domain_min: [f32; 3],
    domain_max: [f32; 3],
}

/// Equal when the tables are: size, entries and domain. The id is a cache key, not content.
impl PartialEq for Lut3d {
    fn eq(&self, other: &Self) -> bool {
        self.size == other.size
            && self.domain_min == other.domain_min
            && self.domain_max == other.domain_max
            && self.data == other.data
    }
}

impl Lut3d {
    fn new(size: u32, data: Vec<[f32; 3]>, domain_min: [f32; 3], domain_max: [f32; 3]) -> Self {
        debug_assert_eq!(data.len(), (size as usize).pow(3));
        Self {
            id: NEXT_LUT_ID.fetch_add(1, Ordering::Relaxed),
            size,
            data,
            domain_min,
            domain_max,
        }
    }

    /// The LUT that maps every colour to itself: entry `(r, g, b)` = `(r, g, b) / (size - 1)`.
    ///
    /// # Panics
    /// If `size` is outside `2..=MAX_SIZE`.
    pub fn identity(size: u32) -> Self {
        Self::from_fn(size, |rgb| rgb)
    }

    /// Tabulates `f` on the grid: entry `(r, g, b)` = `f([r, g, b] / (size - 1))`, stored as `f32`.
    ///
    /// # Panics
    /// If `size` is outside `2..=MAX_SIZE`.
    pub fn from_fn(size: u32, mut f: impl FnMut([f64; 3]) -> [f64; 3]) -> Self {
        assert!(
            (2..=MAX_SIZE).contains(&size),
            "LUT size {size} is outside 2..={MAX_SIZE}"
        );
        let n = size as usize;
        let last = f64::from(size - 1);
        let data = (0..n * n * n)
            .map(|i| {
                let grid = [i % n, i / n % n, i / (n * n)].map(|c| c as f64 / last);
                f(grid).map(|v| v as f32)
            })
            .collect();
        Self::new(size, data, [0.0; 3], [1.0; 3])
    }

    /// A LUT from its table: `size³` entries, red fastest, over the input domain
    /// `[domain_min, domain_max]`. None unless `size` is in `2..=MAX_SIZE`, there are `size³`
    /// entries, every entry is finite and the minimum is below the maximum on every channel.
    pub fn from_table(
        size: u32,
        data: Vec<[f32; 3]>,
        domain_min: [f32; 3],
        domain_max: [f32; 3],
    ) -> Option<Self> {
        let valid = (2..=MAX_SIZE).contains(&size)
            && data.len() == (size as usize).pow(3)
            && data.iter().flatten().all(|v| v.is_finite())
            && (0..3).all(|c| domain_min[c] < domain_max[c]);
        valid.then(|| Self::new(size, data, domain_min, domain_max))
    }

    /// Cache key for the GPU texture; unique per constructed LUT, shared by its clones.
    pub fn id(&self) -> u64 {
        self.id
    }

    /// Entries along each edge.
    pub fn size(&self) -> u32 {
        self.size
    }

    /// The `size³` entries, red fastest (see [`Lut3d`]).
    pub fn data(&self) -> &[[f32; 3]] {
        &self.data
    }

    /// The input range `(min, max)` that the grid spans, per channel; `([0; 3], [1; 3])` unless
    /// a `.cube` file said otherwise.
    pub fn domain(&self) -> ([f32; 3], [f32; 3]) {
        (self.domain_min, self.domain_max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identity_holds_the_grid() {
        for size in [2, 3, 17, 33] {
            let lut = Lut3d::identity(size);
            assert_eq!(lut.size(), size);
            assert_eq!(lut.data().len(), (size as usize).pow(3));
            assert_eq!(lut.data().last(), Some(&[1.0; 3]));
        }
    }

    #[test]
    fn entries_are_red_fastest() {
        let lut = Lut3d::identity(3);
        // Index 1 is r = 1; index 3 is g = 1; index 9 is b = 1.
        assert_eq!(lut.data()[1], [0.5, 0.0, 0.0]);
        assert_eq!(lut.data()[3], [0.0, 0.5, 0.0]);
        assert_eq!(lut.data()[9], [0.0, 0.0, 0.5]);
        assert_eq!(lut.data()[26], [1.0, 1.0, 1.0]);
    }

    #[test]
    fn ids_are_unique_and_ignored_by_equality() {
        let a = Lut3d::identity(2);
        let b = Lut3d::identity(2);
        assert_ne!(a.id(), b.id());
        assert_eq!(a, b);
        assert_eq!(a.clone().id(), a.id());
        assert_ne!(a, Lut3d::from_fn(2, |rgb| rgb.map(|v| 1.0 - v)));
    }

    #[test]
    fn a_table_must_be_whole_finite_and_over_a_real_domain() {
        let eight = vec![[0.5; 3]; 8];
        assert!(Lut3d::from_table(2, eight.clone(), [0.0; 3], [1.0; 3]).is_some());
        assert!(Lut3d::from_table(2, eight[..7].to_vec(), [0.0; 3], [1.0; 3]).is_none());
        assert!(Lut3d::from_table(1, vec![[0.0; 3]], [0.0; 3], [1.0; 3]).is_none());
        assert!(Lut3d::from_table(2, eight.clone(), [0.0, 1.0, 0.0], [1.0; 3]).is_none());
        let mut nan = eight;
        nan[3][1] = f32::NAN;
        assert!(Lut3d::from_table(2, nan, [0.0; 3], [1.0; 3]).is_none());
    }
}
