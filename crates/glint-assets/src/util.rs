//! The decoders the loader needs: base64 (`data:` URIs) and percent-encoded URI paths, on the
//! `base64` and `percent-encoding` crates.

use base64::Engine;
use base64::alphabet;
use base64::engine::{DecodePaddingMode, GeneralPurpose, GeneralPurposeConfig};

/// Padding optional, trailing bits tolerated: files in the wild are not all strict.
const LENIENT: GeneralPurposeConfig = GeneralPurposeConfig::new()
    .with_decode_padding_mode(DecodePaddingMode::Indifferent)
    .with_decode_allow_trailing_bits(true);
const STANDARD: GeneralPurpose = GeneralPurpose::new(&alphabet::STANDARD, LENIENT);
const URL_SAFE: GeneralPurpose = GeneralPurpose::new(&alphabet::URL_SAFE, LENIENT);

/// Decodes standard or URL-safe base64, ignoring whitespace; padding optional.
pub(crate) fn base64_decode(text: &str) -> Result<Vec<u8>, String> {
    let compact: String = text.chars().filter(|c| !c.is_ascii_whitespace()).collect();
    let engine = if compact.contains(['-', '_']) {
        &URL_SAFE
    } else {
        &STANDARD
    };
    engine
        .decode(compact.as_bytes())
        .map_err(|e| format!("invalid base64: {e}"))
}

/// Encodes standard base64 with padding (used to write `data:` URIs, e.g. in tests).
pub fn base64_encode(bytes: &[u8]) -> String {
    base64::engine::general_purpose::STANDARD.encode(bytes)
}

/// The payload of a `data:` URI (`data:[mime][;base64],payload`), or `None` when `uri` is not
/// one.
pub(crate) fn decode_data_uri(uri: &str) -> Option<Result<Vec<u8>, String>> {
    let rest = uri.strip_prefix("data:")?;
    let Some((header, payload)) = rest.split_once(',') else {
        return Some(Err("data URI without a comma".into()));
    };
    Some(if header.ends_with(";base64") {
        base64_decode(payload)
    } else {
        Ok(percent_decode(payload).into_bytes())
    })
}

/// Decodes `%XX` escapes (URIs in glTF are URI-encoded relative paths); a stray `%` stays.
pub(crate) fn percent_decode(text: &str) -> String {
    percent_encoding::percent_decode_str(text)
        .decode_utf8_lossy()
        .into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_round_trips() {
        for len in 0..20 {
            let data: Vec<u8> = (0..len).map(|i| (i * 37 + 11) as u8).collect();
            assert_eq!(base64_decode(&base64_encode(&data)).unwrap(), data);
        }
        assert_eq!(base64_encode(b"Man"), "TWFu");
        assert!(base64_decode("ab*c").is_err());
        // Unpadded, URL-safe and wrapped payloads decode too.
        assert_eq!(base64_decode("TWE").unwrap(), b"Ma");
        assert_eq!(base64_decode("-_8").unwrap(), [0xfb, 0xff]);
        assert_eq!(base64_decode("TW\nFu").unwrap(), b"Man");
    }

    #[test]
    fn percent_and_data_uris() {
        assert_eq!(percent_decode("a%20b%2Fc%"), "a b/c%");
        assert_eq!(
            decode_data_uri("data:application/octet-stream;base64,TWFu")
                .unwrap()
                .unwrap(),
            b"Man"
        );
        assert!(decode_data_uri("file.bin").is_none());
    }
}
