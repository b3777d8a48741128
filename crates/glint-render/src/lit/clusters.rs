//! Clustered light lists: the view frustum cut into screen tiles × depth slices, and for each
//! cluster the point and spot lights whose bound reaches it, built on the CPU once per camera
//! per frame. The lit shader finds its fragment's cluster from its pixel and view depth and
//! loops over that cluster's lists only.
//!
//! Culling is exact, not approximate: a point or spot light is exactly 0 past its range (the
//! range window) and outside its cone, so a light left out of a cluster adds nothing there, and
//! the lists keep the light slots' order, so the sum is the one a loop over every light makes.
//! Every bound is widened by a margin that covers the GPU's f32 rounding of depth, pixel and
//! distance.
//!
//! The lists sit in one `u32` buffer: four words per cluster (its first entry, its point and
//! spot counts, and flags: the shadow-casting lights that reach it, and [`IDENTITY`]), one more
//! header that stays empty (fragments outside the grid), then the entries. A cluster reached
//! by more than [`MAX_CLUSTER_LIGHTS`] lights keeps no list: its flag says "every light", so a
//! crowded cluster is slow, never wrong ([`ClusterStats::overflowed`] counts them).

use glam::{DVec3, UVec2};
use glint_scene::{CameraView, PointLightItem, RenderScene, SpotLightItem};

/// Pixels per side of a screen tile, and depth slices between the nearest and farthest light.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ClusterGrid {
    /// The side of a screen tile in pixels, at most: a small frame keeps at least
    /// [`MIN_TILES_ACROSS`] tiles across its longer side.
    pub tile: u32,
    /// Depth slices at most, spaced evenly in log depth from the nearest light's reach to the
    /// farthest (fewer where the lights are deep enough to span several).
    pub slices: u32,
    /// Cull per cluster even where it does not pay ([`clusters_pay`]): for tests that compare
    /// the clusters with the loop over every light.
    pub always: bool,
}

/// The fewest tiles across a frame's longer side: a small frame's tiles shrink so that a
/// cluster still holds a small share of the lights.
pub const MIN_TILES_ACROSS: u32 = 16;

impl Default for ClusterGrid {
    /// Tiles of up to 64 pixels × 16 slices (chosen by measurement: `docs/performance.md`).
    fn default() -> Self {
        Self {
            tile: 64,
            slices: 16,
            always: false,
        }
    }
}

impl ClusterGrid {
    /// The side of a tile of a frame of `size`, in pixels.
    pub fn tile_size(&self, size: UVec2) -> u32 {
        let longer = size.x.max(size.y).max(1);
        self.tile.min(longer.div_ceil(MIN_TILES_ACROSS)).max(1)
    }

    /// Tiles across and down a frame of `size`.
    pub fn tiles(&self, size: UVec2) -> UVec2 {
        let tile = self.tile_size(size);
        UVec2::new(size.x.max(1).div_ceil(tile), size.y.max(1).div_ceil(tile))
    }

    /// Clusters of a frame of `size`.
    pub fn clusters(&self, size: UVec2) -> u32 {
        let t = self.tiles(size);
        t.x * t.y * self.slices.max(1)
    }
}

/// The most lights one cluster lists; a cluster reached by more lists every light.
pub const MAX_CLUSTER_LIGHTS: u32 = 256;
/// Words per cluster header.
pub const HEADER_WORDS: usize = 4;
/// The header flag of a cluster that lists every light (it overflowed).
pub const IDENTITY: u32 = 1 << 31;
/// The most shadow-casting lights of one kind (the caster bits of a header: points in bits
/// 0–7, spots in 8–15).
const CASTER_BITS: usize = 8;

/// A light's bounding sphere, camera-relative; an infinite radius reaches every cluster.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightBound {
    /// Camera-relative centre.
    pub center: DVec3,
    /// Radius (world units); `INFINITY` for a light without a range.
    pub radius: f64,
}

