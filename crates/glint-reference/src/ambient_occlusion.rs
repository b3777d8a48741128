//! Ambient occlusion in f64: the truth by rays against the scene's triangles, and the exact
//! horizon integral over a depth buffer (what screen space can know at best).
//!
//! Both compute [`glint_scene::ambient_occlusion`]'s visibility V at the surface seen through
//! each pixel centre. The report compares the GPU's GTAO with each: against the horizon integral
//! its error is what sampling and denoising add; the integral against the rays is what the depth
//! buffer cannot show (surfaces behind the first, off screen, the thickness of what it sees).

use glam::{DVec2, DVec3, UVec2};
use glint_scene::{AmbientOcclusion, Camera, CameraView, RenderScene};

use crate::raycast::{nearest_surface, raycast, world_meshes};

/// Per pixel of `camera` (rows top to bottom), V at the surface its centre sees, by `strata`²
/// cosine-weighted rays (one per cell of a `strata` × `strata` grid of the disc's square,
/// jittered by a hash of the pixel) from the surface along its triangle's normal; `None` where
/// the pixel sees no surface. The rays' own noise has a standard error of at most
/// 0.5 / `strata`.
pub fn ray_traced(
    scene: &RenderScene,
    camera: &CameraView,
    ao: &AmbientOcclusion,
    strata: u32,
) -> Vec<Option<f64>> {
    let hits = raycast(scene, camera);
    let meshes = world_meshes(scene);
    let radius = ao.radius() as f64;
    let k = strata.max(1);
    let visibility = |(pixel, hit): (usize, &Option<crate::Hit>)| {
        let hit = hit.as_ref()?;
        if radius <= 0.0 {
            return Some(1.0);
        }
        let n = hit.geometric_normal;
        let (t, b) = n.any_orthonormal_pair();
        let origin = hit.position + n * (1e-9 * hit.position.abs().max_element().max(1.0));
        let mut open = 0.0;
        for i in 0..k {
            for j in 0..k {
                let jitter = hash2(pixel as u64, u64::from(i * k + j));
                let u1 = (f64::from(i) + jitter.x) / f64::from(k);
                let u2 = (f64::from(j) + jitter.y) / f64::from(k);
                // Malley: a uniform point of the disc, lifted to the hemisphere, is cosine-
                // weighted.
                let (r, phi) = (u1.sqrt(), std::f64::consts::TAU * u2);
                let d = t * (r * phi.cos()) + b * (r * phi.sin()) + n * (1.0 - u1).max(0.0).sqrt();
                let hit_t = nearest_surface(scene, &meshes, origin, d.normalize(), radius);
                open += 1.0 - hit_t.map_or(0.0, |t| ao.fade(t));
            }
        }
        Some(open / f64::from(k * k))
    };
    par_map(&hits, visibility)
}

/// The exact horizon integral over `depth` (reverse-Z, as the depth prepass writes it; `size`
/// texels, rows top to bottom) for `camera`: at each texel the GPU's normal from the depth
/// around it, then `slices` evenly spread slices, each searched at every texel out to the
/// radius, and the GPU's closed-form arc. `None` where the texel holds no surface.
pub fn horizon_integral(
    depth: &[f32],
    size: UVec2,
    camera: &Camera,
    ao: &AmbientOcclusion,
    slices: u32,
) -> Vec<Option<f64>> {
    let view = DepthView::new(depth, size, camera);
    let radius = ao.radius() as f64;
    let slices = slices.max(1);
    let cells: Vec<usize> = (0..depth.len()).collect();
    par_map(&cells, |(_, &i)| {
        let p = glam::IVec2::new((i % size.x as usize) as i32, (i / size.x as usize) as i32);
        let c = view.point(p)?;
        if radius <= 0.0 {
            return Some(1.0);
        }
        let v = (-c).normalize();
        let n = view.normal(p, c, v);
        // Every texel whose surface can lie within the radius: one nearer the camera by up to
        // the radius shows farther out on screen.
        let nearest = (-c.z - radius).max(view.near);
        let reach = (radius * view.pixels_per_unit / nearest).min(size.as_dvec2().length());
        let mut visibility = 0.0;
        let (b1, b2) = around_view(v);
        for s in 0..slices {
            let psi = (f64::from(s) + 0.5) * std::f64::consts::PI / f64::from(slices);
            let (direction, omega) = slice_direction(v, b1, b2, psi);
            let slice = Slice::new(direction, v, n);
            let mut horizons = [slice.low[0], slice.low[1]];
            // Every column (or row) the slice crosses out to the radius.
            let lean = omega.x.abs().max(omega.y.abs());
            for k in 1..=((reach * lean).ceil().max(1.0) as u32) {
                let along = f64::from(k) / lean;
                for (side, sign) in [(0, 1.0), (1, -1.0)] {
                    let h = view.horizon(c, v, p, omega * sign, along, slice.low[side], ao);
                    horizons[side] = horizons[side].max(h);
                }
            }
            visibility += slice.visibility(horizons);
        }
        Some((visibility / f64::from(slices)).clamp(0.0, 1.0))
    })
}

