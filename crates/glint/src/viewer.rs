//! How `gltf_viewer` lights a model: as glTF viewers do. The environment is the only light
//! (the loader's default sun is taken away unless asked for), its intensity is set so that a
//! white diffuse surface facing straight up comes out at [`WHITE_FACING_UP`] before
//! tonemapping, and the curve is Khronos PBR Neutral, which the glTF Sample Viewer uses (its
//! screenshots are what a model's author checked their colours against).
//!
//! ```
//! use glint::prelude::*;
//! use glint::viewer::{ViewerEnvironment, ViewerLighting};
//!
//! let mut world = World::new();
//! let lighting = ViewerLighting::default();
//! assert_eq!(lighting.environment, ViewerEnvironment::Studio);
//! lighting.apply(&mut world, None);
//! assert_eq!(world.query::<&Environment>().iter().count(), 1);
//! ```

use glam::{DVec3, Vec3};
use glint_scene::environment::sh_basis;
use glint_scene::post::{PostStack, Tonemap, TonemapOperator};
use glint_scene::{AmbientLight, Camera, DirectionalLight, Environment, EnvironmentMap, Sky};
use hecs::{Entity, World};

/// The radiance (linear, before exposure and tonemapping) that a white Lambertian surface
/// facing straight up reflects under a viewer's environment: a white base colour then comes
/// out near white without clipping (0.8 is where PBR Neutral starts to compress).
pub const WHITE_FACING_UP: f64 = 0.8;

/// The light a model is seen under.
#[derive(Clone, Debug, PartialEq)]
pub enum ViewerEnvironment {
    /// A neutral studio ([`studio_sky`]): grey all round, a soft key light above: no colour of
    /// its own to tint the model. The default.
    Studio,
    /// The project's sky ([`Sky::default`]): blue above, a brown ground below.
    Sky,
    /// An equirectangular map (an `.hdr` file).
    Map(EnvironmentMap),
    /// No environment: the loader's sun and a constant ambient light of 0.3.
    Ambient,
}

/// How [`ViewerLighting::apply`] lights a loaded model.
#[derive(Clone, Debug, PartialEq)]
pub struct ViewerLighting {
    /// The environment.
    pub environment: ViewerEnvironment,
    /// Keep the loader's default sun under an environment too (it is always kept without one).
    pub sun: bool,
    /// The environment's intensity; `None`: [`calibrated_intensity`].
    pub intensity: Option<f32>,
    /// The curve every camera closes with.
    pub tonemap: TonemapOperator,
}

impl Default for ViewerLighting {
    fn default() -> Self {
        Self {
            environment: ViewerEnvironment::Studio,
            sun: false,
            intensity: None,
            tonemap: TonemapOperator::PbrNeutral,
        }
    }
}

/// A neutral studio: a grey dome brighter overhead (1.0 up, 0.8 at the horizon, 0.45 below)
/// and one large soft key light (a disc of radius 0.25 rad, radiance 4) high to the front
/// right, which gives shape and a broad highlight; grey, so it adds no hue.
pub fn studio_sky() -> Sky {
    Sky {
        zenith: Vec3::splat(1.0),
        horizon: Vec3::splat(0.8),
        ground: Vec3::splat(0.45),
        sun_direction: Vec3::new(0.5, 0.8, 0.6),
        sun: Vec3::splat(4.0),
        sun_radius: 0.25,
        glow: Vec3::ZERO,
    }
}

/// The irradiance over π that `map` gives a surface of normal `n` (order-2 spherical harmonics,
/// as the renderer's diffuse environment light): a white Lambertian surface reflects this.
pub fn irradiance(map: &EnvironmentMap, n: DVec3) -> DVec3 {
    let sh = map.irradiance_sh(2);
    sh.iter()
        .zip(sh_basis(n))
        .fold(DVec3::ZERO, |acc, (c, b)| acc + *c * b)
}

/// The intensity at which a white diffuse surface facing up reflects [`WHITE_FACING_UP`]
/// (in luminance) under `map`; 1 where the map is black.
pub fn calibrated_intensity(map: &EnvironmentMap) -> f32 {
    let e = irradiance(map, DVec3::Y);
    let luminance = e.dot(DVec3::new(0.2126, 0.7152, 0.0722));
    if luminance > 1e-9 && luminance.is_finite() {
        (WHITE_FACING_UP / luminance) as f32
    } else {
        1.0
    }
}

