//! The egui inspector (F1): frame times, adapter, frame plans, entities and their components,
//! lights, materials, cameras and the active camera's post stack. Edits go straight into the
//! world; the next frame renders them.

use std::collections::VecDeque;

use egui::{Color32, Ui};
use glam::Vec3;
use glint_render::Frame;
use glint_scene::post::{
    Afterimage, Bloom, BoxBlur, ColorCorrection, ColorGrade, DepthOfField, EdgeDetect, Exposure,
    FilmGrain, GaussianBlur, Greyscale, MotionBlur, Sepia, Tonemap, TonemapOperator, Vignette,
};
use glint_scene::{
    AmbientLight, Camera, DirectionalLight, LinearMotion, Lut3d, Material, Mesh, Orbit, PointLight,
    PostEffect, PreviousTransform, Spin, Teleported, Time, Transform,
};
use hecs::{Entity, World};

use crate::controllers::{FlyController, OrbitController};
use crate::screen::ScreenRect;

/// CPU and GPU time of one frame, in milliseconds (None where unmeasured).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrameStats {
    pub cpu_ms: Option<f64>,
    pub gpu_ms: Option<f64>,
}

impl FrameStats {
    pub fn of(frames: &[Frame], cpu_ms: Option<f64>) -> Self {
        let timed = frames.iter().any(|f| !f.timings.is_empty());
        Self {
            cpu_ms,
            gpu_ms: timed.then(|| frames.iter().map(Frame::gpu_ms).sum()),
        }
    }
}

const HISTORY: usize = 240;

/// Inspector state: whether it shows, the frame-time history and the selected camera.
#[derive(Debug, Default)]
pub struct Inspector {
    pub visible: bool,
    pub history: VecDeque<FrameStats>,
    pub camera: Option<Entity>,
}

impl Inspector {
    pub fn record(&mut self, stats: FrameStats) {
        if self.history.len() == HISTORY {
            self.history.pop_front();
        }
        self.history.push_back(stats);
    }

    /// Draws the inspector for this frame.
    pub fn ui(
        &mut self,
        ctx: &egui::Context,
        world: &mut World,
        time: &mut Time,
        adapter: &str,
        frames: &[Frame],
    ) {
        egui::Window::new("Inspector (F1)")
            .default_width(360.0)
            .default_height(520.0)
            .show(ctx, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    self.frame_section(ui, time, adapter);
                    egui::CollapsingHeader::new("Frame plans").show(ui, |ui| plans(ui, frames));
                    egui::CollapsingHeader::new("Entities")
                        .default_open(true)
                        .show(ui, |ui| entities(ui, world));
                    if self.camera.is_none_or(|c| !world.contains(c)) {
                        self.camera = frames.first().map(|f| f.camera);
                    }
                    egui::CollapsingHeader::new("Post stack")
                        .default_open(true)
                        .show(ui, |ui| {
                            ui.horizontal(|ui| {
                                ui.label("camera");
                                for frame in frames {
                                    let name = format!("{:?}", frame.camera);
                                    ui.selectable_value(&mut self.camera, Some(frame.camera), name);
                                }
                            });
                            if let Some(camera) = self.camera
                                && let Ok(mut cam) = world.get::<&mut Camera>(camera)
                            {
                                post_stack(ui, &mut cam.post.effects);
                            }
                        });
                });
            });
    }

    fn frame_section(&mut self, ui: &mut Ui, time: &mut Time, adapter: &str) {
        ui.label(format!("adapter: {adapter}"));
        let last = self.history.back().copied().unwrap_or_default();
        ui.label(format!(
            "frame {}  t = {:.2} s   CPU {}   GPU {}",
            time.frame,
            time.seconds(),
            fmt_ms(last.cpu_ms),
            fmt_ms(last.gpu_ms)
        ));
        let mut paused = time.is_paused();
        if ui.checkbox(&mut paused, "pause simulation").changed() {
            time.set_step(if paused { 0.0 } else { 1.0 / 60.0 });
        }
        let (rect, _) =
            ui.allocate_exact_size(egui::vec2(ui.available_width(), 60.0), egui::Sense::hover());
        let painter = ui.painter_at(rect);
        painter.rect_filled(rect, 2.0, Color32::from_gray(24));
        let max = self
            .history
            .iter()
            .flat_map(|s| [s.cpu_ms, s.gpu_ms])
            .flatten()
            .fold(1.0f64, f64::max);
        let n = HISTORY as f32;
        for (pick, color) in [
            (0usize, Color32::from_rgb(90, 200, 255)),
            (1, Color32::from_rgb(255, 170, 60)),
        ] {
            let points: Vec<egui::Pos2> = self
                .history
                .iter()
                .enumerate()
                .filter_map(|(i, s)| {
                    let v = if pick == 0 { s.cpu_ms } else { s.gpu_ms }?;
                    Some(egui::pos2(
                        rect.left() + rect.width() * i as f32 / n,
                        rect.bottom() - rect.height() * (v / max) as f32,
                    ))
                })
                .collect();
            if points.len() > 1 {
                painter.add(egui::Shape::line(points, egui::Stroke::new(1.0, color)));
            }
        }
        ui.label(format!(
            "graph: CPU (blue), GPU (orange), top = {max:.1} ms"
        ));
    }
}