/// Two unit vectors that make an orthonormal basis with the view vector `v` (the first in the
/// image's horizontal plane).
fn around_view(v: DVec3) -> (DVec3, DVec3) {
    let b1 = DVec3::Y.cross(v).try_normalize().unwrap_or(DVec3::X);
    (b1, v.cross(b1))
}

/// The slice at azimuth `psi` around the view vector: its direction in view space (in the
/// image plane) and on screen (y down). Slices even in azimuth around `v`, not in screen angle:
/// away from the image's centre the two differ, and only the first weighs the hemisphere evenly.
fn slice_direction(v: DVec3, b1: DVec3, b2: DVec3, psi: f64) -> (DVec3, DVec2) {
    let u = b1 * psi.cos() + b2 * psi.sin();
    // The slice plane (through v and u) meets the image plane along this direction.
    let line = v.cross(u).cross(DVec3::Z);
    let d = DVec2::new(line.x, line.y)
        .try_normalize()
        .unwrap_or(DVec2::X);
    (DVec3::new(d.x, d.y, 0.0), DVec2::new(d.x, -d.y))
}

/// A depth buffer seen as view-space points (x right, y up, looking down −z), as `gtao.wgsl`.
struct DepthView<'a> {
    depth: &'a [f32],
    size: UVec2,
    tan_half: DVec2,
    near: f64,
    far: f64,
    pixels_per_unit: f64,
}

impl<'a> DepthView<'a> {
    fn new(depth: &'a [f32], size: UVec2, camera: &Camera) -> Self {
        let projection = camera.projection();
        let tan_half = DVec2::new(1.0 / projection.x_axis.x, 1.0 / projection.y_axis.y);
        let near = (camera.near as f64).max(1e-7);
        let far = (camera.far as f64).max(near * (1.0 + 1e-6));
        Self {
            depth,
            size,
            tan_half,
            near,
            far,
            pixels_per_unit: 0.5 * f64::from(size.y) / tan_half.y,
        }
    }

    /// The point at texel `p`, clamped to the buffer; none where there is no surface.
    fn point(&self, p: glam::IVec2) -> Option<DVec3> {
        let q = p.clamp(glam::IVec2::ZERO, self.size.as_ivec2() - 1);
        let d = f64::from(self.depth[(q.y as u32 * self.size.x + q.x as u32) as usize]);
        (d > 0.0 && d <= 1.0).then(|| self.point_at(q.as_dvec2(), d))
    }

    /// The normal from the neighbours nearer in depth on each axis, toward the viewer.
    fn normal(&self, p: glam::IVec2, c: DVec3, v: DVec3) -> DVec3 {
        let nearer = |a: Option<DVec3>, b: Option<DVec3>| {
            let da = a.map_or(f64::INFINITY, |a| (a.z - c.z).abs());
            let db = b.map_or(f64::INFINITY, |b| (b.z - c.z).abs());
            if db < da {
                b.map_or(DVec3::ZERO, |b| c - b)
            } else {
                a.map_or(DVec3::ZERO, |a| a - c)
            }
        };
        let step = |dx, dy| {
            let q = p + glam::IVec2::new(dx, dy);
            let inside = q.cmpge(glam::IVec2::ZERO).all() && q.cmplt(self.size.as_ivec2()).all();
            if inside { self.point(q) } else { None }
        };
        let dx = nearer(step(1, 0), step(-1, 0));
        let dy = nearer(step(0, -1), step(0, 1));
        let n = dx.cross(dy).try_normalize().unwrap_or(v);
        if n.dot(v) < 0.0 { -n } else { n }
    }

