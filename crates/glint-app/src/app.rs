//! The app: world + systems + fixed step + renderer, in a window or headless.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use glam::{UVec2, Vec2};
use glint_render::context::{WindowSystem, backend_choices, instance_for};
use glint_render::{Frame, GpuContext, RenderError, Renderer};
use glint_scene::{Time, step, sync_previous_transforms};
use hecs::World;
use image::RgbaImage;
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::{ElementState, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{KeyCode, PhysicalKey};
use winit::raw_window_handle::{HasDisplayHandle, RawDisplayHandle};
use winit::window::{Window, WindowId};

use crate::headless::RenderSchedule;
use crate::input::Input;
use crate::inspector::{FrameStats, Inspector};
use crate::options::Options;
use crate::overlay::{OffscreenScreen, Overlay, headless_input};
use crate::screen::{composite, fit_cameras, placements, shown_cameras};
use crate::wall_clock::WallClock;

/// A system: runs once per fixed step with the world, the clock and this step's input.
pub type System = Box<dyn FnMut(&mut World, &Time, &Input)>;
/// A deterministic input script: called before each step with the frame about to be simulated.
pub type InputScript = Box<dyn FnMut(u64, &mut Input)>;
/// A test hook, called in the window after each presented frame (`frames` presented so far)
/// and, while the window is minimised, about every 50 ms (so it can restore it).
pub type WindowHook = Box<dyn FnMut(&Window, u64)>;
/// Settings applied to the renderer once it is opened, in the window or headless.
pub type RendererSetup = Box<dyn FnMut(&mut Renderer)>;
/// A game's on-screen UI (a HUD): called once per drawn frame, after the steps, with egui's
/// context, the world and the clock. What it lays out is drawn over the camera outputs, after
/// their post stacks (tonemapping, anti-aliasing), in the window and in headless frames alike.
pub type UiSystem = Box<dyn FnMut(&egui::Context, &mut World, &Time)>;

/// Keys the app itself handles in the window.
pub const INSPECTOR_KEY: KeyCode = KeyCode::F1;
/// Toggles vsync (the surface's present mode) in the window.
pub const VSYNC_KEY: KeyCode = KeyCode::F2;
/// Saves the next frame without the UI to `glint-FRAME.png` (six-digit frame number).
pub const CAPTURE_KEY: KeyCode = KeyCode::F12;

/// Everything the app reports instead of panicking.
pub enum AppError {
    /// The renderer failed.
    Render(RenderError),
    /// The window, event loop or surface failed.
    Window(String),
    /// An image file could not be written (encoding or I/O).
    Image(image::ImageError),
    /// A file or folder could not be written.
    Io(PathBuf, std::io::Error),
    /// A sequence shard could not be set up or written (see [`crate::shard`]).
    Shard(String),
}

impl std::fmt::Display for AppError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Render(e) => write!(f, "{e}"),
            Self::Window(e) => write!(f, "window: {e}"),
            Self::Image(e) => write!(f, "image: {e}"),
            Self::Io(path, e) => write!(f, "{}: {e}", path.display()),
            Self::Shard(e) => write!(f, "{e}"),
        }
    }
}

/// Where a sequence writes: the folder, the first step written, and the frames written so far
/// (frame number → file, SHA-256).
type SequenceOut<'a> = (
    &'a std::path::Path,
    u64,
    &'a mut std::collections::BTreeMap<u64, (String, String)>,
);

/// As [`std::fmt::Display`]: a `main` that returns the error prints it as the user reads it.
impl std::fmt::Debug for AppError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Display::fmt(self, f)
    }
}

impl std::error::Error for AppError {}

impl From<RenderError> for AppError {
    fn from(e: RenderError) -> Self {
        Self::Render(e)
    }
}

impl From<image::ImageError> for AppError {
    fn from(e: image::ImageError) -> Self {
        Self::Image(e)
    }
}

