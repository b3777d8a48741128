//! The camera's post-process stack: an ordered list of effect settings, plain structs with
//! public fields and an `enabled` flag. The renderer turns the enabled ones into passes (fusing
//! consecutive per-pixel effects into one); a disabled effect costs nothing.
//!
//! **Effects are listed once**, in [`with_effects!`](crate::with_effects): one line per effect gives its variant of
//! [`PostEffect`], its settings type, its name and its [`EffectClass`]. The enum, its names,
//! classes and enabled flags come from that list here; the GPU side (glint-render), the f64 side
//! (glint-reference) and the inspector (glint-app) each generate their dispatch from the same list,
//! so an effect missing a side is a compile error there, never a catch-all arm. Each effect's
//! settings live in a file of their own, with the clamping accessors that every side calls.

mod afterimage;
mod auto_exposure;
mod bloom;
mod box_blur;
mod color_correction;
mod color_grade;
mod color_replace;
mod custom;
mod depth_of_field;
mod edge_detect;
mod exposure;
mod film_grain;
mod fxaa;
mod gaussian_blur;
mod greyscale;
mod kawase_blur;
mod lift_gamma_gain;
mod motion_blur;
mod sepia;
mod smaa;
mod taa;
mod tonemap;
mod vignette;

pub use afterimage::Afterimage;
pub use auto_exposure::AutoExposure;
pub use bloom::{Bloom, BloomBlend};
pub use box_blur::BoxBlur;
pub use color_correction::ColorCorrection;
pub use color_grade::ColorGrade;
pub use color_replace::ColorReplace;
pub use custom::CustomEffect;
pub use depth_of_field::DepthOfField;
pub use edge_detect::EdgeDetect;
pub use exposure::{Exposure, clamp_stops};
pub use film_grain::FilmGrain;
pub use fxaa::Fxaa;
pub use gaussian_blur::{GaussianBlur, gaussian_radius};
pub use greyscale::Greyscale;
pub use kawase_blur::KawaseBlur;
pub use lift_gamma_gain::LiftGammaGain;
pub use motion_blur::MotionBlur;
pub use sepia::Sepia;
pub use smaa::Smaa;
pub use taa::{Taa, TaaClip};
pub use tonemap::{Tonemap, TonemapOperator};
pub use vignette::Vignette;

/// Each side of the next level of a half-size chain (bloom's, Kawase's): half, rounded up, at
/// least one texel.
pub fn half_extent(n: u32) -> u32 {
    n.div_ceil(2).max(1)
}

/// Blur kernels are cut beyond this many taps from the centre (a sigma of ~680 px at 3σ).
pub const MAX_BLUR_RADIUS: u32 = 2048;

/// Whether an effect reads only its own pixel (and so can share a pass with its neighbours in
/// the stack) or reads other pixels (and so takes passes of its own).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EffectClass {
    /// Reads only its own pixel: fuses with neighbouring per-pixel effects into one pass.
    PerPixel,
    /// Reads other pixels: takes passes of its own.
    Neighbourhood,
}

/// What an effect's settings say about the scene targets it needs. Every effect implements it
/// (the list below requires it); most keep the default.
pub trait EffectSettings {
    /// Reads per-pixel velocity (the lit pass then writes the velocity target).
    fn reads_velocity(&self) -> bool {
        false
    }

    /// Shifts the camera's projection by a sub-pixel jitter each frame ([`Taa`]).
    fn jitters(&self) -> bool {
        false
    }
}

