//! Environment maps: equirectangular Radiance `.hdr` files into [`EnvironmentMap`]s, and back
//! (the project's own sky is written this way).

use std::io::Cursor;
use std::path::{Path, PathBuf};

use glam::Vec3;
use glint_scene::EnvironmentMap;
use image::ImageDecoder;
use image::codecs::hdr::{HdrDecoder, HdrEncoder};

use crate::AssetError;

/// Decodes a Radiance `.hdr` image (equirectangular, 2:1 expected) into an environment map.
/// The header is read first: a map over [`EnvironmentMap::MAX_WIDTH`] ×
/// [`EnvironmentMap::MAX_HEIGHT`] is refused before anything is decoded. NaN, infinite or
/// negative texels become 0 (logged); a map that is not 2:1 is used as it is, with a warning.
pub fn decode_environment(bytes: &[u8], name: &str) -> Result<EnvironmentMap, AssetError> {
    let path = PathBuf::from(name);
    let image_error = |e: image::ImageError| AssetError::Image {
        path: path.clone(),
        message: e.to_string(),
    };
    let decoder = HdrDecoder::new(Cursor::new(bytes)).map_err(image_error)?;
    let (width, height) = decoder.dimensions();
    if width > EnvironmentMap::MAX_WIDTH || height > EnvironmentMap::MAX_HEIGHT {
        return Err(AssetError::Image {
            path,
            message: format!(
                "an environment map of {width}×{height} is larger than {}×{}; downsample it first",
                EnvironmentMap::MAX_WIDTH,
                EnvironmentMap::MAX_HEIGHT
            ),
        });
    }
    if width != 2 * height {
        log::warn!(
            "glint: {name}: an environment map of {width}×{height} is not 2:1 (equirectangular)"
        );
    }
    let mut buf = vec![0u8; decoder.total_bytes() as usize];
    decoder.read_image(&mut buf).map_err(image_error)?;
    let texels = buf
        .chunks_exact(12)
        .map(|c| {
            let f = |i: usize| f32::from_le_bytes([c[i], c[i + 1], c[i + 2], c[i + 3]]);
            Vec3::new(f(0), f(4), f(8))
        })
        .collect();
    EnvironmentMap::new(width, height, texels).map_err(|e| AssetError::Image {
        path,
        message: e.to_string(),
    })
}

/// Reads and decodes a Radiance `.hdr` environment map ([`decode_environment`]).
pub fn load_environment(path: impl AsRef<Path>) -> Result<EnvironmentMap, AssetError> {
    let path = path.as_ref();
    let bytes = std::fs::read(path).map_err(|source| AssetError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    decode_environment(&bytes, &path.display().to_string())
}

/// `map` as a Radiance `.hdr` file (RGBE: 8 bits of mantissa per channel, a shared exponent).
pub fn encode_environment(map: &EnvironmentMap) -> Vec<u8> {
    let rgb: Vec<image::Rgb<f32>> = map
        .texels()
        .iter()
        .map(|t| image::Rgb([t.x, t.y, t.z]))
        .collect();
    let mut out = Vec::new();
    HdrEncoder::new(&mut out)
        .encode(&rgb, map.width() as usize, map.height() as usize)
        .unwrap_or_else(|e| unreachable!("writing to memory does not fail: {e}"));
    out
}

/// The project's own sky (`assets/environments/sky.hdr`): [`glint_scene::Sky::default`] at
/// 512 × 256, made by the project, nothing downloaded. A test checks the file is this.
pub fn default_sky_map() -> EnvironmentMap {
    glint_scene::Sky::default().to_map(512)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_map_round_trips_through_hdr_within_rgbe_precision() {
        let map = glint_scene::Sky::default().to_map(64);
        let back = decode_environment(&encode_environment(&map), "sky").unwrap();
        assert_eq!((back.width(), back.height()), (64, 32));
        for (a, b) in map.texels().iter().zip(back.texels()) {
            // RGBE keeps 8 bits of mantissa of the largest channel.
            assert!(
                (*a - *b).abs().max_element() <= a.max_element() / 128.0 + 1e-6,
                "{a} {b}"
            );
        }
    }

    #[test]
    fn broken_and_oversized_files_are_clear_errors() {
        let err = decode_environment(b"#?RADIANCE\nnot a header", "broken.hdr").unwrap_err();
        assert!(err.to_string().contains("broken.hdr"), "{err}");
        // A header that claims 16384 × 8192 is refused before decoding.
        let huge = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 8192 +X 16384\n";
        let err = decode_environment(huge, "huge.hdr").unwrap_err();
        assert!(err.to_string().contains("16384×8192"), "{err}");
        assert!(load_environment("no/such/file.hdr").is_err());
    }

    #[test]
    fn the_shipped_sky_is_the_generated_one() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../assets/environments/sky.hdr"
        );
        let made = encode_environment(&default_sky_map());
        if std::env::var("GLINT_BLESS").as_deref() == Ok("1") {
            std::fs::write(path, &made).unwrap();
        }
        let shipped = std::fs::read(path).expect("assets/environments/sky.hdr");
        assert!(
            shipped == made,
            "assets/environments/sky.hdr differs from Sky::default(); regenerate it with \
             GLINT_BLESS=1 cargo test -p glint-assets shipped_sky"
        );
    }
}