/// A world, its systems and clock. The window and headless runs share everything but the
/// surface: the same systems, the same fixed step ([`Time`]), the same [`Renderer`] and the same
/// composite of camera outputs ([`crate::ScreenRect`]).
pub struct App {
    /// The ECS world the systems update and the renderer draws.
    pub world: World,
    /// The fixed-step simulation clock.
    pub time: Time,
    /// Input for the next step, from the window or the input script.
    pub input: Input,
    /// The options (command-line flags) the app runs with.
    pub options: Options,
    /// The egui inspector's state (toggled with F1).
    pub inspector: Inspector,
    /// The window title.
    pub title: String,
    /// Whether the game's UI ([`App::with_ui`]) is drawn (default on). The inspector has its own
    /// switch; pictures of the scene alone (F12, `--out` of a window run) never show either.
    pub ui_visible: bool,
    systems: Vec<System>,
    ui_systems: Vec<UiSystem>,
    script: Option<InputScript>,
    window_hook: Option<WindowHook>,
    renderer_setup: Option<RendererSetup>,
    /// Frames rendered so far.
    frames_rendered: u64,
    /// Where headless frames with the UI are drawn (made on the first such frame).
    headless_screen: Option<HeadlessScreen>,
    /// The frame's snapshot, kept so that its allocations are reused.
    scene: glint_scene::RenderScene,
}

/// The offscreen screen of headless runs with the UI, on one renderer's device.
struct HeadlessScreen {
    device: wgpu::Device,
    overlay: Overlay,
    target: OffscreenScreen,
    /// The frame the UI was last drawn on.
    last_ui_frame: Option<u64>,
}

impl App {
    /// An app on `world` with default options, the default clock (a 1/60 s step) and no
    /// systems.
    pub fn new(mut world: World) -> Self {
        sync_previous_transforms(&mut world);
        Self {
            world,
            time: Time::default(),
            input: Input::default(),
            options: Options::default(),
            inspector: Inspector::default(),
            title: "Glint".into(),
            ui_visible: true,
            systems: Vec::new(),
            ui_systems: Vec::new(),
            script: None,
            window_hook: None,
            renderer_setup: None,
            frames_rendered: 0,
            headless_screen: None,
            scene: Default::default(),
        }
    }

    /// Takes the standard flags; `--inspector` opens the inspector from the first frame.
    pub fn with_options(mut self, options: Options) -> Self {
        self.inspector.visible |= options.inspector;
        self.options = options;
        self
    }

    /// Sets the window title (default "Glint").
    pub fn with_title(mut self, title: impl Into<String>) -> Self {
        self.title = title.into();
        self
    }

    /// Adds a system; systems run in the order added, once per fixed step.
    pub fn add_system(mut self, system: impl FnMut(&mut World, &Time, &Input) + 'static) -> Self {
        self.systems.push(Box::new(system));
        self
    }

    /// Adds a UI system: the game's HUD, menus and messages, laid out with egui each frame the
    /// app draws (see [`UiSystem`]). UI systems run in the order added, before the inspector.
    ///
    /// ```no_run
    /// # use glint_app::{App, egui};
    /// # let world = hecs::World::new();
    /// let app = App::new(world).with_ui(|ctx, world, time| {
    ///     egui::Area::new(egui::Id::unique("frame"))
    ///         .anchor(egui::Align2::LEFT_TOP, [16.0, 16.0])
    ///         .show(ctx, |ui| ui.label(format!("frame {}, {} entities", time.frame, world.len())));
    /// });
    /// ```
    pub fn with_ui(mut self, ui: impl FnMut(&egui::Context, &mut World, &Time) + 'static) -> Self {
        self.ui_systems.push(Box::new(ui));
        self
    }

    /// Whether a frame draws any UI: the game's (when it has some and shows it) or the
    /// inspector.
    pub fn draws_ui(&self) -> bool {
        self.inspector.visible || (self.ui_visible && !self.ui_systems.is_empty())
    }

    /// Drives input from a script (called before every step, in the window too).
    pub fn with_input_script(mut self, script: impl FnMut(u64, &mut Input) + 'static) -> Self {
        self.script = Some(Box::new(script));
        self
    }

    /// A hook on the real window (tests: resize, minimise).
    pub fn with_window_hook(mut self, hook: impl FnMut(&Window, u64) + 'static) -> Self {
        self.window_hook = Some(Box::new(hook));
        self
    }

    /// Sets the renderer up once it is opened (in the window and headless): e.g. its light
    /// clusters ([`Renderer::set_light_clusters`]).
    pub fn with_renderer_setup(mut self, setup: impl FnMut(&mut Renderer) + 'static) -> Self {
        self.renderer_setup = Some(Box::new(setup));
        self
    }

    /// Frames rendered so far.
    pub fn frames_rendered(&self) -> u64 {
        self.frames_rendered
    }

    /// One fixed simulation step: script, systems, then the step's input edges are cleared.
    pub fn step(&mut self) {
        if let Some(script) = &mut self.script {
            script(self.time.frame + 1, &mut self.input);
        }
        let systems = &mut self.systems;
        let input = &self.input;
        step(&mut self.world, &mut self.time, |world, time| {
            for system in systems.iter_mut() {
                system(world, time, input);
            }
        });
        self.input.end_step();
    }

