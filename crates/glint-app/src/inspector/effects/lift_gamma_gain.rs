//! Lift, gamma, gain in the inspector: three values each (lift ±0.5, gamma 0.1 to 4, gain 0 to 4).

use egui::Ui;
use glam::Vec3;
use glint_scene::post::LiftGammaGain;

use super::Inspect;

fn channels(ui: &mut Ui, label: &str, v: &mut Vec3, range: std::ops::RangeInclusive<f32>) {
    ui.horizontal(|ui| {
        ui.label(label);
        for c in [&mut v.x, &mut v.y, &mut v.z] {
            ui.add(egui::DragValue::new(c).speed(0.005).range(range.clone()));
        }
    });
}

impl Inspect for LiftGammaGain {
    fn inspect(&mut self, ui: &mut Ui) {
        channels(ui, "lift", &mut self.lift, -0.5..=0.5);
        channels(ui, "gamma", &mut self.gamma, 0.1..=4.0);
        channels(ui, "gain", &mut self.gain, 0.0..=4.0);
    }

    /// A warm grade: lifted blue shadows, warmer highlights.
    fn example() -> Self {
        Self {
            lift: Vec3::new(0.0, 0.0, 0.03),
            gamma: Vec3::ONE,
            gain: Vec3::new(1.06, 1.0, 0.94),
            ..Self::default()
        }
    }
}
