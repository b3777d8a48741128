//! Node transforms and the default camera.

use glam::{DMat4, UVec2, Vec3};
use glint_scene::{Camera, Transform};

use super::Loader;

/// A camera looking at the centre of `bounds` from the front (+Z) and above, far enough that the
/// bounding sphere fits in both the vertical and the horizontal field of view.
pub fn framing_camera(bounds: Option<(Vec3, Vec3)>, size: UVec2) -> (Camera, Transform) {
    let camera = Camera::default().with_size(size.x, size.y);
    let (lo, hi) = bounds.unwrap_or((Vec3::splat(-1.0), Vec3::ONE));
    let centre = (lo + hi) * 0.5;
    let radius = ((hi - lo).length() * 0.5).max(1e-3);
    let half_v = camera.fov_y * 0.5;
    let half_h = (half_v.tan() * camera.aspect() as f32).atan();
    let half = half_v.min(half_h);
    let distance = radius / half.sin() * 1.05;
    let eye = centre + Vec3::new(0.0, 0.5, 1.0).normalize() * distance;
    let camera = Camera {
        near: ((distance - radius) * 0.5).max(distance * 1e-4),
        far: (distance + radius) * 2.0,
        ..camera
    };
    (camera, Transform::looking_at(eye, centre, Vec3::Y))
}

/// Whether a matrix's axes are skewed (beyond 1e-4 in the cosine of any pair's angle), so
/// that no translation, rotation and scale can express it.
pub(super) fn has_shear(m: &DMat4) -> bool {
    let (c0, c1, c2) = (
        m.x_axis.truncate(),
        m.y_axis.truncate(),
        m.z_axis.truncate(),
    );
    let (l0, l1, l2) = (c0.length(), c1.length(), c2.length());
    if l0 <= 1e-12 || l1 <= 1e-12 || l2 <= 1e-12 {
        return false;
    }
    let skew = (c0.dot(c1) / (l0 * l1))
        .abs()
        .max((c0.dot(c2) / (l0 * l2)).abs())
        .max((c1.dot(c2) / (l1 * l2)).abs());
    skew > 1e-4
}

/// A node's local matrix as the nearest `Transform` (a shear is kept whole beside it, as a
/// `LocalMatrix`); `None`, with a warning, where it is not finite.
pub(super) fn decompose(loader: &mut Loader, m: &DMat4, node: usize) -> Option<Transform> {
    if !m.is_finite() {
        loader.warn(format!(
            "node {node} has a non-finite transform; skipped with everything below it"
        ));
        return None;
    }
    let (scale, rotation, translation) = m.to_scale_rotation_translation();
    let rotation = rotation.as_quat().normalize();
    let t = Transform {
        translation: translation.as_vec3(),
        rotation: if rotation.is_finite() {
            rotation
        } else {
            glam::Quat::IDENTITY
        },
        scale: scale.as_vec3(),
    };
    Some(t)
}