    /// The surface point `along` texels from `p` along `omega`, as `gtao.wgsl`'s
    /// `slice_point`: on a whole column (or row), its depth interpolated between the two texels
    /// the line crosses there where they are of one surface (exact for a plane), else the
    /// nearer one's; none off the buffer or where there is no surface.
    fn slice_point(&self, p: glam::IVec2, omega: DVec2, along: f64) -> Option<DVec3> {
        let major_x = omega.x.abs() >= omega.y.abs();
        let lean = omega.x.abs().max(omega.y.abs());
        let pos = p.as_dvec2() + omega * ((along * lean).round().max(1.0) / lean);
        let (minor, major) = if major_x {
            (pos.y, pos.x)
        } else {
            (pos.x, pos.y)
        };
        let below = minor.floor();
        let t = minor - below;
        let (q0, q1) = if major_x {
            let q = glam::IVec2::new(major.round() as i32, below as i32);
            (q, q + glam::IVec2::Y)
        } else {
            let q = glam::IVec2::new(below as i32, major.round() as i32);
            (q, q + glam::IVec2::X)
        };
        let size = self.size.as_ivec2();
        if q0.cmplt(glam::IVec2::ZERO).any() || q1.cmpge(size).any() {
            return None;
        }
        let load = |q: glam::IVec2| f64::from(self.depth[(q.y * size.x + q.x) as usize]);
        let (d0, d1) = (load(q0), load(q1));
        // Interpolated wherever both hold a surface: the depth buffer is taken as one surface
        // (GTAO's heightfield), and a gap test would fail grazing planes, whose rows step far.
        let same = d0 > 0.0 && d1 > 0.0;
        let d = if same {
            d0 + (d1 - d0) * t
        } else if t >= 0.5 {
            d1
        } else {
            d0
        };
        (d > 0.0 && d <= 1.0).then(|| self.point_at(pos, d))
    }

    /// The distance along the view axis at reverse-Z depth `d`.
    fn distance(&self, d: f64) -> f64 {
        self.near * self.far / (self.near + d * (self.far - self.near))
    }

    /// The view-space point at texel position `pos` (centres at integers) of depth `d`.
    fn point_at(&self, pos: DVec2, d: f64) -> DVec3 {
        let z = self.distance(d);
        let uv = (pos + 0.5) / self.size.as_dvec2();
        let ndc = DVec2::new(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0);
        let xy = ndc * self.tan_half * z;
        DVec3::new(xy.x, xy.y, -z)
    }

    /// The faded horizon cosine of the surface `along` texels from `p` along `omega`, or `low`
    /// off the buffer or on none.
    #[allow(clippy::too_many_arguments)]
    fn horizon(
        &self,
        c: DVec3,
        v: DVec3,
        p: glam::IVec2,
        omega: DVec2,
        along: f64,
        low: f64,
        ao: &AmbientOcclusion,
    ) -> f64 {
        let Some(s) = self.slice_point(p, omega, along) else {
            return low;
        };
        let delta = s - c;
        let len = delta.length();
        if len <= 0.0 {
            return low;
        }
        let weight = ao.fade(len);
        low + (delta.dot(v) / len - low) * weight
    }
}

/// One slice through the view vector: the normal's angle in it and the horizons' bounds.
struct Slice {
    n_angle: f64,
    projected_len: f64,
    /// The tangent plane's horizon cosine on the side along the slice's direction, and against.
    low: [f64; 2],
}

impl Slice {
    fn new(direction: DVec3, v: DVec3, n: DVec3) -> Self {
        let ortho = direction - direction.dot(v) * v;
        let axis = ortho.cross(v).normalize();
        let projected = n - axis * n.dot(axis);
        let projected_len = projected.length();
        let cos_n = (projected.dot(v) / projected_len.max(1e-300)).clamp(-1.0, 1.0);
        let sign = if ortho.dot(projected) >= 0.0 {
            1.0
        } else {
            -1.0
        };
        let n_angle = sign * cos_n.acos();
        let half = std::f64::consts::FRAC_PI_2;
        Self {
            n_angle,
            projected_len,
            low: [(n_angle + half).cos(), (n_angle - half).cos()],
        }
    }

    /// The cosine-weighted visible arc between the horizons (cosines along and against).
    fn visibility(&self, horizons: [f64; 2]) -> f64 {
        let n = self.n_angle;
        let half = std::f64::consts::FRAC_PI_2;
        let h0 = n + (-horizons[1].clamp(-1.0, 1.0).acos() - n).max(-half);
        let h1 = n + (horizons[0].clamp(-1.0, 1.0).acos() - n).min(half);
        let arc = |h: f64| n.cos() + 2.0 * h * n.sin() - (2.0 * h - n).cos();
        self.projected_len * 0.25 * (arc(h0) + arc(h1))
    }
}