impl ViewerLighting {
    /// Lights `world`: spawns the environment (or the ambient light), takes the loader's
    /// `default_light` away under an environment unless [`ViewerLighting::sun`], and gives
    /// every camera a stack of this tonemap alone. Returns the environment's intensity.
    pub fn apply(&self, world: &mut World, default_light: Option<Entity>) -> Option<f32> {
        let environment = match &self.environment {
            ViewerEnvironment::Studio => Some(Environment::sky(studio_sky())),
            ViewerEnvironment::Sky => Some(Environment::sky(Sky::default())),
            ViewerEnvironment::Map(map) => Some(Environment::from_map(map.clone())),
            ViewerEnvironment::Ambient => None,
        };
        let intensity = environment.map(|environment| {
            let intensity = self
                .intensity
                .unwrap_or_else(|| calibrated_intensity(&environment.map));
            world.spawn((environment.with_intensity(intensity),));
            intensity
        });
        match intensity {
            Some(_) if !self.sun => {
                if let Some(light) = default_light
                    && world.get::<&DirectionalLight>(light).is_ok()
                {
                    let _ = world.despawn(light);
                }
            }
            Some(_) => {}
            None => {
                world.spawn((AmbientLight {
                    color: Vec3::ONE,
                    intensity: 0.3,
                },));
            }
        }
        for camera in world.query_mut::<&mut Camera>() {
            camera.post = PostStack::new([Tonemap {
                operator: self.tonemap,
                ..Default::default()
            }
            .into()]);
        }
        intensity
    }
}

/// Despawns every mesh of `world`, leaving its camera and light: the backdrop a render of the
/// model is compared with to find the model's pixels ([`ColorStats::of_render`]).
pub fn remove_meshes(world: &mut World) {
    let meshes: Vec<Entity> = world
        .query::<(Entity, &glint_scene::Mesh)>()
        .iter()
        .map(|(e, _)| e)
        .collect();
    for e in meshes {
        let _ = world.despawn(e);
    }
}

/// The mean colour of a model's pixels in an 8-bit sRGB picture: chroma is max − min of the
/// channels (HSV's chroma, 0–255), luminance the Rec. 709 weights of the encoded channels.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ColorStats {
    /// The pixels counted.
    pub pixels: usize,
    /// Mean chroma, 0–255.
    pub chroma: f64,
    /// Mean luminance of the encoded values, 0–255.
    pub luminance: f64,
}

impl ColorStats {
    /// Over the pixels of `image` where `is_model(x, y)`.
    pub fn of(image: &image::RgbaImage, is_model: impl Fn(u32, u32) -> bool) -> Self {
        let mut stats = ColorStats::default();
        for (x, y, p) in image.enumerate_pixels() {
            if !is_model(x, y) {
                continue;
            }
            let [r, g, b] = [p[0], p[1], p[2]].map(f64::from);
            stats.pixels += 1;
            stats.chroma += r.max(g).max(b) - r.min(g).min(b);
            stats.luminance += 0.2126 * r + 0.7152 * g + 0.0722 * b;
        }
        let n = stats.pixels.max(1) as f64;
        stats.chroma /= n;
        stats.luminance /= n;
        stats
    }

    /// Over the pixels where `render` differs from `empty` (the same camera and light with no
    /// model) by more than 2/255 in a channel: the model, whatever the background.
    pub fn of_render(render: &image::RgbaImage, empty: &image::RgbaImage) -> Self {
        Self::of(render, |x, y| {
            let (a, b) = (render.get_pixel(x, y), empty.get_pixel(x, y));
            (0..3).any(|c| a[c].abs_diff(b[c]) > 2)
        })
    }

    /// Over the pixels of a screenshot that are not its background: the background is taken to
    /// be the median colour of the frame's border, and a pixel within 10/255 of it in every
    /// channel counts as background (the glTF Sample Viewer's screenshots stand on a plain or
    /// gently varying backdrop). Also returns the border's spread (the largest channel range
    /// among the middle half of its pixels), so a busy backdrop can be told apart.
    pub fn of_screenshot(shot: &image::RgbaImage) -> (Self, u8) {
        let (w, h) = shot.dimensions();
        let mut border: Vec<[u8; 3]> = Vec::new();
        for x in 0..w {
            for y in [0, h - 1] {
                let p = shot.get_pixel(x, y);
                border.push([p[0], p[1], p[2]]);
            }
        }
        for y in 0..h {
            for x in [0, w - 1] {
                let p = shot.get_pixel(x, y);
                border.push([p[0], p[1], p[2]]);
            }
        }
        let mut background = [0u8; 3];
        let mut spread = 0u8;
        for (c, value) in background.iter_mut().enumerate() {
            let mut channel: Vec<u8> = border.iter().map(|p| p[c]).collect();
            channel.sort_unstable();
            let n = channel.len();
            *value = channel[n / 2];
            spread = spread.max(channel[3 * n / 4] - channel[n / 4]);
        }
        let stats = Self::of(shot, |x, y| {
            let p = shot.get_pixel(x, y);
            (0..3).any(|c| p[c].abs_diff(background[c]) > 10)
        });
        (stats, spread)
    }
}
