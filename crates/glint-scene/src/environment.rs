//! Light from the sky: an [`Environment`] component holding an equirectangular HDR
//! [`EnvironmentMap`] (loaded from a `.hdr` file or made from a procedural [`Sky`]), drawn
//! behind the geometry as a skybox and lighting every surface.
//!
//! How it lights a surface, in the units of the lit pass (where a directional light of
//! radiance `R` head-on gives `R × albedo`), with `L(ω)` the environment's radiance:
//!
//! - **diffuse** = albedo × occlusion × E(n), E(n) = (1/π) ∫ L(ω) max(n·ω, 0) dω: a constant
//!   environment of colour c gives exactly c × albedo. E is kept as spherical harmonics of
//!   order 2 (nine coefficients per colour, [`EnvironmentMap::irradiance_sh`]);
//! - **specular** = F × occlusion × ∫ L(ω) w(ω) dω / ∫ w(ω) dω, with Schlick's Fresnel
//!   F = c + (k − c)(1 − n·v)⁵ (c the specular colour × strength k, after the specular map:
//!   c head-on, k at grazing views, as glTF's `KHR_materials_specular` has it) and the
//!   punctual lights' Blinn-Phong lobe w(ω) = clamp(n·h, 0, 1)^s over n·ω > 0: the sky
//!   averaged over the lobe, so a mirror reflects the specular colour × the sky behind it and a
//!   white sky gives the specular colour at every shininess. (The punctual lobe is
//!   unnormalised, its peak the specular colour whatever s; integrated over a sky unnormalised
//!   it would leave a mirror reflecting 8/(s + 2) of it, and every shiny metal black.) The
//!   renderer reads the average from a cube map prefiltered with a Phong lobe of exponent s/4
//!   about the mirror direction, one mip level per lobe width ([`prefilter_exponent`]).
//!
//! `glint-reference` integrates the same two terms against the same map in f64.

use std::f64::consts::PI;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use glam::{DVec2, DVec3, Vec3};

static NEXT_MAP_ID: AtomicU64 = AtomicU64::new(1);

/// Why an environment map was refused.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum EnvironmentError {
    /// Zero width or height.
    #[error("an environment map of {width}×{height} texels is empty")]
    Empty {
        /// Texels across.
        width: u32,
        /// Texels down.
        height: u32,
    },
    /// Larger than [`EnvironmentMap::MAX_WIDTH`] × [`EnvironmentMap::MAX_HEIGHT`].
    #[error(
        "an environment map of {width}×{height} texels is larger than {}×{} (downsample it first)",
        EnvironmentMap::MAX_WIDTH,
        EnvironmentMap::MAX_HEIGHT
    )]
    TooLarge {
        /// Texels across.
        width: u32,
        /// Texels down.
        height: u32,
    },
    /// The texel count is not width × height.
    #[error("an environment map of {width}×{height} needs {} texels, got {got}", *width as u64 * *height as u64)]
    WrongLength {
        /// Texels across.
        width: u32,
        /// Texels down.
        height: u32,
        /// Texels given.
        got: usize,
    },
}

/// An equirectangular map of linear HDR radiance: x is the azimuth (u = 0.5 looks along −Z,
/// u grows toward +X), y the polar angle (row 0 at +Y, the last row at −Y). Shared, cheap to
/// clone; its `id` keys the renderer's prefiltered copy.
#[derive(Clone, Debug)]
pub struct EnvironmentMap {
    id: u64,
    width: u32,
    height: u32,
    texels: Arc<[Vec3]>,
}

impl PartialEq for EnvironmentMap {
    fn eq(&self, other: &Self) -> bool {
        self.id == other.id
    }
}

impl EnvironmentMap {
    /// The widest map accepted (texels).
    pub const MAX_WIDTH: u32 = 8192;
    /// The tallest map accepted (texels).
    pub const MAX_HEIGHT: u32 = 4096;

