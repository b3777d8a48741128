use super::{EffectSettings, finite_or};

/// The tonemapping curve.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum TonemapOperator {
    /// Clamp to [0, 1]: what closes a stack that has no tonemap.
    #[default]
    None,
    /// c / (1 + c), per channel.
    Reinhard,
    /// Reinhard on luminance with a white point: maps `white` to 1 and keeps hue.
    ReinhardExtended,
    /// Narkowicz's fit of the ACES filmic curve (per channel, input pre-scaled by 0.6): bright
    /// colours drift in hue and lose saturation.
    AcesFilmic,
    /// Khronos PBR Neutral (2024): colours whose largest channel is under 0.76 come out as they
    /// are (less a small black offset), brighter ones are compressed toward white. The glTF
    /// Sample Viewer's curve: a base colour comes out as its author picked it.
    PbrNeutral,
    /// AgX (Sobotka; Blender's and Godot's): a log encoding over [−12.47, 4.03] stops around
    /// 0.18, a sigmoid (the published sixth-order fit of its contrast curve) between an inset
    /// and an outset matrix, so bright saturated colours go toward white smoothly.
    AgX,
}

impl TonemapOperator {
    /// Every curve, in the order a menu lists them.
    pub const ALL: [TonemapOperator; 6] = [
        TonemapOperator::None,
        TonemapOperator::Reinhard,
        TonemapOperator::ReinhardExtended,
        TonemapOperator::AcesFilmic,
        TonemapOperator::PbrNeutral,
        TonemapOperator::AgX,
    ];

    /// The curve named `name` (as `--tonemap` takes it: `none`, `reinhard`,
    /// `reinhard-extended`, `aces`, `pbr-neutral`, `agx`).
    pub fn from_name(name: &str) -> Option<TonemapOperator> {
        Self::ALL.into_iter().find(|op| op.name() == name)
    }

    /// The curve's short name (see [`TonemapOperator::from_name`]).
    pub fn name(self) -> &'static str {
        match self {
            TonemapOperator::None => "none",
            TonemapOperator::Reinhard => "reinhard",
            TonemapOperator::ReinhardExtended => "reinhard-extended",
            TonemapOperator::AcesFilmic => "aces",
            TonemapOperator::PbrNeutral => "pbr-neutral",
            TonemapOperator::AgX => "agx",
        }
    }
}

/// Maps HDR to [0, 1]. Without one in the stack, [`TonemapOperator::None`] closes it.
#[derive(Clone, Debug, PartialEq)]
pub struct Tonemap {
    /// Whether the effect runs; a disabled one costs nothing.
    pub enabled: bool,
    /// The curve applied.
    pub operator: TonemapOperator,
    /// White point for `ReinhardExtended` (linear radiance that maps to 1).
    pub white: f32,
}

impl Default for Tonemap {
    fn default() -> Self {
        Self {
            enabled: true,
            operator: TonemapOperator::AcesFilmic,
            white: 4.0,
        }
    }
}

impl Tonemap {
    /// The white point used: finite and at least 1e-3 (1 where it is not finite).
    pub fn white(&self) -> f32 {
        finite_or(self.white, 1.0).max(1e-3)
    }
}

impl EffectSettings for Tonemap {}
