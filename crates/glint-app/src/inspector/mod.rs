//! The egui inspector (F1): frame times, adapter, frame plans, entities and their components,
//! lights, materials, cameras and the active camera's post stack.
//!
//! Widgets never write to the world while they draw: each change becomes an [`Edit`], and
//! [`apply`] carries the frame's edits out after the UI has run. Tests drive exactly what a click
//! does by calling [`apply`] with the same edit. [`Inspector::show_panels`] opens chosen panels
//! from code (headless frames, goldens, a user's shortcut).

mod effects;

use std::collections::VecDeque;

use egui::{Color32, Ui};
use glam::Vec3;
use glint_render::Frame;
use glint_scene::{
    AmbientLight, Camera, Children, DirectionalLight, Environment, GlobalTransform, LinearMotion,
    Material, Mesh, MorphWeights, Name, Orbit, Parent, PointLight, PostEffect, PreviousTransform,
    ShadowFilter, ShadowSettings, Spin, SpotLight, Teleported, Time, Transform, remove_parent,
    set_parent,
};

pub use effects::{Inspect, effect_catalogue, effect_params};
use hecs::{Entity, World};

use crate::controllers::{FlyController, OrbitController};
use crate::screen::ScreenRect;

/// CPU and GPU time of one frame, in milliseconds (None where unmeasured).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrameStats {
    /// CPU milliseconds of a window frame, from its start through acquiring the surface
    /// texture; None headless.
    pub cpu_ms: Option<f64>,
    /// GPU milliseconds, summed over the frame's timed passes; None without GPU timings.
    pub gpu_ms: Option<f64>,
}

impl FrameStats {
    /// The stats of one frame from its cameras' `frames` and the measured `cpu_ms`.
    pub fn of(frames: &[Frame], cpu_ms: Option<f64>) -> Self {
        let timed = frames.iter().any(|f| !f.timings.is_empty());
        Self {
            cpu_ms,
            gpu_ms: timed.then(|| frames.iter().map(Frame::gpu_ms).sum()),
        }
    }
}

const HISTORY: usize = 240;

/// The inspector's title, also its window's id.
pub const TITLE: &str = "Inspector (F1)";
/// Where the inspector's window opens, in points from the screen's top-left corner.
pub const DEFAULT_POS: [f32; 2] = [8.0, 8.0];
/// Its size when it opens, in points.
pub const DEFAULT_SIZE: [f32; 2] = [360.0, 520.0];

/// A collapsible part of the inspector, to open from code with [`Inspector::show_panels`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Panel {
    /// The frame plans: passes, targets with their sizes and bytes, pass timings.
    Plans,
    /// The list of entities.
    Entities,
    /// One entity's components (inside [`Panel::Entities`]).
    Entity(Entity),
    /// The selected camera's post stack.
    PostStack,
    /// The parameters of the effect at this index of the stack (inside [`Panel::PostStack`]).
    Effect(usize),
}

/// How deep the entity tree folds out; deeper children are counted, not listed.
const MAX_TREE_DEPTH: usize = 64;

/// Frames a [`Inspector::show_panels`] request holds the panels open: long enough for egui's
/// open animation to finish and the scroll to settle on the last panel asked for.
const REQUEST_FRAMES: u32 = 8;

#[derive(Clone, Debug)]
struct PanelRequest {
    open: Vec<Panel>,
    frames_left: u32,
}

/// Inspector state: whether it shows, the frame-time history, the selected camera and any panel
/// request from code.
#[derive(Debug, Default)]
pub struct Inspector {
    /// Whether the inspector shows (toggled with F1).
    pub visible: bool,
    /// Stats of the last 240 frames recorded, oldest first.
    pub history: VecDeque<FrameStats>,
    /// The camera whose post stack is shown (the first rendered camera when unset or gone).
    pub camera: Option<Entity>,
    /// Hide what differs between runs and machines (the adapter's name, CPU and GPU times and
    /// their graph), so a frame with the inspector open is the same everywhere: goldens.
    pub hide_measurements: bool,
    request: Option<PanelRequest>,
    /// Where each entity's row header was drawn last frame (what a drag can land on).
    row_headers: Vec<(Entity, egui::Rect)>,
}

/// What an entity row carries while it is dragged onto another row (its new parent) or onto the
/// entity list's root zone.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct DraggedEntity(Entity);

impl Inspector {
    /// Appends one frame's stats to `history`, dropping the oldest beyond 240.
    pub fn record(&mut self, stats: FrameStats) {
        if self.history.len() == HISTORY {
            self.history.pop_front();
        }
        self.history.push_back(stats);
    }

    /// Opens exactly `panels` (every other collapsible part closes) for the next frames and
    /// scrolls to the last one. Panels inside others need their parents listed too, e.g.
    /// `[Panel::Entities, Panel::Entity(light)]`.
    pub fn show_panels(&mut self, panels: impl IntoIterator<Item = Panel>) {
        self.request = Some(PanelRequest {
            open: panels.into_iter().collect(),
            frames_left: REQUEST_FRAMES,
        });
    }

    /// Gives back the frame a layout-only pass took from a panel request (a headless screen
    /// lays a newly shown window out twice on its first frame).
    pub(crate) fn replay_frame(&mut self) {
        if let Some(request) = &mut self.request {
            request.frames_left += 1;
        }
    }

    /// What the current request says of `panel`: open, closed, or nothing (the user decides).
    fn wanted(&self, panel: Panel) -> Option<bool> {
        self.request.as_ref().map(|r| r.open.contains(&panel))
    }

    /// Whether the current request scrolls to `panel`.
    fn focus(&self, panel: Panel) -> bool {
        self.request
            .as_ref()
            .is_some_and(|r| r.open.last() == Some(&panel))
    }

