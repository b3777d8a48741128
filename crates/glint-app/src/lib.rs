//! Glint app (being written).