    /// Sizes the cameras to a `screen`-sized window and renders every camera.
    pub fn render(
        &mut self,
        renderer: &mut Renderer,
        screen: UVec2,
    ) -> Result<Vec<Frame>, RenderError> {
        fit_cameras(&mut self.world, screen);
        glint_scene::extract_into(&self.world, &self.time, &mut self.scene);
        let shown = shown_cameras(&self.world, screen);
        self.scene.cameras.retain(|c| shown.contains(&c.entity));
        let frames = renderer.render(&self.scene)?;
        self.frames_rendered += 1;
        Ok(frames)
    }

    /// Runs `frames` fixed steps offscreen at `options.size` and returns the final frame: every
    /// shown camera composited at its screen rectangle, after the post stacks, and with the
    /// game's UI ([`App::with_ui`]) and the inspector over them when they are visible (drawn as the window draws it, see
    /// [`crate::overlay`]). Only the frames the result depends on are rendered (see
    /// [`crate::headless`]); with `options.sequence`, every frame is rendered and written there.
    pub fn run_headless(&mut self, frames: u64) -> Result<RgbaImage, AppError> {
        let mut renderer = Renderer::headless()?;
        if let Some(setup) = &mut self.renderer_setup {
            setup(&mut renderer);
        }
        self.run_headless_on(&mut renderer, frames)
    }

    /// [`App::run_headless`] on a renderer you opened.
    pub fn run_headless_on(
        &mut self,
        renderer: &mut Renderer,
        frames: u64,
    ) -> Result<RgbaImage, AppError> {
        let steps = frames.max(1);
        if let Some(dir) = self.options.sequence.clone() {
            return self.run_sequence(renderer, steps, &dir);
        }
        // The inspector's statistics read every frame.
        let schedule = if self.inspector.visible {
            RenderSchedule::every(steps)
        } else {
            RenderSchedule::last_of(&self.world, self.time.dt(), steps)
        };
        self.run_schedule(renderer, schedule)
    }

    /// A sequence of `steps` frames into `dir`, or with `options.shard` its shard's range
    /// (after the warm-up its first frame needs), then the manifest (see [`crate::shard`]).
    fn run_sequence(
        &mut self,
        renderer: &mut Renderer,
        steps: u64,
        dir: &std::path::Path,
    ) -> Result<RgbaImage, AppError> {
        let shard = match &self.options.shard {
            Some(spec) => spec
                .resolve(|name| std::env::var(name).ok())
                .map_err(AppError::Shard)?,
            None => crate::shard::Shard {
                index: 0,
                count: 1,
                source: "a whole run".into(),
            },
        };
        let range = shard.range(steps);
        let history = crate::headless::history_frames(&self.world, self.time.dt());
        if self.options.shard.is_some() {
            println!(
                "shard {}/{} (index from {}): frames {}..={} of {steps}",
                shard.index,
                shard.count,
                shard.source,
                range.start + 1,
                range.end,
            );
        }
        // A history effect's state depends on every frame before (its warm-up is near-exact
        // only, see `PostStack::history_frames`): a shard then renders from the first frame,
        // and writes exactly the bytes of a whole run. Without one it starts at its range.
        let first_rendered = if history > 0 || self.inspector.visible {
            0
        } else {
            range.start
        };
        if self.options.shard.is_some() && first_rendered < range.start {
            println!(
                "  rendering the {} frames before them too (a history effect reads them)",
                range.start - first_rendered
            );
        }
        let schedule = RenderSchedule {
            steps: range.end,
            first_rendered,
        };
        std::fs::create_dir_all(dir).map_err(|e| AppError::Io(dir.to_path_buf(), e))?;
        let mut written = std::collections::BTreeMap::new();
        let last =
            self.run_schedule_writing(renderer, schedule, Some((dir, range.start, &mut written)));
        let last = match last {
            Err(AppError::Render(RenderError::NoCamera)) if range.is_empty() => {
                RgbaImage::new(self.options.size.0, self.options.size.1)
            }
            other => other?,
        };
        let info = renderer.context().adapter.get_info();
        let mut args: Vec<String> = Vec::new();
        let mut skip = false;
        // The settings every shard shares: not where it writes, nor which shard it is.
        for arg in std::env::args().skip(1) {
            if std::mem::take(&mut skip) {
                continue;
            }
            let flag = arg.split('=').next().unwrap_or_default();
            if ["--shard", "--out", "--sequence"].contains(&flag) {
                skip = !arg.contains('=');
                continue;
            }
            args.push(arg);
        }
        let program = std::env::args()
            .next()
            .map(|p| {
                std::path::Path::new(&p)
                    .file_stem()
                    .map_or(p.clone(), |s| s.to_string_lossy().to_string())
            })
            .unwrap_or_default();
        let cx = crate::shard::ManifestContext {
            frames: steps,
            adapter: renderer.adapter_name(),
            driver: format!("{} {}", info.driver, info.driver_info),
            settings: serde_json::json!({
                "program": program,
                "args": args,
                "size": [self.options.size.0, self.options.size.1],
                "history_frames": history,
            }),
            written: &written,
        };
        let manifest = crate::shard::write_manifest(dir, &shard, &cx).map_err(AppError::Shard)?;
        log::info!("wrote {}", manifest.display());
        Ok(last)
    }

