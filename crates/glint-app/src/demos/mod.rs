//! Small complete programs on the public API, shared by `examples/` and `tests/it/app.rs`.

pub mod arena;
pub mod split;