    /// A map of `width × height` texels, row-major from the top. Non-finite and negative
    /// texels become 0 (with a warning naming how many): a NaN in an image must not light a
    /// scene.
    pub fn new(width: u32, height: u32, texels: Vec<Vec3>) -> Result<Self, EnvironmentError> {
        if width == 0 || height == 0 {
            return Err(EnvironmentError::Empty { width, height });
        }
        if width > Self::MAX_WIDTH || height > Self::MAX_HEIGHT {
            return Err(EnvironmentError::TooLarge { width, height });
        }
        if texels.len() != width as usize * height as usize {
            return Err(EnvironmentError::WrongLength {
                width,
                height,
                got: texels.len(),
            });
        }
        let mut texels = texels;
        let mut bad = 0usize;
        for t in &mut texels {
            for c in t.as_mut() {
                if !c.is_finite() || *c < 0.0 {
                    bad += 1;
                    *c = 0.0;
                }
            }
        }
        if bad > 0 {
            log::warn!(
                "glint: {bad} texel channels of a {width}×{height} environment map were NaN, \
                 infinite or negative; they are 0"
            );
        }
        Ok(Self {
            id: NEXT_MAP_ID.fetch_add(1, Ordering::Relaxed),
            width,
            height,
            texels: texels.into(),
        })
    }

    /// A map of one colour everywhere (1×1).
    pub fn constant(color: Vec3) -> Self {
        Self::new(1, 1, vec![color]).unwrap_or_else(|_| unreachable!("1×1 is valid"))
    }

    /// Unique per map made (clones share it).
    pub fn id(&self) -> u64 {
        self.id
    }

    /// Texels across.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Texels down.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Every texel, row-major from the top (finite, non-negative).
    pub fn texels(&self) -> &[Vec3] {
        &self.texels
    }

    /// The texel at (x, y), x wrapping around, y clamped to the poles.
    pub fn texel(&self, x: i64, y: i64) -> Vec3 {
        let x = x.rem_euclid(self.width as i64) as usize;
        let y = y.clamp(0, self.height as i64 - 1) as usize;
        self.texels[y * self.width as usize + x]
    }

    /// The brightest channel of any texel.
    pub fn max_radiance(&self) -> f32 {
        self.texels
            .iter()
            .map(|t| t.max_element())
            .fold(0.0, f32::max)
    }

    /// Radiance arriving from world direction `dir` (in the map's own frame), bilinear between
    /// texel centres as the GPU's sampler filters it.
    pub fn radiance(&self, dir: DVec3) -> DVec3 {
        let uv = equirect_uv(dir);
        let x = uv.x * self.width as f64 - 0.5;
        let y = uv.y * self.height as f64 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let t = |dx: i64, dy: i64| self.texel(x0 as i64 + dx, y0 as i64 + dy).as_dvec3();
        let a = t(0, 0).lerp(t(1, 0), fx);
        let b = t(0, 1).lerp(t(1, 1), fx);
        a.lerp(b, fy)
    }

    /// The solid angle of a texel of row `y` (steradians).
    pub fn texel_solid_angle(&self, y: u32) -> f64 {
        let (h, w) = (self.height as f64, self.width as f64);
        let top = (PI * y as f64 / h).cos();
        let bottom = (PI * (y + 1) as f64 / h).cos();
        2.0 * PI / w * (top - bottom)
    }

    /// The direction through the centre of texel (x, y).
    pub fn texel_direction(&self, x: u32, y: u32) -> DVec3 {
        equirect_direction(DVec2::new(
            (x as f64 + 0.5) / self.width as f64,
            (y as f64 + 0.5) / self.height as f64,
        ))
    }

    /// The irradiance over π, E(n) = (1/π) ∫ L max(n·ω, 0) dω, as spherical harmonics of
    /// order 2: coefficient `i` multiplies [`sh_basis`]`(n)[i]`. Each texel is integrated at its
    /// centre with its solid angle; the cosine lobe's convolution (π, 2π/3, π/4 per band, over
    /// π) is folded in. `order` 0 keeps one coefficient, 1 four, 2 (and more) nine.
    pub fn irradiance_sh(&self, order: u32) -> [DVec3; 9] {
        // Small maps are integrated over cells finer than their texels (each texel constant
        // over its cells), so that at least 128 rows and 256 columns carry the basis: a 1×1
        // map is then a constant to 1e-4, not a light from its one texel's centre.
        let (w, h) = (self.width as u64, self.height as u64);
        let ky = 128u64.div_ceil(h).max(1);
        let kx = 256u64.div_ceil(w).max(1);
        let (rows, cols) = (h * ky, w * kx);
        let mut c = [DVec3::ZERO; 9];
        for row in 0..rows {
            let top = (PI * row as f64 / rows as f64).cos();
            let bottom = (PI * (row + 1) as f64 / rows as f64).cos();
            let d_omega = 2.0 * PI / cols as f64 * (top - bottom);
            let v = (row as f64 + 0.5) / rows as f64;
            for col in 0..cols {
                let texel = self.texels[((row / ky) * w + col / kx) as usize];
                if texel == Vec3::ZERO {
                    continue;
                }
                let l = texel.as_dvec3() * d_omega;
                let u = (col as f64 + 0.5) / cols as f64;
                let basis = sh_basis(equirect_direction(DVec2::new(u, v)));
                for (ci, b) in c.iter_mut().zip(basis) {
                    *ci += l * b;
                }
            }
        }
        let band = [
            1.0,
            2.0 / 3.0,
            2.0 / 3.0,
            2.0 / 3.0,
            0.25,
            0.25,
            0.25,
            0.25,
            0.25,
        ];
        let kept = match order {
            0 => 1,
            1 => 4,
            _ => 9,
        };
        for (i, ci) in c.iter_mut().enumerate() {
            *ci = if i < kept { *ci * band[i] } else { DVec3::ZERO };
        }
        c
    }
}