/// Widens a bound by what f32 rounding on the GPU may add to a light's reach.
fn widened(center: DVec3, radius: f64) -> LightBound {
    LightBound {
        center,
        radius: radius * (1.0 + 1e-3) + 1e-5 * center.length() + 1e-6,
    }
}

/// The bound of point light `item` seen from `origin`, or `None` where it reaches nothing.
pub fn point_bound(item: &PointLightItem, origin: DVec3) -> Option<LightBound> {
    let range = item.light.range as f64;
    // NaN and ≤ 0 reach nothing (the lit pass gives them no radiance).
    (range > 0.0).then(|| widened(item.position - origin, range))
}

/// The bound of spot light `item` seen from `origin`: the smallest sphere around its cone cut
/// off at its range, or `None` where it reaches nothing.
pub fn spot_bound(item: &SpotLightItem, origin: DVec3) -> Option<LightBound> {
    let range = item.light.range as f64;
    // NaN and ≤ 0 reach nothing.
    if range.is_nan() || range <= 0.0 {
        return None;
    }
    let apex = item.position - origin;
    if !range.is_finite() {
        return Some(widened(apex, range));
    }
    let (cos_outer, _) = item.light.cone_terms();
    let cos = f64::from(cos_outer).clamp(0.0, 1.0);
    let sin = (1.0 - cos * cos).sqrt();
    let axis = item.direction.normalize_or_zero();
    // Narrower than 45°: the sphere through the apex and the rim of the cap; wider: the sphere
    // around the rim, which holds the apex and the cap.
    let (offset, radius) = if cos > std::f64::consts::FRAC_1_SQRT_2 {
        let r = range / (2.0 * cos);
        (r, r)
    } else {
        (range * cos, range * sin)
    };
    Some(widened(apex + axis * offset, radius))
}

/// Whether culling `view`'s point and spot lights per cluster pays. It does not where the lights
/// reach most of the frame each (a few large lamps): then the loop over every light, from
/// uniform arrays with its bounds compiled in, costs less than a loop over a cluster's list
/// (about half as much per light on lavapipe, measured with scene A's eight lamps). The share of
/// the frame a light reaches is estimated from its bounding sphere on screen; a light outside
/// the view reaches none of it.
pub fn clusters_pay(scene: &RenderScene, view: &CameraView) -> bool {
    let origin = view.position;
    let bounds = scene
        .point_lights
        .iter()
        .map(|p| point_bound(p, origin))
        .chain(scene.spot_lights.iter().map(|s| spot_bound(s, origin)));
    let to_view = view.rotation.inverse();
    let camera = &view.camera;
    let tan_y = ((camera.fov_y as f64).clamp(1e-4, std::f64::consts::PI - 1e-4) * 0.5).tan();
    let tan_x = tan_y * camera.aspect();
    let near = (camera.near as f64).max(1e-7);
    let (mut lights, mut reach) = (0usize, 0.0f64);
    for b in bounds.flatten() {
        lights += 1;
        let v = to_view * b.center;
        let (x, y, z, r) = (v.x, v.y, -v.z, b.radius);
        let outside = z + r <= near
            || x.abs() > z * tan_x + r * (1.0 + tan_x * tan_x).sqrt()
            || y.abs() > z * tan_y + r * (1.0 + tan_y * tan_y).sqrt();
        reach += if outside {
            0.0
        } else if !r.is_finite() || z - r <= near {
            1.0
        } else {
            // The sphere's disc on screen over the screen's area (NDC: 2 × 2).
            let rho = r / ((z - r) * tan_y);
            (std::f64::consts::PI * rho * rho / camera.aspect() / 4.0).min(1.0)
        };
    }
    lights > 0 && reach < 0.5 * lights as f64
}

