//! Where cameras appear on screen, and the CPU composite of a captured frame.

use glam::UVec2;
use glint_render::{Frame, RenderError, Renderer};
use glint_scene::Camera;
use hecs::World;
use image::RgbaImage;

/// A camera's rectangle in the window (and in the captured frame), as fractions of the window:
/// `x, y` from the top-left, `w, h` its size. A camera without one fills the window. The app
/// keeps every camera's `size` equal to its rectangle in physical pixels, so presenting and
/// capturing are 1:1 copies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScreenRect {
    /// Left edge, as a fraction of the window's width from its left.
    pub x: f32,
    /// Top edge, as a fraction of the window's height from its top.
    pub y: f32,
    /// Width, as a fraction of the window's width.
    pub w: f32,
    /// Height, as a fraction of the window's height.
    pub h: f32,
}

impl ScreenRect {
    /// The whole window.
    pub const FULL: Self = Self {
        x: 0.0,
        y: 0.0,
        w: 1.0,
        h: 1.0,
    };

    /// A rectangle with its top-left at `x, y` and size `w, h`, as fractions of the window.
    pub fn new(x: f32, y: f32, w: f32, h: f32) -> Self {
        Self { x, y, w, h }
    }

    /// The rectangle in pixels of a `screen`-sized window: (origin, size), size at least 1×1
    /// and clipped to the window.
    pub fn pixels(&self, screen: UVec2) -> (UVec2, UVec2) {
        let sx = screen.x as f32;
        let sy = screen.y as f32;
        let x0 = (self.x.clamp(0.0, 1.0) * sx).round() as u32;
        let y0 = (self.y.clamp(0.0, 1.0) * sy).round() as u32;
        let x1 = ((self.x + self.w).clamp(0.0, 1.0) * sx).round() as u32;
        let y1 = ((self.y + self.h).clamp(0.0, 1.0) * sy).round() as u32;
        let x0 = x0.min(screen.x.saturating_sub(1));
        let y0 = y0.min(screen.y.saturating_sub(1));
        let size = UVec2::new(x1.saturating_sub(x0).max(1), y1.saturating_sub(y0).max(1));
        (UVec2::new(x0, y0), size)
    }
}

/// Sets every camera's `size` to its [`ScreenRect`] (or the whole screen) at `screen` pixels.
pub fn fit_cameras(world: &mut World, screen: UVec2) {
    for (camera, rect) in world.query_mut::<(&mut Camera, Option<&ScreenRect>)>() {
        let (_, size) = rect.copied().unwrap_or(ScreenRect::FULL).pixels(screen);
        if camera.size != size {
            camera.size = size;
        }
    }
}

/// The cameras whose output shows on a `screen`: all but those that a camera drawn after them
/// (a higher `order`, as the renderer sorts them) covers whole. Nothing is rendered that
/// nobody will see: a file with 14 full-screen cameras renders only the one on top.
pub fn shown_cameras(world: &World, screen: UVec2) -> Vec<hecs::Entity> {
    // (draw order, entity, top-left, bottom-right in pixels).
    let mut cameras: Vec<((i32, u32), hecs::Entity, UVec2, UVec2)> = world
        .query::<(hecs::Entity, &Camera, Option<&ScreenRect>)>()
        .iter()
        .map(|(entity, camera, rect)| {
            let (origin, size) = rect.copied().unwrap_or(ScreenRect::FULL).pixels(screen);
            ((camera.order, entity.id()), entity, origin, origin + size)
        })
        .collect();
    cameras.sort_by_key(|c| c.0);
    let mut shown = Vec::with_capacity(cameras.len());
    for (i, &(_, entity, min, max)) in cameras.iter().enumerate() {
        let covered = cameras[i + 1..]
            .iter()
            .any(|&(_, _, above_min, above_max)| {
                above_min.cmple(min).all() && above_max.cmpge(max).all()
            });
        if !covered {
            shown.push(entity);
        }
    }
    shown
}

/// Screen placement of each rendered frame, in render order (later cameras draw on top).
pub fn placements(world: &World, frames: &[Frame], screen: UVec2) -> Vec<(hecs::Entity, UVec2)> {
    frames
        .iter()
        .map(|frame| {
            let rect = world
                .get::<&ScreenRect>(frame.camera)
                .map(|r| *r)
                .unwrap_or(ScreenRect::FULL);
            (frame.camera, rect.pixels(screen).0)
        })
        .collect()
}

/// The final frame as the window shows it before the UI: every camera's output (after its post
/// stack) at its [`ScreenRect`], in render order, over black.
pub fn composite(
    renderer: &Renderer,
    world: &World,
    frames: &[Frame],
    screen: UVec2,
) -> Result<RgbaImage, RenderError> {
    let first = frames.first().ok_or(RenderError::NoCamera)?;
    if frames.len() == 1 && world.get::<&ScreenRect>(first.camera).is_err() {
        return renderer.read_output(first.camera);
    }
    let mut out = RgbaImage::from_pixel(screen.x, screen.y, image::Rgba([0, 0, 0, 255]));
    for (camera, origin) in placements(world, frames, screen) {
        let img = renderer.read_output(camera)?;
        image::imageops::replace(&mut out, &img, origin.x as i64, origin.y as i64);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rect_pixels() {
        let s = UVec2::new(100, 50);
        assert_eq!(ScreenRect::FULL.pixels(s), (UVec2::ZERO, s));
        let r = ScreenRect::new(0.5, 0.5, 0.5, 0.5).pixels(s);
        assert_eq!(r, (UVec2::new(50, 25), UVec2::new(50, 25)));
        // Degenerate rectangles stay at least 1×1 inside the screen.
        let r = ScreenRect::new(1.0, 1.0, 0.0, 0.0).pixels(s);
        assert_eq!(r, (UVec2::new(99, 49), UVec2::new(1, 1)));
    }

    #[test]
    fn cameras_covered_by_a_later_one_are_not_shown() {
        let screen = UVec2::new(100, 50);
        let mut world = World::new();
        let under = world.spawn((Camera::default(),));
        let top = world.spawn((Camera::default(),));
        assert_eq!(shown_cameras(&world, screen), [top]);
        // A higher order draws on top, whatever the spawn order.
        world.get::<&mut Camera>(under).unwrap().order = 1;
        assert_eq!(shown_cameras(&world, screen), [under]);
        // Side by side, both show; a picture-in-picture over a full camera shows both.
        world
            .insert_one(under, ScreenRect::new(0.0, 0.0, 0.5, 1.0))
            .unwrap();
        world
            .insert_one(top, ScreenRect::new(0.5, 0.0, 0.5, 1.0))
            .unwrap();
        assert_eq!(shown_cameras(&world, screen).len(), 2);
        world.insert_one(top, ScreenRect::FULL).unwrap();
        assert_eq!(shown_cameras(&world, screen).len(), 2);
        // A rectangle under a larger one on top is hidden.
        world.get::<&mut Camera>(top).unwrap().order = 2;
        assert_eq!(shown_cameras(&world, screen), [top]);
    }
}