/// The list of effects, one line each: `Variant(settings type): "name", class;`. It calls
/// `$then! { … }` with the list, so that each crate generates what it needs from it (this crate
/// the [`PostEffect`] enum, glint-render its GPU dispatch, glint-reference its f64 dispatch,
/// glint-app its inspector). Adding an effect is its files plus one line here.
#[macro_export]
macro_rules! with_effects {
    ($then:ident) => {
        $then! {
            Exposure($crate::post::Exposure): "exposure", PerPixel;
            Tonemap($crate::post::Tonemap): "tonemap", PerPixel;
            ColorCorrection($crate::post::ColorCorrection): "colour correction", PerPixel;
            ColorGrade($crate::post::ColorGrade): "colour grade", PerPixel;
            Greyscale($crate::post::Greyscale): "greyscale", PerPixel;
            Sepia($crate::post::Sepia): "sepia", PerPixel;
            ColorReplace($crate::post::ColorReplace): "colour replace", PerPixel;
            Vignette($crate::post::Vignette): "vignette", PerPixel;
            FilmGrain($crate::post::FilmGrain): "film grain", PerPixel;
            LiftGammaGain($crate::post::LiftGammaGain): "lift gamma gain", PerPixel;
            Custom($crate::post::CustomEffect): "custom", PerPixel;
            EdgeDetect($crate::post::EdgeDetect): "edge detect", Neighbourhood;
            BoxBlur($crate::post::BoxBlur): "box blur", Neighbourhood;
            GaussianBlur($crate::post::GaussianBlur): "gaussian blur", Neighbourhood;
            KawaseBlur($crate::post::KawaseBlur): "kawase blur", Neighbourhood;
            Bloom($crate::post::Bloom): "bloom", Neighbourhood;
            DepthOfField($crate::post::DepthOfField): "depth of field", Neighbourhood;
            MotionBlur($crate::post::MotionBlur): "motion blur", Neighbourhood;
            Afterimage($crate::post::Afterimage): "afterimage", Neighbourhood;
            Fxaa($crate::post::Fxaa): "fxaa", Neighbourhood;
            Smaa($crate::post::Smaa): "smaa", Neighbourhood;
            Taa($crate::post::Taa): "taa", Neighbourhood;
            AutoExposure($crate::post::AutoExposure): "auto exposure", Neighbourhood;
        }
    };
}

macro_rules! define_post_effect {
    ($($variant:ident($ty:ty): $name:literal, $class:ident;)*) => {
        /// One effect of a camera's post-process stack.
        #[derive(Clone, Debug, PartialEq)]
        pub enum PostEffect {
            $(
                #[doc = concat!("The ", $name, " effect, with its settings.")]
                $variant($ty),
            )*
        }

        impl PostEffect {
            /// Every effect's name, in the list's order.
            pub const NAMES: &'static [&'static str] = &[$($name),*];

            /// The effect's name, as in [`PostEffect::NAMES`].
            pub fn name(&self) -> &'static str {
                match self {
                    $(Self::$variant(_) => $name,)*
                }
            }

            /// Whether the effect reads only its own pixel or its neighbourhood.
            pub fn class(&self) -> EffectClass {
                match self {
                    $(Self::$variant(_) => EffectClass::$class,)*
                }
            }

            /// Whether the effect runs (its settings' `enabled`).
            pub fn enabled(&self) -> bool {
                match self {
                    $(Self::$variant(e) => e.enabled,)*
                }
            }

            /// Turns the effect on or off (its settings' `enabled`).
            pub fn set_enabled(&mut self, on: bool) {
                match self {
                    $(Self::$variant(e) => e.enabled = on,)*
                }
            }

            /// The effect's settings as the trait every effect implements.
            pub fn settings(&self) -> &dyn EffectSettings {
                match self {
                    $(Self::$variant(e) => e,)*
                }
            }
        }

        $(impl From<$ty> for PostEffect {
            fn from(e: $ty) -> Self {
                Self::$variant(e)
            }
        })*
    };
}

with_effects!(define_post_effect);

/// A camera's ordered list of post effects; the order in the list is the order applied.
///
/// ```
/// use glint_scene::post::{Bloom, MotionBlur, PostStack, Tonemap, TonemapOperator};
///
/// let mut stack = PostStack::new([
///     MotionBlur::default().into(), // before the tonemap: it blurs HDR light
///     Bloom { intensity: 0.3, ..Default::default() }.into(),
///     Tonemap { operator: TonemapOperator::AcesFilmic, ..Default::default() }.into(),
/// ]);
/// assert!(stack.needs_velocity()); // the lit pass will write a velocity target
/// stack.effects[0].set_enabled(false); // a disabled effect is not in the frame plan
/// assert!(!stack.needs_velocity());
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PostStack {
    /// The effects, applied first to last; disabled ones are skipped.
    pub effects: Vec<PostEffect>,
}

impl PostStack {
    /// A stack of `effects`, in their order.
    pub fn new(effects: impl IntoIterator<Item = PostEffect>) -> Self {
        Self {
            effects: effects.into_iter().collect(),
        }
    }

    /// True when an enabled effect reads velocity (an enabled motion blur with an open
    /// shutter): only then does the lit pass write it.
    pub fn needs_velocity(&self) -> bool {
        self.enabled().any(|(_, e)| e.settings().reads_velocity())
    }