    /// Runs `schedule` and returns its last frame (see [`App::run_headless`]).
    pub fn run_schedule(
        &mut self,
        renderer: &mut Renderer,
        schedule: RenderSchedule,
    ) -> Result<RgbaImage, AppError> {
        self.run_schedule_writing(renderer, schedule, None)
    }

    /// [`App::run_schedule`], writing every frame from step `from` on into `dir` (and
    /// recording each in `written`: frame number → file, SHA-256).
    fn run_schedule_writing(
        &mut self,
        renderer: &mut Renderer,
        schedule: RenderSchedule,
        mut sequence: Option<SequenceOut<'_>>,
    ) -> Result<RgbaImage, AppError> {
        let screen = UVec2::new(self.options.size.0, self.options.size.1);
        let mut last = None;
        schedule.run(|i, render| {
            self.step();
            // Systems see the cameras sized as the window would size them, rendered or not.
            fit_cameras(&mut self.world, screen);
            if !render {
                return Ok(());
            }
            let frames = self.render(renderer, screen)?;
            self.inspector.record(FrameStats::of(&frames, None));
            let with_ui = self.draws_ui();
            if with_ui {
                self.draw_headless_screen(renderer, screen, &frames);
            }
            // Only written frames are read back.
            let writes = sequence.as_ref().is_some_and(|(_, from, _)| i >= *from);
            if !writes && i + 1 < schedule.steps {
                return Ok(());
            }
            let image = match &self.headless_screen {
                Some(drawn) if with_ui => drawn.target.read(renderer.context())?,
                _ => composite(renderer, &self.world, &frames, screen)?,
            };
            if let Some((dir, _, written)) = sequence.as_mut().filter(|_| writes) {
                let file = crate::shard::frame_file(self.time.frame);
                let sha = crate::shard::write_frame(&image, dir, &file).map_err(AppError::Shard)?;
                written.insert(self.time.frame, (file, sha));
            }
            last = Some(image);
            Ok::<_, AppError>(())
        })?;
        last.ok_or(AppError::Render(RenderError::NoCamera))
    }

    /// Lays out this frame's UI from `input` — the game's UI systems, then the inspector when it
    /// is visible, whose edits it applies — or none when nothing draws UI.
    fn run_ui(
        &mut self,
        overlay: &Overlay,
        input: egui::RawInput,
        adapter: &str,
        frames: &[Frame],
    ) -> Option<egui::FullOutput> {
        if !self.draws_ui() {
            return None;
        }
        let game_ui = self.ui_visible;
        let (inspector, world, time) = (&mut self.inspector, &mut self.world, &mut self.time);
        let ui_systems = &mut self.ui_systems;
        Some(overlay.run_ui(input, |ui| {
            let ctx = ui.ctx().clone();
            if game_ui {
                for system in ui_systems.iter_mut() {
                    system(&ctx, world, time);
                }
            }
            if inspector.visible {
                inspector.ui(&ctx, world, time, adapter, frames);
            }
        }))
    }

