//! A CPU-side linear HDR image, [`HdrImage`]: renderer readbacks and CPU reference results.

/// A linear HDR image: `width × height` RGBA texels in f32, rows top to bottom.
#[derive(Clone, Debug, PartialEq)]
pub struct HdrImage {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// Linear RGBA per texel, row by row from the top (`width × height` entries).
    pub pixels: Vec<[f32; 4]>,
}

impl HdrImage {
    /// A `width × height` image with every channel 0 (transparent black).
    pub fn new(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            pixels: vec![[0.0; 4]; width as usize * height as usize],
        }
    }

    /// The texel at column `x`, row `y` (row 0 at the top).
    pub fn get(&self, x: u32, y: u32) -> [f32; 4] {
        self.pixels[(y * self.width + x) as usize]
    }

    /// Writes the texel at column `x`, row `y` (row 0 at the top).
    pub fn set(&mut self, x: u32, y: u32, value: [f32; 4]) {
        self.pixels[(y * self.width + x) as usize] = value;
    }
}