/// The next mip level of `width × height` texels (row-major): `max(1, side / 2)` each way, as
/// GPU mip chains are sized (rounding down), each texel the mean of the 2×2 above it (clamped
/// at the edges; an odd last row or column is left out, as the GPU's own mip sizes leave it).
pub fn half_size(width: u32, height: u32, texels: &[Vec3]) -> (u32, u32, Vec<Vec3>) {
    let (w, h) = ((width / 2).max(1), (height / 2).max(1));
    let at = |x: u32, y: u32| texels[(y.min(height - 1) * width + x.min(width - 1)) as usize];
    let mut out = Vec::with_capacity((w * h) as usize);
    for y in 0..h {
        for x in 0..w {
            let (x0, y0) = (2 * x, 2 * y);
            let sum = at(x0, y0) + at(x0 + 1, y0) + at(x0, y0 + 1) + at(x0 + 1, y0 + 1);
            out.push(sum * 0.25);
        }
    }
    (w, h, out)
}

/// Equirectangular coordinates of unit direction `dir`: u = 0.5 + atan2(x, −z) / 2π,
/// v = acos(y) / π.
pub fn equirect_uv(dir: DVec3) -> DVec2 {
    let d = dir.try_normalize().unwrap_or(DVec3::Y);
    DVec2::new(
        0.5 + d.x.atan2(-d.z) / (2.0 * PI),
        d.y.clamp(-1.0, 1.0).acos() / PI,
    )
}

/// The unit direction at equirectangular coordinates `uv` (the inverse of [`equirect_uv`]).
pub fn equirect_direction(uv: DVec2) -> DVec3 {
    let theta = uv.y * PI;
    let phi = (uv.x - 0.5) * 2.0 * PI;
    DVec3::new(
        theta.sin() * phi.sin(),
        theta.cos(),
        -theta.sin() * phi.cos(),
    )
}

/// The nine real spherical harmonics of bands 0 to 2 at unit direction `n` (the lit shader
/// evaluates the same polynomial).
pub fn sh_basis(n: DVec3) -> [f64; 9] {
    let (x, y, z) = (n.x, n.y, n.z);
    [
        0.282_094_791_773_878_14,
        0.488_602_511_902_919_9 * y,
        0.488_602_511_902_919_9 * z,
        0.488_602_511_902_919_9 * x,
        1.092_548_430_592_079_2 * x * y,
        1.092_548_430_592_079_2 * y * z,
        0.315_391_565_252_520_05 * (3.0 * z * z - 1.0),
        1.092_548_430_592_079_2 * x * z,
        0.546_274_215_296_039_6 * (x * x - y * y),
    ]
}

/// The Phong exponent that the prefiltered cube's mip level of `face_size` texels per side is
/// filtered with: a lobe whose angular spread 1/√p is two of its texels (π/2 per face side),
/// p = face_size² / π².
pub fn prefilter_exponent(face_size: u32) -> f64 {
    let s = face_size.max(1) as f64;
    s * s / (PI * PI)
}

/// The (fractional) mip level of a prefiltered cube whose level 0 has `face_size` texels per
/// side that matches a Blinn-Phong shininess (a Phong lobe of exponent s/4 about the mirror
/// direction), clamped to `[0, levels − 1]`.
pub fn prefilter_level(shininess: f64, face_size: u32, levels: u32) -> f64 {
    let p = (shininess / 4.0).max(1e-6);
    let level = (face_size.max(1) as f64 / (PI * p.sqrt())).log2();
    level.clamp(0.0, levels.saturating_sub(1) as f64)
}