    /// Draws the screen of a headless frame (cameras, then the UI) into the offscreen target.
    fn draw_headless_screen(&mut self, renderer: &Renderer, screen: UVec2, frames: &[Frame]) {
        let gpu = renderer.context();
        let mut headless = match self.headless_screen.take() {
            Some(s) if s.device == gpu.device => s,
            _ => HeadlessScreen {
                device: gpu.device.clone(),
                overlay: Overlay::headless(&gpu.device, OffscreenScreen::FORMAT),
                target: OffscreenScreen::new(&gpu.device, screen),
                last_ui_frame: None,
            },
        };
        if headless.target.size() != screen {
            headless.target = OffscreenScreen::new(&gpu.device, screen);
        }
        // egui sizes a window that has just appeared in an invisible pass: run that pass first,
        // so that even the first frame with the UI shows it.
        let appeared = headless
            .last_ui_frame
            .is_none_or(|f| f + 1 != self.frames_rendered);
        let max_side = gpu.device.limits().max_texture_dimension_2d as usize;
        let adapter = renderer.adapter_name();
        let sources = screen_sources(renderer, &self.world, frames, screen);
        // The layout pass is drawn too (its texture uploads, such as the font atlas, count);
        // the real pass then draws over it. Headless input has no events, so neither edits.
        for pass in 0..if appeared { 2 } else { 1 } {
            let input = headless_input(screen, self.frames_rendered, max_side);
            let ui = self.run_ui(&headless.overlay, input, &adapter, frames);
            headless
                .overlay
                .draw(gpu, headless.target.view(), screen, &sources, ui);
            if appeared && pass == 0 && self.inspector.visible {
                self.inspector.replay_frame();
            }
        }
        headless.last_ui_frame = Some(self.frames_rendered);
        self.headless_screen = Some(headless);
    }

    /// Runs as the options say: headless, or in a window (falling back to headless, with a
    /// message, where no display or window can be had). With `--out`, the final frame is written
    /// there (headless always writes; default `frame.png`).
    pub fn run(mut self) -> Result<(), AppError> {
        let no_display =
            std::env::var_os("DISPLAY").is_none() && std::env::var_os("WAYLAND_DISPLAY").is_none();
        if !self.options.headless && cfg!(target_os = "linux") && no_display {
            eprintln!(
                "glint: no display (neither DISPLAY nor WAYLAND_DISPLAY is set); running headless."
            );
            self.options.headless = true;
        }
        if !self.options.headless {
            match self.run_window()? {
                WindowOutcome::Done => return Ok(()),
                WindowOutcome::NoWindow(why) => {
                    eprintln!("glint: no window ({why}); running headless.");
                }
            }
        }
        let frames = self.options.frames.unwrap_or(60);
        let image = self.run_headless(frames)?;
        let out = self
            .options
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from("frame.png"));
        image.save(&out)?;
        println!(
            "glint: wrote frame {} ({}×{}) to {}",
            self.time.frame,
            image.width(),
            image.height(),
            out.display()
        );
        Ok(())
    }

    fn run_window(&mut self) -> Result<WindowOutcome, AppError> {
        let mut builder = EventLoop::builder();
        #[cfg(any(target_os = "linux", target_os = "freebsd", target_os = "openbsd"))]
        {
            // Tests drive windows from test threads.
            use winit::platform::wayland::EventLoopBuilderExtWayland;
            use winit::platform::x11::EventLoopBuilderExtX11;
            EventLoopBuilderExtX11::with_any_thread(&mut builder, true);
            EventLoopBuilderExtWayland::with_any_thread(&mut builder, true);
        }
        let event_loop = match builder.build() {
            Ok(l) => l,
            Err(e) => return Ok(WindowOutcome::NoWindow(e.to_string())),
        };
        let mut runner = Runner {
            app: self,
            gfx: None,
            outcome: None,
            clock: WallClock::default(),
            capture: false,
        };
        if let Err(e) = event_loop.run_app(&mut runner) {
            return Err(AppError::Window(e.to_string()));
        }
        match runner.outcome.take() {
            Some(Err(e)) => Err(e),
            Some(Ok(outcome)) => Ok(outcome),
            None => Ok(WindowOutcome::Done),
        }
    }
}

/// Each rendered camera's output texture at its origin on a `screen`-sized screen.
fn screen_sources<'r>(
    renderer: &'r Renderer,
    world: &World,
    frames: &[Frame],
    screen: UVec2,
) -> Vec<(&'r wgpu::Texture, UVec2)> {
    placements(world, frames, screen)
        .into_iter()
        .filter_map(|(camera, origin)| Some((renderer.output_texture(camera).ok()?, origin)))
        .collect()
}

enum WindowOutcome {
    Done,
    NoWindow(String),
}

struct Gfx {
    window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    renderer: Renderer,
    overlay: Overlay,
    egui_state: egui_winit::State,
    vsync: bool,
    minimized: bool,
}