    /// This frame's sub-pixel jitter of the projection in pixels (x right, y down), where an
    /// enabled effect jitters ([`Taa::jitter`]); zero otherwise.
    pub fn jitter(&self, frame: u64) -> glam::DVec2 {
        if self.enabled().any(|(_, e)| e.settings().jitters()) {
            Taa::jitter(frame)
        } else {
            glam::DVec2::ZERO
        }
    }

    /// The enabled effects with their index in the stack.
    pub fn enabled(&self) -> impl Iterator<Item = (usize, &PostEffect)> {
        self.effects.iter().enumerate().filter(|(_, e)| e.enabled())
    }

    /// How many frames before a written frame must be rendered for it to come out as it would
    /// if every frame were rendered, at a fixed step of `dt` seconds: 0 without a history
    /// effect. An [`AutoExposure`] needs [`AutoExposure::warm_up_frames`]. An [`Afterimage`] of
    /// persistence p needs the fewest k with p^k < 2^-20: what the frames before the warm-up
    /// left in its f16 history then weighs less than f16's rounding of any but the darkest
    /// values, and the f16 rounding of each blend makes the two histories meet. A [`Taa`] of blend
    /// b needs the same for a persistence of 1 − b ([`Taa::warm_up_frames`]). (At p^k < 1/255,
    /// the old frames' weight under one 8-bit step in linear light, the tonemap's and sRGB's
    /// slope still left 16 channels up to 2 steps off in `tests/it/determinism.rs`; at 2^-20, none.)
    pub fn history_frames(&self, dt: f64) -> u64 {
        self.enabled()
            .map(|(_, effect)| match effect {
                PostEffect::Afterimage(a) => warm_up_frames(a.persistence()),
                PostEffect::AutoExposure(a) => a.warm_up_frames(dt),
                PostEffect::Taa(t) => t.warm_up_frames(),
                _ => 0,
            })
            .max()
            .unwrap_or(0)
    }
}

/// The weight under which the frames before a history effect's warm-up may fall.
const HISTORY_WEIGHT: f64 = 1.0 / (1u64 << 20) as f64;

/// The fewest k with `persistence`^k < [`HISTORY_WEIGHT`] (0 for no persistence).
fn warm_up_frames(persistence: f32) -> u64 {
    let p = f64::from(persistence);
    if p <= 0.0 {
        return 0;
    }
    let mut k = 1;
    let mut weight = p;
    while weight >= HISTORY_WEIGHT {
        weight *= p;
        k += 1;
    }
    k
}

/// `x` where it is finite, else `fallback`: settings from a UI or a file may be anything.
pub(crate) fn finite_or(x: f32, fallback: f32) -> f32 {
    if x.is_finite() { x } else { fallback }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique() {
        let mut names = PostEffect::NAMES.to_vec();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), PostEffect::NAMES.len());
    }

    #[test]
    fn history_frames_are_the_afterimage_warm_up() {
        assert_eq!(PostStack::default().history_frames(1.0 / 60.0), 0);
        let stack = |persistence: f32| {
            PostStack::new([
                Afterimage {
                    persistence,
                    ..Default::default()
                }
                .into(),
                Tonemap::default().into(),
            ])
        };
        assert_eq!(stack(0.0).history_frames(1.0 / 60.0), 0);
        // 0.6^27 = 1.03e-6 ≥ 2^-20 = 9.54e-7; 0.6^28 = 6.1e-7 < 2^-20.
        assert_eq!(stack(0.6).history_frames(1.0 / 60.0), 28);
        assert_eq!(stack(0.5).history_frames(1.0 / 60.0), 21);
        // Clamped to 0.999: 20 ln 2 / −ln 0.999 = 13856.5.
        assert_eq!(stack(1.0).history_frames(1.0 / 60.0), 13857);
        assert_eq!(stack(f32::NAN).history_frames(1.0 / 60.0), 0);
        let mut off = stack(0.6);
        off.effects[0].set_enabled(false);
        assert_eq!(off.history_frames(1.0 / 60.0), 0);
    }

    #[test]
    fn velocity_only_for_an_open_shutter() {
        let open = PostStack::new([MotionBlur::default().into()]);
        assert!(open.needs_velocity());
        let closed = PostStack::new([MotionBlur {
            shutter_angle: 0.0,
            ..Default::default()
        }
        .into()]);
        assert!(!closed.needs_velocity());
    }
}
