//! Deterministic inputs for effect tests, references and benchmarks, made by the project.

use glint_scene::HdrImage;

/// A photo-like image in [0, 1]: a sky-like vertical gradient, a ground with a checker, coloured
/// discs with soft edges and fine stripes (edges and detail for blurs and edge detection).
pub fn photo_like(width: u32, height: u32) -> HdrImage {
    let mut img = HdrImage::new(width, height);
    let discs = [
        (0.25, 0.35, 0.12, [0.9, 0.2, 0.15]),
        (0.62, 0.42, 0.16, [0.15, 0.7, 0.3]),
        (0.8, 0.7, 0.1, [0.2, 0.3, 0.95]),
        (0.4, 0.72, 0.08, [0.95, 0.85, 0.2]),
    ];
    for y in 0..height {
        for x in 0..width {
            let u = (x as f32 + 0.5) / width as f32;
            let v = (y as f32 + 0.5) / height as f32;
            let mut c = if v < 0.55 {
                [0.35 + 0.3 * v, 0.5 + 0.3 * v, 0.85 - 0.2 * v]
            } else {
                let check = ((u * 12.0).floor() + (v * 12.0).floor()) as i32 % 2 == 0;
                let g = if check { 0.55 } else { 0.3 };
                [g * 0.8, g, g * 0.6]
            };
            if (0.1..0.3).contains(&u) && v > 0.8 && ((x / 2) % 2 == 0) {
                c = [0.95, 0.95, 0.95];
            }
            for (cx, cy, r, col) in discs {
                let d = ((u - cx) * width as f32 / height as f32).hypot(v - cy);
                let t = (1.0 - (d - r) / 0.01).clamp(0.0, 1.0);
                for i in 0..3 {
                    c[i] = c[i] * (1.0 - t) + col[i] * t;
                }
            }
            img.set(x, y, [c[0], c[1], c[2], 1.0]);
        }
    }
    img
}

/// The photo-like image with very bright spots (radiance 5 to 500) for bloom.
pub fn hdr_spots(width: u32, height: u32) -> HdrImage {
    let mut img = photo_like(width, height);
    let spots = [
        (0.3, 0.3, 500.0),
        (0.7, 0.25, 40.0),
        (0.5, 0.7, 5.0),
        (0.15, 0.8, 100.0),
    ];
    for (u, v, value) in spots {
        let (cx, cy) = ((u * width as f32) as i32, (v * height as f32) as i32);
        for dy in -1..=1 {
            for dx in -1..=1 {
                let (x, y) = (cx + dx, cy + dy);
                if x >= 0 && y >= 0 && (x as u32) < width && (y as u32) < height {
                    img.set(x as u32, y as u32, [value, value * 0.9, value * 0.7, 1.0]);
                }
            }
        }
    }
    img
}

/// Reverse-Z depth of a ground plane receding from `near_distance` (bottom row) to
/// `far_distance` (top row), for a camera with the given near and far planes.
pub fn depth_ramp(
    width: u32,
    height: u32,
    near: f32,
    far: f32,
    near_distance: f32,
    far_distance: f32,
) -> Vec<f32> {
    let mut depth = Vec::with_capacity((width * height) as usize);
    for y in 0..height {
        let t = 1.0 - (y as f32 + 0.5) / height as f32;
        // Distance grows geometrically with height in the image, as on a real ground plane.
        let d = near_distance * (far_distance / near_distance).powf(t);
        let reverse_z = near * (far - d) / (d * (far - near));
        for _ in 0..width {
            depth.push(reverse_z);
        }
    }
    depth
}
