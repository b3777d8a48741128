//! Tiny bitmap text for labelling images (test tiles, comparison sheets): a built-in 5×7 font,
//! drawn with nearest-neighbour scaling and clipped at the image border.
//!
//! Covers space, A–Z (lower case draws as upper case), 0–9 and `. , : ; - + = _ / ( ) [ ] % ° ×
//! # ! ? ' " < > *`. Anything else, including newlines, draws as a small box.

use image::RgbaImage;

/// Glyph height in font pixels (multiply by the scale for image pixels).
pub const GLYPH_HEIGHT: u32 = 7;
/// Glyph width in font pixels.
pub const GLYPH_WIDTH: u32 = 5;
/// Blank columns between glyphs, in font pixels.
const SPACING: u32 = 1;
/// Padding around the text of a [`draw_label`] box, in font pixels.
const LABEL_PADDING: u32 = 2;
/// How far [`draw_label`] darkens what lies behind its box: 65% of the way to black.
const LABEL_SHADE: f32 = 0.65;

/// One row per entry, top first; bit 4 is the leftmost column.
type Glyph = [u8; GLYPH_HEIGHT as usize];

#[rustfmt::skip]
const BOX: Glyph = [0b00000, 0b11111, 0b10001, 0b10001, 0b10001, 0b11111, 0b00000];

