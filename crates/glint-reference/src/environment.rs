//! The truth of light from the sky: the lit pass's two environment terms (see
//! `glint_scene::environment`) integrated against the map itself, with no spherical harmonics,
//! no prefiltered cube and no lobe-mass table.
//!
//! - diffuse, (1/π) ∫ L max(n·ω, 0) dω, and specular lobes wide enough to span many cells
//!   (s ≤ [`QUADRATURE_SHININESS`]) are summed over 128 × 64 cells, each carrying exactly the
//!   energy of the map's texels inside it at its centre's direction: within 10⁻³ of the sum
//!   over cells twice as fine (a test shows it), so well below the errors compared;
//! - sharper lobes are integrated by Monte Carlo over half vectors drawn from the lobe
//!   (stratified, [`LOBE_SAMPLES`] per point, the same pattern everywhere so references are
//!   deterministic), reading the map bilinearly as the GPU's sampler does.

use std::f64::consts::PI;
use std::sync::{Arc, Mutex};

use glam::DVec3;
use glint_scene::Environment;

/// Lobes up to this shininess are summed over cells; sharper ones are sampled.
pub const QUADRATURE_SHININESS: f64 = 16.0;
/// Cells across the sphere for the summed integrals (half as many down).
pub const CELLS_ACROSS: u32 = 128;
/// Stratified samples per point for sharp lobes (a 64 × 64 grid).
pub const LOBE_SAMPLES: usize = 4096;

/// The map's texels as directions with their radiance × solid angle, made once per map.
struct Texels {
    id: u64,
    directions: Vec<DVec3>,
    weighted: Vec<DVec3>,
    solid_angles: Vec<f64>,
}

fn texels(environment: &Environment) -> Arc<Texels> {
    static CACHE: Mutex<Option<Arc<Texels>>> = Mutex::new(None);
    let map = &environment.map;
    let mut cache = CACHE.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(t) = cache.as_ref().filter(|t| t.id == map.id()) {
        return t.clone();
    }
    let t = Arc::new(cells(map, 1));
    *cache = Some(t.clone());
    t
}

/// The map as cells of at most [`CELLS_ACROSS`] × half as many (× `refine` each way): each cell
/// carries exactly the energy (radiance × solid angle) of the texels it covers, at its centre's
/// direction; a smaller map's texels are split into cells constant at their radiance.
fn cells(map: &glint_scene::EnvironmentMap, refine: u32) -> Texels {
    let (w, h) = (map.width(), map.height());
    let cols = CELLS_ACROSS * refine;
    let rows = (CELLS_ACROSS / 2).max(1) * refine;
    let mut energy = vec![DVec3::ZERO; (cols * rows) as usize];
    let mut solid = vec![0.0; (cols * rows) as usize];
    // Each texel (or, for a small map, each piece of one) goes to the cell holding its centre.
    let (sx, sy) = (cols.div_ceil(w).max(1), rows.div_ceil(h).max(1));
    let (fine_w, fine_h) = (w * sx, h * sy);
    for y in 0..fine_h {
        let top = (PI * y as f64 / fine_h as f64).cos();
        let bottom = (PI * (y + 1) as f64 / fine_h as f64).cos();
        let d_omega = 2.0 * PI / fine_w as f64 * (top - bottom);
        let row = (y as u64 * rows as u64 / fine_h as u64) as u32;
        for x in 0..fine_w {
            let l = map.texel((x / sx) as i64, (y / sy) as i64).as_dvec3();
            let col = (x as u64 * cols as u64 / fine_w as u64) as u32;
            energy[(row * cols + col) as usize] += l * d_omega;
            solid[(row * cols + col) as usize] += d_omega;
        }
    }
    let mut directions = Vec::new();
    for row in 0..rows {
        for col in 0..cols {
            directions.push(glint_scene::environment::equirect_direction(
                glam::DVec2::new(
                    (col as f64 + 0.5) / cols as f64,
                    (row as f64 + 0.5) / rows as f64,
                ),
            ));
        }
    }
    Texels {
        id: map.id(),
        directions,
        weighted: energy,
        solid_angles: solid,
    }
}

/// The environment's light leaving a surface toward `v` (unit, toward the eye), normal `n`
/// (unit): albedo × E(n) + specular × ∫ L w dω / ∫ w dω (w = clamp(n·h)^s over n·ω > 0), both
/// × occlusion, at the environment's intensity and rotation.
pub fn environment_light(
    environment: &Environment,
    n: DVec3,
    v: DVec3,
    albedo: DVec3,
    specular: DVec3,
    shininess: f64,
    occlusion: f64,
) -> DVec3 {
    // Into the map's frame, where the texels lie.
    let n = environment.to_map_frame(n);
    let v = environment.to_map_frame(v);
    integrate(
        environment,
        &texels(environment),
        n,
        v,
        albedo,
        specular,
        shininess,
        occlusion,
    )
}