    /// Draws the inspector for this frame, then applies the edits its widgets made.
    pub fn ui(
        &mut self,
        ctx: &egui::Context,
        world: &mut World,
        time: &mut Time,
        adapter: &str,
        frames: &[Frame],
    ) {
        let mut edits = Vec::new();
        if self.camera.is_none_or(|c| !world.contains(c)) {
            self.camera = frames.first().map(|f| f.camera);
        }
        egui::Window::new(TITLE)
            .default_pos(DEFAULT_POS)
            .default_size(DEFAULT_SIZE)
            .show(ctx, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    self.frame_section(ui, time, adapter);
                    self.section(ui, "Frame plans", Panel::Plans, false, |ui, me| {
                        plans(ui, frames, me.hide_measurements)
                    });
                    self.section(ui, "Entities", Panel::Entities, true, |ui, me| {
                        me.entities(ui, world, &mut edits)
                    });
                    self.section(ui, "Post stack", Panel::PostStack, true, |ui, me| {
                        me.post_section(ui, world, frames, &mut edits)
                    });
                });
            });
        // A new parent's `Children` (which the tree draws from) are kept by propagation: run
        // it now, so the tree and the transforms are right on the next frame whether or not
        // the clock steps (a paused or headless world).
        let reparented = edits.iter().any(|e| matches!(e, Edit::Parent(..)));
        for edit in edits {
            apply(world, edit);
        }
        if reparented {
            glint_scene::propagate_transforms(world);
        }
        if let Some(request) = &mut self.request {
            request.frames_left = request.frames_left.saturating_sub(1);
            if request.frames_left == 0 {
                self.request = None;
            }
        }
    }

    /// A collapsing section that follows panel requests.
    fn section(
        &mut self,
        ui: &mut Ui,
        title: &str,
        panel: Panel,
        default_open: bool,
        body: impl FnOnce(&mut Ui, &mut Self),
    ) {
        let response = egui::CollapsingHeader::new(title)
            .default_open(default_open)
            .open(self.wanted(panel))
            .show(ui, |ui| body(ui, self));
        if self.focus(panel) {
            response
                .header_response
                .scroll_to_me(Some(egui::Align::Min));
        }
    }

    fn frame_section(&mut self, ui: &mut Ui, time: &mut Time, adapter: &str) {
        let hide = self.hide_measurements;
        ui.label(format!(
            "adapter: {}",
            if hide { "(hidden)" } else { adapter }
        ));
        let last = self.history.back().copied().unwrap_or_default();
        let (cpu, gpu) = if hide {
            (None, None)
        } else {
            (last.cpu_ms, last.gpu_ms)
        };
        ui.label(format!(
            "frame {}  t = {:.2} s   CPU {}   GPU {}",
            time.frame,
            time.seconds(),
            fmt_ms(cpu),
            fmt_ms(gpu)
        ));
        let mut paused = time.is_paused();
        if ui.checkbox(&mut paused, "pause simulation").changed() {
            time.set_step(if paused { 0.0 } else { 1.0 / 60.0 });
        }
        let (rect, _) =
            ui.allocate_exact_size(egui::vec2(ui.available_width(), 60.0), egui::Sense::hover());
        let painter = ui.painter_at(rect);
        painter.rect_filled(rect, 2.0, Color32::from_gray(24));
        let history: Vec<FrameStats> = if hide {
            Vec::new()
        } else {
            self.history.iter().copied().collect()
        };
        let max = history
            .iter()
            .flat_map(|s| [s.cpu_ms, s.gpu_ms])
            .flatten()
            .fold(1.0f64, f64::max);
        let n = HISTORY as f32;
        for (pick, color) in [
            (0usize, Color32::from_rgb(90, 200, 255)),
            (1, Color32::from_rgb(255, 170, 60)),
        ] {
            let points: Vec<egui::Pos2> = history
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
        // A headless run times nothing (its frames must be byte-identical from run to run):
        // say so rather than show an empty graph that looks broken.
        let measured = history
            .iter()
            .any(|s| s.cpu_ms.is_some() || s.gpu_ms.is_some());
        if !hide && !measured {
            painter.text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                "not timed: a headless run's frames stay byte-identical",
                egui::FontId::proportional(12.0),
                Color32::from_gray(150),
            );
        }
        ui.label(format!(
            "graph: CPU (blue), GPU (orange), top = {max:.1} ms"
        ));
    }

    /// The entities as a tree: roots in world order, each child folded under its parent.
    fn entities(&mut self, ui: &mut Ui, world: &World, edits: &mut Vec<Edit>) {
        let roots: Vec<Entity> = world
            .iter()
            .filter(|e| !e.has::<Parent>())
            .map(|e| e.entity())
            .collect();
        self.row_headers.clear();
        ui.label(format!("{} entities", world.len()))
            .on_hover_text("drag an entity's row onto another to make it its child");
        // While a row is dragged: a zone that makes it a root. Shown only then, so the list
        // looks the same at rest.
        if egui::DragAndDrop::has_payload_of_type::<DraggedEntity>(ui.ctx()) {
            let (_, dropped) =
                ui.dnd_drop_zone::<DraggedEntity, _>(egui::Frame::group(ui.style()), |ui| {
                    ui.label("drop here: no parent (a root)");
                });
            if let Some(dropped) = dropped {
                edits.push(Edit::Parent(dropped.0, None));
            }
        }
        for entity in roots {
            self.entity_row(ui, world, entity, edits, 0);
        }
    }

    /// One entity's header (its name where it has one, else its id) with its components and
    /// its children folded out below; folded rows cost nothing, so any tree shows.
    fn entity_row(
        &mut self,
        ui: &mut Ui,
        world: &World,
        entity: Entity,
        edits: &mut Vec<Edit>,
        depth: usize,
    ) {
        let names = component_names(world, entity);
        let label = match world.get::<&Name>(entity) {
            Ok(name) => format!("{} ({entity:?})", name.0),
            Err(_) => format!("{entity:?}"),
        };
        let children: Vec<Entity> = world
            .get::<&Children>(entity)
            .map(|c| c.as_slice().to_vec())
            .unwrap_or_default();
        let panel = Panel::Entity(entity);
        let response = egui::CollapsingHeader::new(format!("{label}: {}", names.join(", ")))
            .id_salt(entity)
            .open(self.wanted(panel))
            .show(ui, |ui| {
                edit_entity(ui, world, entity, edits);
                if depth >= MAX_TREE_DEPTH && !children.is_empty() {
                    ui.label(format!(
                        "{} children (deeper than {MAX_TREE_DEPTH} levels)",
                        children.len()
                    ));
                    return;
                }
                for child in children {
                    self.entity_row(ui, world, child, edits, depth + 1);
                }
            });
        let header = &response.header_response;
        if self.focus(panel) {
            header.scroll_to_me(Some(egui::Align::Min));
        }
        self.row_headers.push((entity, header.rect));
        drag_to_reparent(ui, header, entity, &label, edits);
    }

    fn post_section(
        &mut self,
        ui: &mut Ui,
        world: &World,
        frames: &[Frame],
        edits: &mut Vec<Edit>,
    ) {
        ui.horizontal(|ui| {
            ui.label("camera");
            for frame in frames {
                let name = format!("{:?}", frame.camera);
                ui.selectable_value(&mut self.camera, Some(frame.camera), name);
            }
        });
        let Some(camera) = self.camera else {
            return;
        };
        let Ok(cam) = world.get::<&Camera>(camera) else {
            return;
        };
        for (i, effect) in cam.post.effects.iter().enumerate() {
            ui.push_id(i, |ui| self.effect_row(ui, camera, i, effect, edits));
        }
        egui::ComboBox::from_label("add effect")
            .selected_text("…")
            .show_ui(ui, |ui| {
                for effect in effect_catalogue() {
                    if ui.selectable_label(false, effect.name()).clicked() {
                        edits.push(Edit::Stack(camera, StackEdit::Add(effect)));
                    }
                }
            });
    }

    /// One effect of the stack: on/off, move, remove; its parameters fold out below.
    fn effect_row(
        &self,
        ui: &mut Ui,
        camera: Entity,
        index: usize,
        effect: &PostEffect,
        edits: &mut Vec<Edit>,
    ) {
        let panel = Panel::Effect(index);
        let id = ui.make_persistent_id("effect");
        let mut state =
            egui::collapsing_header::CollapsingState::load_with_default_open(ui.ctx(), id, false);
        if let Some(open) = self.wanted(panel) {
            state.set_open(open);
        }
        let stack = |edit| Edit::Stack(camera, edit);
        let header = state.show_header(ui, |ui| {
            let mut on = effect.enabled();
            if ui
                .checkbox(&mut on, format!("{index}: {}", effect.name()))
                .changed()
            {
                edits.push(stack(StackEdit::SetEnabled(index, on)));
            }
            if ui.small_button("▲").on_hover_text("move up").clicked() && index > 0 {
                edits.push(stack(StackEdit::Move {
                    from: index,
                    to: index - 1,
                }));
            }
            if ui.small_button("▼").on_hover_text("move down").clicked() {
                edits.push(stack(StackEdit::Move {
                    from: index,
                    to: index + 1,
                }));
            }
            if ui.small_button("×").on_hover_text("remove").clicked() {
                edits.push(stack(StackEdit::Remove(index)));
            }
        });
        let (_, header, _) = header.body(|ui| {
            let mut edited = effect.clone();
            effect_params(ui, &mut edited);
            if edited != *effect {
                edits.push(stack(StackEdit::Set(index, edited)));
            }
        });
        if self.focus(panel) {
            header.response.scroll_to_me(Some(egui::Align::Min));
        }
    }
}

