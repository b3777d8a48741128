//! Skinning: a mesh whose vertices follow up to four joints each (glTF's linear blend
//! skinning). The [`Skin`] component holds one matrix per joint, this frame's and last frame's;
//! a vertex's position is `model × Σ wᵢ · jointᵢ × p`, so the joint matrices are relative to the
//! entity's own transform (which keeps them small and the GPU's camera-relative precision).
//!
//! A [`Rig`](crate::Rig) writes them from its pose each step (joint world × inverse bind,
//! brought into the mesh node's space); [`step`](crate::step) keeps last frame's for motion
//! blur, as it does [`PreviousTransform`](crate::PreviousTransform).

use glam::{DMat4, Mat4, Vec4};

/// The joint matrices of a skinned mesh's entity.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Skin {
    /// Per joint: the mesh's bind-pose space → its space now (the entity's model applies after).
    pub joints: Vec<Mat4>,
    /// Last frame's, for velocity. Of another length (a new skin) it reads as `joints`.
    pub previous: Vec<Mat4>,
}

impl Skin {
    /// A skin at rest in `joints`, not moving.
    pub fn new(joints: Vec<Mat4>) -> Self {
        Self {
            previous: joints.clone(),
            joints,
        }
    }

    /// Last frame's matrices, or this frame's where there are none to match.
    pub fn previous_or_current(&self) -> &[Mat4] {
        if self.previous.len() == self.joints.len() {
            &self.previous
        } else {
            &self.joints
        }
    }

    /// Whether every matrix is finite.
    pub fn is_finite(&self) -> bool {
        self.joints
            .iter()
            .chain(&self.previous)
            .all(|m| m.is_finite())
    }
}

/// A vertex's blended matrix `Σ wᵢ · matrices[jointᵢ]` in f64 (what the GPU computes in f32),
/// with the weights normalised so that they sum to 1. A joint past the end counts as identity.
pub fn blend(matrices: &[Mat4], joints: [u16; 4], weights: Vec4) -> DMat4 {
    let sum = weights.element_sum() as f64;
    let mut out = DMat4::ZERO;
    for k in 0..4 {
        let w = weights[k] as f64;
        if w == 0.0 {
            continue;
        }
        let m = matrices
            .get(usize::from(joints[k]))
            .map_or(DMat4::IDENTITY, Mat4::as_dmat4);
        out += m * (w / sum);
    }
    if sum > 0.0 { out } else { DMat4::IDENTITY }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn blending_weights_the_joints_and_normalises() {
        let a = Mat4::from_translation(Vec3::X * 2.0);
        let b = Mat4::from_translation(Vec3::Y * 4.0);
        let m = blend(&[a, b], [0, 1, 0, 0], Vec4::new(0.25, 0.75, 0.0, 0.0));
        let p = m.transform_point3(glam::DVec3::ZERO);
        assert!(
            (p - glam::DVec3::new(0.5, 3.0, 0.0)).length() < 1e-12,
            "{p}"
        );
        // Weights that do not sum to 1 are normalised (as the loader does).
        let m2 = blend(&[a, b], [0, 1, 0, 0], Vec4::new(0.5, 1.5, 0.0, 0.0));
        assert!(m2.abs_diff_eq(m, 1e-12));
        // A zero weight's joint is never read, even past the end.
        let m3 = blend(&[a], [0, 9, 0, 0], Vec4::new(1.0, 0.0, 0.0, 0.0));
        assert_eq!(m3, a.as_dmat4());
    }

    #[test]
    fn a_new_skin_does_not_move() {
        let mut skin = Skin::new(vec![Mat4::IDENTITY; 3]);
        assert_eq!(skin.previous_or_current(), &skin.joints[..]);
        skin.joints.push(Mat4::IDENTITY);
        assert_eq!(skin.previous_or_current().len(), 4);
        assert!(skin.is_finite());
        skin.joints[1].x_axis.x = f32::NAN;
        assert!(!skin.is_finite());
    }
}
