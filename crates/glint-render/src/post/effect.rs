//! The GPU side of an effect, and the dispatch to it generated from the effect list
//! ([`glint_scene::with_effects!`]): a per-pixel effect is a [`FusedEffect`] (one WGSL function
//! of the fused pass), a neighbourhood effect a [`PassEffect`] (passes of its own). An effect
//! of the list without its implementation here does not compile.

use std::sync::Arc;

use glam::Vec4;
use glint_scene::lut::Lut3d;
use glint_scene::post::PostEffect;

use super::params::{ParamLayout, PostParams};
use super::{Composer, ParamContext};

/// A per-pixel effect: a WGSL function the fused pass calls on each pixel, with its typed
/// parameters (`post_params!`).
pub trait FusedEffect {
    /// Its parameters: a Rust struct whose WGSL twin the function takes.
    type Params: PostParams;
    /// WGSL defining the effect's function (included once in each fused pass that uses it).
    fn wgsl(&self) -> &str;
    /// The function's name without its `fx_` prefix (the prefix is the convention for built-in
    /// effects, `fn fx_NAME(c: vec4<f32>, uv: vec2<f32>, px: vec2<u32>, p: NameParams)`).
    fn function(&self) -> &str;
    /// This frame's parameters.
    fn params(&self, cx: &ParamContext) -> Self::Params;
    /// A 3D LUT the function samples (then it is bound to the pass).
    fn lut(&self) -> Option<&Arc<Lut3d>> {
        None
    }
    /// What besides the kind of effect changes the generated shader (a LUT's identity, a custom
    /// function's source).
    fn structure(&self) -> Vec<u64> {
        Vec::new()
    }
    /// The call expression, given the WGSL expression of its parameters (`name_params(slot)`)
    /// and the name of its LUT.
    fn call(&self, params: &str, _lut: Option<&str>) -> String {
        format!("fx_{}(c, uv, px, {params})", self.function())
    }
}

/// A neighbourhood effect: passes of its own, reading the current image (and the scene's depth
/// or velocity where it says so), with targets of its own. Every pass of the effect reads one
/// parameter struct (its shader module gets the struct's WGSL and reader).
pub trait PassEffect {
    /// Its passes' parameters.
    type Params: PostParams;
    /// What changes its passes or targets (anything else must be a uniform).
    fn structure(&self) -> Vec<u64> {
        Vec::new()
    }
    /// Whether it reads its input's luma from the alpha channel: the fused pass right before
    /// it then stores the luma there (`FusedProgram::luma_alpha`, [`Composer::luma_alpha`]), so
    /// that the effect gathers one channel instead of working luma out per load (FXAA does).
    fn reads_luma_in_alpha(&self) -> bool {
        false
    }
    /// Adds its passes after `c.current` (the effect is at `index` in the stack) and leaves
    /// `c.current` at its result.
    fn plan(&self, index: usize, c: &mut Composer);
    /// The parameters of its pass numbered `stage` this frame.
    fn uniforms(&self, stage: u8, cx: &ParamContext) -> Self::Params;
}

/// A [`FusedEffect`] as the fused pass sees it, parameters packed: any per-pixel effect.
pub trait AnyFused {
    /// [`FusedEffect::wgsl`].
    fn wgsl(&self) -> &str;
    /// [`FusedEffect::function`].
    fn function(&self) -> &str;
    /// The layout of its parameters.
    fn layout(&self) -> ParamLayout;
    /// How many `vec4`s its parameters take.
    fn param_count(&self) -> usize {
        self.layout().vec4s()
    }
    /// This frame's parameters, packed: exactly [`AnyFused::param_count`] `vec4`s.
    fn packed_params(&self, cx: &ParamContext) -> Vec<Vec4>;
    /// [`FusedEffect::lut`].
    fn lut(&self) -> Option<&Arc<Lut3d>>;
    /// [`FusedEffect::structure`].
    fn structure(&self) -> Vec<u64>;
    /// [`FusedEffect::call`].
    fn call(&self, params: &str, lut: Option<&str>) -> String;
}

impl<T: FusedEffect> AnyFused for T {
    fn wgsl(&self) -> &str {
        FusedEffect::wgsl(self)
    }
    fn function(&self) -> &str {
        FusedEffect::function(self)
    }
    fn layout(&self) -> ParamLayout {
        T::Params::LAYOUT
    }
    fn packed_params(&self, cx: &ParamContext) -> Vec<Vec4> {
        FusedEffect::params(self, cx).pack()
    }
    fn lut(&self) -> Option<&Arc<Lut3d>> {
        FusedEffect::lut(self)
    }
    fn structure(&self) -> Vec<u64> {
        FusedEffect::structure(self)
    }
    fn call(&self, params: &str, lut: Option<&str>) -> String {
        FusedEffect::call(self, params, lut)
    }
}

/// A [`PassEffect`] as the plan and the runner see it, parameters packed: any neighbourhood
/// effect.
pub trait AnyPasses {
    /// [`PassEffect::structure`].
    fn structure(&self) -> Vec<u64>;
    /// [`PassEffect::reads_luma_in_alpha`].
    fn reads_luma_in_alpha(&self) -> bool;
    /// [`PassEffect::plan`].
    fn plan(&self, index: usize, c: &mut Composer);
    /// The layout of its parameters.
    fn layout(&self) -> ParamLayout;
    /// The parameters of pass `stage` this frame, packed.
    fn packed_uniforms(&self, stage: u8, cx: &ParamContext) -> Vec<Vec4>;
}

impl<T: PassEffect> AnyPasses for T {
    fn structure(&self) -> Vec<u64> {
        PassEffect::structure(self)
    }
    fn reads_luma_in_alpha(&self) -> bool {
        PassEffect::reads_luma_in_alpha(self)
    }
    fn plan(&self, index: usize, c: &mut Composer) {
        PassEffect::plan(self, index, c)
    }
    fn layout(&self) -> ParamLayout {
        T::Params::LAYOUT
    }
    fn packed_uniforms(&self, stage: u8, cx: &ParamContext) -> Vec<Vec4> {
        PassEffect::uniforms(self, stage, cx).pack()
    }
}

/// An effect's GPU side.
pub enum GpuSide<'a> {
    /// A per-pixel effect, run as a step of a fused pass.
    Fused(&'a dyn AnyFused),
    /// A neighbourhood effect, with passes of its own.
    Passes(&'a dyn AnyPasses),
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