/// The bitmap for `c`, or [`BOX`] for characters the font lacks.
#[rustfmt::skip]
fn glyph(c: char) -> Glyph {
    // Each row below reads as the glyph's pixels, left to right.
    match c.to_ascii_uppercase() {
        ' ' => [0b00000, 0b00000, 0b00000, 0b00000, 0b00000, 0b00000, 0b00000],
        'A' => [0b01110, 0b10001, 0b10001, 0b11111, 0b10001, 0b10001, 0b10001],
        'B' => [0b11110, 0b10001, 0b10001, 0b11110, 0b10001, 0b10001, 0b11110],
        'C' => [0b01110, 0b10001, 0b10000, 0b10000, 0b10000, 0b10001, 0b01110],
        'D' => [0b11100, 0b10010, 0b10001, 0b10001, 0b10001, 0b10010, 0b11100],
        'E' => [0b11111, 0b10000, 0b10000, 0b11110, 0b10000, 0b10000, 0b11111],
        'F' => [0b11111, 0b10000, 0b10000, 0b11110, 0b10000, 0b10000, 0b10000],
        'G' => [0b01110, 0b10001, 0b10000, 0b10111, 0b10001, 0b10001, 0b01111],
        'H' => [0b10001, 0b10001, 0b10001, 0b11111, 0b10001, 0b10001, 0b10001],
        'I' => [0b01110, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100, 0b01110],
        'J' => [0b00111, 0b00010, 0b00010, 0b00010, 0b00010, 0b10010, 0b01100],
        'K' => [0b10001, 0b10010, 0b10100, 0b11000, 0b10100, 0b10010, 0b10001],
        'L' => [0b10000, 0b10000, 0b10000, 0b10000, 0b10000, 0b10000, 0b11111],
        'M' => [0b10001, 0b11011, 0b10101, 0b10101, 0b10001, 0b10001, 0b10001],
        'N' => [0b10001, 0b10001, 0b11001, 0b10101, 0b10011, 0b10001, 0b10001],
        'O' => [0b01110, 0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b01110],
        'P' => [0b11110, 0b10001, 0b10001, 0b11110, 0b10000, 0b10000, 0b10000],
        'Q' => [0b01110, 0b10001, 0b10001, 0b10001, 0b10101, 0b10010, 0b01101],
        'R' => [0b11110, 0b10001, 0b10001, 0b11110, 0b10100, 0b10010, 0b10001],
        'S' => [0b01111, 0b10000, 0b10000, 0b01110, 0b00001, 0b00001, 0b11110],
        'T' => [0b11111, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100],
        'U' => [0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b01110],
        'V' => [0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b01010, 0b00100],
        'W' => [0b10001, 0b10001, 0b10001, 0b10101, 0b10101, 0b10101, 0b01010],
        'X' => [0b10001, 0b10001, 0b01010, 0b00100, 0b01010, 0b10001, 0b10001],
        'Y' => [0b10001, 0b10001, 0b10001, 0b01010, 0b00100, 0b00100, 0b00100],
        'Z' => [0b11111, 0b00001, 0b00010, 0b00100, 0b01000, 0b10000, 0b11111],
        '0' => [0b01110, 0b10001, 0b10011, 0b10101, 0b11001, 0b10001, 0b01110],
        '1' => [0b00100, 0b01100, 0b00100, 0b00100, 0b00100, 0b00100, 0b01110],
        '2' => [0b01110, 0b10001, 0b00001, 0b00010, 0b00100, 0b01000, 0b11111],
        '3' => [0b11111, 0b00010, 0b00100, 0b00010, 0b00001, 0b10001, 0b01110],
        '4' => [0b00010, 0b00110, 0b01010, 0b10010, 0b11111, 0b00010, 0b00010],
        '5' => [0b11111, 0b10000, 0b11110, 0b00001, 0b00001, 0b10001, 0b01110],
        '6' => [0b00110, 0b01000, 0b10000, 0b11110, 0b10001, 0b10001, 0b01110],
        '7' => [0b11111, 0b00001, 0b00010, 0b00100, 0b01000, 0b01000, 0b01000],
        '8' => [0b01110, 0b10001, 0b10001, 0b01110, 0b10001, 0b10001, 0b01110],
        '9' => [0b01110, 0b10001, 0b10001, 0b01111, 0b00001, 0b00010, 0b01100],
        '.' => [0b00000, 0b00000, 0b00000, 0b00000, 0b00000, 0b01100, 0b01100],
        ',' => [0b00000, 0b00000, 0b00000, 0b00000, 0b01100, 0b00100, 0b01000],
        ':' => [0b00000, 0b01100, 0b01100, 0b00000, 0b01100, 0b01100, 0b00000],
        ';' => [0b00000, 0b01100, 0b01100, 0b00000, 0b01100, 0b00100, 0b01000],
        '-' => [0b00000, 0b00000, 0b00000, 0b11111, 0b00000, 0b00000, 0b00000],
        '+' => [0b00000, 0b00100, 0b00100, 0b11111, 0b00100, 0b00100, 0b00000],
        '=' => [0b00000, 0b00000, 0b11111, 0b00000, 0b11111, 0b00000, 0b00000],
        '_' => [0b00000, 0b00000, 0b00000, 0b00000, 0b00000, 0b00000, 0b11111],
        '/' => [0b00000, 0b00001, 0b00010, 0b00100, 0b01000, 0b10000, 0b00000],
        '(' => [0b00010, 0b00100, 0b01000, 0b01000, 0b01000, 0b00100, 0b00010],
        ')' => [0b01000, 0b00100, 0b00010, 0b00010, 0b00010, 0b00100, 0b01000],
        '[' => [0b01110, 0b01000, 0b01000, 0b01000, 0b01000, 0b01000, 0b01110],
        ']' => [0b01110, 0b00010, 0b00010, 0b00010, 0b00010, 0b00010, 0b01110],
        '%' => [0b11000, 0b11001, 0b00010, 0b00100, 0b01000, 0b10011, 0b00011],
        '°' => [0b01100, 0b10010, 0b10010, 0b01100, 0b00000, 0b00000, 0b00000],
        '×' => [0b00000, 0b10001, 0b01010, 0b00100, 0b01010, 0b10001, 0b00000],
        '#' => [0b01010, 0b01010, 0b11111, 0b01010, 0b11111, 0b01010, 0b01010],
        '!' => [0b00100, 0b00100, 0b00100, 0b00100, 0b00100, 0b00000, 0b00100],
        '?' => [0b01110, 0b10001, 0b00001, 0b00010, 0b00100, 0b00000, 0b00100],
        '\'' => [0b00100, 0b00100, 0b01000, 0b00000, 0b00000, 0b00000, 0b00000],
        '"' => [0b01010, 0b01010, 0b00000, 0b00000, 0b00000, 0b00000, 0b00000],
        '<' => [0b00010, 0b00100, 0b01000, 0b10000, 0b01000, 0b00100, 0b00010],
        '>' => [0b01000, 0b00100, 0b00010, 0b00001, 0b00010, 0b00100, 0b01000],
        '*' => [0b00000, 0b00100, 0b10101, 0b01110, 0b10101, 0b00100, 0b00000],
        _ => BOX,
    }
}

