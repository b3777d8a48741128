//! Cascade fitting for a directional light, in f64: split distances (the practical scheme),
//! one bounding sphere per slice of the view frustum, a light basis that depends only on the
//! light's direction, and each cascade's centre snapped to whole texels in world space, so that
//! a moving camera moves its shadows by whole texels only (no shimmer). The matrices come out
//! camera-relative, like the lit pass's.

use glam::{DMat4, DVec3, DVec4, Mat4};
use glint_scene::{CameraView, ShadowSettings};

/// One cascade as the shaders read it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cascade {
    /// Camera-relative world → the map: x, y in [−1, 1] (y up), depth in [0, 1] (0 nearest
    /// the light).
    pub view_proj: Mat4,
    /// The view depth (distance along the camera's forward axis) where the cascade ends.
    pub far: f32,
    /// World size of one texel.
    pub texel: f32,
}

/// The split distances (view depth) of `count` cascades from `near` to `far`.
pub fn splits(near: f64, far: f64, count: u32, lambda: f64) -> Vec<f64> {
    (0..=count)
        .map(|i| {
            let t = f64::from(i) / f64::from(count.max(1));
            let log = near * (far / near).powf(t);
            let uniform = near + (far - near) * t;
            lambda * log + (1.0 - lambda) * uniform
        })
        .collect()
}

/// An orthonormal basis (right, up, forward) of the light's view; forward is `direction`.
pub fn light_basis(direction: DVec3) -> (DVec3, DVec3, DVec3) {
    let forward = direction.try_normalize().unwrap_or(DVec3::NEG_Y);
    let helper = if forward.y.abs() < 0.99 {
        DVec3::Y
    } else {
        DVec3::X
    };
    let right = forward.cross(helper).normalize();
    let up = right.cross(forward);
    (right, up, forward)
}

/// The bounding sphere of the view frustum's slice between view depths `d0` and `d1`: its
/// centre's view depth and its radius. `k` is the lateral reach per unit of depth (the half
/// diagonal of the image plane at depth 1).
fn slice_sphere(d0: f64, d1: f64, k: f64) -> (f64, f64) {
    let z = ((d0 + d1) * 0.5 * (1.0 + k * k)).min(d1);
    let r = ((d1 - z).powi(2) + (d1 * k).powi(2)).sqrt();
    (z, r)
}