#[allow(clippy::too_many_arguments)]
fn integrate(
    environment: &Environment,
    t: &Texels,
    n: DVec3,
    v: DVec3,
    albedo: DVec3,
    specular: DVec3,
    shininess: f64,
    occlusion: f64,
) -> DVec3 {
    let intensity = environment.intensity as f64;
    let s = if shininess.is_finite() {
        shininess.clamp(0.0, 1e6)
    } else {
        0.0
    };
    let mut diffuse = DVec3::ZERO;
    let mut lobe = DVec3::ZERO;
    let mut mass = 0.0;
    let quadrature = s <= QUADRATURE_SHININESS;
    for (i, (d, w)) in t.directions.iter().zip(&t.weighted).enumerate() {
        let n_dot_l = n.dot(*d);
        if n_dot_l <= 0.0 {
            continue;
        }
        diffuse += *w * n_dot_l;
        if quadrature && specular != DVec3::ZERO {
            let h = *d + v;
            if h.length_squared() > 1e-12 {
                let n_dot_h = n.dot(h.normalize()).clamp(0.0, 1.0);
                let weight = if s == 0.0 { 1.0 } else { n_dot_h.powf(s) };
                // The cell's energy over its solid angle is its radiance; `solid` its share.
                lobe += *w * weight;
                mass += t.solid_angles[i] * weight;
            }
        }
    }
    let reflected = if !quadrature {
        sampled_lobe(environment, n, v, s)
    } else if mass > 0.0 {
        lobe / mass
    } else {
        DVec3::ZERO
    };
    (albedo * diffuse / PI + specular * reflected) * (occlusion * intensity)
}

/// ∫ L w dω / ∫ w dω (w = (n·h)^s over n·ω > 0) by sampling h with density ∝ (n·h)^s: each
/// sample's ω (v reflected about h) weighs 4 (v·h), the Jacobian to ω, in both integrals. In
/// the map's frame, intensity 1.
fn sampled_lobe(environment: &Environment, n: DVec3, v: DVec3, s: f64) -> DVec3 {
    let side = (LOBE_SAMPLES as f64).sqrt() as usize;
    let (t, b) = n.any_orthonormal_pair();
    let mut sum = DVec3::ZERO;
    let mut mass = 0.0;
    for i in 0..side {
        for j in 0..side {
            // A fixed jitter inside each stratum (a hash of its index), not a random one.
            let jitter = |k: usize| {
                let x = (k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 11;
                x as f64 / (1u64 << 53) as f64
            };
            let u1 = (i as f64 + jitter(i * side + j)) / side as f64;
            let u2 = (j as f64 + jitter(i * side + j + 7919)) / side as f64;
            let cos_t = (1.0 - u1).powf(1.0 / (s + 1.0));
            let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
            let phi = 2.0 * PI * u2;
            let h = t * (sin_t * phi.cos()) + b * (sin_t * phi.sin()) + n * cos_t;
            let v_dot_h = v.dot(h);
            if v_dot_h <= 0.0 {
                continue;
            }
            let omega = 2.0 * v_dot_h * h - v;
            if omega.dot(n) <= 0.0 {
                continue;
            }
            sum += environment.map.radiance(omega) * (4.0 * v_dot_h);
            mass += 4.0 * v_dot_h;
        }
    }
    if mass > 0.0 { sum / mass } else { DVec3::ZERO }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;
    use glint_scene::{EnvironmentMap, Sky};

    #[test]
    fn a_constant_sky_gives_its_color_times_albedo_and_times_specular() {
        let c = Vec3::new(0.5, 1.0, 2.0);
        let env = Environment::from_map(EnvironmentMap::constant(c));
        let n = DVec3::Y;
        for (mu, s) in [
            (1.0, 0.0),
            (0.7, 8.0),
            (0.5, 30.0),
            (0.9, 200.0),
            (0.6, 5000.0),
        ] {
            let v = DVec3::new((1.0f64 - mu * mu).sqrt(), mu, 0.0);
            let d = environment_light(&env, n, v, DVec3::ONE, DVec3::ZERO, s, 1.0);
            assert!(
                ((d - c.as_dvec3()).abs() / c.as_dvec3()).max_element() < 1e-3,
                "diffuse {d}"
            );
            let sp = environment_light(&env, n, v, DVec3::ZERO, DVec3::ONE, s, 1.0);
            assert!(
                ((sp - c.as_dvec3()).abs() / c.as_dvec3()).max_element() < 1e-9,
                "s {s}, n·v {mu}: {sp}"
            );
        }
    }

    #[test]
    fn quadrature_holds_at_twice_the_cells() {
        // The same map summed over cells twice as fine each way: the smooth integrals agree
        // to 10⁻³.
        let env = Environment::from_map(Sky::default().to_map(512));
        let (coarse, fine) = (cells(&env.map, 1), cells(&env.map, 2));
        let n = DVec3::new(0.3, 0.8, -0.2).normalize();
        let v = DVec3::new(-0.2, 0.5, 0.6).normalize();
        for s in [0.0, 4.0, QUADRATURE_SHININESS] {
            let a = integrate(&env, &coarse, n, v, DVec3::ONE, DVec3::ONE, s, 1.0);
            let b = integrate(&env, &fine, n, v, DVec3::ONE, DVec3::ONE, s, 1.0);
            assert!(
                ((a - b).abs() / b).max_element() < 1e-3,
                "s {s}: {a} vs {b}"
            );
        }
    }
}