/// How one frame's clusters came out.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ClusterStats {
    /// The grid's tiles across and down.
    pub tiles: UVec2,
    /// A tile's side in pixels (chosen per frame from the lights' size on screen).
    pub tile: u32,
    /// Depth slices.
    pub slices: u32,
    /// The view depths the slices span (the nearest and farthest reach of any light).
    pub depth_range: (f32, f32),
    /// List entries over all clusters (a light counts once per cluster it reaches).
    pub entries: u32,
    /// Clusters that list at least one light.
    pub occupied: u32,
    /// The longest list.
    pub max_lights: u32,
    /// Clusters reached by more than [`MAX_CLUSTER_LIGHTS`] lights (or past the frame's
    /// [`MAX_ENTRIES`]), which loop over every light instead.
    pub overflowed: u32,
    /// CPU milliseconds spent building the lists (the only figure here that is not the same
    /// from run to run).
    pub build_ms: f64,
}

impl ClusterStats {
    /// Clusters of the grid.
    pub fn clusters(&self) -> u32 {
        self.tiles.x * self.tiles.y * self.slices
    }

    /// The mean list length over the grid's clusters.
    pub fn mean_lights(&self) -> f64 {
        f64::from(self.entries) / f64::from(self.clusters().max(1))
    }
}

/// What the lit shader reads besides the lists: the view direction and where the slices start,
/// and the grid's size with the slices' scale (`FrameUniforms::cluster_*` in `lit.wgsl`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ClusterUniforms {
    /// xyz: the camera's unit forward (camera-relative world), w: the depth the slices start at.
    pub view: glam::Vec4,
    /// x, y: tiles across and down, z: slices, w: slices per unit of ln(depth).
    pub grid: glam::Vec4,
    /// x: a tile's side in pixels.
    pub tile: glam::Vec4,
}

/// The lights of one frame in the lit pass's slot order, with their bounds (`None`: reaches
/// nothing); the first `*_casters` of each kind cast shadows.
pub struct ClusterLights<'a> {
    /// Point lights in slot order.
    pub points: &'a [Option<LightBound>],
    /// How many of them (the first) cast shadows.
    pub point_casters: usize,
    /// Spot lights in slot order.
    pub spots: &'a [Option<LightBound>],
    /// How many of them (the first) cast shadows.
    pub spot_casters: usize,
}

/// The camera's projection as the cluster build needs it.
struct Frustum {
    /// World → view rotation.
    to_view: glam::DQuat,
    /// tan of the half field of view, across and up.
    tan: glam::DVec2,
    shift: glam::DVec2,
    size: glam::DVec2,
    near: f64,
    far: f64,
}

impl Frustum {
    fn of(view: &CameraView, size: UVec2) -> Self {
        let camera = &view.camera;
        let fov = (camera.fov_y as f64).clamp(1e-4, std::f64::consts::PI - 1e-4);
        let tan_y = (fov * 0.5).tan();
        let near = (camera.near as f64).max(1e-7);
        Self {
            to_view: view.rotation.inverse(),
            tan: glam::DVec2::new(tan_y * camera.aspect(), tan_y),
            shift: view.lens_shift,
            size: size.as_dvec2(),
            near,
            far: (camera.far as f64).max(near * (1.0 + 1e-6)),
        }
    }

    /// The pixel span (x min, x max, y min, y max) of a view-space box x, y ∈ [lo, hi] over
    /// depths [za, zb], 0 < za ≤ zb.
    fn pixels(&self, lo: glam::DVec2, hi: glam::DVec2, za: f64, zb: f64) -> [f64; 4] {
        // x / z is smallest at the far depth where x ≥ 0, at the near one where x < 0.
        let least = |v: f64| if v >= 0.0 { v / zb } else { v / za };
        let most = |v: f64| if v >= 0.0 { v / za } else { v / zb };
        let ndc_lo = glam::DVec2::new(least(lo.x), least(lo.y)) / self.tan + self.shift;
        let ndc_hi = glam::DVec2::new(most(hi.x), most(hi.y)) / self.tan + self.shift;
        // Screen y runs down.
        [
            (ndc_lo.x * 0.5 + 0.5) * self.size.x,
            (ndc_hi.x * 0.5 + 0.5) * self.size.x,
            (0.5 - ndc_hi.y * 0.5) * self.size.y,
            (0.5 - ndc_lo.y * 0.5) * self.size.y,
        ]
    }
}

