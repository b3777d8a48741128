//! One light table per frame, built once at the top of [`crate::Renderer::render`] from the
//! snapshot: which lights cast shadows and where their maps sit, the settings all shadows share,
//! and the order of the light slots (each kind's shadow-casting lights first, where the lit
//! shader looks their shadows up). The plan key, the shadow pass and the lit pass read it and
//! never re-derive it. Each local light's bounds for the light clusters are
//! [`crate::lit::clusters`]'s, worked out from the lights in this slot order.
//!
//! A new light kind has one home here (its casters and slot order), its GPU struct and loop
//! (`lit/gpu_types.rs`, `lit/lit.wgsl`), its bound (`lit/clusters.rs`) where it is local, and
//! its shading in `glint-reference` (`docs/lights.md` lists the places).

use std::fmt;

use glint_scene::{MAX_POINT_SHADOWS, MAX_SPOT_SHADOWS, RenderScene, ShadowFilter, ShadowSettings};

/// The widest and tallest shadow map: WebGPU's guaranteed 2D texture size.
pub const MAX_MAP_WIDTH: u32 = 8192;

/// The frame's lights as the passes use them: the shadow casters and their map, and the slots.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrameLights {
    /// The directional light that casts shadows (the first that asks), with its index among the
    /// scene's directional lights and its settings as the renderer uses them; it takes
    /// directional slot 0.
    pub sun: Option<(usize, ShadowSettings)>,
    /// The point lights that cast shadows: the first [`MAX_POINT_SHADOWS`] that ask and reach
    /// anything (a range > 0), by index; they take the first point slots, in order.
    pub point_casters: Vec<usize>,
    /// The spot lights that cast shadows, the same way ([`MAX_SPOT_SHADOWS`]).
    pub spot_casters: Vec<usize>,
    /// The settings all the frame's shadows share (filter, biases): the sun's where it casts,
    /// else the first shadowed point light's, else the first spot's.
    pub shadow_settings: Option<ShadowSettings>,
    /// Where each shadow sits in the map, where any light casts.
    pub shadow_layout: Option<ShadowLayout>,
}

impl FrameLights {
    /// The table of `scene`'s lights.
    pub fn of(scene: &RenderScene) -> Self {
        let sun = scene
            .directional_lights
            .iter()
            .enumerate()
            .find_map(|(i, l)| l.shadows.map(|s| (i, s.sanitized())));
        let point_casters: Vec<usize> = scene
            .point_lights
            .iter()
            .enumerate()
            .filter(|(_, p)| p.light.shadows.is_some() && p.light.range > 0.0)
            .map(|(i, _)| i)
            .take(MAX_POINT_SHADOWS)
            .collect();
        let spot_casters: Vec<usize> = scene
            .spot_lights
            .iter()
            .enumerate()
            .filter(|(_, s)| s.light.shadows.is_some() && s.light.range > 0.0)
            .map(|(i, _)| i)
            .take(MAX_SPOT_SHADOWS)
            .collect();
        let point_settings = point_casters
            .first()
            .and_then(|&i| scene.point_lights[i].light.shadows)
            .map(|s| s.sanitized());
        let spot_settings = spot_casters
            .first()
            .and_then(|&i| scene.spot_lights[i].light.shadows)
            .map(|s| s.sanitized());
        let shadow_settings = sun.map(|(_, s)| s).or(point_settings).or(spot_settings);
        let shadow_layout = ShadowLayout::of(
            sun.map(|(_, s)| s),
            (point_casters.len() as u32, point_settings),
            (spot_casters.len() as u32, spot_settings),
        );
        Self {
            sun,
            point_casters,
            spot_casters,
            shadow_settings,
            shadow_layout,
        }
    }

    /// What of the shadows shapes the lit shader, where any light casts.
    pub fn shadow_shader(&self) -> Option<ShadowShader> {
        let settings = self.shadow_settings?;
        Some(ShadowShader {
            cascades: self.sun.map_or(0, |(_, s)| s.cascades),
            points: self.point_casters.len() as u32,
            spots: self.spot_casters.len() as u32,
            filter: settings.filter,
        })
    }

    /// The indices of `count` directional lights in slot order (the sun first).
    pub fn directional_slots(&self, count: usize) -> impl Iterator<Item = usize> + '_ {
        let sun = self
            .sun
            .as_ref()
            .map_or(&[][..], |(i, _)| std::slice::from_ref(i));
        slot_order(count, sun)
    }

    /// The indices of `count` point lights in slot order (the casters first).
    pub fn point_slots(&self, count: usize) -> impl Iterator<Item = usize> + '_ {
        slot_order(count, &self.point_casters)
    }

    /// The indices of `count` spot lights in slot order (the casters first).
    pub fn spot_slots(&self, count: usize) -> impl Iterator<Item = usize> + '_ {
        slot_order(count, &self.spot_casters)
    }
}

/// `0..count` with `first` (each below `count`) moved to the front, the rest in order.
fn slot_order(count: usize, first: &[usize]) -> impl Iterator<Item = usize> + '_ {
    first
        .iter()
        .copied()
        .filter(move |&i| i < count)
        .chain((0..count).filter(move |i| !first.contains(i)))
}

