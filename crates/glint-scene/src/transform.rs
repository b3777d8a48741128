use glam::{DMat4, Mat4, Quat, Vec3};

/// Position, orientation and scale of an entity in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    pub translation: Vec3,
    pub rotation: Quat,
    pub scale: Vec3,
}

impl Default for Transform {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Transform {
    pub const IDENTITY: Self = Self {
        translation: Vec3::ZERO,
        rotation: Quat::IDENTITY,
        scale: Vec3::ONE,
    };

    pub fn from_translation(translation: Vec3) -> Self {
        Self {
            translation,
            ..Self::IDENTITY
        }
    }

    pub fn with_scale(mut self, scale: Vec3) -> Self {
        self.scale = scale;
        self
    }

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
