//! Placement of entities: [`Transform`], last frame's [`PreviousTransform`], the
//! [`Teleported`] marker, and [`normal_matrix`].

use glam::{DMat3, DMat4, Mat4, Quat, Vec3};

/// Position, orientation and scale of an entity in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// Position in world units.
    pub translation: Vec3,
    /// Orientation as a unit quaternion.
    pub rotation: Quat,
    /// Scale factor per local axis.
    pub scale: Vec3,
}

impl Default for Transform {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Transform {
    /// At the origin, unrotated, at scale 1.
    pub const IDENTITY: Self = Self {
        translation: Vec3::ZERO,
        rotation: Quat::IDENTITY,
        scale: Vec3::ONE,
    };

    /// An unrotated, unscaled transform at `translation`.
    pub fn from_translation(translation: Vec3) -> Self {
        Self {
            translation,
            ..Self::IDENTITY
        }
    }

    /// This transform with scale `scale`.
    pub fn with_scale(mut self, scale: Vec3) -> Self {
        self.scale = scale;
        self
    }

    /// This transform with rotation `rotation`.
    pub fn with_rotation(mut self, rotation: Quat) -> Self {
        self.rotation = rotation;
        self
    }

    /// A transform at `eye` whose -Z axis points at `target` (the camera convention).
    pub fn looking_at(eye: Vec3, target: Vec3, up: Vec3) -> Self {
        let forward = (target - eye).normalize_or(Vec3::NEG_Z);
        let up = if forward.cross(up).length_squared() < 1e-12 {
            // Looking straight along `up`: any perpendicular up will do.
            forward.any_orthonormal_vector()
        } else {
            up
        };
        let view = Mat4::look_to_rh(Vec3::ZERO, forward, up);
        Self {
            translation: eye,
            rotation: Quat::from_mat4(&view.inverse()),
            scale: Vec3::ONE,
        }
    }

    /// The world matrix: scale, then rotation, then translation.
    pub fn matrix(&self) -> Mat4 {
        Mat4::from_scale_rotation_translation(self.scale, self.rotation, self.translation)
    }

    /// The world matrix in f64, so camera-relative maths keeps precision at large coordinates.
    pub fn matrix_f64(&self) -> DMat4 {
        self.matrix().as_dmat4()
    }

    /// True when every component is finite (NaN or Inf transforms are skipped, with a log line).
    pub fn is_finite(&self) -> bool {
        self.translation.is_finite() && self.rotation.is_finite() && self.scale.is_finite()
    }
}

/// Last frame's world matrix, kept by [`crate::systems::step`] for every entity with a
/// [`Transform`]. Motion blur derives per-object velocity from it. A freshly spawned entity gets
/// previous = current, so it never streaks on its first frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PreviousTransform(pub Mat4);

/// Marker: this entity jumped this frame. [`crate::systems::step`] sets its previous transform to
/// the current one (zero velocity) and removes the marker.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Teleported;

/// The normal matrix of `model`: the cofactor matrix (= det × inverse-transpose), which stays
/// defined for a singular matrix (a scale of 0 on one axis), sign-corrected so mirrored models
/// keep outward normals, and scaled so tiny or huge scales do not underflow or overflow f32.
pub fn normal_matrix(model: &DMat4) -> DMat3 {
    let m = DMat3::from_mat4(*model);
    let cofactor = DMat3::from_cols(
        m.y_axis.cross(m.z_axis),
        m.z_axis.cross(m.x_axis),
        m.x_axis.cross(m.y_axis),
    );
    let sign = if m.determinant() < 0.0 { -1.0 } else { 1.0 };
    let largest = [cofactor.x_axis, cofactor.y_axis, cofactor.z_axis]
        .iter()
        .map(|c| c.length())
        .fold(0.0, f64::max);
    if largest > 0.0 && largest.is_finite() {
        cofactor * (sign / largest)
    } else {
        DMat3::IDENTITY
    }
}

#[cfg(test)]
mod normal_matrix_tests {
    use super::*;
    use glam::DVec3;

    #[test]
    fn normal_matrix_handles_scale_mirror_and_singularity() {
        let n = |m: DMat4, v: DVec3| (normal_matrix(&m) * v).normalize();
        // Non-uniform scale: a 45° face normal tilts towards the squashed axis.
        let squash = DMat4::from_scale(DVec3::new(1.0, 0.5, 1.0));
        let got = n(squash, DVec3::new(1.0, 1.0, 0.0).normalize());
        let want = DVec3::new(0.5, 1.0, 0.0).normalize();
        assert!((got - want).length() < 1e-12, "{got:?}");
        // Mirroring X keeps the +X face's normal pointing out (to -X after the mirror).
        let mirror = DMat4::from_scale(DVec3::new(-1.0, 1.0, 1.0));
        assert!((n(mirror, DVec3::X) - DVec3::NEG_X).length() < 1e-12);
        assert!((n(mirror, DVec3::Y) - DVec3::Y).length() < 1e-12);
        // A zero scale on Y: the top face still has normal +Y, finite.
        let flat = DMat4::from_scale(DVec3::new(2.0, 0.0, 3.0));
        assert!((n(flat, DVec3::Y) - DVec3::Y).length() < 1e-12);
        // Tiny uniform scale does not underflow.
        let tiny = normal_matrix(&DMat4::from_scale(DVec3::splat(1e-30)));
        assert!((tiny * DVec3::Z - DVec3::Z).length() < 1e-12);
    }
}