fn fmt_ms(v: Option<f64>) -> String {
    v.map_or("–".into(), |v| format!("{v:.2} ms"))
}

fn plans(ui: &mut Ui, frames: &[Frame]) {
    for frame in frames {
        ui.label(format!(
            "camera {:?}: {} passes, {} targets, {:.1} KiB",
            frame.camera,
            frame.plan.passes.len(),
            frame.plan.targets.len(),
            frame.plan.total_bytes() as f64 / 1024.0
        ));
        ui.label(
            egui::RichText::new(frame.plan.to_string())
                .monospace()
                .small(),
        );
        for target in &frame.plan.targets {
            ui.label(
                egui::RichText::new(format!(
                    "  {:<18} {:>5}×{:<5} {:?}  {:.1} KiB",
                    target.name,
                    target.size.x,
                    target.size.y,
                    target.format,
                    target.bytes() as f64 / 1024.0
                ))
                .monospace()
                .small(),
            );
        }
        for timing in &frame.timings {
            ui.label(format!("  {}: {:.3} ms GPU", timing.pass, timing.gpu_ms));
        }
    }
}

/// Names of the components the inspector knows on `entity`.
pub fn component_names(world: &World, entity: Entity) -> Vec<&'static str> {
    let Ok(e) = world.entity(entity) else {
        return Vec::new();
    };
    let known: [(&str, bool); 15] = [
        ("Transform", e.has::<Transform>()),
        ("PreviousTransform", e.has::<PreviousTransform>()),
        ("Mesh", e.has::<Mesh>()),
        ("Material", e.has::<Material>()),
        ("Camera", e.has::<Camera>()),
        ("DirectionalLight", e.has::<DirectionalLight>()),
        ("PointLight", e.has::<PointLight>()),
        ("AmbientLight", e.has::<AmbientLight>()),
        ("Spin", e.has::<Spin>()),
        ("Orbit", e.has::<Orbit>()),
        ("LinearMotion", e.has::<LinearMotion>()),
        ("Teleported", e.has::<Teleported>()),
        ("ScreenRect", e.has::<ScreenRect>()),
        ("OrbitController", e.has::<OrbitController>()),
        ("FlyController", e.has::<FlyController>()),
    ];
    let mut names: Vec<&str> = known.iter().filter(|k| k.1).map(|k| k.0).collect();
    let other = e.len().saturating_sub(names.len());
    if other > 0 {
        names.push(if other == 1 { "+1 other" } else { "+others" });
    }
    names
}

fn color(ui: &mut Ui, label: &str, c: &mut Vec3) {
    ui.horizontal(|ui| {
        let mut rgb = c.to_array();
        if ui.color_edit_button_rgb(&mut rgb).changed() {
            *c = Vec3::from(rgb);
        }
        ui.label(label);
    });
}

fn vec3(ui: &mut Ui, label: &str, v: &mut Vec3, speed: f64) {
    ui.horizontal(|ui| {
        ui.label(label);
        ui.add(egui::DragValue::new(&mut v.x).speed(speed));
        ui.add(egui::DragValue::new(&mut v.y).speed(speed));
        ui.add(egui::DragValue::new(&mut v.z).speed(speed));
    });
}