/// The most clusters a frame's grid has (its headers are 16 bytes each: 4 MiB).
pub const MAX_CLUSTERS: u32 = 1 << 18;
/// The smallest tile side, in pixels.
pub const MIN_TILE: u32 = 4;
/// The most depth slices.
pub const MAX_SLICES: u32 = 64;
/// The most list entries of a frame (64 MiB): clusters past it list every light instead.
pub const MAX_ENTRIES: u32 = 1 << 24;

/// One light placed in view space: x right, y up, z its depth along the view.
#[derive(Clone, Copy)]
struct Placed {
    kind: usize,
    slot: u32,
    caster: bool,
    center: DVec3,
    radius: f64,
}

/// Clusters a light reaches: a slice and a rectangle of tiles in it.
#[derive(Clone, Copy)]
struct Span {
    slice: u32,
    x: (u32, u32),
    y: (u32, u32),
}

/// Builds cluster lists frame after frame, keeping its memory.
#[derive(Default)]
pub struct ClusterBuilder {
    placed: Vec<Placed>,
    /// Each placed light's spans, in order, and where each light's start.
    spans: Vec<Span>,
    starts: Vec<usize>,
    radii: Vec<f64>,
    /// Per cluster: its point and spot counts, then the next entry to write of each.
    counts: [Vec<u32>; 2],
    masks: Vec<u32>,
    /// The buffer as the shader reads it.
    words: Vec<u32>,
}

