//! Small complete programs on the public API, shared by `examples/` and `tests/app.rs`.

pub mod arena;
pub mod split;
