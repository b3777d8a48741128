//! The arena's HUD: score and health while playing, and a card over the arena for the start
//! screen, the game over and the win. Laid out with egui by [`hud`], a UI system
//! ([`crate::App::with_ui`]), so the window and headless frames show the same thing.
//!
//! Everything is sized from the screen's height ([`hud_scale`]: a 720-pixel screen is the design
//! size). egui rasterises glyphs at their pixel size and snaps them to pixels: text stays crisp
//! at any scale.

use egui::{Align2, Color32, CornerRadius, FontId, Id, Margin, RichText, Stroke, Vec2};
use glint_scene::Time;
use hecs::World;

use super::{Arena, GameState, MAX_HEALTH, WIN_SCORE, state};

/// The HUD's colours: the projectiles' orange, the health pips' red, and panels that let the
/// arena show through.
const ACCENT: Color32 = Color32::from_rgb(255, 140, 40);
const HEALTH: Color32 = Color32::from_rgb(255, 64, 56);
const LOST_HEALTH: Color32 = Color32::from_rgb(90, 40, 40);
const TEXT: Color32 = Color32::from_rgb(236, 238, 244);
const DIM: Color32 = Color32::from_rgb(160, 166, 182);
const PANEL: Color32 = Color32::from_rgba_premultiplied(8, 10, 16, 190);

/// Frames per blink of the start screen's prompt (on for two thirds of them).
const BLINK_FRAMES: u64 = 60;

/// The arena's UI system: draws the HUD for the game's state (nothing without an [`Arena`]).
pub fn hud(ctx: &egui::Context, world: &mut World, time: &Time) {
    let Some(arena) = state(world) else {
        return;
    };
    let scale = hud_scale(ctx.content_rect().height());
    match arena.state {
        GameState::Ready => {
            let prompt_on = time.frame % BLINK_FRAMES < BLINK_FRAMES * 2 / 3;
            card(
                ctx,
                scale,
                "ARENA",
                ACCENT,
                &[
                    "Dodge the glowing shots: each one that flies past scores a point.".into(),
                    format!("{WIN_SCORE} points win. {MAX_HEALTH} hits and it is over."),
                    "WASD or the arrow keys move.".into(),
                ],
                prompt_on.then_some("Press Enter to start"),
            );
        }
        GameState::Playing => status(ctx, scale, &arena),
        GameState::Lost => {
            status(ctx, scale, &arena);
            card(
                ctx,
                scale,
                "GAME OVER",
                HEALTH,
                &[format!("You scored {} of {WIN_SCORE} points.", arena.score)],
                Some("R restarts"),
            );
        }
        GameState::Won => {
            status(ctx, scale, &arena);
            let hits = match arena.hits {
                0 => "without a single hit".to_string(),
                1 => "taking 1 hit".to_string(),
                n => format!("taking {n} hits"),
            };
            card(
                ctx,
                scale,
                "YOU WIN!",
                ACCENT,
                &[format!("{} points, {hits}.", arena.score)],
                Some("R plays again"),
            );
        }
    }
}

/// The HUD's size for a screen `height` pixels tall, 1 at 720. From 360 up to 540 it stays at
/// three quarters, so that small windows keep readable text (the smallest, the captions, at
/// 10 px); below 360 the whole HUD shrinks with the screen, as a thumbnail of it would.
pub fn hud_scale(height: f32) -> f32 {
    (height / 720.0).max(0.75 * (height / 360.0).min(1.0))
}

/// A panel's frame at `scale`.
fn panel(scale: f32) -> egui::Frame {
    egui::Frame::new()
        .fill(PANEL)
        .stroke(Stroke::new(1.0, Color32::from_white_alpha(28)))
        .corner_radius(CornerRadius::same((8.0 * scale) as u8))
        .inner_margin(Margin::symmetric(
            (16.0 * scale) as i8,
            (10.0 * scale) as i8,
        ))
}

/// Small capitals over a value: the panels' captions.
fn caption(text: &str, scale: f32) -> RichText {
    RichText::new(text)
        .font(FontId::proportional(13.0 * scale))
        .color(DIM)
        .extra_letter_spacing(2.0 * scale)
}

/// The score (top left) and health (top right) while the game shows.
fn status(ctx: &egui::Context, scale: f32, arena: &Arena) {
    let margin = 20.0 * scale;
    egui::Area::new(Id::unique("arena score"))
        .anchor(Align2::LEFT_TOP, [margin, margin])
        .interactable(false)
        .show(ctx, |ui| {
            panel(scale).show(ui, |ui| {
                ui.label(caption("SCORE", scale));
                ui.horizontal(|ui| {
                    ui.spacing_mut().item_spacing.x = 4.0 * scale;
                    ui.label(
                        RichText::new(arena.score.to_string())
                            .font(FontId::proportional(40.0 * scale))
                            .color(TEXT)
                            .strong(),
                    );
                    ui.label(
                        RichText::new(format!("/ {WIN_SCORE}"))
                            .font(FontId::proportional(20.0 * scale))
                            .color(DIM),
                    );
                });
                progress(ui, scale, arena.score as f32 / WIN_SCORE as f32);
            });
        });
    egui::Area::new(Id::unique("arena health"))
        .anchor(Align2::RIGHT_TOP, [-margin, margin])
        .interactable(false)
        .show(ctx, |ui| {
            panel(scale).show(ui, |ui| {
                ui.label(caption("HEALTH", scale));
                pips(ui, scale, arena.health);
            });
        });
}

