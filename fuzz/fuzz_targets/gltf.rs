//! Any bytes as a .gltf or .glb: the loader must return `Ok` or an error, never panic, hang or
//! allocate without bound. (libFuzzer's panic hook aborts on any panic, even one the loader
//! would catch: every panic in a dependency counts.)
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut world = hecs::World::new();
    let options = glint_assets::LoadOptions::default();
    let _ = glint_assets::load_gltf_slice(data, None, &mut world, &options);
});