/// The prefiltered cube's levels for a level-0 face of `face_size` texels: down to 2×2 faces
/// (a 1×1 face would make each face one constant).
pub fn prefilter_levels(face_size: u32) -> u32 {
    let size = face_size.max(2);
    32 - size.leading_zeros() - 1
}

/// A procedural sky: a gradient from the zenith to the horizon, the ground below, and a sun
/// disc with a soft glow around it. Linear HDR radiance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sky {
    /// Radiance straight up.
    pub zenith: Vec3,
    /// Radiance at the horizon.
    pub horizon: Vec3,
    /// Radiance straight down (the ground).
    pub ground: Vec3,
    /// Direction toward the sun (need not be normalised).
    pub sun_direction: Vec3,
    /// The sun disc's radiance.
    pub sun: Vec3,
    /// The sun disc's angular radius (radians).
    pub sun_radius: f32,
    /// The glow around the sun: radiance added at the disc's edge, falling off with angle.
    pub glow: Vec3,
}

impl Default for Sky {
    fn default() -> Self {
        Self {
            zenith: Vec3::new(0.18, 0.32, 0.75),
            horizon: Vec3::new(0.75, 0.82, 0.9),
            ground: Vec3::new(0.22, 0.2, 0.18),
            sun_direction: Vec3::new(0.45, 0.6, 0.35),
            sun: Vec3::new(60.0, 55.0, 48.0),
            sun_radius: 0.035,
            glow: Vec3::new(1.2, 1.0, 0.7),
        }
    }
}

impl Sky {
    /// Radiance arriving from direction `dir`.
    pub fn radiance(&self, dir: DVec3) -> DVec3 {
        let d = dir.try_normalize().unwrap_or(DVec3::Y);
        let y = d.y;
        let horizon = self.horizon.as_dvec3();
        let mut c = if y >= 0.0 {
            let t = (1.0 - y).powi(4);
            self.zenith.as_dvec3().lerp(horizon, t)
        } else {
            let t = (1.0 + y).powi(12);
            self.ground.as_dvec3().lerp(horizon, t)
        };
        let sun = self
            .sun_direction
            .as_dvec3()
            .try_normalize()
            .unwrap_or(DVec3::Y);
        let angle = d.dot(sun).clamp(-1.0, 1.0).acos();
        let r = (self.sun_radius as f64).max(1e-4);
        if angle <= r {
            c += self.sun.as_dvec3();
        } else if y > -0.05 {
            let glow = (-(angle - r) / (4.0 * r)).exp() + 0.25 * (-(angle - r) / 0.4).exp();
            c += self.glow.as_dvec3() * glow;
        }
        c
    }

    /// The sky as an equirectangular map `width` texels across and half as tall, each texel
    /// the mean of 2×2 samples inside it.
    pub fn to_map(&self, width: u32) -> EnvironmentMap {
        let width = width.clamp(2, EnvironmentMap::MAX_WIDTH);
        let height = (width / 2).max(1);
        let mut texels = Vec::with_capacity((width * height) as usize);
        for y in 0..height {
            for x in 0..width {
                let mut sum = DVec3::ZERO;
                for (sx, sy) in [(0.25, 0.25), (0.75, 0.25), (0.25, 0.75), (0.75, 0.75)] {
                    let uv = DVec2::new(
                        (x as f64 + sx) / width as f64,
                        (y as f64 + sy) / height as f64,
                    );
                    sum += self.radiance(equirect_direction(uv));
                }
                texels.push((sum * 0.25).as_vec3());
            }
        }
        EnvironmentMap::new(width, height, texels)
            .unwrap_or_else(|e| unreachable!("a sky's map is valid: {e}"))
    }
}

/// How finely the renderer keeps an environment: the irradiance's spherical-harmonic order,
/// the prefiltered cube's size, and the samples per texel of its prefilter.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct EnvironmentQuality {
    /// 0 (a constant), 1 (four coefficients) or 2 (nine).
    pub irradiance_order: u32,
    /// Texels per side of the prefiltered cube's level 0 (a power of two, 8 to 1024).
    pub specular_size: u32,
    /// Importance samples per texel of the prefiltered cube's level 0 (1 to 4096); each level
    /// below takes twice as many, up to 4096.
    pub prefilter_samples: u32,
}

