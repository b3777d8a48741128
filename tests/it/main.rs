//! Glint's integration tests: one binary, a module per file (each linked binary holds wgpu,
//! naga and egui, ~45 MB; one binary links once). Run one file's tests with its module's name:
//! `cargo test --test it golden::`, one test with its path: `cargo test --test it
//! golden::showcase_frame_30 -- --exact`.

mod common;

mod allocations;
mod antialiasing;
mod app;
mod auto_exposure;
mod bloom_dof;
mod determinism;
mod docs;
mod emissive;
mod environment;
mod examples;
mod extremes;
mod gltf_samples;
mod golden;
mod hierarchy;
mod hud;
mod inspector;
mod kawase_blur;
mod lift_gamma_gain;
mod materials;
mod morph;
mod motion_blur;
mod post;
mod reference_shading;
mod renderer;
mod report;
mod shadows;
mod skinning;
mod surfaces;
mod taa;
