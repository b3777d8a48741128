//! The window's clock: wall time in, whole fixed simulation steps out. (Headless runs and
//! scripted windows take exactly one step per frame and never read it.)

use std::time::Instant;

/// The longest wall time one frame may account for: a stall (a breakpoint, a dragged window)
/// does not become a burst of catch-up steps.
const MAX_FRAME_SECONDS: f64 = 0.25;
/// Steps one frame may take; past that the backlog is dropped rather than spiral.
const MAX_STEPS: u32 = 8;

#[derive(Debug, Default)]
pub(crate) struct WallClock {
    last: Option<Instant>,
    accumulator: f64,
}

impl WallClock {
    /// How many steps of `dt` seconds to take at `now`: the wall time since the last call (none
    /// on the first) plus what was left over, in whole steps.
    pub fn steps(&mut self, now: Instant, dt: f64) -> u32 {
        let elapsed = self
            .last
            .map_or(0.0, |t| (now - t).as_secs_f64().min(MAX_FRAME_SECONDS));
        self.last = Some(now);
        if dt <= 0.0 {
            return 0;
        }
        self.accumulator += elapsed;
        let mut steps = 0;
        while self.accumulator >= dt {
            self.accumulator -= dt;
            steps += 1;
            if steps == MAX_STEPS {
                self.accumulator = 0.0;
                break;
            }
        }
        steps
    }

    /// Forgets the last frame's time (while minimised nothing runs, and the pause is not
    /// caught up afterwards).
    pub fn pause(&mut self) {
        self.last = None;
    }
}

#[cfg(test)]
mod tests {
    use std::time::Duration;

    use super::*;

    #[test]
    fn whole_steps_carry_the_remainder_and_a_stall_is_capped() {
        let t0 = Instant::now();
        let at = |ms: u64| t0 + Duration::from_millis(ms);
        let dt = 0.010;
        let mut clock = WallClock::default();
        assert_eq!(
            clock.steps(at(0), dt),
            0,
            "the first frame has no elapsed time"
        );
        assert_eq!(clock.steps(at(25), dt), 2);
        assert_eq!(clock.steps(at(30), dt), 1, "the 5 ms left over counts");
        // A 10 s stall counts as 0.25 s, capped at 8 steps, and leaves no backlog.
        assert_eq!(clock.steps(at(10_030), dt), 8);
        assert_eq!(clock.steps(at(10_031), dt), 0);
        clock.pause();
        assert_eq!(clock.steps(at(20_000), dt), 0, "a pause is not caught up");
    }
}