impl Default for EnvironmentQuality {
    fn default() -> Self {
        Self {
            irradiance_order: 2,
            specular_size: 128,
            prefilter_samples: 64,
        }
    }
}

impl EnvironmentQuality {
    /// The quality as the renderer uses it: order ≤ 2, a power-of-two size in [8, 1024],
    /// samples in [1, 4096].
    pub fn sanitized(&self) -> Self {
        Self {
            irradiance_order: self.irradiance_order.min(2),
            specular_size: self
                .specular_size
                .clamp(8, 1024)
                .next_power_of_two()
                .min(1024),
            prefilter_samples: self.prefilter_samples.clamp(1, 4096),
        }
    }
}

/// Light from the sky, and the sky drawn behind the geometry. One per world: the renderer uses
/// the first it finds.
///
/// ```
/// use glint_scene::{Environment, Sky, hecs::World};
///
/// let mut world = World::new();
/// world.spawn((Environment::sky(Sky::default()).with_intensity(0.8),));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Environment {
    /// The radiance from every direction.
    pub map: EnvironmentMap,
    /// Scales the map (finite, ≥ 0).
    pub intensity: f32,
    /// Turns the map about the world's +Y axis (radians, counter-clockwise seen from above).
    pub rotation: f32,
    /// Draws the map behind the geometry where nothing covers it (otherwise the camera's
    /// clear colour stays).
    pub skybox: bool,
    /// How finely the renderer keeps it.
    pub quality: EnvironmentQuality,
}

impl Environment {
    /// An environment of `map`, intensity 1, unturned, with a skybox.
    pub fn from_map(map: EnvironmentMap) -> Self {
        Self {
            map,
            intensity: 1.0,
            rotation: 0.0,
            skybox: true,
            quality: EnvironmentQuality::default(),
        }
    }

    /// An environment of `sky`, made into a 512×256 map.
    pub fn sky(sky: Sky) -> Self {
        Self::from_map(sky.to_map(512))
    }

    /// This environment at `intensity`.
    pub fn with_intensity(self, intensity: f32) -> Self {
        Self { intensity, ..self }
    }

    /// This environment turned by `rotation` radians about +Y.
    pub fn with_rotation(self, rotation: f32) -> Self {
        Self { rotation, ..self }
    }

    /// This environment drawn behind the geometry (`true`, the default) or only lighting it
    /// (`false`: the camera's clear colour shows where nothing covers it).
    ///
    /// ```
    /// use glint_scene::{Environment, Sky};
    ///
    /// let lighting_only = Environment::sky(Sky::default()).with_skybox(false);
    /// assert!(!lighting_only.skybox);
    /// ```
    pub fn with_skybox(self, skybox: bool) -> Self {
        Self { skybox, ..self }
    }

    /// This environment kept at `quality` by the renderer.
    pub fn with_quality(self, quality: EnvironmentQuality) -> Self {
        Self { quality, ..self }
    }

    /// A world direction in the map's frame (turned back by `rotation`).
    pub fn to_map_frame(&self, dir: DVec3) -> DVec3 {
        glam::DQuat::from_rotation_y(-(self.rotation as f64)) * dir
    }

    /// Radiance arriving from world direction `dir`, with intensity and rotation.
    pub fn radiance(&self, dir: DVec3) -> DVec3 {
        self.map.radiance(self.to_map_frame(dir)) * self.intensity as f64
    }