impl ClusterBuilder {
    /// The lists of `lights` for `view`'s frame of `size` on `grid`: the buffer's words, what
    /// the shader reads with them, and the frame's statistics.
    ///
    /// The tiles are as small as the lights seen (the median light's radius on screen, at
    /// least [`MIN_TILE`] pixels, at most the grid's tile), so that a cluster lists about the
    /// lights that reach its pixels whatever their size.
    pub fn build(
        &mut self,
        grid: ClusterGrid,
        view: &CameraView,
        size: UVec2,
        lights: &ClusterLights<'_>,
    ) -> (&[u32], ClusterUniforms, ClusterStats) {
        let frustum = Frustum::of(view, size);

        // Each light in view space, in slot order, points first.
        self.placed.clear();
        for (kind, (bounds, casters)) in [
            (lights.points, lights.point_casters),
            (lights.spots, lights.spot_casters),
        ]
        .into_iter()
        .enumerate()
        {
            for (slot, bound) in bounds.iter().enumerate() {
                if let Some(b) = bound {
                    let v = frustum.to_view * b.center;
                    self.placed.push(Placed {
                        kind,
                        slot: slot as u32,
                        caster: slot < casters.min(CASTER_BITS),
                        center: DVec3::new(v.x, v.y, -v.z),
                        radius: b.radius,
                    });
                }
            }
        }
        // The slices span the depths where any light reaches (no light reaches nearer or
        // farther, so a fragment outside them has no local light).
        let (mut z0, mut z1) = (f64::INFINITY, 0.0f64);
        // Each light's radius over its depth: its size on screen.
        self.radii.clear();
        for p in &self.placed {
            let (c, r) = (p.center, p.radius);
            if c.z + r > frustum.near && c.z - r < frustum.far {
                z0 = z0.min(c.z - r);
                z1 = z1.max(c.z + r);
                if r.is_finite() {
                    self.radii.push(r / c.z.max(frustum.near));
                }
            }
        }
        if z0 > z1 {
            // No light reaches the view: every cluster stays empty.
            (z0, z1) = (frustum.near, frustum.far);
        }
        let z0 = z0.max(frustum.near) * (1.0 - 1e-4);
        let z1 = z1.min(frustum.far).max(z0 * (1.0 + 1e-3)) * (1.0 + 1e-4);
        let median = (!self.radii.is_empty()).then(|| {
            let mid = self.radii.len() / 2;
            *self.radii.select_nth_unstable_by(mid, f64::total_cmp).1
        });
        // Slices no thinner than the median light is deep (a thinner slice lists the same
        // lights as its neighbours, at a cost), at most the grid's.
        let slices = median.map_or(grid.slices, |m| {
            let needed = ((z1 / z0).ln() / (2.0 * m).ln_1p()).ceil();
            grid.slices
                .min(needed.clamp(1.0, f64::from(u32::MAX)) as u32)
        });
        let slices = slices.clamp(1, MAX_SLICES);
        let scale = f64::from(slices) / (z1 / z0).ln();
        let slice_of = |z: f64| ((z / z0).ln() * scale).floor();
        let slice_start = |s: u32| z0 * (f64::from(s) / scale).exp();

        // Tiles about the median light's radius on screen, within the grid's bounds.
        let half_height = 0.5 * frustum.size.y / frustum.tan.y;
        let mut tile = grid.tile_size(size);
        if let Some(m) = median {
            tile = tile.min((m * half_height).max(f64::from(MIN_TILE)) as u32);
        }
        let tiles_of = |t: u32| UVec2::new(size.x.max(1).div_ceil(t), size.y.max(1).div_ceil(t));
        while {
            let t = tiles_of(tile);
            u64::from(t.x) * u64::from(t.y) * u64::from(slices) > u64::from(MAX_CLUSTERS)
        } {
            tile += tile.div_ceil(4);
        }
        let tiles = tiles_of(tile);
        let count = (tiles.x * tiles.y * slices) as usize;

        // Each light's spans: per slice it crosses, its widest cross-section there projected to
        // a rectangle of tiles (a one-pixel margin for the fragment's rounding).
        self.spans.clear();
        self.starts.clear();
        for p in &self.placed {
            self.starts.push(self.spans.len());
            let (c, r) = (p.center, p.radius);
            let (front, back) = (c.z - r, c.z + r);
            if back <= z0 || front >= z1 {
                continue;
            }
            if !r.is_finite() {
                for slice in 0..slices {
                    self.spans.push(Span {
                        slice,
                        x: (0, tiles.x - 1),
                        y: (0, tiles.y - 1),
                    });
                }
                continue;
            }
            let last_slice = f64::from(slices - 1);
            let first = slice_of(front.max(z0)).clamp(0.0, last_slice) as u32;
            let last = slice_of(back.min(z1)).clamp(0.0, last_slice) as u32;
            for slice in first..=last {
                let za = slice_start(slice).max(front).max(z0);
                let zb = slice_start(slice + 1).min(back).max(za);
                let nearest = (c.z.clamp(za, zb) - c.z).abs();
                let rr = (r * r - nearest * nearest).max(0.0).sqrt();
                let lo = glam::DVec2::new(c.x - rr, c.y - rr);
                let hi = glam::DVec2::new(c.x + rr, c.y + rr);
                let [x0, x1, y0, y1] = frustum.pixels(lo, hi, za, zb);
                let t = f64::from(tile);
                let span = |a: f64, b: f64, n: u32| -> Option<(u32, u32)> {
                    let (a, b) = ((a - 1.0) / t, (b + 1.0) / t);
                    let last = f64::from(n - 1);
                    (b >= 0.0 && a < f64::from(n)).then(|| {
                        (
                            a.floor().clamp(0.0, last) as u32,
                            b.floor().clamp(0.0, last) as u32,
                        )
                    })
                };
                if let (Some(x), Some(y)) = (span(x0, x1, tiles.x), span(y0, y1, tiles.y)) {
                    self.spans.push(Span { slice, x, y });
                }
            }
        }
        self.starts.push(self.spans.len());

        // Count each cluster's lights (the casters are bits of its header, not entries).
        for counts in &mut self.counts {
            counts.clear();
            counts.resize(count, 0);
        }
        self.masks.clear();
        self.masks.resize(count, 0);
        let clusters_of = |s: Span| {
            (s.y.0..=s.y.1).flat_map(move |y| {
                let row = ((s.slice * tiles.y + y) * tiles.x) as usize;
                (s.x.0..=s.x.1).map(move |x| row + x as usize)
            })
        };
        for (i, p) in self.placed.iter().enumerate() {
            for &s in &self.spans[self.starts[i]..self.starts[i + 1]] {
                for c in clusters_of(s) {
                    if p.caster {
                        self.masks[c] |= 1 << (p.slot as usize + p.kind * CASTER_BITS);
                    } else {
                        self.counts[p.kind][c] += 1;
                    }
                }
            }
        }

        // Headers, then the empty one, then the lists; the counts become each list's cursor.
        let mut stats = ClusterStats {
            tiles,
            tile,
            slices,
            depth_range: (z0 as f32, z1 as f32),
            ..Default::default()
        };
        let unshadowed = |n: usize, casters: usize| (n - casters.min(n)) as u32;
        let every = [
            unshadowed(lights.points.len(), lights.point_casters),
            unshadowed(lights.spots.len(), lights.spot_casters),
        ];
        self.words.clear();
        self.words.resize((count + 1) * HEADER_WORDS, 0);
        let mut next = self.words.len() as u32;
        for c in 0..count {
            let (p, s) = (self.counts[0][c], self.counts[1][c]);
            let n = p + s;
            let header = &mut self.words[c * HEADER_WORDS..][..HEADER_WORDS];
            if n > MAX_CLUSTER_LIGHTS || next + n > MAX_ENTRIES {
                stats.overflowed += 1;
                header.copy_from_slice(&[0, every[0], every[1], self.masks[c] | IDENTITY]);
                // Nothing to write: the cursors point nowhere.
                self.counts[0][c] = u32::MAX;
            } else {
                header.copy_from_slice(&[next, p, s, self.masks[c]]);
                self.counts[0][c] = next;
                self.counts[1][c] = next + p;
                next += n;
            }
            stats.entries += n;
            stats.occupied += u32::from(n > 0 || self.masks[c] != 0);
            stats.max_lights = stats.max_lights.max(n);
        }
        // Whole vec4s: the headers are read as `array<vec4<u32>>` from the same buffer.
        self.words
            .resize((next as usize).next_multiple_of(HEADER_WORDS), 0);
        // The lists, each in slot order (the lights are walked in it).
        for (i, p) in self.placed.iter().enumerate() {
            if p.caster {
                continue;
            }
            for &s in &self.spans[self.starts[i]..self.starts[i + 1]] {
                for c in clusters_of(s) {
                    if self.counts[0][c] == u32::MAX {
                        continue;
                    }
                    let cursor = &mut self.counts[p.kind][c];
                    self.words[*cursor as usize] = p.slot;
                    *cursor += 1;
                }
            }
        }
        let forward = view.rotation * DVec3::NEG_Z;
        let uniforms = ClusterUniforms {
            view: forward.as_vec3().extend(z0 as f32),
            grid: glam::Vec4::new(tiles.x as f32, tiles.y as f32, slices as f32, scale as f32),
            tile: glam::Vec4::new(tile as f32, 0.0, 0.0, 0.0),
        };
        (&self.words, uniforms, stats)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DQuat, DVec2, Vec3};
    use glint_scene::{Camera, PointLight};