/// One change the inspector makes to the world: the value a widget left a component with.
#[derive(Clone, Debug, PartialEq)]
pub enum Edit {
    /// Sets the entity's `Transform`.
    Transform(Entity, Transform),
    /// Sets the entity's `DirectionalLight`.
    DirectionalLight(Entity, DirectionalLight),
    /// Sets the entity's `PointLight`.
    PointLight(Entity, PointLight),
    /// Sets the entity's `SpotLight`.
    SpotLight(Entity, SpotLight),
    /// Sets the entity's `Environment` (its intensity, rotation and skybox; the map is kept).
    Environment(Entity, Box<Environment>),
    /// Sets the entity's `AmbientLight`.
    AmbientLight(Entity, AmbientLight),
    /// Sets the entity's `Material`.
    Material(Entity, Box<Material>),
    /// Sets the entity's `MorphWeights` (this frame's; last frame's stay, so the change blurs).
    MorphWeights(Entity, MorphWeights),
    /// The camera's own settings (its post stack is edited with [`Edit::Stack`]).
    Camera(Entity, CameraSettings),
    /// A change to a camera's post stack.
    Stack(Entity, StackEdit),
    /// Re-parents the entity (`None`: makes it a root); a link that would close a cycle is
    /// refused.
    Parent(Entity, Option<Entity>),
}

/// The settings of a [`Camera`] the inspector edits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraSettings {
    /// Vertical field of view in radians.
    pub fov_y: f32,
    /// Exposure in stops.
    pub exposure: f32,
    /// Linear RGB the camera's HDR target is cleared to.
    pub clear_color: Vec3,
    /// MSAA samples per pixel: 1, 2 or 4.
    pub msaa: u32,
    /// Ambient occlusion (`None`: off).
    pub ambient_occlusion: Option<glint_scene::AmbientOcclusion>,
}

impl CameraSettings {
    /// The current settings of `camera`.
    pub fn of(camera: &Camera) -> Self {
        Self {
            fov_y: camera.fov_y,
            exposure: camera.exposure,
            clear_color: camera.clear_color,
            msaa: camera.msaa_samples(),
            ambient_occlusion: camera.ambient_occlusion,
        }
    }
}

/// The anti-aliasing filter at the end of a camera's stack (beside its MSAA, a camera setting):
/// the inspector switches between them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AaFilter {
    /// None of FXAA, SMAA or TAA is on.
    None,
    /// FXAA.
    Fxaa,
    /// SMAA 1×.
    Smaa,
    /// TAA, which leads the stack (on the HDR colour) where FXAA and SMAA end it.
    Taa,
}

impl AaFilter {
    /// Every filter, in the inspector's order.
    pub const ALL: [AaFilter; 4] = [Self::None, Self::Fxaa, Self::Smaa, Self::Taa];

    /// Its name in the inspector.
    pub fn name(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::Fxaa => "FXAA",
            Self::Smaa => "SMAA",
            Self::Taa => "TAA",
        }
    }

    /// The filter `effects` run, and its index: the last enabled FXAA, SMAA or TAA.
    pub fn of(effects: &[PostEffect]) -> (Self, Option<usize>) {
        effects
            .iter()
            .enumerate()
            .rev()
            .filter(|(_, e)| e.enabled())
            .find_map(|(i, e)| match e {
                PostEffect::Fxaa(_) => Some((Self::Fxaa, Some(i))),
                PostEffect::Smaa(_) => Some((Self::Smaa, Some(i))),
                PostEffect::Taa(_) => Some((Self::Taa, Some(i))),
                _ => None,
            })
            .unwrap_or((Self::None, None))
    }

    /// The edits that make `effects` run `to` instead of what they run: the filter replaced in
    /// place (at its defaults) where the two sit at the same end of the stack, else removed and
    /// the new one added where it goes (FXAA and SMAA at the end, TAA at the front); none where
    /// it already runs.
    pub fn switch(effects: &[PostEffect], to: Self) -> Vec<StackEdit> {
        let (now, at) = Self::of(effects);
        if now == to {
            return Vec::new();
        }
        let effect: Option<PostEffect> = match to {
            Self::None => None,
            Self::Fxaa => Some(glint_scene::post::Fxaa::default().into()),
            Self::Smaa => Some(glint_scene::post::Smaa::default().into()),
            Self::Taa => Some(glint_scene::post::Taa::default().into()),
        };
        let leads = |f: Self| f == Self::Taa;
        match (at, effect) {
            (Some(i), Some(e)) if leads(now) == leads(to) => vec![StackEdit::Set(i, e)],
            (at, e) => at
                .map(StackEdit::Remove)
                .into_iter()
                .chain(e.map(|e| match leads(to) {
                    true => StackEdit::Insert(0, e),
                    false => StackEdit::Add(e),
                }))
                .collect(),
        }
    }
}

