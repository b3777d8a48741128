//! Stepping a world at the fixed time step and rendering it without a window.

use glint_app::RenderSchedule;
use glint_render::{Frame, RenderError, Renderer};
use glint_scene::{
    RenderScene, Time, extract, extract_into, propagate_transforms, step, sync_previous_transforms,
};
use hecs::World;

/// A world, its clock and a renderer: step, render, read back. Frame N depends only on the
/// world as built, the update function and N × dt.
///
/// ```no_run
/// use glint::prelude::*;
///
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let mut world = World::new();
/// glint::scenes::showcase(&mut world, 640, 360);
/// let mut app = Headless::new(world)?;
/// let image = app.render_frame(60, animate)?; // t = 60 × 1/60 s; only frame 60 renders
/// image.save("showcase.png")?;
/// # Ok(())
/// # }
/// ```
pub struct Headless {
    /// The scene; edit it between frames like any hecs world.
    pub world: World,
    /// The fixed-step clock: frame N is at N × `time.dt` seconds.
    pub time: Time,
    /// The renderer every frame goes through (its plans and GPU timings are readable).
    pub renderer: Renderer,
    /// The frame's snapshot, kept so that its allocations are reused.
    scene: RenderScene,
}

impl Headless {
    /// Opens a headless renderer (see [`Renderer::headless`]) for `world`.
    pub fn new(world: World) -> Result<Self, RenderError> {
        Ok(Self::with_renderer(world, Renderer::headless()?))
    }

    /// Wraps `world` with a renderer already made (e.g. one that shares a device), at frame 0.
    pub fn with_renderer(mut world: World, renderer: Renderer) -> Self {
        sync_previous_transforms(&mut world);
        Self {
            world,
            time: Time::default(),
            renderer,
            scene: RenderScene::default(),
        }
    }

    /// Advances one fixed step, running `update` (e.g. [`glint_scene::animate`]).
    pub fn step(&mut self, update: impl FnMut(&mut World, &Time)) {
        step(&mut self.world, &mut self.time, update);
    }

    /// Poses the world by hand without advancing the clock: runs `pose`, then carries its edits
    /// down the hierarchy ([`propagate_transforms`]), so that children follow a moved parent in
    /// the next snapshot. (Rendering propagates too; a step does it as part of the step.)
    ///
    /// ```no_run
    /// use glint::prelude::*;
    ///
    /// # fn main() -> Result<(), Box<dyn std::error::Error>> {
    /// let mut world = World::new();
    /// glint::scenes::showcase(&mut world, 320, 180);
    /// let mut app = Headless::new(world)?;
    /// app.pose(|world| {
    ///     for (t, _) in world.query_mut::<(&mut Transform, &Camera)>() {
    ///         t.translation.y += 1.0; // the camera's children (if any) go with it
    ///     }
    /// });
    /// let image = app.render_frame(0, |_, _| {})?; // this frame, as posed
    /// # Ok(())
    /// # }
    /// ```
    pub fn pose(&mut self, pose: impl FnOnce(&mut World)) {
        pose(&mut self.world);
        propagate_transforms(&mut self.world);
    }

    /// The snapshot of the current frame (as last propagated: see [`Headless::pose`]).
    pub fn snapshot(&self) -> RenderScene {
        extract(&self.world, &self.time)
    }

    /// Renders the current frame for every camera. Edits made to the world since the last
    /// step are carried down the hierarchy first: a moved parent moves its children.
    pub fn render(&mut self) -> Result<Vec<Frame>, RenderError> {
        propagate_transforms(&mut self.world);
        extract_into(&self.world, &self.time, &mut self.scene);
        self.renderer.render(&self.scene)
    }

    /// Steps until the clock reaches `frame` and returns the first camera's image there. Only
    /// what that image depends on is rendered: the first camera (by `order`), at `frame` and
    /// at the warm-up frames before it that a history effect reads ([`RenderSchedule`], the
    /// rule the app's headless runs follow too). At `frame` already, it renders that frame.
    pub fn render_frame(
        &mut self,
        frame: u64,
        mut update: impl FnMut(&mut World, &Time),
    ) -> Result<image::RgbaImage, RenderError> {
        let steps = frame.saturating_sub(self.time.frame);
        let mut written = None;
        if steps == 0 {
            written = Some(self.render_first_camera()?);
        } else {
            RenderSchedule::last_of(&self.world, self.time.dt(), steps).run(|_, render| {
                self.step(&mut update);
                if render {
                    written = Some(self.render_first_camera()?);
                }
                Ok::<_, RenderError>(())
            })?;
        }
        let camera = written.ok_or(RenderError::NoCamera)?;
        self.renderer.read_output(camera)
    }

    /// Renders the current frame for the first camera only; returns that camera.
    fn render_first_camera(&mut self) -> Result<hecs::Entity, RenderError> {
        propagate_transforms(&mut self.world);
        extract_into(&self.world, &self.time, &mut self.scene);
        self.scene.cameras.truncate(1);
        let frames = self.renderer.render(&self.scene)?;
        Ok(frames.first().ok_or(RenderError::NoCamera)?.camera)
    }
}

#[cfg(test)]
mod tests {
    use glint_app::parse_size;

    #[test]
    fn sizes_parse() {
        assert_eq!(parse_size("1280x720"), Ok((1280, 720)));
        assert_eq!(parse_size("64×32"), Ok((64, 32)));
        assert!(parse_size("0x10").is_err());
        assert!(parse_size("12").is_err());
        assert!(parse_size("ax3").is_err());
    }
}