impl Gfx {
    fn new(event_loop: &ActiveEventLoop, app: &App) -> Result<Self, String> {
        let (w, h) = app.options.size;
        let attrs = Window::default_attributes()
            .with_title(app.title.clone())
            .with_inner_size(PhysicalSize::new(w, h));
        let window = Arc::new(
            event_loop
                .create_window(attrs)
                .map_err(|e| format!("creating the window: {e}"))?,
        );
        // The renderer's backend order (GL last), each with a surface of its own.
        let window_system = match event_loop.display_handle().map(|h| h.as_raw()) {
            Ok(RawDisplayHandle::Wayland(_)) => WindowSystem::Wayland,
            Ok(RawDisplayHandle::Xlib(_) | RawDisplayHandle::Xcb(_)) => WindowSystem::X11,
            _ => WindowSystem::Any,
        };
        let choices = backend_choices().map_err(|e| e.to_string())?;
        let mut found = None;
        let mut why = Vec::new();
        for backends in choices {
            let mut desc = wgpu::InstanceDescriptor::new_with_display_handle_from_env(Box::new(
                event_loop.owned_display_handle(),
            ));
            desc.backends = backends;
            let instance = instance_for(desc, window_system);
            let surface = match instance.create_surface(window.clone()) {
                Ok(surface) => surface,
                Err(e) => {
                    why.push(format!("{backends:?}: creating the surface: {e}"));
                    continue;
                }
            };
            let adapter =
                pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
                    power_preference: wgpu::PowerPreference::HighPerformance,
                    force_fallback_adapter: false,
                    compatible_surface: Some(&surface),
                    apply_limit_buckets: false,
                }));
            match adapter {
                Ok(adapter) => {
                    found = Some((instance, surface, adapter));
                    break;
                }
                Err(e) => why.push(format!("{backends:?}: {e}")),
            }
        }
        let (instance, surface, adapter) = found
            .ok_or_else(|| format!("no adapter can present to this window ({})", why.join("; ")))?;
        let ctx = GpuContext::from_adapter(instance, adapter).map_err(|e| e.to_string())?;
        let caps = surface.get_capabilities(&ctx.adapter);
        // A plain (not sRGB) 8-bit format where there is one: egui blends in gamma space, and
        // the blit encodes the camera outputs to sRGB itself.
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| {
                matches!(
                    f,
                    wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Rgba8Unorm
                )
            })
            .or_else(|| caps.formats.first().copied())
            .ok_or("the surface offers no format")?;
        let size = window.inner_size();
        let vsync = !app.options.no_vsync;
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode: present_mode(vsync),
            desired_maximum_frame_latency: 2,
            alpha_mode: caps
                .alpha_modes
                .first()
                .copied()
                .unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: vec![],
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        let minimized = size.width == 0 || size.height == 0;
        if !minimized {
            surface.configure(&ctx.device, &config);
        }
        let overlay = Overlay::new(&ctx.device, format);
        let max_side = ctx.device.limits().max_texture_dimension_2d as usize;
        let egui_state = egui_winit::State::new(
            overlay.egui_ctx().clone(),
            egui::ViewportId::ROOT,
            &*window,
            Some(window.scale_factor() as f32),
            None,
            Some(max_side),
        );
        let renderer = Renderer::new(ctx);
        println!(
            "glint: window {}×{} on {}",
            size.width,
            size.height,
            renderer.adapter_name()
        );
        Ok(Self {
            window,
            surface,
            config,
            renderer,
            overlay,
            egui_state,
            vsync,
            minimized,
        })
    }

    fn resize(&mut self, size: PhysicalSize<u32>) {
        self.minimized = size.width == 0 || size.height == 0;
        if self.minimized {
            return;
        }
        self.config.width = size.width;
        self.config.height = size.height;
        self.configure();
    }

    fn configure(&mut self) {
        let device = &self.renderer.context().device;
        self.surface.configure(device, &self.config);
    }

    fn set_vsync(&mut self, on: bool) {
        self.vsync = on;
        self.config.present_mode = present_mode(on);
        if !self.minimized {
            self.configure();
        }
        println!("glint: vsync {}", if on { "on" } else { "off" });
    }

    fn screen(&self) -> UVec2 {
        UVec2::new(self.config.width, self.config.height)
    }
}

fn present_mode(vsync: bool) -> wgpu::PresentMode {
    if vsync {
        wgpu::PresentMode::AutoVsync
    } else {
        wgpu::PresentMode::AutoNoVsync
    }
}