fn slider(ui: &mut Ui, label: &str, v: &mut f32, range: std::ops::RangeInclusive<f32>) {
    ui.add(egui::Slider::new(v, range).text(label));
}

fn entities(ui: &mut Ui, world: &mut World) {
    let list: Vec<Entity> = world.iter().map(|e| e.entity()).collect();
    ui.label(format!("{} entities", list.len()));
    for entity in list {
        let names = component_names(world, entity);
        egui::CollapsingHeader::new(format!("{entity:?}: {}", names.join(", ")))
            .id_salt(entity)
            .show(ui, |ui| edit_entity(ui, world, entity));
    }
}

fn edit_entity(ui: &mut Ui, world: &World, entity: Entity) {
    if let Ok(mut t) = world.get::<&mut Transform>(entity) {
        vec3(ui, "position", &mut t.translation, 0.05);
        vec3(ui, "scale", &mut t.scale, 0.01);
    }
    if let Ok(mut l) = world.get::<&mut DirectionalLight>(entity) {
        ui.label("directional light");
        color(ui, "colour", &mut l.color);
        slider(ui, "intensity", &mut l.intensity, 0.0..=20.0);
        let mut d = l.direction;
        vec3(ui, "direction", &mut d, 0.01);
        if d != l.direction && d.length_squared() > 1e-8 {
            l.direction = d.normalize();
        }
    }
    if let Ok(mut l) = world.get::<&mut PointLight>(entity) {
        ui.label("point light (position above)");
        color(ui, "colour", &mut l.color);
        slider(ui, "intensity", &mut l.intensity, 0.0..=200.0);
        let mut infinite = l.range.is_infinite();
        ui.checkbox(&mut infinite, "infinite range");
        if infinite {
            l.range = f32::INFINITY;
        } else {
            if !l.range.is_finite() {
                l.range = 10.0;
            }
            slider(ui, "range", &mut l.range, 0.1..=100.0);
        }
    }
    if let Ok(mut l) = world.get::<&mut AmbientLight>(entity) {
        ui.label("ambient light");
        color(ui, "colour", &mut l.color);
        slider(ui, "intensity", &mut l.intensity, 0.0..=5.0);
    }
    if let Ok(mut m) = world.get::<&mut Material>(entity) {
        ui.label("material");
        color(ui, "base colour", &mut m.base_color);
        slider(ui, "ambient", &mut m.ambient, 0.0..=20.0);
        color(ui, "specular colour", &mut m.specular_color);
        slider(ui, "specular strength", &mut m.specular_strength, 0.0..=4.0);
        ui.add(
            egui::Slider::new(&mut m.shininess, 0.0..=512.0)
                .logarithmic(true)
                .text("shininess"),
        );
    }
    if let Ok(mut c) = world.get::<&mut Camera>(entity) {
        ui.label(format!(
            "camera {}×{}, order {}",
            c.size.x, c.size.y, c.order
        ));
        let mut fov = c.fov_y.to_degrees();
        if ui
            .add(egui::Slider::new(&mut fov, 5.0..=150.0).text("fov (°)"))
            .changed()
        {
            c.fov_y = fov.to_radians();
        }
        slider(ui, "exposure (stops)", &mut c.exposure, -8.0..=8.0);
        color(ui, "clear colour", &mut c.clear_color);
        ui.label(format!(
            "{} post effects (edit below)",
            c.post.effects.len()
        ));
    }
}

/// Every effect the "add" menu offers, with default parameters.
pub fn effect_catalogue() -> Vec<PostEffect> {
    vec![
        Exposure::default().into(),
        Tonemap::default().into(),
        ColorCorrection::default().into(),
        ColorGrade::new(Lut3d::identity(16)).into(),
        Greyscale::default().into(),
        Sepia::default().into(),
        Vignette::default().into(),
        FilmGrain::default().into(),
        EdgeDetect::default().into(),
        BoxBlur::default().into(),
        GaussianBlur::default().into(),
        Bloom::default().into(),
        DepthOfField::default().into(),
        MotionBlur::default().into(),
        Afterimage::default().into(),
    ]
}

enum StackEdit {
    Up(usize),
    Down(usize),
    Remove(usize),
    Add(PostEffect),
}

