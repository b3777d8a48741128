//! Any bytes as a .gltf or .glb: the loader must return `Ok` or an error, never panic, hang or
//! allocate without bound. (libFuzzer's panic hook aborts on any panic, even one the loader
//! would catch: every panic in a dependency counts.) What loads is then played (animations,
//! skins, morph target weights) at a few times and snapshotted, so the runtime side of a file
//! is fuzzed too.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut world = hecs::World::new();
    let options = glint_assets::LoadOptions::default();
    if glint_assets::load_gltf_slice(data, None, &mut world, &options).is_ok() {
        for frame in [0, 7, 1000] {
            let mut time = glint_scene::Time::with_step(1.0 / 60.0);
            time.frame = frame;
            glint_scene::animate(&mut world, &time);
            let scene = glint_scene::extract(&world, &time);
            // Morph weights a channel wrote (any accessor's values) reach a draw only usable.
            for d in &scene.draws {
                assert!(d.morph.as_ref().is_none_or(|m| m.is_usable()));
            }
        }
    }
});