/// Where each shadow sits in the map: row 0 holds the cascades' squares (`resolution` texels),
/// then a row of six cube faces (`point_resolution` texels) per point light.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ShadowLayout {
    /// Side of each cascade's square, in texels.
    pub resolution: u32,
    /// Side of each cube face's square, in texels.
    pub point_resolution: u32,
    /// The directional light's cascades (0: none).
    pub cascades: u32,
    /// Shadow-casting point lights.
    pub points: u32,
    /// Side of each spot light's square, in texels.
    pub spot_resolution: u32,
    /// Shadow-casting spot lights.
    pub spots: u32,
}

impl ShadowLayout {
    /// The map's size in texels.
    pub fn size(&self) -> glam::UVec2 {
        let faces = if self.points > 0 { 6 } else { 0 };
        glam::UVec2::new(
            (self.cascades * self.resolution)
                .max(faces * self.point_resolution)
                .max(self.spots * self.spot_resolution),
            self.spot_row() + u32::from(self.spots > 0) * self.spot_resolution,
        )
    }

    /// The first texel row of the spot lights' squares.
    pub fn spot_row(&self) -> u32 {
        self.point_row(self.points)
    }

    /// The first texel row of point light `k`'s faces.
    pub fn point_row(&self, k: u32) -> u32 {
        u32::from(self.cascades > 0) * self.resolution + k * self.point_resolution
    }

    /// The map of a frame's shadows: the cascades at the sun's resolution, the cube faces at the
    /// first shadowed point light's, the spot squares at the first spot's, all made small enough
    /// for the map to fit [`MAX_MAP_WIDTH`] each way; `None` where nothing casts.
    fn of(
        sun: Option<ShadowSettings>,
        (count, point): (u32, Option<ShadowSettings>),
        (spot_count, spot): (u32, Option<ShadowSettings>),
    ) -> Option<Self> {
        let cascades = sun.map_or(0, |d| d.cascades);
        let resolution = sun.map_or(0, |d| d.resolution.min(MAX_MAP_WIDTH / cascades));
        let point_resolution = point.map_or(0, |s| {
            let room = (MAX_MAP_WIDTH - resolution) / count.max(1);
            s.resolution.min(MAX_MAP_WIDTH / 6).min(room)
        });
        let spot_resolution = spot.map_or(0, |s| {
            let height = u32::from(cascades > 0) * resolution + count * point_resolution;
            s.resolution
                .min(MAX_MAP_WIDTH / spot_count.max(1))
                .min(MAX_MAP_WIDTH.saturating_sub(height).max(16))
        });
        (cascades > 0 || count > 0 || spot_count > 0).then_some(Self {
            resolution,
            point_resolution,
            cascades,
            points: count,
            spot_resolution,
            spots: spot_count,
        })
    }
}

/// What of the shadows shapes the lit shader: the directional light's cascade count (0: it
/// casts none), how many point and spot lights cast, and the filter.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ShadowShader {
    /// The directional light's cascade count (0: it casts none).
    pub cascades: u32,
    /// How many point lights cast shadows.
    pub points: u32,
    /// How many spot lights cast shadows.
    pub spots: u32,
    /// The shadow filter.
    pub filter: ShadowFilter,
}

impl ShadowShader {
    /// The WGSL constants of its lookups (the filter itself is `lit/shadow_filter.wgsl`'s,
    /// chosen by [`ShadowShader::filter_features`]).
    pub(crate) fn wgsl_constants(&self) -> String {
        // How far sideways the filter reads, in texels (the normal offset scales with it).
        let reach = match self.filter {
            ShadowFilter::Hard => 1.0,
            ShadowFilter::Pcf3x3 => 2.0,
            ShadowFilter::Poisson16 => 2.5,
        };
        format!(
            "const SHADOW_CASCADES: u32 = {}u;\nconst DIRECTIONAL_SHADOW: bool = {};\n\
             const POINT_SHADOWS: u32 = {}u;\nconst SPOT_SHADOWS: u32 = {}u;\n\
             const SHADOW_REACH: f32 = {reach:?};\n",
            self.cascades.max(1),
            self.cascades > 0,
            self.points,
            self.spots
        )
    }

    /// The preprocessor features that pick the filter in `lit/shadow_filter.wgsl`.
    pub(crate) fn filter_features(&self) -> [(&'static str, bool); 3] {
        [
            ("SHADOW_HARD", self.filter == ShadowFilter::Hard),
            ("SHADOW_PCF", self.filter == ShadowFilter::Pcf3x3),
            ("SHADOW_POISSON", self.filter == ShadowFilter::Poisson16),
        ]
    }
}

impl fmt::Display for ShadowShader {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let filter = match self.filter {
            ShadowFilter::Hard => "1 tap",
            ShadowFilter::Pcf3x3 => "PCF 3×3",
            ShadowFilter::Poisson16 => "Poisson 16",
        };
        let mut parts = Vec::new();
        if self.cascades > 0 {
            parts.push(format!("{} cascades", self.cascades));
        }
        if self.points > 0 {
            parts.push(format!("{} point light cube maps", self.points));
        }
        if self.spots > 0 {
            parts.push(format!("{} spot light maps", self.spots));
        }
        write!(f, "{}, {filter}", parts.join(" + "))
    }
}

#[cfg(test)]
mod tests {
    use super::slot_order;

    #[test]
    fn casters_come_first_and_the_rest_keep_their_order() {
        let order = |count, first| slot_order(count, first).collect::<Vec<_>>();
        assert_eq!(order(5, &[3, 1]), [3, 1, 0, 2, 4]);
        assert_eq!(order(3, &[]), [0, 1, 2]);
        assert_eq!(order(0, &[0]), Vec::<usize>::new());
    }
}
