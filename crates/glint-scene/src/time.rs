//! The fixed-step simulation clock, [`Time`].

/// Simulation time with a fixed step: frame N's time is exactly `N × dt`.
///
/// Nothing in Glint reads the wall clock: a frame depends only on the scene, the frame index and
/// the step. Pausing is a step of 0 ([`Time::set_step`]); changing the step re-bases the clock so
/// time stays continuous (from then on, time = t₀ + (N − N₀) × dt).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Time {
    /// Index of the current frame: the world after `frame` fixed steps (0: as built, before
    /// any step). Every frame number Glint prints or writes is this one: `--frames N` runs N
    /// steps and writes frame N, a sequence names it `frame_0000N.png`.
    pub frame: u64,
    dt: f64,
    base_frame: u64,
    base_seconds: f64,
}

impl Default for Time {
    fn default() -> Self {
        Self::with_step(1.0 / 60.0)
    }
}

impl Time {
    /// A clock at frame 0 with a fixed step of `dt` seconds (negative or non-finite becomes 0).
    pub fn with_step(dt: f64) -> Self {
        Self {
            frame: 0,
            dt: if dt.is_finite() { dt.max(0.0) } else { 0.0 },
            base_frame: 0,
            base_seconds: 0.0,
        }
    }

    /// The fixed step in seconds.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Changes the step from the current frame on; `0` pauses.
    pub fn set_step(&mut self, dt: f64) {
        self.base_seconds = self.seconds();
        self.base_frame = self.frame;
        self.dt = Self::with_step(dt).dt;
    }

    /// Whether the step is 0, so the clock stands still.
    pub fn is_paused(&self) -> bool {
        self.dt == 0.0
    }

    /// Seconds since frame 0, computed from the frame index, never accumulated.
    pub fn seconds(&self) -> f64 {
        self.seconds_at(0.0)
    }

    /// Time of a point inside the current frame interval, `fraction` in [0, 1] (0 = this frame,
    /// 1 = the next). Sub-frame references (motion blur ground truth) sample here.
    pub fn seconds_at(&self, fraction: f64) -> f64 {
        self.base_seconds + ((self.frame - self.base_frame) as f64 + fraction) * self.dt
    }
}
