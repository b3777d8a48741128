use super::EffectSettings;

/// Film grain: adds (noise − 0.5) × intensity, noise hashed from the pixel, the frame index and
/// `seed`, so frames stay deterministic.
#[derive(Clone, Debug, PartialEq)]
pub struct FilmGrain {
    /// Whether the effect runs; a disabled one costs nothing.
    pub enabled: bool,
    /// Peak-to-peak amplitude of the noise, added equally to every channel.
    pub intensity: f32,
    /// Mixed into the noise hash (XORed with the frame index) to vary the pattern.
    pub seed: u32,
}

impl Default for FilmGrain {
    fn default() -> Self {
        Self {
            enabled: true,
            intensity: 0.05,
            seed: 0,
        }
    }
}

impl EffectSettings for FilmGrain {}
