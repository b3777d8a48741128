//! Lift, gamma, gain: one WGSL function of the fused per-pixel pass.

use glam::Vec4;
use glint_scene::post::LiftGammaGain;

use super::{FusedEffect, ParamContext};

impl FusedEffect for LiftGammaGain {
    fn wgsl(&self) -> &str {
        include_str!("lift_gamma_gain.wgsl")
    }

    fn function(&self) -> &str {
        "lift_gamma_gain"
    }

    fn param_count(&self) -> usize {
        3
    }

    fn params(&self, _: &ParamContext) -> Vec<Vec4> {
        vec![
            self.lift.extend(0.0),
            self.exponent().extend(0.0),
            self.gain.extend(0.0),
        ]
    }
}
