//! Any bytes as a PNG or JPEG texture: decoded within the size limits, or an error.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = glint_assets::decode_texture_data(data, true, "fuzz input");
});
