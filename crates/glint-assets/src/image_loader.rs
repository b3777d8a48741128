//! PNG and JPEG decoding into [`Texture`]s, with size limits checked from the image header
//! before anything is decoded.
//!
//! Rows are kept in file order (top row first), which is what [`TextureData`] expects and what
//! glTF's UV convention needs: glTF's UV (0, 0) is the top-left of the image, so no V flip is
//! made anywhere in this crate.

use std::io::Cursor;
use std::path::{Path, PathBuf};

use glint_scene::{Texture, TextureData};
use image::{ImageReader, Limits};

use crate::AssetError;

/// Largest accepted image side, in pixels.
pub const MAX_TEXTURE_SIDE: u32 = 16384;
/// Largest accepted decoded size (RGBA8), in bytes: 256 MiB.
pub const MAX_TEXTURE_BYTES: u64 = 256 << 20;

/// Checks a `width × height` RGBA8 image against [`MAX_TEXTURE_SIDE`] and [`MAX_TEXTURE_BYTES`].
pub fn check_texture_size(width: u32, height: u32) -> bool {
    width > 0
        && height > 0
        && width <= MAX_TEXTURE_SIDE
        && height <= MAX_TEXTURE_SIDE
        && width as u64 * height as u64 * 4 <= MAX_TEXTURE_BYTES
}

/// Decodes PNG or JPEG bytes (format sniffed from the content) into RGBA8 texture data.
/// `name` is used in errors (a file path, or a description such as `model.glb image 3`).
///
/// The header is read first and an image over the size limits is refused with
/// [`AssetError::ImageTooLarge`] without decoding it; the decoder also runs under the same
/// [`Limits`], so a header that lies cannot make it allocate more.
pub fn decode_texture_data(
    bytes: &[u8],
    srgb: bool,
    name: &str,
) -> Result<TextureData, AssetError> {
    let path = PathBuf::from(name);
    let image_error = |e: image::ImageError| AssetError::Image {
        path: path.clone(),
        message: e.to_string(),
    };
    let reader = || -> Result<ImageReader<Cursor<&[u8]>>, AssetError> {
        ImageReader::new(Cursor::new(bytes))
            .with_guessed_format()
            .map_err(|e| AssetError::Image {
                path: path.clone(),
                message: e.to_string(),
            })
    };
    let probe = reader()?;
    if probe.format().is_none() {
        return Err(AssetError::Image {
            path,
            message: "not a PNG or JPEG image".into(),
        });
    }
    let (width, height) = probe.into_dimensions().map_err(image_error)?;
    if !check_texture_size(width, height) {
        return Err(AssetError::ImageTooLarge {
            path,
            width,
            height,
            max_side: MAX_TEXTURE_SIDE,
            max_bytes: MAX_TEXTURE_BYTES,
        });
    }
    let mut limits = Limits::default();
    limits.max_image_width = Some(MAX_TEXTURE_SIDE);
    limits.max_image_height = Some(MAX_TEXTURE_SIDE);
    // Room for the decoder's own buffer plus the RGBA8 conversion.
    limits.max_alloc = Some(MAX_TEXTURE_BYTES * 2 + (1 << 20));
    let mut reader = reader()?;
    reader.limits(limits);
    let rgba = reader.decode().map_err(image_error)?.into_rgba8();
    let (w, h) = rgba.dimensions();
    TextureData::new(w, h, rgba.into_raw(), srgb).ok_or_else(|| AssetError::Image {
        path,
        message: format!("decoded {w}×{h} image has an unexpected size"),
    })
}

/// [`decode_texture_data`] wrapped in a [`Texture`] handle.
pub fn decode_texture(bytes: &[u8], srgb: bool, name: &str) -> Result<Texture, AssetError> {
    decode_texture_data(bytes, srgb, name).map(Texture::new)
}