/// Width in image pixels of `text` drawn at `scale`: glyphs plus the gaps between them, with no
/// trailing gap. Saturates rather than overflowing for absurdly long text.
pub fn text_width(text: &str, scale: u32) -> u32 {
    let glyphs = text.chars().count() as u64;
    let font_pixels = glyphs
        .saturating_mul(u64::from(GLYPH_WIDTH + SPACING))
        .saturating_sub(u64::from(SPACING));
    u32::try_from(font_pixels.saturating_mul(u64::from(scale))).unwrap_or(u32::MAX)
}

/// Size in image pixels of the box [`draw_label`] fills for `text`.
pub fn label_size(text: &str, scale: u32) -> (u32, u32) {
    let padding = (2 * LABEL_PADDING).saturating_mul(scale);
    (
        text_width(text, scale).saturating_add(padding),
        GLYPH_HEIGHT.saturating_mul(scale).saturating_add(padding),
    )
}

/// Draws `text` with its top-left corner at (`x`, `y`), each font pixel a `scale × scale`
/// square. Covered pixels are replaced by `color` (no blending). Anything outside the image is
/// clipped, so any position is fine, negative or far off-image.
pub fn draw_text(image: &mut RgbaImage, x: i32, y: i32, text: &str, scale: u32, color: [u8; 4]) {
    // i64 throughout: positions of later glyphs can pass i32::MAX for long or large text.
    let scale = i64::from(scale);
    let advance = i64::from(GLYPH_WIDTH + SPACING) * scale;
    let (x, y) = (i64::from(x), i64::from(y));
    for (i, c) in text.chars().enumerate() {
        let left = x + i as i64 * advance;
        if left >= i64::from(image.width()) {
            break; // every later glyph is further right
        }
        if left + advance <= 0 {
            continue;
        }
        for (row, bits) in glyph(c).into_iter().enumerate() {
            for col in 0..GLYPH_WIDTH {
                if bits & (1 << (GLYPH_WIDTH - 1 - col)) != 0 {
                    let px = left + i64::from(col) * scale;
                    let py = y + row as i64 * scale;
                    for_each_pixel(image, px, py, scale, scale, |pixel| pixel.0 = color);
                }
            }
        }
    }
}

/// Draws a caption: a box 65% of the way to black behind white `text`, padded by `2 × scale` on
/// every side. (`x`, `y`) is the top-left corner of the box, so `draw_label(img, 0, 0, …)`
/// shows the whole label; [`label_size`] gives its extent for other alignments.
pub fn draw_label(image: &mut RgbaImage, x: i32, y: i32, text: &str, scale: u32) {
    let (width, height) = label_size(text, scale);
    let (x64, y64) = (i64::from(x), i64::from(y));
    for_each_pixel(image, x64, y64, width.into(), height.into(), shade);
    let padding = i64::from(LABEL_PADDING) * i64::from(scale);
    // Out of i32 range means off-image anyway, where there is nothing to draw.
    if let (Ok(tx), Ok(ty)) = (i32::try_from(x64 + padding), i32::try_from(y64 + padding)) {
        draw_text(image, tx, ty, text, scale, [255; 4]);
    }
}

/// Composites black at [`LABEL_SHADE`] opacity over the pixel ("over" in straight alpha), so an
/// opaque pixel keeps 35% of its colour and a transparent one becomes a translucent dark grey.
fn shade(pixel: &mut image::Rgba<u8>) {
    let alpha = f32::from(pixel[3]) / 255.0;
    let out_alpha = LABEL_SHADE + (1.0 - LABEL_SHADE) * alpha;
    for channel in &mut pixel.0[..3] {
        *channel = (f32::from(*channel) * (1.0 - LABEL_SHADE) * alpha / out_alpha).round() as u8;
    }
    pixel[3] = (out_alpha * 255.0).round() as u8;
}

