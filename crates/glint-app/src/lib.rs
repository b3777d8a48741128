//! Glint's app layer: one loop for the window and for headless runs.
//!
//! - [`App`]: a world, systems `FnMut(&mut World, &Time, &Input)`, the fixed simulation step and
//!   the renderer. [`App::run`] opens a winit window (or falls back to headless without a
//!   display); [`App::run_headless`] renders offscreen, exactly one step per frame, rendering
//!   only the frames the written image depends on ([`headless`]).
//! - [`App::with_ui`]: the game's own UI (a HUD, menus, messages) with egui, drawn over the
//!   camera outputs in the window and in headless frames.
//! - [`Input`]: keys (pressed / just pressed / just released), mouse position, delta, buttons
//!   and scroll, passed to every system.
//! - [`Options`]: the standard example flags (`--headless --frames N --size WxH --out FILE`).
//! - [`controllers`]: [`OrbitController`] and [`FlyController`] camera components and systems.
//! - [`inspector`]: the egui inspector (F1), its [`inspector::Edit`]s and panels.
//! - [`overlay`]: the screen — camera outputs, then the UI — drawn by one path in the window and
//!   headless.
//! - [`ScreenRect`]: where a camera appears in the window / the captured frame.
//! - [`demos`]: the arena game and the split-screen scene used by the examples and tests.
#![warn(missing_docs)]

pub mod app;
mod blit;
pub mod controllers;
pub mod demos;
pub mod headless;
pub mod input;
pub mod inspector;
pub mod options;
pub mod overlay;
pub mod screen;
pub mod shard;
mod wall_clock;

pub use app::{App, AppError, UiSystem, WindowHook};
pub use controllers::{FlyController, OrbitController, camera_controllers};
pub use headless::RenderSchedule;
pub use input::{Input, MouseButton};
pub use options::{Options, parse_size};
pub use screen::{ScreenRect, composite, shown_cameras};
pub use winit::keyboard::KeyCode;
pub use {egui, winit};