    /// Whether its numbers can be used (finite, non-negative intensity and finite rotation).
    pub fn is_usable(&self) -> bool {
        self.intensity.is_finite() && self.intensity >= 0.0 && self.rotation.is_finite()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equirect_mapping_round_trips() {
        for uv in [
            DVec2::new(0.5, 0.5),
            DVec2::new(0.1, 0.3),
            DVec2::new(0.9, 0.8),
        ] {
            let back = equirect_uv(equirect_direction(uv));
            assert!((back - uv).length() < 1e-12, "{uv} → {back}");
        }
        assert!((equirect_direction(DVec2::new(0.5, 0.5)) - DVec3::NEG_Z).length() < 1e-12);
        assert!((equirect_direction(DVec2::new(0.75, 0.5)) - DVec3::X).length() < 1e-12);
    }

    #[test]
    fn texel_solid_angles_sum_to_the_sphere() {
        let map = Sky::default().to_map(64);
        let sum: f64 = (0..map.height())
            .map(|y| map.texel_solid_angle(y))
            .sum::<f64>()
            * map.width() as f64;
        assert!((sum - 4.0 * PI).abs() < 1e-9, "{sum}");
    }

    #[test]
    fn constant_map_has_irradiance_equal_to_its_color() {
        let c = Vec3::new(0.3, 0.5, 2.0);
        for map in [
            EnvironmentMap::new(32, 16, vec![c; 512]).unwrap(),
            EnvironmentMap::constant(c),
        ] {
            let sh = map.irradiance_sh(2);
            for n in [
                DVec3::Y,
                DVec3::NEG_X,
                DVec3::new(0.3, -0.5, 0.8).normalize(),
            ] {
                let e: DVec3 = sh.iter().zip(sh_basis(n)).map(|(c, b)| *c * b).sum();
                assert!((e - c.as_dvec3()).abs().max_element() < 1e-3 * 2.0, "{e}");
            }
        }
    }

    #[test]
    fn irradiance_of_a_bright_band_matches_the_cosine_integral() {
        // Upper hemisphere 1, lower 0: E(up) = 1, E(down) = 0, E(side) = 1/2.
        let (w, h) = (256, 128);
        let texels = (0..w * h)
            .map(|i| if i / w < h / 2 { Vec3::ONE } else { Vec3::ZERO })
            .collect();
        let map = EnvironmentMap::new(w, h, texels).unwrap();
        let sh = map.irradiance_sh(2);
        let e = |n: DVec3| -> f64 { sh.iter().zip(sh_basis(n)).map(|(c, b)| c.x * b).sum() };
        assert!((e(DVec3::Y) - 1.0).abs() < 0.07, "{}", e(DVec3::Y));
        assert!(e(DVec3::NEG_Y).abs() < 0.07, "{}", e(DVec3::NEG_Y));
        assert!((e(DVec3::X) - 0.5).abs() < 1e-3, "{}", e(DVec3::X));
    }

    #[test]
    fn bad_texels_are_zero_and_bad_sizes_refused() {
        let map = EnvironmentMap::new(
            2,
            1,
            vec![Vec3::new(f32::NAN, f32::INFINITY, -1.0), Vec3::ONE],
        )
        .unwrap();
        assert_eq!(map.texels()[0], Vec3::ZERO);
        assert!(matches!(
            EnvironmentMap::new(16384, 8192, Vec::new()),
            Err(EnvironmentError::TooLarge {
                width: 16384,
                height: 8192
            })
        ));
        assert!(matches!(
            EnvironmentMap::new(0, 4, Vec::new()),
            Err(EnvironmentError::Empty { .. })
        ));
        assert!(matches!(
            EnvironmentMap::new(4, 2, vec![Vec3::ONE; 3]),
            Err(EnvironmentError::WrongLength { got: 3, .. })
        ));
    }

    #[test]
    fn mips_round_down_as_the_gpu_sizes_them() {
        // 100 × 50 → 50 × 25 → 25 × 12 → 12 × 6 → 6 × 3 → 3 × 1 → 1 × 1: seven levels, as
        // floor(log2(100)) + 1.
        let mut level = (100, 50, vec![Vec3::ONE; 5000]);
        let mut sizes = vec![(level.0, level.1)];
        while (level.0, level.1) != (1, 1) {
            level = half_size(level.0, level.1, &level.2);
            assert_eq!(level.2.len(), (level.0 * level.1) as usize);
            assert!(level.2.iter().all(|t| *t == Vec3::ONE));
            sizes.push((level.0, level.1));
        }
        assert_eq!(sizes.len(), 7, "{sizes:?}");
        assert_eq!(sizes[2], (25, 12));
    }

    #[test]
    fn levels_follow_shininess_and_stay_in_range() {
        let levels = prefilter_levels(128);
        assert_eq!(levels, 7);
        assert_eq!(prefilter_level(0.0, 128, levels), 6.0);
        assert_eq!(prefilter_level(1e6, 128, levels), 0.0);
        assert!(prefilter_level(f64::NAN, 128, levels).is_finite() || levels == 0);
        // The level whose exponent matches s/4 is the one chosen.
        let p = prefilter_exponent(32);
        let l = prefilter_level(4.0 * p, 128, levels);
        assert!((l - 2.0).abs() < 1e-9, "{l}");
    }
}