/// The cascades of `settings` for `camera`, light travelling along `direction`. `casters`
/// bounds how far toward the light a caster reaches: the least value of `p·forward` over the
/// casters (world space, f64), so casters outside the view (behind the camera, above it) still
/// land in the map. `None` when there are no casters: the maps then only need the slices.
pub fn fit(
    camera: &CameraView,
    direction: DVec3,
    settings: &ShadowSettings,
    casters_toward_light: Option<f64>,
) -> Vec<Cascade> {
    let s = settings.sanitized();
    let near = f64::from(camera.camera.near).max(1e-6);
    let far = f64::from(camera.camera.far)
        .min(f64::from(s.max_distance))
        .max(near * 1.001);
    let tan = (f64::from(camera.camera.fov_y) * 0.5).tan();
    let k = tan * (1.0 + camera.camera.aspect().powi(2)).sqrt();
    let (right, up, forward) = light_basis(direction);
    let camera_forward = camera.rotation * DVec3::NEG_Z;
    let d = splits(near, far, s.cascades, f64::from(s.split_lambda));
    let resolution = f64::from(s.resolution);
    d.windows(2)
        .map(|w| {
            let (z, radius) = slice_sphere(w[0], w[1], k);
            // A radius on a fixed grid (1/64 of a unit and up), so it cannot wobble with rounding.
            let radius = (radius * 64.0).ceil() / 64.0;
            let texel = 2.0 * radius / resolution;
            let centre = camera.position + camera_forward * z;
            // Snap the centre to the light-space texel grid, anchored at the world origin.
            let snap = |v: f64| (v / texel).floor() * texel;
            let (x, y, depth) = (centre.dot(right), centre.dot(up), centre.dot(forward));
            let snapped = right * snap(x) + up * snap(y) + forward * depth;
            // Depth range: the sphere, extended toward the light to the furthest caster.
            let toward = casters_toward_light.map_or(-radius, |c| (c - depth).min(-radius));
            let (near_local, far_local) = (toward - texel, radius + texel);
            let range = far_local - near_local;
            let o = snapped - camera.position;
            let row = |axis: DVec3, scale: f64, offset: f64| {
                (axis * scale).extend((-o.dot(axis)) * scale + offset)
            };
            let rows = [
                row(right, 1.0 / radius, 0.0),
                row(up, 1.0 / radius, 0.0),
                row(forward, 1.0 / range, -near_local / range),
                DVec4::W,
            ];
            let view_proj = DMat4::from_cols_array_2d(&[
                [rows[0].x, rows[1].x, rows[2].x, rows[3].x],
                [rows[0].y, rows[1].y, rows[2].y, rows[3].y],
                [rows[0].z, rows[1].z, rows[2].z, rows[3].z],
                [rows[0].w, rows[1].w, rows[2].w, rows[3].w],
            ]);
            Cascade {
                view_proj: view_proj.as_mat4(),
                far: w[1] as f32,
                texel: texel as f32,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DQuat, DVec2};
    use glint_scene::Camera;

    fn view(position: DVec3, yaw: f64) -> CameraView {
        CameraView {
            entity: hecs::World::new().spawn(()),
            camera: Camera::default().with_size(320, 180),
            position,
            rotation: DQuat::from_rotation_y(yaw),
            prev_position: position,
            prev_rotation: DQuat::from_rotation_y(yaw),
            lens_shift: DVec2::ZERO,
            cut: false,
        }
    }

    #[test]
    fn splits_run_from_near_to_far_and_grow() {
        let d = splits(0.1, 60.0, 3, 0.7);
        assert_eq!(d.len(), 4);
        assert!((d[0] - 0.1).abs() < 1e-12 && (d[3] - 60.0).abs() < 1e-9);
        assert!(d.windows(2).all(|w| w[1] > w[0]));
        // Logarithmic splits put the first one much closer than uniform ones.
        assert!(d[1] < 60.0 / 3.0);
    }

    #[test]
    fn each_slice_lies_inside_its_cascade() {
        let camera = view(DVec3::new(3.0, 2.0, 5.0), 0.4);
        let settings = ShadowSettings::default();
        let cascades = fit(&camera, DVec3::new(-0.3, -1.0, -0.2), &settings, None);
        let d = splits(0.1, 60.0, 3, 0.7);
        for (c, w) in cascades.iter().zip(d.windows(2)) {
            for depth in [w[0], w[1]] {
                for (sx, sy) in [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)] {
                    let size = camera.camera.size.as_dvec2();
                    let (x, y) = ((sx * 0.5 + 0.5) * size.x, (sy * 0.5 + 0.5) * size.y);
                    let (o, dir) = camera.ray(x, y);
                    let along = dir.dot(camera.rotation * DVec3::NEG_Z);
                    let p = o + dir * (depth / along) - camera.position;
                    let q = c.view_proj.as_dmat4() * p.extend(1.0);
                    assert!(q.x.abs() <= 1.0 + 1e-5 && q.y.abs() <= 1.0 + 1e-5, "{q}");
                    assert!((0.0..=1.0).contains(&q.z), "{q}");
                }
            }
        }
    }

    #[test]
    fn a_moving_camera_moves_the_map_by_whole_texels() {
        let direction = DVec3::new(-0.3, -1.0, -0.2);
        let settings = ShadowSettings::default();
        for step in [0.013, 0.37, 2.9] {
            let a = view(DVec3::new(100.0, 2.0, -50.0), 0.3);
            let b = view(a.position + DVec3::new(step, 0.0, step * 0.5), 0.3);
            let ca = fit(&a, direction, &settings, None);
            let cb = fit(&b, direction, &settings, None);
            for (x, y) in ca.iter().zip(&cb) {
                // Where a fixed world point lands in each map, in texels: the same fraction.
                let p = DVec3::new(101.0, 0.0, -52.0);
                let texels = |c: &Cascade, cam: &CameraView| {
                    let q = c.view_proj.as_dmat4() * (p - cam.position).extend(1.0);
                    let t = q.truncate().truncate() * f64::from(settings.resolution) * 0.5;
                    DVec2::new(t.x.rem_euclid(1.0), t.y.rem_euclid(1.0))
                };
                let (fa, fb) = (texels(x, &a), texels(y, &b));
                assert!(
                    (fa - fb).abs().max_element() < 1e-3,
                    "{fa} {fb} (step {step})"
                );
            }
        }
    }
}