/// Applies one edit to a stack (the inspector's buttons).
fn apply(effects: &mut Vec<PostEffect>, edit: StackEdit) {
    match edit {
        StackEdit::Up(i) if i > 0 => effects.swap(i, i - 1),
        StackEdit::Down(i) if i + 1 < effects.len() => effects.swap(i, i + 1),
        StackEdit::Remove(i) if i < effects.len() => {
            effects.remove(i);
        }
        StackEdit::Add(e) => effects.push(e),
        _ => {}
    }
}

fn post_stack(ui: &mut Ui, effects: &mut Vec<PostEffect>) {
    let mut edit = None;
    for (i, effect) in effects.iter_mut().enumerate() {
        ui.push_id(i, |ui| {
            ui.horizontal(|ui| {
                let mut on = effect.enabled();
                if ui
                    .checkbox(&mut on, format!("{i}: {}", effect.name()))
                    .changed()
                {
                    effect.set_enabled(on);
                }
                if ui.small_button("▲").on_hover_text("move up").clicked() {
                    edit = Some(StackEdit::Up(i));
                }
                if ui.small_button("▼").on_hover_text("move down").clicked() {
                    edit = Some(StackEdit::Down(i));
                }
                if ui.small_button("✖").on_hover_text("remove").clicked() {
                    edit = Some(StackEdit::Remove(i));
                }
            });
            ui.indent("params", |ui| effect_params(ui, effect));
        });
    }
    egui::ComboBox::from_label("add effect")
        .selected_text("…")
        .show_ui(ui, |ui| {
            for effect in effect_catalogue() {
                if ui.selectable_label(false, effect.name()).clicked() {
                    edit = Some(StackEdit::Add(effect));
                }
            }
        });
    if let Some(edit) = edit {
        apply(effects, edit);
    }
}

fn effect_params(ui: &mut Ui, effect: &mut PostEffect) {
    match effect {
        PostEffect::Exposure(e) => slider(ui, "stops", &mut e.stops, -8.0..=8.0),
        PostEffect::Tonemap(e) => {
            egui::ComboBox::from_label("operator")
                .selected_text(format!("{:?}", e.operator))
                .show_ui(ui, |ui| {
                    for op in [
                        TonemapOperator::None,
                        TonemapOperator::Reinhard,
                        TonemapOperator::ReinhardExtended,
                        TonemapOperator::AcesFilmic,
                    ] {
                        ui.selectable_value(&mut e.operator, op, format!("{op:?}"));
                    }
                });
            slider(ui, "white", &mut e.white, 0.1..=20.0);
        }
        PostEffect::ColorCorrection(e) => {
            slider(ui, "brightness", &mut e.brightness, -1.0..=1.0);
            slider(ui, "contrast", &mut e.contrast, 0.0..=3.0);
            slider(ui, "saturation", &mut e.saturation, 0.0..=3.0);
            slider(
                ui,
                "hue",
                &mut e.hue,
                -std::f32::consts::PI..=std::f32::consts::PI,
            );
        }
        PostEffect::ColorGrade(e) => slider(ui, "strength", &mut e.strength, 0.0..=1.0),
        PostEffect::Greyscale(e) => slider(ui, "amount", &mut e.amount, 0.0..=1.0),
        PostEffect::Sepia(e) => slider(ui, "amount", &mut e.amount, 0.0..=1.0),
        PostEffect::ColorReplace(e) => {
            color(ui, "source", &mut e.source);
            color(ui, "replacement", &mut e.replacement);
            slider(ui, "tolerance", &mut e.tolerance, 0.0..=1.0);
            slider(ui, "softness", &mut e.softness, 0.0..=1.0);
        }
        PostEffect::Vignette(e) => {
            slider(ui, "intensity", &mut e.intensity, 0.0..=1.0);
            slider(ui, "radius", &mut e.radius, 0.0..=1.5);
            slider(ui, "softness", &mut e.softness, 0.0..=1.0);
        }
        PostEffect::FilmGrain(e) => slider(ui, "intensity", &mut e.intensity, 0.0..=1.0),
        PostEffect::Custom(e) => {
            ui.label(format!("custom fn {}", e.function));
            vec4(ui, &mut e.params);
        }
        PostEffect::EdgeDetect(e) => {
            slider(ui, "threshold", &mut e.threshold, 0.0..=2.0);
            color(ui, "colour", &mut e.color);
            ui.checkbox(&mut e.use_depth, "use depth");
            slider(ui, "depth threshold", &mut e.depth_threshold, 0.0..=1.0);
        }
        PostEffect::BoxBlur(e) => {
            ui.add(egui::Slider::new(&mut e.radius, 0..=16).text("radius"));
        }
        PostEffect::GaussianBlur(e) => {
            slider(ui, "sigma", &mut e.sigma, 0.1..=16.0);
            slider(ui, "extent (σ)", &mut e.extent, 1.0..=4.0);
            ui.add(egui::Slider::new(&mut e.repeat, 1..=4).text("repeat"));
        }
        PostEffect::Bloom(e) => {
            slider(ui, "threshold", &mut e.threshold, 0.0..=8.0);
            slider(ui, "knee", &mut e.knee, 0.0..=1.0);
            slider(ui, "intensity", &mut e.intensity, 0.0..=2.0);
            ui.add(egui::Slider::new(&mut e.levels, 1..=8).text("levels"));
            slider(ui, "sigma", &mut e.sigma, 0.5..=4.0);
        }
        PostEffect::DepthOfField(e) => {
            slider(ui, "focus distance", &mut e.focus_distance, 0.1..=100.0);
            slider(ui, "aperture", &mut e.aperture, 0.0..=1.0);
            slider(ui, "max radius", &mut e.max_radius, 1.0..=32.0);
            ui.add(egui::Slider::new(&mut e.samples, 4..=64).text("samples"));
        }
        PostEffect::MotionBlur(e) => {
            slider(ui, "shutter angle", &mut e.shutter_angle, 0.0..=1.0);
            ui.add(egui::Slider::new(&mut e.samples, 2..=32).text("samples"));
            slider(ui, "max radius", &mut e.max_radius, 1.0..=64.0);
        }
        PostEffect::Afterimage(e) => slider(ui, "persistence", &mut e.persistence, 0.0..=0.99),
    }
}