struct Runner<'a> {
    app: &'a mut App,
    gfx: Option<Gfx>,
    outcome: Option<Result<WindowOutcome, AppError>>,
    clock: WallClock,
    capture: bool,
}

impl Runner<'_> {
    fn fail(&mut self, event_loop: &ActiveEventLoop, error: AppError) {
        self.outcome = Some(Err(error));
        event_loop.exit();
    }

    /// Steps the simulation for the wall time since the last frame, renders, saves a capture if
    /// one is due, presents.
    fn frame(&mut self, event_loop: &ActiveEventLoop) {
        let Some(gfx) = self.gfx.as_mut() else {
            return;
        };
        if gfx.minimized || gfx.window.is_minimized() == Some(true) {
            return;
        }
        let app = &mut *self.app;
        let cpu_start = Instant::now();
        let steps = if app.options.frames.is_some() || app.time.dt() == 0.0 {
            // Scripted runs (and a paused clock) take exactly one step per frame, like headless.
            self.clock.steps(cpu_start, 0.0);
            1
        } else {
            self.clock.steps(cpu_start, app.time.dt())
        };
        for _ in 0..steps {
            app.step();
        }
        let screen = gfx.screen();
        let frames = match app.render(&mut gfx.renderer, screen) {
            Ok(frames) => frames,
            Err(RenderError::ZeroSize { .. }) => return,
            Err(e) => return self.fail(event_loop, e.into()),
        };
        let want_capture = std::mem::take(&mut self.capture);
        let last_scripted = app.options.frames == Some(app.frames_rendered);
        if (want_capture || last_scripted)
            && let Err(e) = save_capture(
                app,
                &gfx.renderer,
                &frames,
                screen,
                last_scripted && !want_capture,
            )
        {
            return self.fail(event_loop, e);
        }
        let surface_texture = match gfx.acquire() {
            Ok(texture) => texture,
            Err(e) => return self.fail(event_loop, e),
        };
        let cpu_ms = cpu_start.elapsed().as_secs_f64() * 1e3;
        app.inspector.record(FrameStats::of(&frames, Some(cpu_ms)));
        if let Some((surface_texture, suboptimal)) = surface_texture {
            gfx.present(app, &frames, surface_texture, suboptimal);
        }
        if let Some(hook) = &mut app.window_hook {
            hook(&gfx.window, app.frames_rendered);
        }
        if last_scripted {
            self.outcome = Some(Ok(WindowOutcome::Done));
            event_loop.exit();
        }
    }
}

/// Saves the scene as the window shows it without the UI: to `--out` at the end of a scripted
/// run, else (F12) to `glint-FRAME.png`.
fn save_capture(
    app: &App,
    renderer: &Renderer,
    frames: &[Frame],
    screen: UVec2,
    to_out: bool,
) -> Result<(), AppError> {
    let image = composite(renderer, &app.world, frames, screen)?;
    let path = if to_out {
        app.options
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from("frame.png"))
    } else {
        PathBuf::from(format!("glint-{:06}.png", app.time.frame))
    };
    image.save(&path)?;
    println!(
        "glint: saved frame {} to {}",
        app.time.frame,
        path.display()
    );
    Ok(())
}

impl Gfx {
    /// The surface's next texture (and whether it is suboptimal), or none this frame: a lost
    /// surface is made again, an outdated one reconfigured, a timeout or occlusion skipped.
    fn acquire(&mut self) -> Result<Option<(wgpu::SurfaceTexture, bool)>, AppError> {
        Ok(match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t) => Some((t, false)),
            wgpu::CurrentSurfaceTexture::Suboptimal(t) => Some((t, true)),
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => None,
            wgpu::CurrentSurfaceTexture::Outdated => {
                self.configure();
                None
            }
            wgpu::CurrentSurfaceTexture::Lost => {
                let ctx = self.renderer.context();
                self.surface = ctx
                    .instance
                    .create_surface(self.window.clone())
                    .map_err(|e| AppError::Window(e.to_string()))?;
                self.configure();
                None
            }
            wgpu::CurrentSurfaceTexture::Validation => {
                return Err(AppError::Window("surface validation error".into()));
            }
        })
    }

    /// Draws the screen (cameras, then the game's UI and the inspector when they show) into `texture` and presents.
    fn present(
        &mut self,
        app: &mut App,
        frames: &[Frame],
        texture: wgpu::SurfaceTexture,
        suboptimal: bool,
    ) {
        let screen = self.screen();
        let view = texture.texture.create_view(&Default::default());
        let input = app
            .draws_ui()
            .then(|| self.egui_state.take_egui_input(&self.window));
        let adapter = self.renderer.adapter_name();
        let mut ui = input.and_then(|input| app.run_ui(&self.overlay, input, &adapter, frames));
        if let Some(output) = &mut ui {
            let platform = std::mem::take(&mut output.platform_output);
            self.egui_state
                .handle_platform_output(&self.window, platform);
        }
        let sources = screen_sources(&self.renderer, &app.world, frames, screen);
        self.overlay
            .draw(self.renderer.context(), &view, screen, &sources, ui);
        self.window.pre_present_notify();
        self.renderer.context().queue.present(texture);
        if suboptimal {
            self.configure();
        }
    }
}