/// Reads and decodes a PNG or JPEG file. `srgb` is true for colour (albedo) textures, false for
/// data (normal maps, masks).
pub fn load_texture(path: &Path, srgb: bool) -> Result<Texture, AssetError> {
    let bytes = std::fs::read(path).map_err(|source| AssetError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    decode_texture(&bytes, srgb, &path.display().to_string())
}

/// The stand-in for an image that is missing, unreadable or too large: an 8×8 magenta/black
/// checker (one texel per square), visible at a glance.
pub fn placeholder_texture_data(srgb: bool) -> TextureData {
    let mut rgba = Vec::with_capacity(8 * 8 * 4);
    for y in 0..8 {
        for x in 0..8 {
            if (x + y) % 2 == 0 {
                rgba.extend([255, 0, 255, 255]);
            } else {
                rgba.extend([0, 0, 0, 255]);
            }
        }
    }
    TextureData::new(8, 8, rgba, srgb).expect("8×8 RGBA")
}

/// Encodes RGBA8 pixels as PNG (deterministic for a given `image`/`png` version).
pub fn encode_png(width: u32, height: u32, rgba: &[u8]) -> Result<Vec<u8>, AssetError> {
    let mut out = Vec::new();
    image::ImageEncoder::write_image(
        image::codecs::png::PngEncoder::new(&mut out),
        rgba,
        width,
        height,
        image::ExtendedColorType::Rgba8,
    )
    .map_err(|e| AssetError::Image {
        path: PathBuf::from("<png encoder>"),
        message: e.to_string(),
    })?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decodes_png_rows_top_first() {
        // 2×2: red, green / blue, white.
        let px = [
            255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255,
        ];
        let png = encode_png(2, 2, &px).unwrap();
        let t = decode_texture(&png, true, "test.png").unwrap();
        let d = t.data();
        assert_eq!((d.width, d.height, d.srgb), (2, 2, true));
        assert_eq!(d.rgba8, px);
    }

    #[test]
    fn decodes_jpeg() {
        let img = image::RgbImage::from_pixel(4, 3, image::Rgb([200, 100, 50]));
        let mut jpg = Vec::new();
        img.write_to(&mut Cursor::new(&mut jpg), image::ImageFormat::Jpeg)
            .unwrap();
        let d = decode_texture_data(&jpg, false, "x.jpg").unwrap();
        assert_eq!((d.width, d.height), (4, 3));
        assert!((d.rgba8[0] as i32 - 200).abs() < 8 && d.rgba8[3] == 255);
    }

    #[test]
    fn refuses_absurd_sizes_before_decoding() {
        let png = encode_png(
            MAX_TEXTURE_SIDE + 1,
            1,
            &vec![0; (MAX_TEXTURE_SIDE as usize + 1) * 4],
        )
        .unwrap();
        let err = decode_texture_data(&png, true, "wide.png").unwrap_err();
        assert!(
            matches!(
                err,
                AssetError::ImageTooLarge {
                    width: 16385,
                    height: 1,
                    ..
                }
            ),
            "{err}"
        );
        assert!(err.to_string().contains("wide.png"));
        assert!(check_texture_size(16384, 4096));
        assert!(!check_texture_size(16384, 4097), "over 256 MiB");
        assert!(!check_texture_size(0, 4));
    }

    #[test]
    fn garbage_and_missing_files_are_errors() {
        let err = decode_texture_data(b"not an image at all", true, "junk.png").unwrap_err();
        assert!(matches!(err, AssetError::Image { .. }), "{err}");
        let png = encode_png(4, 4, &[7; 64]).unwrap();
        let err = decode_texture_data(&png[..png.len() / 2], true, "cut.png").unwrap_err();
        assert!(matches!(err, AssetError::Image { .. }), "{err}");
        let err = load_texture(Path::new("/nonexistent/dir/tex.png"), true).unwrap_err();
        assert!(matches!(err, AssetError::Io { .. }) && err.to_string().contains("tex.png"));
    }

    #[test]
    fn placeholder_is_a_checker() {
        let p = placeholder_texture_data(true);
        assert_eq!((p.width, p.height), (8, 8));
        assert_eq!(p.texel(0, 0), [1.0, 0.0, 1.0, 1.0]);
        assert_eq!(p.texel(1, 0), [0.0, 0.0, 0.0, 1.0]);
    }
}