/// Calls `f` on every pixel of the rectangle that lies inside the image.
fn for_each_pixel(
    image: &mut RgbaImage,
    x: i64,
    y: i64,
    width: i64,
    height: i64,
    mut f: impl FnMut(&mut image::Rgba<u8>),
) {
    let x0 = x.clamp(0, image.width().into());
    let y0 = y.clamp(0, image.height().into());
    let x1 = x.saturating_add(width).clamp(0, image.width().into());
    let y1 = y.saturating_add(height).clamp(0, image.height().into());
    for py in y0..y1 {
        for px in x0..x1 {
            // In range by the clamps above, which also bound the values to u32.
            f(image.get_pixel_mut(px as u32, py as u32));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const RED: [u8; 4] = [255, 0, 0, 255];
    const BACKGROUND: [u8; 4] = [10, 20, 30, 255];

    fn canvas(width: u32, height: u32) -> RgbaImage {
        RgbaImage::from_pixel(width, height, image::Rgba(BACKGROUND))
    }

    /// The set pixels of `image`, as (x, y).
    fn inked(image: &RgbaImage, color: [u8; 4]) -> Vec<(u32, u32)> {
        image
            .enumerate_pixels()
            .filter(|(_, _, p)| p.0 == color)
            .map(|(x, y, _)| (x, y))
            .collect()
    }

    fn bit_count(glyph: Glyph) -> usize {
        glyph.iter().map(|row| row.count_ones() as usize).sum()
    }

    #[test]
    fn draws_a_glyph_and_leaves_the_rest() {
        let mut image = canvas(12, 10);
        draw_text(&mut image, 1, 2, "A", 1, RED);
        let set = inked(&image, RED);
        assert_eq!(set.len(), bit_count(glyph('A')));
        // A's apex row is .###. and its crossbar (row 3) is solid.
        assert!(set.contains(&(2, 2)) && !set.contains(&(1, 2)));
        assert!((1..=5).all(|x| set.contains(&(x, 5))));
        assert!(
            set.iter()
                .all(|&(x, y)| (1..6).contains(&x) && (2..9).contains(&y))
        );
        assert_eq!(image.get_pixel(0, 0).0, BACKGROUND);
    }

    #[test]
    fn scale_makes_square_blocks() {
        let mut image = canvas(24, 24);
        draw_text(&mut image, 0, 0, "A", 3, RED);
        assert_eq!(inked(&image, RED).len(), bit_count(glyph('A')) * 9);
        // Font pixel (1, 0) is set, so image pixels 3..6 × 0..3 are.
        assert!((3..6).all(|x| (0..3).all(|y| image.get_pixel(x, y).0 == RED)));
        assert_eq!(image.get_pixel(2, 0).0, BACKGROUND);
    }

    #[test]
    fn text_width_matches_the_drawn_extent() {
        assert_eq!(text_width("", 2), 0);
        assert_eq!(text_width("A", 1), 5);
        assert_eq!(text_width("AB", 1), 11);
        // H and M touch both outer columns, so the ink spans exactly the text width.
        for (text, scale) in [("H", 1), ("HM", 1), ("HMH", 2), ("M H", 3)] {
            let mut image = canvas(80, 30);
            draw_text(&mut image, 4, 1, text, scale, RED);
            let xs: Vec<u32> = inked(&image, RED).iter().map(|&(x, _)| x).collect();
            let extent = xs.iter().max().unwrap() + 1 - xs.iter().min().unwrap();
            assert_eq!(extent, text_width(text, scale), "{text} ×{scale}");
            assert_eq!(*xs.iter().min().unwrap(), 4);
        }
    }

    #[test]
    fn clips_at_every_border_without_panicking() {
        // Drawing on a small image must match the same region of a larger one drawn with the
        // same text shifted by the margin: nothing wraps, nothing is lost inside the image.
        let (w, h, margin) = (20u32, 12u32, 40i32);
        let positions = [
            (-3, -2),
            (-7, 5),
            (15, 8),
            (18, -4),
            (-30, -30),
            (w as i32, 0),
            (0, h as i32),
        ];
        for (x, y) in positions {
            for scale in [1, 2] {
                let mut small = canvas(w, h);
                draw_text(&mut small, x, y, "Hi!#", scale, RED);
                let mut large = canvas(w + 2 * margin as u32, h + 2 * margin as u32);
                draw_text(&mut large, x + margin, y + margin, "Hi!#", scale, RED);
                let crop = image::imageops::crop_imm(&large, margin as u32, margin as u32, w, h)
                    .to_image();
                assert_eq!(small, crop, "at ({x}, {y}) ×{scale}");
            }
        }

        // Far away and at the extremes: no panic, no change.
        let mut image = canvas(w, h);
        for (x, y) in [
            (i32::MIN, i32::MIN),
            (i32::MAX, i32::MAX),
            (i32::MAX - 3, 0),
            (0, i32::MIN),
            (-1000, 3),
        ] {
            draw_text(&mut image, x, y, "OFFSCREEN", 4, RED);
            draw_label(&mut image, x, y, "OFFSCREEN", 4);
        }
        draw_text(&mut image, 0, 0, "", 1, RED);
        draw_text(&mut image, 0, 0, "A", 0, RED);
        assert_eq!(image, canvas(w, h));

        // A huge scale from far off-image still reaches it (one font pixel covers it all); the
        // point is only that nothing overflows.
        draw_text(
            &mut image,
            i32::MIN,
            i32::MIN,
            &"W".repeat(1000),
            u32::MAX,
            RED,
        );
        draw_label(&mut image, i32::MIN, i32::MAX, "W", u32::MAX);
        assert_eq!(text_width(&"W".repeat(1000), u32::MAX), u32::MAX);
    }

    #[test]
    fn unknown_characters_draw_the_box() {
        let mut image = canvas(10, 10);
        draw_text(&mut image, 0, 0, "€", 1, RED);
        let set = inked(&image, RED);
        assert_eq!(set.len(), bit_count(BOX));
        // The box outline: rows 1 and 5 are solid, corners of the interior are empty.
        assert!((0..5).all(|x| set.contains(&(x, 1)) && set.contains(&(x, 5))));
        assert!(set.contains(&(0, 3)) && set.contains(&(4, 3)) && !set.contains(&(2, 3)));
        assert_eq!(glyph('\n'), BOX);
    }

    #[test]
    fn font_covers_its_charset_with_distinct_glyphs() {
        let charset = "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789.,:;-+=_/()[]%°×#!?'\"<>*";
        let glyphs: Vec<Glyph> = charset.chars().map(glyph).collect();
        for (c, g) in charset.chars().zip(&glyphs) {
            assert_ne!(*g, BOX, "{c:?} has no glyph");
            assert!(
                g.iter().all(|&row| row < 1 << GLYPH_WIDTH),
                "{c:?} is too wide"
            );
            assert!(bit_count(*g) > 0, "{c:?} is blank");
        }
        for (i, (a, ga)) in charset.chars().zip(&glyphs).enumerate() {
            for (b, gb) in charset.chars().zip(&glyphs).skip(i + 1) {
                assert_ne!(ga, gb, "{a:?} and {b:?} look the same");
            }
        }
        assert_eq!(glyph(' '), [0; 7]);
        assert_eq!(glyph('q'), glyph('Q'));
    }

    #[test]
    fn label_darkens_its_box_and_draws_white_text() {
        let (w, h) = label_size("A", 2);
        assert_eq!((w, h), (5 * 2 + 8, 7 * 2 + 8));
        let mut image = canvas(40, 40);
        draw_label(&mut image, 3, 4, "A", 2);

        // Padding inside the box: 35% of the background, still opaque.
        let shaded = [4, 7, 11, 255]; // round(10 × 0.35), round(20 × 0.35), round(30 × 0.35)
        assert_eq!(image.get_pixel(3, 4).0, shaded);
        assert_eq!(image.get_pixel(3 + w - 1, 4 + h - 1).0, shaded);
        // Just outside the box is untouched.
        assert_eq!(image.get_pixel(2, 4).0, BACKGROUND);
        assert_eq!(image.get_pixel(3 + w, 4 + h - 1).0, BACKGROUND);
        assert_eq!(image.get_pixel(3, 4 + h).0, BACKGROUND);
        // The text starts 2 × scale in: A's crossbar row 3 spans the full width.
        let white = inked(&image, [255; 4]);
        assert_eq!(white.len(), bit_count(glyph('A')) * 4);
        assert!(white.contains(&(3 + 4, 4 + 4 + 3 * 2)));

        // A transparent background becomes translucent black.
        let mut clear = RgbaImage::new(30, 30);
        draw_label(&mut clear, 0, 0, "A", 1);
        assert_eq!(clear.get_pixel(0, 0).0, [0, 0, 0, 166]); // round(0.65 × 255)
    }
}
