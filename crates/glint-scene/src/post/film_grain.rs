use super::EffectSettings;

/// Film grain: adds (noise − 0.5) × intensity, noise hashed from the pixel, the frame index and
/// `seed`, so frames stay deterministic.
#[derive(Clone, Debug, PartialEq)]
pub struct FilmGrain {
    pub enabled: bool,
    pub intensity: f32,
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