    fn view(size: UVec2) -> CameraView {
        let rotation = DQuat::from_rotation_x(-0.6) * DQuat::from_rotation_y(0.3);
        CameraView {
            entity: hecs::Entity::DANGLING,
            camera: Camera::default().with_size(size.x, size.y),
            position: DVec3::new(1.0, 4.0, 9.0),
            rotation,
            prev_position: DVec3::new(1.0, 4.0, 9.0),
            prev_rotation: rotation,
            lens_shift: DVec2::ZERO,
            cut: false,
        }
    }

    /// The cluster the shader picks for camera-relative `p` (in f64: the test is of the lists,
    /// the margins cover f32).
    fn cluster_at(view: &CameraView, u: &ClusterUniforms, p: DVec3) -> Option<usize> {
        let clip = view.relative_view_projection() * p.extend(1.0);
        if clip.w <= 0.0 {
            return None;
        }
        let ndc = clip.truncate() / clip.w;
        if ndc.x.abs() > 1.0 || ndc.y.abs() > 1.0 {
            return None;
        }
        let size = view.camera.size.as_dvec2();
        let px = DVec2::new((ndc.x * 0.5 + 0.5) * size.x, (0.5 - ndc.y * 0.5) * size.y);
        let depth = p.dot(u.view.truncate().as_dvec3());
        let s = ((depth / f64::from(u.view.w)).ln() * f64::from(u.grid.w)).floor();
        if !(s >= 0.0 && s < f64::from(u.grid.z)) {
            return None;
        }
        let t = (px / f64::from(u.tile.x))
            .floor()
            .min(u.grid.truncate().truncate().as_dvec2() - 1.0);
        Some(((s * f64::from(u.grid.y) + t.y) * f64::from(u.grid.x) + t.x) as usize)
    }