/// Two numbers in [0, 1) from a pixel and a ray index (SplitMix64), for jitter that depends on
/// nothing else.
fn hash2(a: u64, b: u64) -> DVec2 {
    let mix = |mut z: u64| {
        z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    };
    let h = mix(a.wrapping_mul(0x1000_0000_01b3) ^ mix(b));
    let g = mix(h);
    let unit = |x: u64| (x >> 11) as f64 / (1u64 << 53) as f64;
    DVec2::new(unit(h), unit(g))
}

/// `f` over `items` on every core, in order.
fn par_map<T: Sync, R: Send>(items: &[T], f: impl Fn((usize, &T)) -> R + Sync) -> Vec<R> {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let chunk = items.len().div_ceil(threads).max(1);
    std::thread::scope(|scope| {
        let handles: Vec<_> = items
            .chunks(chunk)
            .enumerate()
            .map(|(c, part)| {
                let f = &f;
                scope.spawn(move || {
                    part.iter()
                        .enumerate()
                        .map(|(i, item)| f((c * chunk + i, item)))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("an occlusion worker panicked"))
            .collect()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_open_hemisphere_is_fully_visible_in_closed_form() {
        // Unoccluded horizons at the tangent plane: V = 1 for any normal in the slice.
        for n_angle in [-1.2f64, -0.5, 0.0, 0.3, 1.0] {
            let v = DVec3::Z;
            let n = DVec3::new(n_angle.sin(), 0.0, n_angle.cos());
            let mut sum = 0.0;
            let slices = 512;
            for s in 0..slices {
                let phi = (s as f64 + 0.5) * std::f64::consts::PI / slices as f64;
                let slice = Slice::new(DVec3::new(phi.cos(), phi.sin(), 0.0), v, n);
                sum += slice.visibility(slice.low);
            }
            let mean = sum / slices as f64;
            assert!((mean - 1.0).abs() < 1e-3, "normal at {n_angle}: {mean}");
        }
    }

    #[test]
    fn a_closed_slice_sees_nothing() {
        let slice = Slice::new(DVec3::X, DVec3::Z, DVec3::Z);
        // Both horizons straight toward the viewer: no arc is open.
        assert!(slice.visibility([1.0, 1.0]).abs() < 1e-12);
        // One side closed, the other open: half.
        assert!((slice.visibility([1.0, slice.low[1]]) - 0.5).abs() < 1e-12);
    }

    /// The reverse-Z depth buffer of the plane y = 0 seen by `camera` at `eye` looking at the
    /// origin (the far plane where a ray misses it).
    fn plane_depth(camera: &Camera, eye: DVec3) -> Vec<f32> {
        let rotation =
            glam::DQuat::from_mat4(&glam::DMat4::look_at_rh(eye, DVec3::ZERO, DVec3::Y).inverse());
        let view = CameraView {
            entity: hecs::World::new().spawn(()),
            camera: camera.clone(),
            position: eye,
            rotation,
            prev_position: eye,
            prev_rotation: rotation,
            lens_shift: DVec2::ZERO,
            cut: false,
        };
        let (near, far) = (camera.near as f64, camera.far as f64);
        let forward = view.rotation * DVec3::NEG_Z;
        let mut depth = Vec::new();
        for y in 0..camera.size.y {
            for x in 0..camera.size.x {
                let (o, d) = view.ray(x as f64 + 0.5, y as f64 + 0.5);
                let t = -o.y / d.y;
                let z = if t > 0.0 { t * d.dot(forward) } else { far };
                depth.push(((near * far / z - near) / (far - near)).max(0.0) as f32);
            }
        }
        depth
    }

    #[test]
    fn an_open_plane_is_unoccluded() {
        let camera = Camera::default().with_size(64, 48);
        let depth = plane_depth(&camera, DVec3::new(0.0, 2.0, 3.0));
        let ao = AmbientOcclusion::default().with_radius(1.0);
        let v = horizon_integral(&depth, camera.size, &camera, &ao, 32);
        let seen: Vec<f64> = v.iter().flatten().copied().collect();
        assert!(seen.len() > 1000);
        let worst = seen.iter().fold(1.0f64, |a, &b| a.min(b));
        assert!(worst > 0.999, "a plane occludes itself: {worst}");
    }

    #[test]
    fn the_jitter_is_spread_and_repeatable() {
        let a = hash2(3, 7);
        assert_eq!(a, hash2(3, 7));
        assert_ne!(a, hash2(7, 3));
        let mean: f64 = (0..4000).map(|i| hash2(i, 1).x).sum::<f64>() / 4000.0;
        assert!((mean - 0.5).abs() < 0.02, "{mean}");
    }
}
