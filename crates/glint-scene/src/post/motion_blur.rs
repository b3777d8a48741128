use super::EffectSettings;

/// True motion blur from per-object velocity: while it is enabled the lit pass also writes a
/// screen-space velocity target, and a reconstruction filter (tile-max and neighbour-max
/// velocity, two directions per tile, then a depth- and velocity-aware gather along two lines;
/// after McGuire et al., I3D 2012, and Guertin et al., HPG 2014) spreads each moving thing along
/// the path it swept while the shutter was open.
/// The shutter closes at the frame's time, so streaks trail behind.
#[derive(Clone, Debug, PartialEq)]
pub struct MotionBlur {
    /// Whether the effect runs; a disabled one costs nothing.
    pub enabled: bool,
    /// Fraction of the frame interval the shutter is open (0 = no blur, 1 = the whole frame).
    pub shutter_angle: f32,
    /// Gather samples per pixel.
    pub samples: u32,
    /// Longest streak in pixels; longer velocities are clamped to it.
    pub max_radius: f32,
    /// Tile size in pixels of the velocity max passes (the neighbour pass looks as many tiles
    /// away as `max_radius` reaches).
    pub tile_size: u32,
}

impl Default for MotionBlur {
    fn default() -> Self {
        Self {
            enabled: true,
            shutter_angle: 0.5,
            samples: 16,
            max_radius: 32.0,
            tile_size: 16,
        }
    }
}

impl MotionBlur {
    /// Tile size of the velocity max passes: 4 to 64 pixels.
    pub fn tile_size(&self) -> u32 {
        self.tile_size.clamp(4, 64)
    }

    /// The open fraction of the frame, in [0, 1].
    pub fn shutter(&self) -> f32 {
        self.shutter_angle.clamp(0.0, 1.0)
    }

    /// Gather samples: 1 to 128.
    pub fn samples(&self) -> u32 {
        self.samples.clamp(1, 128)
    }

    /// The longest streak: 0 to 256 pixels.
    pub fn max_radius(&self) -> f32 {
        self.max_radius.clamp(0.0, 256.0)
    }
}

impl EffectSettings for MotionBlur {
    /// Only an open shutter blurs, so only then does the lit pass write velocity.
    fn reads_velocity(&self) -> bool {
        self.shutter_angle > 0.0
    }
}
