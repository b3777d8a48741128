use glam::DVec2;

use super::{EffectSettings, finite_or};

/// Temporal anti-aliasing: the camera's projection is shifted by a sub-pixel jitter each frame
/// (Halton 2, 3 over [`Taa::JITTER_PERIOD`] frames), and each pixel blends this frame's sample
/// into a history reprojected along the lit pass's velocity, so a still pixel converges to the
/// average over its area. Where the history no longer holds what the pixel sees it is clipped
/// toward this frame's neighbourhood in YCoCg, and dropped where depth says the surface was
/// hidden last frame (a disocclusion). Its history starts over on the first frame, after a
/// resize and on a cut ([`crate::Teleported`]).
///
/// Place it first in the stack, on the HDR scene colour: what follows (motion blur, bloom, the
/// tonemap) then works on the resolved image. While it is enabled the lit pass writes velocity.
#[derive(Clone, Debug, PartialEq)]
pub struct Taa {
    /// Whether the effect runs; a disabled one costs nothing (and the camera does not jitter).
    pub enabled: bool,
    /// The current frame's weight in the blend where the history is read at a texel's centre
    /// (where it holds still), in [1/64, 1]: smaller converges to a smoother image, more
    /// slowly, and ghosts longer where clipping lets the history through.
    pub blend: f32,
    /// The current frame's weight where the history is read halfway between texels (where it
    /// moves by half a pixel), in [`Taa::blend`, 1]; between the two it rises with how far from
    /// a centre the read is. Each read between texels blurs a little, and a history read so
    /// frame after frame would blur what moves.
    pub motion_blend: f32,
    /// How the history is held to this frame's 3×3 neighbourhood.
    pub clip: TaaClip,
    /// Relative difference of view depth past which the history is taken for another surface
    /// (a disocclusion) and dropped, in [0.001, 1].
    pub depth_tolerance: f32,
}

/// How TAA holds its history to the current frame's neighbourhood (in YCoCg).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum TaaClip {
    /// Clip toward the neighbourhood's mean, into the box of mean ± its standard deviation
    /// (Salvi 2016): tighter than the extremes where one outlier widens them.
    #[default]
    Variance,
    /// Clip toward the centre of the box of the neighbourhood's minimum and maximum (Karis
    /// 2014).
    MinMax,
}

impl TaaClip {
    /// Every clip, in the order the inspector lists them.
    pub const ALL: [TaaClip; 2] = [TaaClip::Variance, TaaClip::MinMax];
}

impl Default for Taa {
    fn default() -> Self {
        Self {
            enabled: true,
            blend: 0.1,
            motion_blend: 0.2,
            clip: TaaClip::Variance,
            depth_tolerance: 0.05,
        }
    }
}

impl Taa {
    /// Frames after which the jitter repeats.
    pub const JITTER_PERIOD: u64 = 16;

    /// The current frame's weight used: in [1/64, 1] (0.1 where it is not a number).
    pub fn blend(&self) -> f32 {
        finite_or(self.blend, 0.1).clamp(1.0 / 64.0, 1.0)
    }

    /// The weight used where the history moves by half a pixel: in [`Taa::blend`, 1] (0.2
    /// where it is not a number).
    pub fn motion_blend(&self) -> f32 {
        finite_or(self.motion_blend, 0.2).clamp(self.blend(), 1.0)
    }

    /// The depth tolerance used: in [0.001, 1].
    pub fn depth_tolerance(&self) -> f32 {
        finite_or(self.depth_tolerance, 0.05).clamp(0.001, 1.0)
    }

    /// Frame `frame`'s jitter in pixels, x right and y down, each in (−½, ½): the Halton (2, 3)
    /// point of index `frame % JITTER_PERIOD + 1`, less ½.
    pub fn jitter(frame: u64) -> DVec2 {
        let i = frame % Self::JITTER_PERIOD + 1;
        DVec2::new(radical_inverse(i, 2), radical_inverse(i, 3)) - 0.5
    }

    /// The frames before a written one that a headless run renders so that it comes out as
    /// if every frame were rendered: the fewest k with (1 − blend)^k below the history weight
    /// that Afterimage uses.
    pub fn warm_up_frames(&self) -> u64 {
        super::warm_up_frames(1.0 - self.blend())
    }
}

/// The radical inverse of `i` in `base`: its digits mirrored about the point.
fn radical_inverse(mut i: u64, base: u64) -> f64 {
    let (mut value, mut scale) = (0.0, 1.0 / base as f64);
    while i > 0 {
        value += (i % base) as f64 * scale;
        i /= base;
        scale /= base as f64;
    }
    value
}

impl EffectSettings for Taa {
    fn reads_velocity(&self) -> bool {
        true
    }

    fn jitters(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jitter_is_halton_and_covers_the_pixel_evenly() {
        assert_eq!(Taa::jitter(0), DVec2::new(0.0, 1.0 / 3.0 - 0.5));
        assert_eq!(Taa::jitter(1), DVec2::new(-0.25, 2.0 / 3.0 - 0.5));
        assert_eq!(Taa::jitter(16), Taa::jitter(0));
        // x (base 2) puts four points in each quarter of the pixel, y (base 3) five or six in
        // each third.
        for (axis, parts) in [(0, 4), (1, 3)] {
            let mut counts = vec![0; parts];
            for f in 0..Taa::JITTER_PERIOD {
                let j = Taa::jitter(f).to_array()[axis];
                assert!(j > -0.5 && j < 0.5);
                counts[((j + 0.5) * parts as f64) as usize] += 1;
            }
            let (lo, hi) = (*counts.iter().min().unwrap(), *counts.iter().max().unwrap());
            assert!(hi - lo <= 1, "axis {axis}: {counts:?}");
        }
        let mean: DVec2 = (0..Taa::JITTER_PERIOD).map(Taa::jitter).sum::<DVec2>() / 16.0;
        assert!(mean.abs().max_element() < 0.04, "{mean}");
    }

    #[test]
    fn clamps_its_settings_and_warms_up_for_its_blend() {
        let t = Taa {
            blend: f32::NAN,
            depth_tolerance: 9.0,
            ..Default::default()
        };
        assert_eq!((t.blend(), t.depth_tolerance()), (0.1, 1.0));
        // 0.9^131 = 1.0e-6 ≥ 2^-20; 0.9^132 = 9.2e-7 < 2^-20.
        assert_eq!(Taa::default().warm_up_frames(), 132);
        let off = Taa {
            blend: 1.0,
            ..Default::default()
        };
        assert_eq!(off.warm_up_frames(), 0);
    }
}