    fn header(words: &[u32], c: usize) -> [u32; 4] {
        words[c * HEADER_WORDS..][..HEADER_WORDS]
            .try_into()
            .unwrap()
    }

    /// Every point that a light reaches lies in a cluster that lists it (sampled densely around
    /// each light), for lights near, far, behind the camera, at it, straddling edges, huge and
    /// tiny.
    #[test]
    fn every_point_a_light_reaches_is_in_a_cluster_listing_it() {
        let size = UVec2::new(320, 180);
        let view = view(size);
        let grid = ClusterGrid {
            tile: 32,
            slices: 12,
            ..Default::default()
        };
        let lights = [
            (DVec3::new(0.0, 0.0, 0.0), 1.0),    // at the camera
            (DVec3::new(0.3, -2.0, -6.0), 1.5),  // in view
            (DVec3::new(2.0, -3.0, -12.0), 0.7), // farther
            (DVec3::new(0.0, 0.0, 8.0), 2.0),    // behind the camera
            (DVec3::new(-4.0, -1.0, -5.0), 3.0), // across the left edge
            (DVec3::new(0.5, -1.0, -4.0), 1e-3), // tiny
            (DVec3::new(0.0, -1.0, -4.0), 1e5),  // huge
        ];
        let bounds: Vec<_> = lights
            .iter()
            .map(|&(c, r)| Some(widened(view.rotation * c, r)))
            .collect();
        let mut builder = ClusterBuilder::default();
        let input = ClusterLights {
            points: &bounds,
            point_casters: 1,
            spots: &[],
            spot_casters: 0,
        };
        let (words, u, stats) = builder.build(grid, &view, size, &input);
        assert_eq!(stats.overflowed, 0);
        let mut checked = 0;
        let mut rng = 12345u64;
        let mut next = || {
            rng = rng
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (rng >> 11) as f64 / (1u64 << 53) as f64
        };
        for (slot, &(c, r)) in lights.iter().enumerate() {
            let r = r.min(50.0);
            for _ in 0..4000 {
                let d = DVec3::new(next() * 2.0 - 1.0, next() * 2.0 - 1.0, next() * 2.0 - 1.0);
                if d.length_squared() > 1.0 {
                    continue;
                }
                let p = view.rotation * (c + d * r);
                let Some(cluster) = cluster_at(&view, &u, p) else {
                    continue;
                };
                let [first, points, _, mask] = header(words, cluster);
                let listed = if slot == 0 {
                    mask & 1 != 0
                } else {
                    words[first as usize..][..points as usize].contains(&(slot as u32))
                };
                assert!(
                    listed,
                    "light {slot} reaches {p} in cluster {cluster}, which leaves it out"
                );
                checked += 1;
            }
        }
        assert!(checked > 5_000, "only {checked} points checked");
        // The lists are tight: a small light reaches few clusters.
        assert!(stats.mean_lights() < 3.0, "{stats:?}");
    }

    #[test]
    fn small_frames_keep_enough_tiles() {
        let grid = ClusterGrid::default();
        assert_eq!(grid.tile_size(UVec2::new(1280, 720)), 64);
        assert_eq!(grid.tiles(UVec2::new(1280, 720)), UVec2::new(20, 12));
        assert_eq!(grid.tiles(UVec2::new(256, 144)), UVec2::new(16, 9));
        assert_eq!(grid.tiles(UVec2::new(96, 54)), UVec2::new(16, 9));
        assert_eq!(grid.tiles(UVec2::new(1, 1)), UVec2::new(1, 1));
    }

