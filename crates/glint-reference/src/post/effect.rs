//! The f64 side of every effect, and the dispatch to it generated from the effect list
//! ([`glint_scene::with_effects!`]): an effect of the list without its [`CpuEffect`] here does
//! not compile.

use glint_scene::Camera;
use glint_scene::post::*;

use super::{
    CustomFn, Image, Px, bloom, box_blur, box4, depth_of_field, edge_detect, gaussian_blur,
    sanitize,
};

/// What an effect's f64 version may read besides the image.
pub struct CpuContext<'a> {
    /// The camera rendered: its near and far planes (and vertical FOV) for depth effects.
    pub camera: &'a Camera,
    /// Reverse-Z depth, where the caller has it.
    pub depth: Option<&'a [f32]>,
    /// Frame number, the GPU's frame counter: seeds per-frame noise such as film grain.
    pub frame: u64,
    /// The CPU versions of custom effects.
    pub custom: Option<CustomFn<'a>>,
}

/// An effect in f64, on a whole image.
pub trait CpuEffect {
    /// The effect applied to `img`, or why it cannot be (depth or a custom effect's CPU
    /// version missing from `cx`).
    fn apply(&self, img: &Image, cx: &CpuContext) -> Result<Image, String>;
}

/// Where a per-pixel effect is evaluated.
#[derive(Clone, Copy, Debug)]
pub struct PixelAt {
    /// Column of the pixel, from 0 at the left.
    pub x: u32,
    /// Row of the pixel, from 0 at the top.
    pub y: u32,
    /// Image width, in pixels.
    pub width: u32,
    /// Image height, in pixels.
    pub height: u32,
    /// Frame number, from [`CpuContext::frame`].
    pub frame: u64,
}

/// A per-pixel effect in f64: one pixel in, one out (its [`CpuEffect`] maps it over the image
/// and sanitises, as the fused pass does).
pub trait CpuPixel {
    /// The effect on pixel `c` (f64 linear RGBA) at `at`.
    fn pixel(&self, c: Px, at: &PixelAt) -> Px;
}

impl<T: CpuPixel> CpuEffect for T {
    fn apply(&self, img: &Image, cx: &CpuContext) -> Result<Image, String> {
        let (width, height) = (img.width, img.height);
        Ok(img.map(|x, y, p| {
            let at = PixelAt {
                x,
                y,
                width,
                height,
                frame: cx.frame,
            };
            sanitize(self.pixel(p, &at))
        }))
    }
}

impl CpuEffect for CustomEffect {
    fn apply(&self, img: &Image, cx: &CpuContext) -> Result<Image, String> {
        let f = cx.custom.ok_or("a custom effect needs its CPU version")?;
        let (w, h) = (img.width as f64, img.height as f64);
        Ok(img.map(|x, y, p| sanitize(f(self, p, ((x as f64 + 0.5) / w, (y as f64 + 0.5) / h)))))
    }
}

impl CpuEffect for BoxBlur {
    fn apply(&self, img: &Image, _: &CpuContext) -> Result<Image, String> {
        Ok(if self.radius == 0 {
            box4(img)
        } else {
            box_blur(img, self.radius())
        })
    }
}

impl CpuEffect for GaussianBlur {
    fn apply(&self, img: &Image, _: &CpuContext) -> Result<Image, String> {
        let mut out = img.clone();
        for _ in 0..self.repeat() {
            out = gaussian_blur(&out, self.sigma as f64, self.radius());
        }
        Ok(out)
    }
}

impl CpuEffect for EdgeDetect {
    fn apply(&self, img: &Image, cx: &CpuContext) -> Result<Image, String> {
        Ok(edge_detect(img, cx.depth, self, cx.camera))
    }
}

impl CpuEffect for Bloom {
    fn apply(&self, img: &Image, _: &CpuContext) -> Result<Image, String> {
        Ok(bloom(img, self))
    }
}

impl CpuEffect for DepthOfField {
    fn apply(&self, img: &Image, cx: &CpuContext) -> Result<Image, String> {
        let depth = cx.depth.ok_or("depth of field needs a depth image")?;
        Ok(depth_of_field(img, depth, self, cx.camera))
    }
}

/// On one still image nothing moves: motion blur leaves it as it is (the GPU's velocity is zero
/// everywhere). Its ground truth for moving scenes averages sub-frames
/// (`glint::ground_truth`), which needs the scene, not an image.
impl CpuEffect for MotionBlur {
    fn apply(&self, img: &Image, _: &CpuContext) -> Result<Image, String> {
        Ok(img.clone())
    }
}

/// A single image has no history: the first frame of an afterimage is the frame itself, as on
/// the GPU (its history is invalid until one frame has been stored).
impl CpuEffect for Afterimage {
    fn apply(&self, img: &Image, _: &CpuContext) -> Result<Image, String> {
        Ok(img.clone())
    }
}

/// A single image has no history: TAA's first frame is the frame itself, as on the GPU. Its
/// truth over many frames is each frame supersampled (`glint::ground_truth::supersampled`).
impl CpuEffect for Taa {
    fn apply(&self, img: &Image, _: &CpuContext) -> Result<Image, String> {
        Ok(img.clone())
    }
}

impl CpuEffect for Fxaa {
    fn apply(&self, img: &Image, _: &CpuContext) -> Result<Image, String> {
        Ok(super::fxaa(img, self))
    }
}

impl CpuEffect for Smaa {
    fn apply(&self, img: &Image, _: &CpuContext) -> Result<Image, String> {
        Ok(super::smaa(img, self))
    }
}

impl CpuEffect for AutoExposure {
    fn apply(&self, img: &Image, _: &CpuContext) -> Result<Image, String> {
        Ok(super::auto_exposure(img, self))
    }
}

macro_rules! cpu_dispatch {
    ($($variant:ident($ty:ty): $name:literal, $class:ident;)*) => {
        /// The f64 side of `effect`.
        pub fn cpu(effect: &PostEffect) -> &dyn CpuEffect {
            match effect {
                $(PostEffect::$variant(e) => e,)*
            }
        }
    };
}

glint_scene::with_effects!(cpu_dispatch);
