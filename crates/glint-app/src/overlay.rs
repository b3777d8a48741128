//! The screen the app shows: every camera's output at its rectangle, then the egui UI over them.
//!
//! One code path for the window and for headless runs: the window draws into its surface, a
//! headless run into an offscreen texture of the same kind that it then reads back. Only the
//! input differs — egui-winit's events in the window, [`headless_input`] offscreen — so a
//! headless frame with the inspector open shows what the window would.

use glam::UVec2;
use glint_render::readback::read_texture;
use glint_render::{GpuContext, RenderError};

use crate::blit::Blit;

/// The egui step of one frame's UI on a headless screen: the UI clock advances by this much per
/// frame, whatever the simulation's step (a paused simulation still animates its UI).
pub const HEADLESS_UI_DT: f64 = 1.0 / 60.0;

/// Draws the screen: camera outputs (the blit) and the UI (egui), into any colour target of
/// one format.
pub(crate) struct Overlay {
    egui_ctx: egui::Context,
    egui: egui_wgpu::Renderer,
    blit: Blit,
}

impl Overlay {
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        let egui_ctx = egui::Context::default();
        egui_ctx.set_fonts(ui_fonts());
        // One look everywhere: not the desktop's theme, which a headless run does not have.
        egui_ctx.set_theme(egui::ThemePreference::Dark);
        Self {
            egui_ctx,
            egui: egui_wgpu::Renderer::new(device, format, egui_wgpu::RendererOptions::default()),
            blit: Blit::new(device, format),
        }
    }

    /// An overlay for headless frames: without UI animations, so that every frame shows the UI
    /// settled (a window fully faded in, a section fully open), whatever the frame count.
    pub fn headless(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        let overlay = Self::new(device, format);
        overlay
            .egui_ctx
            .all_styles_mut(|style| style.animation_time = 0.0);
        overlay
    }

    /// The UI's context (the window's egui-winit state shares it).
    pub fn egui_ctx(&self) -> &egui::Context {
        &self.egui_ctx
    }

    /// Lays out one frame of UI from `input`.
    pub fn run_ui(&self, input: egui::RawInput, ui: impl FnMut(&mut egui::Ui)) -> egui::FullOutput {
        self.egui_ctx.run_ui(input, ui)
    }

    /// Draws `sources` (camera outputs at their origins, over black) into `target`, then the
    /// UI's shapes over them, and submits the work. The UI's texture deltas are applied (and
    /// freed textures released) whether or not it has shapes.
    pub fn draw(
        &mut self,
        gpu: &GpuContext,
        target: &wgpu::TextureView,
        screen: UVec2,
        sources: &[(&wgpu::Texture, UVec2)],
        ui: Option<egui::FullOutput>,
    ) {
        let (device, queue) = (&gpu.device, &gpu.queue);
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("glint-app screen"),
        });
        self.blit
            .draw(device, &mut encoder, target, screen, sources);
        let mut commands = Vec::new();
        let mut free = Default::default();
        if let Some(mut output) = ui {
            let jobs = self
                .egui_ctx
                .tessellate(std::mem::take(&mut output.shapes), output.pixels_per_point);
            let descriptor = egui_wgpu::ScreenDescriptor {
                size_in_pixels: [screen.x, screen.y],
                pixels_per_point: output.pixels_per_point,
            };
            for (id, deltas) in &output.textures_delta.set {
                for delta in deltas {
                    self.egui.update_texture(device, queue, *id, delta);
                }
            }
            commands = self
                .egui
                .update_buffers(device, queue, &mut encoder, &jobs, &descriptor);
            let pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("glint-app egui"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: target,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Load,
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            self.egui
                .render(&mut pass.forget_lifetime(), &jobs, &descriptor);
            free = std::mem::take(&mut output.textures_delta.free);
            output.textures_delta.clear();
        }
        commands.push(encoder.finish());
        queue.submit(commands);
        for id in free {
            self.egui.free_texture(&id);
        }
    }
}

/// egui's bundled fonts, with Hack (its monospace font, already loaded) behind Ubuntu-Light in
/// the proportional family too: Ubuntu-Light has no ▲ ▼ and few symbols, Hack has them.
pub fn ui_fonts() -> egui::FontDefinitions {
    let mut fonts = egui::FontDefinitions::default();
    fonts
        .families
        .entry(egui::FontFamily::Proportional)
        .or_default()
        .push("Hack".to_owned());
    fonts
}

/// egui's input for a headless frame: the whole screen at one point per pixel, focused, no
/// events, and a clock that advances [`HEADLESS_UI_DT`] per frame, so the UI of frame N is the
/// same on every run.
pub fn headless_input(screen: UVec2, frame: u64, max_texture_side: usize) -> egui::RawInput {
    egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(screen.x as f32, screen.y as f32),
        )),
        max_texture_side: Some(max_texture_side),
        time: Some(frame as f64 * HEADLESS_UI_DT),
        predicted_dt: HEADLESS_UI_DT as f32,
        focused: true,
        ..Default::default()
    }
}

/// An offscreen stand-in for the window's surface: a colour texture holding sRGB-encoded bytes
/// that the overlay draws into, read back as the headless frame.
pub(crate) struct OffscreenScreen {
    texture: wgpu::Texture,
    view: wgpu::TextureView,
}

impl OffscreenScreen {
    /// Not an sRGB format: egui blends in gamma space, as on the window's surface (the blit
    /// encodes the camera outputs to sRGB itself).
    pub const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

    pub fn new(device: &wgpu::Device, size: UVec2) -> Self {
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("glint-app offscreen screen"),
            size: wgpu::Extent3d {
                width: size.x.max(1),
                height: size.y.max(1),
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: Self::FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = texture.create_view(&Default::default());
        Self { texture, view }
    }

    pub fn size(&self) -> UVec2 {
        UVec2::new(self.texture.width(), self.texture.height())
    }

    pub fn view(&self) -> &wgpu::TextureView {
        &self.view
    }

    /// The last picture drawn, as sRGB RGBA8.
    pub fn read(&self, gpu: &GpuContext) -> Result<image::RgbaImage, RenderError> {
        let bytes = read_texture(&gpu.device, &gpu.queue, &self.texture)?;
        image::RgbaImage::from_raw(self.texture.width(), self.texture.height(), bytes)
            .ok_or_else(|| RenderError::Readback("offscreen screen size mismatch".into()))
    }
}
