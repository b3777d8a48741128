//! The one rule of headless runs: step the fixed clock every frame, render only what the
//! written image depends on. Stepping the simulation is cheap; rendering is not.
//!
//! A run of N steps that writes its last frame renders that frame and the warm-up a history
//! effect needs before it ([`glint_scene::PostStack::history_frames`]); a run that writes or
//! shows every frame (a sequence, a visible inspector whose statistics read every frame)
//! renders every step. [`App::run_headless`](crate::App::run_headless) and the facade's
//! `Headless` both go through [`RenderSchedule::run`], so the rule lives here only.

use std::time::{Duration, Instant};

use glint_scene::Camera;
use hecs::World;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Which of a run's steps are followed by a render: every step from `first_rendered` on
/// (steps are numbered from 0).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RenderSchedule {
    /// Fixed steps the run takes.
    pub steps: u64,
    /// The first step after which a frame is rendered.
    pub first_rendered: u64,
}

impl RenderSchedule {
    /// A frame rendered after every step.
    pub fn every(steps: u64) -> Self {
        Self {
            steps,
            first_rendered: 0,
        }
    }

    /// The last step's frame, and the `history` frames before it that a history effect reads.
    pub fn last(steps: u64, history: u64) -> Self {
        Self {
            steps,
            first_rendered: steps.saturating_sub(history.saturating_add(1)),
        }
    }

    /// [`RenderSchedule::last`] with the longest warm-up any camera of `world` needs at a
    /// fixed step of `dt` seconds.
    pub fn last_of(world: &World, dt: f64, steps: u64) -> Self {
        Self::last(steps, history_frames(world, dt))
    }

    /// Whether the frame after step `step` (from 0) is rendered.
    pub fn renders(&self, step: u64) -> bool {
        step >= self.first_rendered && step < self.steps
    }

    /// How many frames the run renders.
    pub fn rendered(&self) -> u64 {
        self.steps - self.first_rendered.min(self.steps)
    }

    /// Runs the schedule: `step(i, render)` takes step `i` and renders its frame when `render`
    /// says so. A run that lasts over a second shows a progress bar (on a terminal only).
    pub fn run<E>(&self, mut step: impl FnMut(u64, bool) -> Result<(), E>) -> Result<(), E> {
        let mut progress = Progress::new(self.steps, self.rendered());
        for i in 0..self.steps {
            let render = self.renders(i);
            step(i, render)?;
            progress.advance(render);
        }
        progress.finish();
        Ok(())
    }
}

/// The longest warm-up any camera's stack needs at a fixed step of `dt` seconds
/// ([`glint_scene::PostStack::history_frames`]).
pub fn history_frames(world: &World, dt: f64) -> u64 {
    world
        .query::<&Camera>()
        .iter()
        .map(|camera| camera.post.history_frames(dt))
        .max()
        .unwrap_or(0)
}

/// A progress bar on stderr that appears only once a run has taken a second, and only on a
/// terminal (indicatif draws nothing to a pipe), so short runs and logs stay quiet.
struct Progress {
    bar: ProgressBar,
    started: Instant,
    shown: bool,
    rendered: u64,
    to_render: u64,
}

impl Progress {
    const DELAY: Duration = Duration::from_secs(1);

    fn new(steps: u64, to_render: u64) -> Self {
        let bar = ProgressBar::with_draw_target(Some(steps), ProgressDrawTarget::hidden());
        if let Ok(style) =
            ProgressStyle::with_template("{bar:30} {pos}/{len} steps · {msg} · {elapsed}")
        {
            bar.set_style(style);
        }
        Self {
            bar,
            started: Instant::now(),
            shown: false,
            rendered: 0,
            to_render,
        }
    }

    fn advance(&mut self, rendered: bool) {
        self.rendered += u64::from(rendered);
        if !self.shown && self.started.elapsed() >= Self::DELAY {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
            self.shown = true;
        }
        self.bar.set_message(format!(
            "{}/{} frames rendered",
            self.rendered, self.to_render
        ));
        self.bar.inc(1);
    }

    /// Clears the bar: the run's caller says what it wrote.
    fn finish(self) {
        if self.shown {
            self.bar.finish_and_clear();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glint_scene::PostStack;
    use glint_scene::post::{Afterimage, Tonemap};

    #[test]
    fn schedules_render_the_last_frame_and_its_warm_up() {
        let last = RenderSchedule::last(60, 0);
        assert_eq!((last.first_rendered, last.rendered()), (59, 1));
        assert!(!last.renders(58) && last.renders(59) && !last.renders(60));
        let warm = RenderSchedule::last(60, 11);
        assert_eq!((warm.first_rendered, warm.rendered()), (48, 12));
        // A warm-up longer than the run renders the whole run.
        assert_eq!(RenderSchedule::last(5, 100), RenderSchedule::every(5));
        assert_eq!(RenderSchedule::last(3, u64::MAX).rendered(), 3);
        assert_eq!(RenderSchedule::every(4).rendered(), 4);
        assert_eq!(RenderSchedule::last(0, 0).rendered(), 0);
    }

    #[test]
    fn run_steps_every_frame_and_renders_what_the_schedule_says() {
        let mut seen = Vec::new();
        RenderSchedule::last(6, 2)
            .run(|i, render| {
                seen.push((i, render));
                Ok::<_, ()>(())
            })
            .unwrap();
        let rendered: Vec<u64> = seen.iter().filter(|s| s.1).map(|s| s.0).collect();
        assert_eq!(seen.len(), 6);
        assert_eq!(rendered, [3, 4, 5]);
        // An error stops the run.
        let mut steps = 0;
        let stopped = RenderSchedule::every(9).run(|i, _| {
            steps += 1;
            if i == 2 { Err("stop") } else { Ok(()) }
        });
        assert_eq!((stopped, steps), (Err("stop"), 3));
    }

    #[test]
    fn the_warm_up_follows_the_longest_history_in_the_world() {
        let mut world = World::new();
        world.spawn((Camera::default(),));
        assert_eq!(
            RenderSchedule::last_of(&world, 1.0 / 60.0, 60).rendered(),
            1
        );
        let trail = Camera {
            post: PostStack::new([Afterimage::default().into(), Tonemap::default().into()]),
            ..Default::default()
        };
        world.spawn((trail,));
        assert_eq!(history_frames(&world, 1.0 / 60.0), 28);
        assert_eq!(
            RenderSchedule::last_of(&world, 1.0 / 60.0, 60).rendered(),
            29
        );
    }
}
