//! Each effect's inspector UI, and the dispatch to it generated from the effect list
//! ([`glint_scene::with_effects!`]): an effect of the list without its [`Inspect`] here does not
//! compile, and the "add effect" menu ([`effect_catalogue`]) offers every effect of the list.

mod kawase_blur;
mod lift_gamma_gain;

use std::sync::Arc;

use egui::Ui;
use glam::Vec4;
use glint_scene::Lut3d;
use glint_scene::post::*;

use super::{color, slider};

/// An effect's widgets, and what the "add effect" menu adds.
pub trait Inspect {
    /// Widgets for the settings (the caller compares before and after to record an edit).
    fn inspect(&mut self, ui: &mut Ui);
    /// The settings the "add effect" menu starts from.
    fn example() -> Self
    where
        Self: Sized;
}

pub(super) fn count(ui: &mut Ui, label: &str, v: &mut u32, range: std::ops::RangeInclusive<u32>) {
    ui.add(egui::Slider::new(v, range).text(label));
}

impl Inspect for Exposure {
    fn inspect(&mut self, ui: &mut Ui) {
        slider(ui, "stops", &mut self.stops, -8.0..=8.0);
    }
    fn example() -> Self {
        Self::default()
    }
}

impl Inspect for Tonemap {
    fn inspect(&mut self, ui: &mut Ui) {
        egui::ComboBox::from_label("operator")
            .selected_text(format!("{:?}", self.operator))
            .show_ui(ui, |ui| {
                for op in TonemapOperator::ALL {
                    ui.selectable_value(&mut self.operator, op, format!("{op:?}"));
                }
            });
        slider(ui, "white", &mut self.white, 0.1..=20.0);
    }
    fn example() -> Self {
        Self::default()
    }
}

impl Inspect for ColorCorrection {
    fn inspect(&mut self, ui: &mut Ui) {
        slider(ui, "brightness", &mut self.brightness, -1.0..=1.0);
        slider(ui, "contrast", &mut self.contrast, 0.0..=3.0);
        slider(ui, "saturation", &mut self.saturation, 0.0..=3.0);
        let pi = std::f32::consts::PI;
        slider(ui, "hue", &mut self.hue, -pi..=pi);
    }
    fn example() -> Self {
        Self::default()
    }
}

impl Inspect for ColorGrade {
    fn inspect(&mut self, ui: &mut Ui) {
        ui.label(format!("LUT {}³", self.lut.size()));
        slider(ui, "strength", &mut self.strength, 0.0..=1.0);
    }
    fn example() -> Self {
        Self::new(Lut3d::identity(16))
    }
}

impl Inspect for Greyscale {
    fn inspect(&mut self, ui: &mut Ui) {
        slider(ui, "amount", &mut self.amount, 0.0..=1.0);
    }
    fn example() -> Self {
        Self::default()
    }
}

impl Inspect for Sepia {
    fn inspect(&mut self, ui: &mut Ui) {
        slider(ui, "amount", &mut self.amount, 0.0..=1.0);
    }
    fn example() -> Self {
        Self::default()
    }
}

impl Inspect for ColorReplace {
    fn inspect(&mut self, ui: &mut Ui) {
        color(ui, "source", &mut self.source);
        color(ui, "replacement", &mut self.replacement);
        slider(ui, "tolerance", &mut self.tolerance, 0.0..=1.0);
        slider(ui, "softness", &mut self.softness, 0.0..=1.0);
    }
    fn example() -> Self {
        Self::default()
    }
}

impl Inspect for Vignette {
    fn inspect(&mut self, ui: &mut Ui) {
        slider(ui, "intensity", &mut self.intensity, 0.0..=1.0);
        slider(ui, "radius", &mut self.radius, 0.0..=1.5);
        slider(ui, "softness", &mut self.softness, 0.0..=1.0);
    }
    fn example() -> Self {
        Self::default()
    }
}

impl Inspect for FilmGrain {
    fn inspect(&mut self, ui: &mut Ui) {
        slider(ui, "intensity", &mut self.intensity, 0.0..=1.0);
    }
    fn example() -> Self {
        Self::default()
    }
}

/// WGSL of the custom effect the "add" menu offers: a template to start a user effect from.
const INVERT_WGSL: &str = "fn invert(c: vec4<f32>, uv: vec2<f32>, p: vec4<f32>) -> vec4<f32> {
    let amount = clamp(p.x, 0.0, 1.0);
    return vec4<f32>(mix(c.rgb, vec3<f32>(1.0) - clamp(c.rgb, vec3<f32>(0.0), vec3<f32>(1.0)), amount), c.a);
}";

impl Inspect for CustomEffect {
    fn inspect(&mut self, ui: &mut Ui) {
        ui.label(format!("custom fn {}", self.function));
        ui.horizontal(|ui| {
            ui.label("params");
            let mut a = self.params.to_array();
            for c in &mut a {
                ui.add(egui::DragValue::new(c).speed(0.01));
            }
            self.params = Vec4::from(a);
        });
    }
    /// A WGSL template that inverts display colours, `params.x` = amount.
    fn example() -> Self {
        Self {
            enabled: true,
            function: "invert".into(),
            wgsl: Arc::from(INVERT_WGSL),
            params: Vec4::new(1.0, 0.0, 0.0, 0.0),
        }
    }
}

impl Inspect for EdgeDetect {
    fn inspect(&mut self, ui: &mut Ui) {
        slider(ui, "threshold", &mut self.threshold, 0.0..=2.0);
        color(ui, "colour", &mut self.color);
        ui.checkbox(&mut self.use_depth, "use depth");
        slider(ui, "depth threshold", &mut self.depth_threshold, 0.0..=1.0);
    }
    fn example() -> Self {
        Self::default()
    }
}