/// A thin bar filled to `fraction` (the way to the winning score).
fn progress(ui: &mut egui::Ui, scale: f32, fraction: f32) {
    let size = Vec2::new(140.0 * scale, (5.0 * scale).round().max(3.0));
    let (rect, _) = ui.allocate_exact_size(size, egui::Sense::hover());
    let radius = CornerRadius::same((size.y / 2.0) as u8);
    let painter = ui.painter();
    painter.rect_filled(rect, radius, Color32::from_white_alpha(30));
    let mut filled = rect;
    filled.set_width(rect.width() * fraction.clamp(0.0, 1.0));
    if filled.width() > 0.0 {
        painter.rect_filled(filled, radius, ACCENT);
    }
}

/// One disc per health point: lit for those left, dark for those lost.
fn pips(ui: &mut egui::Ui, scale: f32, health: u32) {
    let radius = (9.0 * scale).round();
    let gap = (8.0 * scale).round();
    let width = MAX_HEALTH as f32 * 2.0 * radius + (MAX_HEALTH - 1) as f32 * gap;
    let (rect, _) = ui.allocate_exact_size(
        Vec2::new(width, 2.0 * radius + 12.0 * scale),
        egui::Sense::hover(),
    );
    let painter = ui.painter();
    for i in 0..MAX_HEALTH {
        let centre = egui::pos2(
            rect.left() + radius + i as f32 * (2.0 * radius + gap),
            rect.center().y,
        );
        if i < health {
            painter.circle_filled(centre, radius, HEALTH);
            painter.circle_stroke(
                centre,
                radius,
                Stroke::new(1.5, Color32::from_white_alpha(90)),
            );
        } else {
            painter.circle_stroke(centre, radius - 1.0, Stroke::new(2.0, LOST_HEALTH));
        }
    }
}

/// A card in the middle of the screen: a title, lines of text, and a prompt (or none, for the
/// blink's off phase, which keeps its place so nothing moves).
fn card(
    ctx: &egui::Context,
    scale: f32,
    title: &str,
    title_color: Color32,
    lines: &[String],
    prompt: Option<&str>,
) {
    egui::Area::new(Id::unique("arena card"))
        .anchor(Align2::CENTER_CENTER, [0.0, 0.0])
        .interactable(false)
        .show(ctx, |ui| {
            panel(scale)
                .inner_margin(Margin::symmetric(
                    (40.0 * scale) as i8,
                    (28.0 * scale) as i8,
                ))
                .show(ui, |ui| {
                    // One line per line: an area's default width would wrap the longest.
                    ui.style_mut().wrap_mode = Some(egui::TextWrapMode::Extend);
                    ui.vertical_centered(|ui| {
                        ui.label(
                            RichText::new(title)
                                .font(FontId::proportional(64.0 * scale))
                                .color(title_color)
                                .strong()
                                .extra_letter_spacing(4.0 * scale),
                        );
                        ui.add_space(10.0 * scale);
                        for line in lines {
                            ui.label(
                                RichText::new(line)
                                    .font(FontId::proportional(20.0 * scale))
                                    .color(TEXT),
                            );
                        }
                        ui.add_space(18.0 * scale);
                        let prompt_text = RichText::new(prompt.unwrap_or(" "))
                            .font(FontId::proportional(22.0 * scale))
                            .color(ACCENT)
                            .strong();
                        ui.label(prompt_text);
                    });
                });
        });
}

#[cfg(test)]
mod tests {
    use super::hud_scale;

    #[test]
    fn the_hud_keeps_readable_text_down_to_360_pixels_then_shrinks_whole() {
        assert_eq!(hud_scale(720.0), 1.0);
        assert_eq!(hud_scale(1440.0), 2.0);
        assert_eq!(hud_scale(360.0), 0.75);
        assert_eq!(hud_scale(480.0), 0.75);
        // Continuous at 360 and at 540, and never 0 or NaN for a real window.
        assert!((hud_scale(359.9) - 0.75).abs() < 1e-3);
        assert!((hud_scale(540.0) - 0.75).abs() < 1e-6);
        assert!((hud_scale(144.0) - 0.3).abs() < 1e-6);
        assert!(hud_scale(1.0) > 0.0);
    }
}