/// A change to a post stack, by effect index.
#[derive(Clone, Debug, PartialEq)]
pub enum StackEdit {
    /// Turns the effect at this index on or off.
    SetEnabled(usize, bool),
    /// Moves the effect at `from` to `to` (the effects between shift by one).
    Move {
        /// Index of the effect to move.
        from: usize,
        /// Its index afterwards.
        to: usize,
    },
    /// Removes the effect at this index.
    Remove(usize),
    /// Appends an effect to the end of the stack.
    Add(PostEffect),
    /// Inserts an effect at this index (the effects from it on shift by one).
    Insert(usize, PostEffect),
    /// New parameters for the effect at this index.
    Set(usize, PostEffect),
}

/// Carries out one edit. Returns false, changing nothing, where the entity, its component or the
/// effect index no longer exists.
pub fn apply(world: &mut World, edit: Edit) -> bool {
    fn set<T: hecs::Component>(world: &World, entity: Entity, value: T) -> bool {
        match world.get::<&mut T>(entity) {
            Ok(mut c) => {
                *c = value;
                true
            }
            Err(_) => false,
        }
    }
    match edit {
        Edit::Transform(e, v) => set(world, e, v),
        Edit::DirectionalLight(e, v) => set(world, e, v),
        Edit::PointLight(e, v) => set(world, e, v),
        Edit::SpotLight(e, v) => set(world, e, v),
        Edit::Environment(e, v) => set(world, e, *v),
        Edit::AmbientLight(e, v) => set(world, e, v),
        Edit::Material(e, v) => set(world, e, *v),
        Edit::MorphWeights(e, v) => set(world, e, v),
        Edit::Camera(e, v) => match world.get::<&mut Camera>(e) {
            Ok(mut c) => {
                c.fov_y = v.fov_y;
                c.exposure = v.exposure;
                c.clear_color = v.clear_color;
                c.msaa = v.msaa;
                c.ambient_occlusion = v.ambient_occlusion;
                true
            }
            Err(_) => false,
        },
        Edit::Stack(e, edit) => match world.get::<&mut Camera>(e) {
            Ok(mut c) => apply_to_stack(&mut c.post.effects, edit),
            Err(_) => false,
        },
        Edit::Parent(e, Some(parent)) => match set_parent(world, e, parent) {
            Ok(()) => true,
            Err(err) => {
                log::warn!("inspector: {err}");
                false
            }
        },
        Edit::Parent(e, None) => {
            let had = world.get::<&Parent>(e).is_ok();
            remove_parent(world, e);
            had
        }
    }
}

/// Applies one edit to a list of effects.
pub fn apply_to_stack(effects: &mut Vec<PostEffect>, edit: StackEdit) -> bool {
    let n = effects.len();
    match edit {
        StackEdit::SetEnabled(i, on) => match effects.get_mut(i) {
            Some(effect) => effect.set_enabled(on),
            None => return false,
        },
        StackEdit::Move { from, to } => {
            if from >= n || to >= n {
                return false;
            }
            let effect = effects.remove(from);
            effects.insert(to, effect);
        }
        StackEdit::Remove(i) => {
            if i >= n {
                return false;
            }
            effects.remove(i);
        }
        StackEdit::Add(effect) => effects.push(effect),
        StackEdit::Insert(i, effect) => {
            if i > n {
                return false;
            }
            effects.insert(i, effect);
        }
        StackEdit::Set(i, effect) => match effects.get_mut(i) {
            Some(slot) => *slot = effect,
            None => return false,
        },
    }
    true
}

fn fmt_ms(v: Option<f64>) -> String {
    v.map_or("–".into(), |v| format!("{v:.2} ms"))
}

fn plans(ui: &mut Ui, frames: &[Frame], hide_measurements: bool) {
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
        if !hide_measurements {
            for timing in &frame.timings {
                ui.label(format!("  {}: {:.3} ms GPU", timing.pass, timing.gpu_ms));
            }
        }
    }
}