impl ApplicationHandler for Runner<'_> {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gfx.is_some() {
            return;
        }
        match Gfx::new(event_loop, self.app) {
            Ok(gfx) => {
                let mut gfx = gfx;
                if let Some(setup) = &mut self.app.renderer_setup {
                    setup(&mut gfx.renderer);
                }
                gfx.renderer.set_gpu_timing(self.app.inspector.visible);
                gfx.window.request_redraw();
                self.gfx = Some(gfx);
            }
            Err(why) => {
                self.outcome = Some(Ok(WindowOutcome::NoWindow(why)));
                event_loop.exit();
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(gfx) = self.gfx.as_mut() else {
            return;
        };
        let consumed = if self.app.draws_ui() {
            gfx.egui_state.on_window_event(&gfx.window, &event).consumed
        } else {
            false
        };
        let input = &mut self.app.input;
        match event {
            WindowEvent::CloseRequested => {
                self.outcome = Some(Ok(WindowOutcome::Done));
                event_loop.exit();
            }
            WindowEvent::Resized(size) => {
                gfx.resize(size);
                gfx.window.request_redraw();
            }
            WindowEvent::Focused(false) => input.release_all(),
            WindowEvent::KeyboardInput { event, .. } => {
                let PhysicalKey::Code(code) = event.physical_key else {
                    return;
                };
                if event.state == ElementState::Pressed {
                    if !event.repeat {
                        match code {
                            INSPECTOR_KEY => {
                                let inspector = &mut self.app.inspector;
                                inspector.visible = !inspector.visible;
                                gfx.renderer.set_gpu_timing(inspector.visible);
                                return;
                            }
                            VSYNC_KEY => {
                                let on = !gfx.vsync;
                                gfx.set_vsync(on);
                                return;
                            }
                            CAPTURE_KEY => {
                                self.capture = true;
                                return;
                            }
                            _ => {}
                        }
                    }
                    if !consumed {
                        input.press(code);
                    }
                } else {
                    input.release(code);
                }
            }
            WindowEvent::CursorMoved { position, .. } => {
                let p = Vec2::new(position.x as f32, position.y as f32);
                if let Some(old) = input.mouse_position {
                    input.mouse_delta += p - old;
                }
                input.mouse_position = Some(p);
            }
            WindowEvent::CursorLeft { .. } => input.mouse_position = None,
            WindowEvent::MouseInput { state, button, .. } => match state {
                ElementState::Pressed if !consumed => input.press_button(button),
                ElementState::Pressed => {}
                ElementState::Released => input.release_button(button),
            },
            WindowEvent::MouseWheel { delta, .. } if !consumed => {
                input.scroll += match delta {
                    MouseScrollDelta::LineDelta(_, y) => y,
                    MouseScrollDelta::PixelDelta(p) => p.y as f32 / 40.0,
                };
            }
            WindowEvent::RedrawRequested => self.frame(event_loop),
            _ => {}
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        let Some(gfx) = self.gfx.as_ref() else {
            return;
        };
        let minimized = gfx.minimized || gfx.window.is_minimized() == Some(true);
        if minimized {
            // Nothing to draw: sleep until an event (or the test hook's next tick).
            if let Some(hook) = &mut self.app.window_hook {
                hook(&gfx.window, self.app.frames_rendered);
                event_loop.set_control_flow(ControlFlow::WaitUntil(
                    Instant::now() + Duration::from_millis(50),
                ));
            } else {
                event_loop.set_control_flow(ControlFlow::Wait);
            }
            self.clock.pause();
        } else {
            event_loop.set_control_flow(ControlFlow::Poll);
            gfx.window.request_redraw();
        }
    }
}