fn vec4(ui: &mut Ui, v: &mut glam::Vec4) {
    ui.horizontal(|ui| {
        ui.label("params");
        let mut a = v.to_array();
        for c in &mut a {
            ui.add(egui::DragValue::new(c).speed(0.01));
        }
        *v = glam::Vec4::from(a);
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stack_edits() {
        let mut fx: Vec<PostEffect> = vec![Bloom::default().into(), Vignette::default().into()];
        apply(&mut fx, StackEdit::Down(0));
        assert_eq!(fx[0].name(), "vignette");
        apply(&mut fx, StackEdit::Up(1));
        assert_eq!(fx[0].name(), "bloom");
        apply(&mut fx, StackEdit::Up(0));
        assert_eq!(fx[0].name(), "bloom");
        apply(&mut fx, StackEdit::Add(Sepia::default().into()));
        apply(&mut fx, StackEdit::Remove(0));
        let names: Vec<_> = fx.iter().map(|e| e.name()).collect();
        assert_eq!(names, ["vignette", "sepia"]);
    }

    #[test]
    fn inspector_draws_headless() {
        // The whole UI runs against a world without a window (egui needs no GPU to lay out).
        let mut world = World::new();
        world.spawn((Transform::IDENTITY, DirectionalLight::default()));
        world.spawn((Transform::IDENTITY, PointLight::default()));
        world.spawn((
            Transform::IDENTITY,
            Mesh::new(glint_scene::MeshData::cube()),
            Material::default(),
        ));
        let mut cam = Camera::default();
        cam.post.effects = effect_catalogue();
        let cam = world.spawn((cam, Transform::IDENTITY));
        let mut inspector = Inspector {
            visible: true,
            camera: Some(cam),
            ..Default::default()
        };
        inspector.record(FrameStats {
            cpu_ms: Some(2.0),
            gpu_ms: None,
        });
        let mut time = Time::default();
        let ctx = egui::Context::default();
        for _ in 0..2 {
            let mut out = ctx.run_ui(Default::default(), |ui| {
                inspector.ui(ui.ctx(), &mut world, &mut time, "test", &[]);
            });
            assert!(!out.shapes.is_empty());
            out.textures_delta.clear();
        }
        assert_eq!(component_names(&world, cam), ["Transform", "Camera"]);
    }
}
