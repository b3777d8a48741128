//! The Kawase blur in the inspector.

use egui::Ui;
use glint_scene::post::KawaseBlur;

use super::{Inspect, count};
use crate::inspector::slider;

impl Inspect for KawaseBlur {
    fn inspect(&mut self, ui: &mut Ui) {
        count(ui, "iterations", &mut self.iterations, 1..=6);
        slider(ui, "offset", &mut self.offset, 0.0..=4.0);
    }

    fn example() -> Self {
        Self::default()
    }
}