impl Inspect for BoxBlur {
    fn inspect(&mut self, ui: &mut Ui) {
        count(ui, "radius", &mut self.radius, 0..=16);
    }
    fn example() -> Self {
        Self::default()
    }
}

impl Inspect for GaussianBlur {
    fn inspect(&mut self, ui: &mut Ui) {
        slider(ui, "sigma", &mut self.sigma, 0.1..=16.0);
        slider(ui, "extent (σ)", &mut self.extent, 1.0..=4.0);
        count(ui, "repeat", &mut self.repeat, 1..=4);
    }
    fn example() -> Self {
        Self::default()
    }
}

impl Inspect for Bloom {
    fn inspect(&mut self, ui: &mut Ui) {
        slider(ui, "threshold", &mut self.threshold, 0.0..=8.0);
        slider(ui, "knee", &mut self.knee, 0.0..=1.0);
        slider(ui, "intensity", &mut self.intensity, 0.0..=2.0);
        count(ui, "levels", &mut self.levels, 1..=8);
        slider(ui, "sigma", &mut self.sigma, 0.5..=4.0);
    }
    fn example() -> Self {
        Self::default()
    }
}

impl Inspect for DepthOfField {
    fn inspect(&mut self, ui: &mut Ui) {
        slider(ui, "focus distance", &mut self.focus_distance, 0.1..=100.0);
        slider(ui, "aperture", &mut self.aperture, 0.0..=1.0);
        slider(ui, "max radius", &mut self.max_radius, 1.0..=32.0);
        count(ui, "samples", &mut self.samples, 4..=64);
        ui.checkbox(&mut self.half_resolution, "half resolution");
    }
    fn example() -> Self {
        Self::default()
    }
}

impl Inspect for MotionBlur {
    fn inspect(&mut self, ui: &mut Ui) {
        slider(ui, "shutter angle", &mut self.shutter_angle, 0.0..=1.0);
        count(ui, "samples", &mut self.samples, 2..=32);
        slider(ui, "max radius", &mut self.max_radius, 1.0..=64.0);
    }
    fn example() -> Self {
        Self::default()
    }
}

impl Inspect for Afterimage {
    fn inspect(&mut self, ui: &mut Ui) {
        slider(ui, "persistence", &mut self.persistence, 0.0..=0.99);
    }
    fn example() -> Self {
        Self::default()
    }
}

impl Inspect for Fxaa {
    fn inspect(&mut self, ui: &mut Ui) {
        slider(
            ui,
            "edge threshold",
            &mut self.edge_threshold,
            1.0 / 64.0..=0.5,
        );
        slider(
            ui,
            "edge threshold min",
            &mut self.edge_threshold_min,
            0.0..=0.1,
        );
        slider(ui, "sub-pixel", &mut self.subpixel, 0.0..=1.0);
        count(
            ui,
            "search steps",
            &mut self.search_steps,
            1..=Fxaa::MAX_SEARCH_STEPS,
        );
    }
    fn example() -> Self {
        Self::default()
    }
}

impl Inspect for Smaa {
    fn inspect(&mut self, ui: &mut Ui) {
        slider(ui, "threshold", &mut self.threshold, 1.0 / 256.0..=0.5);
        slider(ui, "local contrast", &mut self.local_contrast, 1.0..=8.0);
        count(
            ui,
            "search steps",
            &mut self.search_steps,
            1..=Smaa::MAX_SEARCH_STEPS,
        );
    }
    fn example() -> Self {
        Self::default()
    }
}

impl Inspect for Taa {
    fn inspect(&mut self, ui: &mut Ui) {
        slider(ui, "blend (this frame)", &mut self.blend, 1.0 / 64.0..=1.0);
        slider(
            ui,
            "blend in motion",
            &mut self.motion_blend,
            1.0 / 64.0..=1.0,
        );
        egui::ComboBox::from_label("clip")
            .selected_text(format!("{:?}", self.clip))
            .show_ui(ui, |ui| {
                for clip in TaaClip::ALL {
                    ui.selectable_value(&mut self.clip, clip, format!("{clip:?}"));
                }
            });
        slider(
            ui,
            "depth tolerance",
            &mut self.depth_tolerance,
            0.001..=0.5,
        );
    }
    fn example() -> Self {
        Self::default()
    }
}

impl Inspect for AutoExposure {
    fn inspect(&mut self, ui: &mut Ui) {
        slider(
            ui,
            "compensation (stops)",
            &mut self.compensation,
            -4.0..=4.0,
        );
        slider(ui, "speed up (/s)", &mut self.speed_up, 0.0..=10.0);
        slider(ui, "speed down (/s)", &mut self.speed_down, 0.0..=10.0);
        slider(ui, "low percentile", &mut self.low_percentile, 0.0..=0.98);
        slider(ui, "high percentile", &mut self.high_percentile, 0.01..=1.0);
        slider(ui, "darkest (stops)", &mut self.min_stops, -32.0..=0.0);
        slider(ui, "brightest (stops)", &mut self.max_stops, 0.0..=32.0);
    }
    fn example() -> Self {
        Self::default()
    }
}

macro_rules! inspect_dispatch {
    ($($variant:ident($ty:ty): $name:literal, $class:ident;)*) => {
        /// The widgets of `effect`'s settings.
        pub fn effect_params(ui: &mut Ui, effect: &mut PostEffect) {
            match effect {
                $(PostEffect::$variant(e) => e.inspect(ui),)*
            }
        }

        /// Every effect the "add effect" menu offers, one of each kind in the list, in its order.
        pub fn effect_catalogue() -> Vec<PostEffect> {
            vec![$(<$ty as Inspect>::example().into(),)*]
        }
    };
}

glint_scene::with_effects!(inspect_dispatch);
