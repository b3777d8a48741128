//! Lift, gamma, gain in f64.

use glam::DVec3;
use glint_scene::post::LiftGammaGain;

use super::{CpuPixel, PixelAt, Px, rgb, with_rgb};

impl CpuPixel for LiftGammaGain {
    fn pixel(&self, c: Px, _: &PixelAt) -> Px {
        let x = rgb(c).max(DVec3::ZERO);
        let (lift, gain) = (self.lift.as_dvec3(), self.gain.as_dvec3());
        let y = (gain * (x + lift * (DVec3::ONE - x))).max(DVec3::ZERO);
        let e = self.exponent().as_dvec3();
        with_rgb(
            DVec3::new(y.x.powf(e.x), y.y.powf(e.y), y.z.powf(e.z)),
            c[3],
        )
    }
}
