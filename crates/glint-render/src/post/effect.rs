//! The GPU side of an effect, and the dispatch to it generated from the effect list
//! ([`glint_scene::with_effects!`]): a per-pixel effect is a [`FusedEffect`] (one WGSL function
//! of the fused pass), a neighbourhood effect a [`PassEffect`] (passes of its own). An effect
//! of the list without its implementation here does not compile.

use std::sync::Arc;

use glam::Vec4;
use glint_scene::lut::Lut3d;
use glint_scene::post::PostEffect;

use super::{Composer, ParamContext};

/// A per-pixel effect: a WGSL function the fused pass calls on each pixel.
pub trait FusedEffect {
    /// WGSL defining the effect's function (included once in each fused pass that uses it).
    fn wgsl(&self) -> &str;
    /// The function's name without its `fx_` prefix (the prefix is the convention for built-in
    /// effects, `fn fx_NAME(c: vec4<f32>, uv: vec2<f32>, px: vec2<u32>, p0: vec4<f32>, …)`).
    fn function(&self) -> &str;
    /// How many `vec4` parameters the function takes.
    fn param_count(&self) -> usize {
        1
    }
    /// This frame's parameters, `p0, p1, …`; exactly [`FusedEffect::param_count`] of them.
    fn params(&self, cx: &ParamContext) -> Vec<Vec4>;
    /// A 3D LUT the function samples (then it is bound to the pass).
    fn lut(&self) -> Option<&Arc<Lut3d>> {
        None
    }
    /// What besides the kind of effect changes the generated shader (a LUT's identity, a custom
    /// function's source).
    fn structure(&self) -> Vec<u64> {
        Vec::new()
    }
    /// The call expression, given the WGSL names of its parameters and of its LUT.
    fn call(&self, params: &[String], _lut: Option<&str>) -> String {
        format!("fx_{}(c, uv, px, {})", self.function(), params.join(", "))
    }
}

/// A neighbourhood effect: passes of its own, reading the current image (and the scene's depth
/// or velocity where it says so), with targets of its own.
pub trait PassEffect {
    /// What changes its passes or targets (anything else must be a uniform).
    fn structure(&self) -> Vec<u64> {
        Vec::new()
    }
    /// Adds its passes after `c.current` (the effect is at `index` in the stack) and leaves
    /// `c.current` at its result.
    fn plan(&self, index: usize, c: &mut Composer);
    /// The parameters of its pass numbered `stage` this frame.
    fn uniforms(&self, stage: u8, cx: &ParamContext) -> Vec<Vec4>;
}

/// An effect's GPU side.
pub enum GpuSide<'a> {
    /// A per-pixel effect, run as a step of a fused pass.
    Fused(&'a dyn FusedEffect),
    /// A neighbourhood effect, with passes of its own.
    Passes(&'a dyn PassEffect),
}

macro_rules! gpu_side {
    (PerPixel, $e:expr) => {
        GpuSide::Fused($e)
    };
    (Neighbourhood, $e:expr) => {
        GpuSide::Passes($e)
    };
}

macro_rules! gpu_dispatch {
    ($($variant:ident($ty:ty): $name:literal, $class:ident;)*) => {
        /// The GPU side of `effect`, as its class in the effect list says.
        pub fn gpu(effect: &PostEffect) -> GpuSide<'_> {
            match effect {
                $(PostEffect::$variant(e) => gpu_side!($class, e),)*
            }
        }
    };
}

glint_scene::with_effects!(gpu_dispatch);