    #[test]
    fn a_crowded_cluster_lists_every_light_and_is_counted() {
        let size = UVec2::new(64, 64);
        let view = view(size);
        let grid = ClusterGrid {
            tile: 64,
            slices: 1,
            ..Default::default()
        };
        let ahead = view.rotation * DVec3::new(0.0, 0.0, -5.0);
        let bounds = vec![Some(widened(ahead, 2.0)); MAX_CLUSTER_LIGHTS as usize + 1];
        let input = ClusterLights {
            points: &bounds,
            point_casters: 0,
            spots: &[],
            spot_casters: 0,
        };
        let mut builder = ClusterBuilder::default();
        let (words, _, stats) = builder.build(grid, &view, size, &input);
        assert!(stats.overflowed > 0, "{stats:?}");
        let clusters = stats.clusters() as usize;
        let crowded: Vec<[u32; 4]> = (0..clusters)
            .map(|c| header(words, c))
            .filter(|h| h[3] & IDENTITY != 0)
            .collect();
        assert_eq!(crowded.len(), stats.overflowed as usize);
        // Each lists every light.
        assert!(
            crowded
                .iter()
                .all(|h| *h == [0, MAX_CLUSTER_LIGHTS + 1, 0, IDENTITY])
        );
        // The empty header after the grid.
        assert_eq!(header(words, clusters), [0; 4]);
    }

    #[test]
    fn an_infinite_light_reaches_every_cluster_and_a_dark_one_none() {
        let size = UVec2::new(128, 64);
        let view = view(size);
        let grid = ClusterGrid {
            tile: 32,
            slices: 4,
            ..Default::default()
        };
        let item = |range: f32| PointLightItem {
            entity: hecs::Entity::DANGLING,
            position: DVec3::new(50.0, 0.0, 0.0),
            light: PointLight {
                color: Vec3::ONE,
                intensity: 1.0,
                range,
                shadows: None,
            },
        };
        assert!(point_bound(&item(0.0), view.position).is_none());
        assert!(point_bound(&item(f32::NAN), view.position).is_none());
        let bounds = vec![point_bound(&item(f32::INFINITY), view.position)];
        let input = ClusterLights {
            points: &bounds,
            point_casters: 0,
            spots: &[],
            spot_casters: 0,
        };
        let mut builder = ClusterBuilder::default();
        let (_, _, stats) = builder.build(grid, &view, size, &input);
        assert_eq!(stats.occupied, stats.clusters());
        assert_eq!(stats.entries, stats.clusters());
    }

    #[test]
    fn a_spot_bound_holds_its_cone() {
        use glint_scene::SpotLight;
        for outer in [
            0.0f32,
            0.1,
            0.5,
            0.78,
            0.8,
            1.2,
            std::f32::consts::FRAC_PI_2,
        ] {
            let item = SpotLightItem {
                entity: hecs::Entity::DANGLING,
                position: DVec3::new(1.0, 2.0, 3.0),
                direction: DVec3::new(0.0, -1.0, 0.0),
                light: SpotLight {
                    outer_angle: outer,
                    inner_angle: outer * 0.5,
                    range: 4.0,
                    ..SpotLight::default()
                },
            };
            let b = spot_bound(&item, DVec3::ZERO).unwrap();
            // The apex, the tip of the cap and its rim lie inside.
            let (s, c) = (outer as f64).sin_cos();
            for p in [
                DVec3::ZERO,
                DVec3::new(0.0, -4.0, 0.0),
                DVec3::new(4.0 * s, -4.0 * c, 0.0),
                DVec3::new(0.0, -4.0 * c, -4.0 * s),
            ] {
                let d = (item.position + p - b.center).length();
                assert!(d <= b.radius, "outer {outer}: {p} at {d} > {}", b.radius);
            }
            assert!(b.radius <= 4.0 * 1.01, "outer {outer}: {}", b.radius);
        }
    }
}