/// Names of the components the inspector knows on `entity`.
pub fn component_names(world: &World, entity: Entity) -> Vec<&'static str> {
    let Ok(e) = world.entity(entity) else {
        return Vec::new();
    };
    let known: [(&str, bool); 22] = [
        ("Transform", e.has::<Transform>()),
        ("PreviousTransform", e.has::<PreviousTransform>()),
        ("GlobalTransform", e.has::<GlobalTransform>()),
        ("Parent", e.has::<Parent>()),
        ("Children", e.has::<Children>()),
        ("Name", e.has::<Name>()),
        ("Mesh", e.has::<Mesh>()),
        ("Material", e.has::<Material>()),
        ("MorphWeights", e.has::<MorphWeights>()),
        ("Camera", e.has::<Camera>()),
        ("DirectionalLight", e.has::<DirectionalLight>()),
        ("PointLight", e.has::<PointLight>()),
        ("SpotLight", e.has::<SpotLight>()),
        ("Environment", e.has::<Environment>()),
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
    // The header shows the name itself.
    names.retain(|n| *n != "Name");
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

/// Shows a copy of `entity`'s `T` in `widgets` and records an edit when they change it.
fn edit_copy<T: hecs::Component + Clone + PartialEq>(
    world: &World,
    entity: Entity,
    edits: &mut Vec<Edit>,
    widgets: impl FnOnce(&mut T),
    edit: impl FnOnce(T) -> Edit,
) {
    let Some(before) = world.get::<&T>(entity).ok().map(|c| (*c).clone()) else {
        return;
    };
    let mut after = before.clone();
    widgets(&mut after);
    if after != before {
        edits.push(edit(after));
    }
}

/// Drag and drop on an entity row's header: dragging it carries the entity, dropping another
/// entity on it makes this one that entity's parent (a cycle is refused when the edit applies,
/// as the parent field's is). The drag senses only drags, so a click still opens the row.
fn drag_to_reparent(
    ui: &mut Ui,
    header: &egui::Response,
    entity: Entity,
    label: &str,
    edits: &mut Vec<Edit>,
) {
    let drag = ui.interact(
        header.rect,
        egui::Id::unique(("drag entity", entity)),
        egui::Sense::drag(),
    );
    if drag.dragged() {
        egui::DragAndDrop::set_payload(ui.ctx(), DraggedEntity(entity));
        ui.ctx().set_cursor_icon(egui::CursorIcon::Grabbing);
        if let Some(pointer) = ui.ctx().pointer_interact_pos() {
            egui::Area::new(egui::Id::unique("dragged entity"))
                .order(egui::Order::Tooltip)
                .fixed_pos(pointer + egui::vec2(12.0, 4.0))
                .interactable(false)
                .show(ui.ctx(), |ui| {
                    egui::Frame::popup(ui.style()).show(ui, |ui| ui.label(label));
                });
        }
    }
    let offered = header
        .dnd_hover_payload::<DraggedEntity>()
        .filter(|d| d.0 != entity);
    if offered.is_some() {
        let stroke = ui.visuals().selection.stroke;
        ui.painter()
            .rect_stroke(header.rect, 2.0, stroke, egui::StrokeKind::Inside);
    }
    if let Some(dropped) = header.dnd_release_payload::<DraggedEntity>()
        && dropped.0 != entity
    {
        edits.push(Edit::Parent(dropped.0, Some(entity)));
    }
}

/// The entity's parent, chosen from the entities with a transform (named ones by name).
fn parent_field(ui: &mut Ui, world: &World, entity: Entity, edits: &mut Vec<Edit>) {
    let label = |e: Entity| match world.get::<&Name>(e) {
        Ok(name) => format!("{} ({e:?})", name.0),
        Err(_) => format!("{e:?}"),
    };
    let current = world.get::<&Parent>(entity).ok().map(|p| p.0);
    let mut chosen = current;
    egui::ComboBox::new(("parent", entity), "parent")
        .selected_text(current.map_or("none (a root)".to_string(), label))
        .show_ui(ui, |ui| {
            ui.selectable_value(&mut chosen, None, "none (a root)");
            let mut candidates = world.query::<(Entity, &Transform)>();
            for (e, _) in candidates.iter().filter(|(e, _)| *e != entity) {
                ui.selectable_value(&mut chosen, Some(e), label(e));
            }
        });
    if chosen != current {
        edits.push(Edit::Parent(entity, chosen));
    }
}

/// A light's shadows: on or off, and their settings while on.
fn shadow_settings(ui: &mut Ui, shadows: &mut Option<ShadowSettings>) {
    let mut on = shadows.is_some();
    ui.checkbox(&mut on, "casts shadows");
    if !on {
        *shadows = None;
        return;
    }
    let s = shadows.get_or_insert_with(ShadowSettings::default);
    egui::ComboBox::from_label("shadow map")
        .selected_text(format!("{}²", s.resolution))
        .show_ui(ui, |ui| {
            for r in [256, 512, 1024, 2048, 4096] {
                ui.selectable_value(&mut s.resolution, r, format!("{r}²"));
            }
        });
    ui.add(egui::Slider::new(&mut s.cascades, 1..=4).text("cascades"));
    egui::ComboBox::from_label("filter")
        .selected_text(format!("{:?}", s.filter))
        .show_ui(ui, |ui| {
            for f in [
                ShadowFilter::Hard,
                ShadowFilter::Pcf3x3,
                ShadowFilter::Poisson16,
            ] {
                ui.selectable_value(&mut s.filter, f, format!("{f:?}"));
            }
        });
    slider(ui, "depth bias (texels)", &mut s.depth_bias, 0.0..=8.0);
    slider(
        ui,
        "normal offset (texels)",
        &mut s.normal_offset,
        0.0..=8.0,
    );
    slider(ui, "shadow distance", &mut s.max_distance, 1.0..=500.0);
}

fn edit_entity(ui: &mut Ui, world: &World, entity: Entity, edits: &mut Vec<Edit>) {
    let in_tree = world.get::<&GlobalTransform>(entity).ok().map(|g| *g);
    if in_tree.is_some() {
        ui.label("local transform (relative to the parent)");
    }
    edit_copy(
        world,
        entity,
        edits,
        |t: &mut Transform| {
            vec3(ui, "position", &mut t.translation, 0.05);
            vec3(ui, "scale", &mut t.scale, 0.01);
        },
        |t| Edit::Transform(entity, t),
    );
    if let Some(global) = in_tree {
        let (scale, rotation, position) = global.matrix().to_scale_rotation_translation();
        let (y, x, z) = rotation.to_euler(glam::EulerRot::YXZ);
        ui.label(format!(
            "global: position ({:.3}, {:.3}, {:.3}), rotation YXZ ({:.1}°, {:.1}°, {:.1}°), \
             scale ({:.3}, {:.3}, {:.3}){}",
            position.x,
            position.y,
            position.z,
            y.to_degrees(),
            x.to_degrees(),
            z.to_degrees(),
            scale.x,
            scale.y,
            scale.z,
            if global.is_visible() {
                ""
            } else {
                ", hidden by an ancestor"
            }
        ));
    }
    if world.get::<&Transform>(entity).is_ok() {
        parent_field(ui, world, entity, edits);
    }
    edit_copy(
        world,
        entity,
        edits,
        |l: &mut DirectionalLight| {
            ui.label("directional light");
            color(ui, "colour", &mut l.color);
            slider(ui, "intensity", &mut l.intensity, 0.0..=20.0);
            let mut d = l.direction;
            vec3(ui, "direction", &mut d, 0.01);
            if d != l.direction && d.length_squared() > 1e-8 {
                l.direction = d.normalize();
            }
            shadow_settings(ui, &mut l.shadows);
        },
        |l| Edit::DirectionalLight(entity, l),
    );
    edit_copy(
        world,
        entity,
        edits,
        |l: &mut PointLight| {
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
            shadow_settings(ui, &mut l.shadows);
        },
        |l| Edit::PointLight(entity, l),
    );
    edit_copy(
        world,
        entity,
        edits,
        |l: &mut SpotLight| {
            ui.label("spot light (position and aim above: it shines along −Z)");
            color(ui, "colour", &mut l.color);
            slider(ui, "intensity", &mut l.intensity, 0.0..=200.0);
            slider(ui, "range", &mut l.range, 0.1..=100.0);
            let right = std::f32::consts::FRAC_PI_2;
            slider(ui, "outer angle (rad)", &mut l.outer_angle, 0.0..=right);
            let outer = l.outer_angle;
            slider(ui, "inner angle (rad)", &mut l.inner_angle, 0.0..=outer);
            shadow_settings(ui, &mut l.shadows);
        },
        |l| Edit::SpotLight(entity, l),
    );
    edit_copy(
        world,
        entity,
        edits,
        |e: &mut Environment| {
            ui.label(format!(
                "environment ({}×{} map)",
                e.map.width(),
                e.map.height()
            ));
            slider(ui, "intensity", &mut e.intensity, 0.0..=4.0);
            let turn = std::f32::consts::TAU;
            slider(ui, "rotation (rad)", &mut e.rotation, 0.0..=turn);
            ui.checkbox(&mut e.skybox, "skybox");
        },
        |e| Edit::Environment(entity, Box::new(e)),
    );
    edit_copy(
        world,
        entity,
        edits,
        |m: &mut MorphWeights| {
            ui.label(format!("morph weights ({} targets)", m.weights.len()));
            for (t, w) in m.weights.iter_mut().enumerate() {
                slider(ui, &format!("target {t}"), w, -1.0..=2.0);
            }
        },
        |m| Edit::MorphWeights(entity, m),
    );
    edit_copy(
        world,
        entity,
        edits,
        |l: &mut AmbientLight| {
            ui.label("ambient light");
            color(ui, "colour", &mut l.color);
            slider(ui, "intensity", &mut l.intensity, 0.0..=5.0);
        },
        |l| Edit::AmbientLight(entity, l),
    );
    edit_copy(
        world,
        entity,
        edits,
        |m: &mut Material| {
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
            color(ui, "emissive colour", &mut m.emissive);
            ui.add(
                egui::Slider::new(&mut m.emissive_strength, 0.0..=100.0)
                    .logarithmic(true)
                    .text("emissive strength"),
            );
        },
        |m| Edit::Material(entity, Box::new(m)),
    );
    let Ok(camera) = world.get::<&Camera>(entity) else {
        return;
    };
    ui.label(format!(
        "camera {}×{}, order {}",
        camera.size.x, camera.size.y, camera.order
    ));
    let before = CameraSettings::of(&camera);
    let mut view = before;
    let mut fov = view.fov_y.to_degrees();
    if ui
        .add(egui::Slider::new(&mut fov, 5.0..=150.0).text("fov (°)"))
        .changed()
    {
        view.fov_y = fov.to_radians();
    }
    slider(ui, "exposure (stops)", &mut view.exposure, -8.0..=8.0);
    color(ui, "clear colour", &mut view.clear_color);
    egui::ComboBox::from_label("MSAA")
        .selected_text(format!("{}×", view.msaa))
        .show_ui(ui, |ui| {
            for n in [1, 2, 4] {
                ui.selectable_value(&mut view.msaa, n, format!("{n}×"));
            }
        });
    let (filter, _) = AaFilter::of(&camera.post.effects);
    let mut wanted = filter;
    egui::ComboBox::from_label("anti-aliasing filter")
        .selected_text(wanted.name())
        .show_ui(ui, |ui| {
            for f in AaFilter::ALL {
                ui.selectable_value(&mut wanted, f, f.name());
            }
        });
    for edit in AaFilter::switch(&camera.post.effects, wanted) {
        edits.push(Edit::Stack(entity, edit));
    }
    ambient_occlusion_ui(ui, &mut view.ambient_occlusion);
    ui.label(format!(
        "{} post effects (edit below)",
        camera.post.effects.len()
    ));
    if view != before {
        edits.push(Edit::Camera(entity, view));
    }
}

/// A camera's ambient occlusion: on or off, and its radius, falloff and quality.
fn ambient_occlusion_ui(ui: &mut egui::Ui, ao: &mut Option<glint_scene::AmbientOcclusion>) {
    let mut on = ao.is_some();
    ui.checkbox(&mut on, "ambient occlusion");
    if on != ao.is_some() {
        *ao = on.then(glint_scene::AmbientOcclusion::default);
    }
    let Some(ao) = ao else {
        return;
    };
    slider(ui, "AO radius", &mut ao.radius, 0.0..=10.0);
    slider(ui, "AO falloff", &mut ao.falloff, 0.0..=1.0);
    ui.add(egui::Slider::new(&mut ao.slices, 1..=8).text("AO slices"));
    ui.add(egui::Slider::new(&mut ao.steps, 1..=32).text("AO steps per side"));
    ui.checkbox(&mut ao.half_resolution, "AO at half resolution");
}

#[cfg(test)]
mod tests {
    use super::*;
    use glint_scene::post::{Bloom, Fxaa, Greyscale, Sepia, Smaa, Tonemap, Vignette};

    #[test]
    fn the_anti_aliasing_filter_switches_in_place() {
        let mut effects: Vec<PostEffect> = vec![Tonemap::default().into()];
        assert_eq!(AaFilter::of(&effects), (AaFilter::None, None));
        assert!(AaFilter::switch(&effects, AaFilter::None).is_empty());
        // (filter, where it ends up, edits it takes)
        for (to, at, edits) in [
            (AaFilter::Smaa, 1, 1),
            (AaFilter::Fxaa, 1, 1),
            (AaFilter::Taa, 0, 2),
            (AaFilter::Smaa, 1, 2),
        ] {
            let switch = AaFilter::switch(&effects, to);
            assert_eq!(switch.len(), edits, "{switch:?}");
            for edit in switch {
                assert!(apply_to_stack(&mut effects, edit));
            }
            assert_eq!(AaFilter::of(&effects), (to, Some(at)));
            assert_eq!(effects.len(), 2, "{effects:?}");
        }
        effects.push(Greyscale::default().into());
        for edit in AaFilter::switch(&effects, AaFilter::None) {
            assert!(apply_to_stack(&mut effects, edit));
        }
        assert_eq!(AaFilter::of(&effects), (AaFilter::None, None));
        assert!(matches!(
            effects[..],
            [PostEffect::Tonemap(_), PostEffect::Greyscale(_)]
        ));
        // A disabled filter does not count; switching on adds one at the end (TAA at the front).
        effects.insert(
            1,
            Fxaa {
                enabled: false,
                ..Default::default()
            }
            .into(),
        );
        assert_eq!(AaFilter::of(&effects).0, AaFilter::None);
        let edit = AaFilter::switch(&effects, AaFilter::Smaa);
        assert_eq!(edit, vec![StackEdit::Add(Smaa::default().into())]);
        let edit = AaFilter::switch(&effects, AaFilter::Taa);
        assert_eq!(
            edit,
            vec![StackEdit::Insert(
                0,
                glint_scene::post::Taa::default().into()
            )]
        );
    }

    #[test]
    fn the_ui_fonts_have_every_symbol_the_inspector_draws() {
        let ctx = egui::Context::default();
        ctx.set_fonts(crate::overlay::ui_fonts());
        ctx.run_ui(Default::default(), |_| {})
            .textures_delta
            .clear();
        // Buttons, units and the frame plan's names (½, ¼, ⅛ levels; "640×360").
        let symbols = "▲▼×…–°σ½¼⅛";
        for family in [egui::FontFamily::Proportional, egui::FontFamily::Monospace] {
            let font = egui::FontId::new(14.0, family.clone());
            for c in symbols.chars() {
                let ok = ctx.fonts_mut(|f| f.has_glyph(&font, c));
                assert!(
                    ok,
                    "{c:?} is missing from {family:?}: it would draw as a box"
                );
            }
        }
    }

    #[test]
    fn stack_edits() {
        let mut fx: Vec<PostEffect> = vec![Bloom::default().into(), Vignette::default().into()];
        let names = |fx: &[PostEffect]| fx.iter().map(|e| e.name()).collect::<Vec<_>>();
        assert!(apply_to_stack(&mut fx, StackEdit::Move { from: 0, to: 1 }));
        assert_eq!(names(&fx), ["vignette", "bloom"]);
        assert!(!apply_to_stack(&mut fx, StackEdit::Move { from: 1, to: 2 }));
        assert!(apply_to_stack(&mut fx, StackEdit::SetEnabled(1, false)));
        assert!(!fx[1].enabled());
        apply_to_stack(&mut fx, StackEdit::Add(Sepia::default().into()));
        apply_to_stack(&mut fx, StackEdit::Remove(0));
        assert_eq!(names(&fx), ["bloom", "sepia"]);
        assert!(!apply_to_stack(&mut fx, StackEdit::Remove(2)));
        assert!(apply_to_stack(
            &mut fx,
            StackEdit::Set(1, Greyscale::default().into())
        ));
        assert_eq!(names(&fx), ["bloom", "greyscale"]);
    }

    #[test]
    fn the_add_menu_offers_every_kind_of_effect_once() {
        // The catalogue is generated from the effect list; this checks the generation.
        let names: Vec<&str> = effect_catalogue().iter().map(PostEffect::name).collect();
        assert_eq!(names, PostEffect::NAMES);
        assert!(effect_catalogue().iter().all(PostEffect::enabled));
    }

    #[test]
    fn edits_change_the_world_and_refuse_what_is_gone() {
        let mut world = World::new();
        let light = world.spawn((Transform::IDENTITY, PointLight::default()));
        let red = PointLight {
            color: Vec3::X,
            ..PointLight::default()
        };
        assert!(apply(&mut world, Edit::PointLight(light, red)));
        assert_eq!(*world.get::<&PointLight>(light).unwrap(), red);
        // The entity has no material, and a despawned entity has nothing.
        let m = Box::new(Material::default());
        assert!(!apply(&mut world, Edit::Material(light, m.clone())));
        let spot = world.spawn((Transform::IDENTITY, SpotLight::default()));
        let narrow = SpotLight {
            outer_angle: 0.2,
            inner_angle: 0.1,
            ..SpotLight::default()
        };
        assert!(apply(&mut world, Edit::SpotLight(spot, narrow)));
        assert_eq!(*world.get::<&SpotLight>(spot).unwrap(), narrow);
        let blob = world.spawn((Transform::IDENTITY, MorphWeights::new(vec![0.0, 0.0])));
        let bent = MorphWeights {
            weights: vec![0.5, -0.25],
            previous: vec![0.0, 0.0],
        };
        assert!(apply(&mut world, Edit::MorphWeights(blob, bent.clone())));
        assert_eq!(*world.get::<&MorphWeights>(blob).unwrap(), bent);
        world.despawn(light).unwrap();
        assert!(!apply(&mut world, Edit::PointLight(light, red)));
        // The camera's ambient occlusion goes through its view, on and off.
        let camera = world.spawn((Transform::IDENTITY, Camera::default()));
        let mut view = CameraSettings::of(&Camera::default());
        view.ambient_occlusion = Some(glint_scene::AmbientOcclusion::default().with_radius(2.5));
        assert!(apply(&mut world, Edit::Camera(camera, view)));
        let radius = world
            .get::<&Camera>(camera)
            .unwrap()
            .ambient_occlusion
            .map(|a| a.radius);
        assert_eq!(radius, Some(2.5));
        view.ambient_occlusion = None;
        assert!(apply(&mut world, Edit::Camera(camera, view)));
        assert!(
            world
                .get::<&Camera>(camera)
                .unwrap()
                .ambient_occlusion
                .is_none()
        );
    }

    #[test]
    fn inspector_lays_out_every_panel_without_a_window() {
        // The whole UI runs against a world without a window (egui needs no GPU to lay out).
        let mut world = World::new();
        world.spawn((Transform::IDENTITY, DirectionalLight::default()));
        let light = world.spawn((Transform::IDENTITY, PointLight::default()));
        world.spawn((Transform::IDENTITY, SpotLight::default()));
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
        inspector.show_panels([
            Panel::Entities,
            Panel::Entity(light),
            Panel::PostStack,
            Panel::Effect(3),
        ]);
        let mut time = Time::default();
        let ctx = egui::Context::default();
        for _ in 0..REQUEST_FRAMES + 1 {
            let mut out = ctx.run_ui(Default::default(), |ui| {
                inspector.ui(ui.ctx(), &mut world, &mut time, "test", &[]);
            });
            assert!(!out.shapes.is_empty());
            out.textures_delta.clear();
        }
        assert!(inspector.request.is_none(), "the request ends");
        assert_eq!(component_names(&world, cam), ["Transform", "Camera"]);
    }

    /// Where the text `label` was drawn in `shapes`, if anywhere.
    fn text_rect(shapes: &[egui::epaint::ClippedShape], label: &str) -> Option<egui::Rect> {
        fn find(shape: &egui::Shape, label: &str) -> Option<egui::Rect> {
            match shape {
                egui::Shape::Text(t) if t.galley.text() == label => {
                    Some(t.galley.rect.translate(t.pos.to_vec2()))
                }
                egui::Shape::Vec(shapes) => shapes.iter().find_map(|s| find(s, label)),
                _ => None,
            }
        }
        shapes.iter().find_map(|c| find(&c.shape, label))
    }

    /// The inspector over a world, run frame by frame on real egui input.
    struct UiHarness {
        ctx: egui::Context,
        inspector: Inspector,
        world: World,
        time: Time,
        frame: u64,
    }

    impl UiHarness {
        fn new(world: World) -> Self {
            let ctx = egui::Context::default();
            ctx.set_fonts(crate::overlay::ui_fonts());
            let inspector = Inspector {
                visible: true,
                ..Default::default()
            };
            let time = Time::default();
            Self {
                ctx,
                inspector,
                world,
                time,
                frame: 0,
            }
        }

        /// One frame with `events`; what it drew.
        fn run(&mut self, events: Vec<egui::Event>) -> Vec<egui::epaint::ClippedShape> {
            self.frame += 1;
            let input = egui::RawInput {
                events,
                ..crate::overlay::headless_input(glam::UVec2::new(800, 600), self.frame, 4096)
            };
            let (inspector, world, time) = (&mut self.inspector, &mut self.world, &mut self.time);
            let mut out = self.ctx.run_ui(input, |ui| {
                inspector.ui(ui.ctx(), world, time, "test", &[]);
            });
            out.textures_delta.clear();
            out.shapes
        }

        /// The centre of `entity`'s row header, as last drawn.
        fn header(&self, entity: Entity) -> egui::Pos2 {
            self.inspector
                .row_headers
                .iter()
                .find(|(row, _)| *row == entity)
                .map(|(_, rect)| rect.center())
                .unwrap_or_else(|| {
                    panic!(
                        "{entity:?}'s row is not drawn: {:?}",
                        self.inspector.row_headers
                    )
                })
        }

        /// Presses at `from`, moves past egui's drag threshold, then to where `target` says
        /// (given what the frame held during the drag drew) and releases there.
        fn drag(
            &mut self,
            from: egui::Pos2,
            target: impl Fn(&[egui::epaint::ClippedShape], &Self) -> egui::Pos2,
        ) {
            let button = |pos, pressed| egui::Event::PointerButton {
                pos,
                button: egui::PointerButton::Primary,
                pressed,
                modifiers: egui::Modifiers::NONE,
            };
            self.run(vec![egui::Event::PointerMoved(from)]);
            self.run(vec![button(from, true)]);
            let mut shapes = Vec::new();
            for step in 1..=4 {
                let p = from + egui::vec2(0.0, 3.0 * step as f32);
                shapes = self.run(vec![egui::Event::PointerMoved(p)]);
            }
            let to = target(&shapes, self);
            self.run(vec![egui::Event::PointerMoved(to)]);
            self.run(vec![egui::Event::PointerMoved(to)]);
            self.run(vec![button(to, false)]);
            self.run(vec![]);
        }

        fn parent(&self, entity: Entity) -> Option<Entity> {
            self.world.get::<&Parent>(entity).map(|p| p.0).ok()
        }
    }

    #[test]
    fn dragging_a_row_onto_another_reparents_and_refuses_a_cycle() {
        // Real pointer events through the real rows: press on one header, move, release on
        // another; the edit then goes through `apply` as the parent field's does.
        let mut world = World::new();
        let a = world.spawn((Name::new("a"), Transform::IDENTITY));
        let b = world.spawn((Name::new("b"), Transform::IDENTITY));
        let mut ui = UiHarness::new(world);
        ui.inspector.show_panels([Panel::Entities]);
        for _ in 0..3 {
            ui.run(vec![]);
        }
        // a onto b: b is a's parent now.
        ui.drag(ui.header(a), |_, ui| ui.header(b));
        assert_eq!(ui.parent(a), Some(b));
        // b onto a (its child, shown with b's row open): a cycle, refused.
        ui.inspector
            .show_panels([Panel::Entities, Panel::Entity(b)]);
        for _ in 0..3 {
            ui.run(vec![]);
        }
        ui.drag(ui.header(b), |_, ui| ui.header(a));
        assert_eq!(ui.parent(b), None, "b stays a root");
        assert_eq!(ui.parent(a), Some(b));
        // a onto the root zone, which shows only while a row is dragged: a root again.
        const ROOT_ZONE: &str = "drop here: no parent (a root)";
        ui.drag(ui.header(a), |shapes, _| {
            text_rect(shapes, ROOT_ZONE)
                .expect("the root zone shows during a drag")
                .center()
        });
        assert_eq!(ui.parent(a), None, "a is a root");
        assert!(text_rect(&ui.run(vec![]), ROOT_ZONE).is_none());
    }

    #[test]
    fn a_click_on_an_effect_goes_through_an_edit_into_the_world() {
        // Real egui input (pointer events), the real widgets, the real edit path.
        let mut world = World::new();
        let mut cam = Camera::default();
        cam.post.effects = vec![Bloom::default().into(), Vignette::default().into()];
        let cam = world.spawn((cam, Transform::IDENTITY));
        let mut inspector = Inspector {
            visible: true,
            camera: Some(cam),
            ..Default::default()
        };
        inspector.show_panels([Panel::PostStack]);
        let mut time = Time::default();
        let ctx = egui::Context::default();
        ctx.set_fonts(crate::overlay::ui_fonts());
        let mut frame = |events: Vec<egui::Event>, n: u64| {
            let input = egui::RawInput {
                events,
                ..crate::overlay::headless_input(glam::UVec2::new(800, 600), n, 4096)
            };
            let mut out = ctx.run_ui(input, |ui| {
                inspector.ui(ui.ctx(), &mut world, &mut time, "test", &[]);
            });
            out.textures_delta.clear();
            (
                out.shapes,
                world.get::<&Camera>(cam).unwrap().post.effects[1].enabled(),
            )
        };
        let mut shapes = Vec::new();
        for n in 0..4 {
            shapes = frame(vec![], n).0;
        }
        let at = text_rect(&shapes, "1: vignette")
            .expect("the post stack lists the vignette")
            .center();
        let button = |pressed| egui::Event::PointerButton {
            pos: at,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        };
        assert!(frame(vec![egui::Event::PointerMoved(at)], 4).1);
        assert!(
            frame(vec![button(true)], 5).1,
            "a press alone changes nothing"
        );
        let (_, enabled) = frame(vec![button(false)], 6);
        assert!(
            !enabled,
            "clicking the vignette's checkbox did not disable it"
        );
        assert!(world.get::<&Camera>(cam).unwrap().post.effects[0].enabled());
    }
}
