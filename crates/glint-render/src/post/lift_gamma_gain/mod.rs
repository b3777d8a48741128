//! Lift, gamma, gain: one WGSL function of the fused per-pixel pass.

use glam::Vec3;
use glint_scene::post::LiftGammaGain;

use super::params::post_params;
use super::{FusedEffect, ParamContext};

post_params! {
    /// [`LiftGammaGain`]'s parameters.
    pub struct LiftGammaGainParams {
        /// Raises the blacks, per channel.
        lift: Vec3,
        /// 1 / gamma, per channel.
        exponent: Vec3,
        /// Scales the whites, per channel.
        gain: Vec3,
    }
}

impl FusedEffect for LiftGammaGain {
    type Params = LiftGammaGainParams;

    fn wgsl(&self) -> &str {
        include_str!("lift_gamma_gain.wgsl")
    }

    fn function(&self) -> &str {
        "lift_gamma_gain"
    }

    fn params(&self, _: &ParamContext) -> LiftGammaGainParams {
        LiftGammaGainParams {
            lift: self.lift,
            exponent: self.exponent(),
            gain: self.gain,
        }
    }
}
