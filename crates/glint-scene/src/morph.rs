//! Morph targets' weights: the [`MorphWeights`] component holds one weight per target of its
//! entity's mesh, this frame's and last frame's (for velocity); a vertex is its base plus each
//! target's offset times its weight, before skinning (glTF's rule).

/// The largest weight magnitude a draw uses: weights are clamped to ±this, and a NaN weight
/// counts as 0, so no weight can carry a vertex to infinity or NaN. (glTF allows any weight;
/// past a few units a target is an exaggeration no model asks for.)
pub const MORPH_WEIGHT_LIMIT: f32 = 16.0;

/// The weights of a morphed mesh's targets, this frame's and last frame's.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MorphWeights {
    /// One weight per target (missing ones count as 0, extra ones are ignored).
    pub weights: Vec<f32>,
    /// Last frame's, kept by [`step`](crate::step). Of another length it reads as `weights`.
    pub previous: Vec<f32>,
}

impl MorphWeights {
    /// Weights at rest, not changing.
    pub fn new(weights: Vec<f32>) -> Self {
        Self {
            previous: weights.clone(),
            weights,
        }
    }

    /// Last frame's weights, or this frame's where there are none to match.
    pub fn previous_or_current(&self) -> &[f32] {
        if self.previous.len() == self.weights.len() {
            &self.previous
        } else {
            &self.weights
        }
    }

    /// Whether every weight (this frame's and last frame's, all of them) is finite and within
    /// [`MORPH_WEIGHT_LIMIT`]. A draw checks only those it uses.
    pub fn is_usable(&self) -> bool {
        self.weights
            .iter()
            .chain(&self.previous)
            .all(|w| w.abs() <= MORPH_WEIGHT_LIMIT)
    }
}

/// `weights` for `targets` targets as a draw uses them: missing ones 0, NaN 0, each clamped to
/// ±[`MORPH_WEIGHT_LIMIT`].
pub fn usable_weights(weights: &[f32], targets: usize, out: &mut Vec<f32>) {
    out.clear();
    out.extend((0..targets).map(|t| {
        let w = weights.get(t).copied().unwrap_or(0.0);
        if w.is_nan() {
            0.0
        } else {
            w.clamp(-MORPH_WEIGHT_LIMIT, MORPH_WEIGHT_LIMIT)
        }
    }));
}

/// Vertex `i` of `mesh` morphed by `weights` (one per target), in f64: its position, normal
/// and tangent (xyz) each plus every target's offset times its weight, as the GPU blends them
/// (the normal and tangent are not renormalised here; shading normalises them).
pub fn morph_vertex(
    mesh: &crate::MeshData,
    weights: &[f32],
    i: usize,
) -> (glam::DVec3, glam::DVec3, glam::DVec3) {
    let mut p = mesh.positions[i].as_dvec3();
    let mut n = mesh
        .normals
        .get(i)
        .map_or(glam::DVec3::ZERO, |n| n.as_dvec3());
    let mut t = mesh
        .tangents
        .get(i)
        .map_or(glam::DVec3::ZERO, |t| t.truncate().as_dvec3());
    for (target, &w) in mesh.morph_targets.iter().zip(weights) {
        let w = w as f64;
        if w == 0.0 {
            continue;
        }
        let offset = |stream: &[glam::Vec3]| {
            stream
                .get(i)
                .map_or(glam::DVec3::ZERO, |d| d.as_dvec3() * w)
        };
        p += offset(&target.positions);
        n += offset(&target.normals);
        t += offset(&target.tangents);
    }
    (p, n, t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_are_padded_clamped_and_nan_free() {
        let mut out = Vec::new();
        usable_weights(&[0.5, f32::NAN, 1e6, -1e6], 6, &mut out);
        assert_eq!(out, vec![0.5, 0.0, 16.0, -16.0, 0.0, 0.0]);
        usable_weights(&[1.0, 2.0, 3.0], 2, &mut out);
        assert_eq!(out, vec![1.0, 2.0]);
        let w = MorphWeights::new(vec![1.0, f32::NAN]);
        assert!(!w.is_usable());
        assert!(MorphWeights::new(vec![1.0, -1.0]).is_usable());
    }
}
