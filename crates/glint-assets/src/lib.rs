//! Glint assets (being written).
