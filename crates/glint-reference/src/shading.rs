//! Blinn-Phong in f64, term for term the lit pass's formula (see `lit.wgsl`).

use glam::{DVec2, DVec3, DVec4};
use glint_scene::{Material, PointLight, RenderScene, TextureData};

use crate::raycast::Hit;

/// A shaded point: world position and unit normal, with the material there and, for its maps,
/// the texture coordinate and tangent frame.
#[derive(Clone, Debug)]
pub struct SurfacePoint<'a> {
    /// World-space position.
    pub position: DVec3,
    /// World-space normal; shading normalises it.
    pub normal: DVec3,
    /// The material shaded at this point.
    pub material: &'a Material,
    /// The first UV set.
    pub uv: DVec2,
    /// The second UV set, for the maps that read it.
    pub uv1: DVec2,
    /// The vertex colour (linear RGBA; white without vertex colours).
    pub color: DVec4,
    /// World tangent and bitangent sign (glTF: B = cross(N, T) × w).
    pub tangent: DVec4,
    /// The camera's ambient occlusion at this point, where it has one: the light from around
    /// takes the lesser of it and the occlusion map's factor (as the GPU does).
    pub ambient_occlusion: Option<f64>,
}

impl<'a> SurfacePoint<'a> {
    /// The point of a ray [`Hit`], with `material` (that of the draw hit).
    pub fn at_hit(h: &Hit, material: &'a Material) -> Self {
        Self {
            position: h.position,
            normal: h.normal,
            material,
            uv: h.uv,
            uv1: h.uv1,
            color: h.color,
            tangent: h.tangent,
            ambient_occlusion: None,
        }
    }

    /// A point at the origin facing +Y with `material`, at UV 0, white.
    pub fn at_rest(material: &'a Material) -> Self {
        Self {
            position: DVec3::ZERO,
            normal: DVec3::Y,
            material,
            uv: DVec2::ZERO,
            uv1: DVec2::ZERO,
            color: DVec4::ONE,
            tangent: DVec4::X,
            ambient_occlusion: None,
        }
    }

    /// The coordinates a map of set `set` (0 or 1) reads, after the material's UV transform.
    pub fn uv_of(&self, set: u8) -> DVec2 {
        let uv = if set == 1 { self.uv1 } else { self.uv };
        let t = self.material.uv_transform();
        glam::DMat2::from_cols(t.matrix2.x_axis.as_dvec2(), t.matrix2.y_axis.as_dvec2()) * uv
            + t.translation.as_dvec2()
    }
}

fn srgb_decode(c: f64) -> f64 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Bilinear sample of mip 0 at `uv` with the texture's wrap modes (what a trilinear sampler
/// returns while the texture is magnified). sRGB texels are decoded before filtering, as the
/// GPU does.
pub fn sample_bilinear(t: &TextureData, uv: DVec2, srgb: bool) -> DVec4 {
    let x = uv.x * t.width as f64 - 0.5;
    let y = uv.y * t.height as f64 - 0.5;
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    let texel = |dx: i64, dy: i64| {
        let p = t.texel(x0 as i64 + dx, y0 as i64 + dy);
        let d = |v: f32| {
            if srgb {
                srgb_decode(v as f64)
            } else {
                v as f64
            }
        };
        DVec4::new(d(p[0]), d(p[1]), d(p[2]), p[3] as f64)
    };
    let a = texel(0, 0).lerp(texel(1, 0), fx);
    let b = texel(0, 1).lerp(texel(1, 1), fx);
    a.lerp(b, fy)
}

/// The opacity at `p`: the material's, times its base colour texture's alpha (bilinear, as
/// the lit pass samples it while magnified) and the vertex colour's.
pub fn opacity(p: &SurfacePoint) -> f64 {
    let material = p.material;
    let texel = material.base_color_texture.as_ref().map_or(1.0, |t| {
        sample_bilinear(t.data(), p.uv_of(material.uv_sets.base_color), false).w
    });
    material.opacity() as f64 * texel * p.color.w
}

/// The normal after the normal map (glTF convention), as `lit.wgsl`'s `perturb` computes it.
pub fn perturbed_normal(n: DVec3, tangent: DVec4, texel: DVec3, scale: f64) -> DVec3 {
    let mut t = tangent.truncate() - n * n.dot(tangent.truncate());
    if t.length_squared() < 1e-12 {
        t = n.any_orthonormal_vector();
    }
    let t = t.normalize();
    let w = if tangent.w >= 0.0 { 1.0 } else { -1.0 };
    let b = n.cross(t) * w;
    let m = DVec3::new(
        (texel.x * 2.0 - 1.0) * scale,
        (texel.y * 2.0 - 1.0) * scale,
        texel.z * 2.0 - 1.0,
    );
    (t * m.x + b * m.y + n * m.z).try_normalize().unwrap_or(n)
}

fn safe_pow(x: f64, s: f64) -> f64 {
    if s <= 0.0 {
        1.0
    } else if x <= 0.0 {
        0.0
    } else {
        x.min(1.0).powf(s)
    }
}

/// The surface at a point after its maps: albedo, specular colour, ambient factor, shininess.
struct Surface {
    albedo: DVec3,
    specular: DVec3,
    ambient: f64,
    shininess: f64,
    /// The occlusion map's factor (1 without one): it scales `ambient` and the environment.
    occlusion: f64,
}

fn blinn_phong(n: DVec3, v: DVec3, l: DVec3, radiance: DVec3, m: &Surface) -> DVec3 {
    let n_dot_l = n.dot(l).max(0.0);
    let half_sum = l + v;
    let specular = if n_dot_l > 0.0 && half_sum.length_squared() > 1e-12 {
        safe_pow(n.dot(half_sum.normalize()).clamp(0.0, 1.0), m.shininess)
    } else {
        0.0
    };
    radiance * (m.ambient * m.albedo + n_dot_l * m.albedo + specular * m.specular)
}

/// The inverse-square falloff with its 1 cm floor and the smooth window to zero at `range`.
pub fn point_attenuation(d2: f64, range: f64) -> f64 {
    let min = PointLight::MIN_DISTANCE as f64;
    let falloff = 1.0 / d2.max(min * min);
    let ratio2 = d2 / (range * range);
    let window = (1.0 - ratio2 * ratio2).clamp(0.0, 1.0);
    falloff * window * window
}

/// A point or spot light `to_light` away from a point of normal `n`: the unit direction to it
/// (the normal where it touches), the squared distance and its falloff; `None` past `range`.
fn local_light(to_light: DVec3, range: f64, n: DVec3) -> Option<(DVec3, f64, f64)> {
    let d2 = to_light.length_squared();
    if d2 >= range * range {
        return None;
    }
    let l = to_light.try_normalize().unwrap_or(n);
    Some((l, d2, point_attenuation(d2, range)))
}

/// Linear HDR radiance leaving `p` towards `eye`, under every light of `scene`, unshadowed.
pub fn shade(scene: &RenderScene, p: &SurfacePoint, eye: DVec3) -> DVec3 {
    shade_visible(scene, p, eye, &|_, _, _| 1.0)
}

/// One of a scene's lights, by its index among its kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightIndex {
    /// Index into `RenderScene::directional_lights`.
    Directional(usize),
    /// Index into `RenderScene::point_lights`.
    Point(usize),
    /// Index into `RenderScene::spot_lights`.
    Spot(usize),
}

/// [`shade`], with each light scaled by `visible(light, l, distance)` (1: unoccluded, 0: in
/// shadow; `l` points from `p` to the light, `distance` is infinite for a directional light).
pub fn shade_visible(
    scene: &RenderScene,
    p: &SurfacePoint,
    eye: DVec3,
    visible: &dyn Fn(LightIndex, DVec3, f64) -> f64,
) -> DVec3 {
    let material = p.material;
    let to_eye = eye - p.position;
    let v = if to_eye.length_squared() > 0.0 {
        to_eye.normalize()
    } else {
        DVec3::Z
    };
    let mut n = p.normal.try_normalize().unwrap_or(v);
    let mut surface = Surface {
        albedo: material.base_color.as_dvec3().max(DVec3::ZERO),
        specular: (material.specular_color.as_dvec3() * material.specular_strength as f64)
            .max(DVec3::ZERO),
        ambient: (material.ambient as f64).max(0.0),
        shininess: (material.shininess as f64).max(0.0),
        occlusion: 1.0,
    };
    let sets = material.uv_sets;
    if let Some(t) = &material.base_color_texture {
        surface.albedo *=
            sample_bilinear(t.data(), p.uv_of(sets.base_color), t.data().srgb).truncate();
    }
    surface.albedo *= p.color.truncate();
    surface.specular *=
        DVec3::ONE.lerp(p.color.truncate(), material.vertex_color_specular() as f64);
    if let Some(t) = &material.specular_texture {
        let texel = sample_bilinear(t.data(), p.uv_of(sets.specular), false);
        surface.specular *= texel.truncate();
        // Alpha is gloss (see `Material::specular_texture`).
        if texel.w < 1.0 {
            surface.shininess = ((1.0 + surface.shininess).powf(texel.w) - 1.0).max(0.0);
        }
    }
    if let Some(t) = &material.occlusion_texture {
        let occlusion = sample_bilinear(t.data(), p.uv_of(sets.occlusion), false).x;
        surface.occlusion = 1.0 + material.occlusion() as f64 * (occlusion - 1.0);
    }
    if let Some(ao) = p.ambient_occlusion {
        surface.occlusion = surface.occlusion.min(ao);
    }
    surface.ambient *= surface.occlusion;
    if let Some(t) = &material.normal_texture {
        let texel = sample_bilinear(t.data(), p.uv_of(sets.normal), false).truncate();
        n = perturbed_normal(n, p.tangent, texel, material.normal_scale as f64);
    }
    let m = &surface;
    let mut color = scene.ambient.as_dvec3() * m.ambient * m.albedo;
    if let Some(environment) = &scene.environment {
        // Schlick's Fresnel: the specular colour head-on, the strength at grazing views.
        let grazing = (1.0 - n.dot(v).clamp(0.0, 1.0)).powi(5);
        let strength = if material.specular_strength.is_finite() {
            (material.specular_strength as f64).max(0.0)
        } else {
            0.0
        };
        let reflectance = m.specular + (DVec3::splat(strength) - m.specular) * grazing;
        color += crate::environment::environment_light(
            environment,
            n,
            v,
            m.albedo,
            reflectance,
            m.shininess,
            m.occlusion,
        );
    }
    for (i, light) in scene.directional_lights.iter().enumerate() {
        let l = -light.direction.as_dvec3().normalize();
        let radiance = light.color.as_dvec3() * light.intensity as f64;
        let lit = blinn_phong(n, v, l, radiance, m);
        if lit != DVec3::ZERO {
            color += lit * visible(LightIndex::Directional(i), l, f64::INFINITY);
        }
    }
    for (i, item) in scene.point_lights.iter().enumerate() {
        let range = item.light.range as f64;
        let Some((l, d2, falloff)) = local_light(item.position - p.position, range, n) else {
            continue;
        };
        let radiance = item.light.color.as_dvec3() * item.light.intensity as f64 * falloff;
        let lit = blinn_phong(n, v, l, radiance, m);
        if lit != DVec3::ZERO {
            color += lit * visible(LightIndex::Point(i), l, d2.sqrt());
        }
    }
    for (i, item) in scene.spot_lights.iter().enumerate() {
        let range = item.light.range as f64;
        let Some((l, d2, falloff)) = local_light(item.position - p.position, range, n) else {
            continue;
        };
        let cos_angle = if d2 > 0.0 {
            -l.dot(item.direction)
        } else {
            1.0
        };
        let radiance = item.light.color.as_dvec3()
            * item.light.intensity as f64
            * falloff
            * item.light.cone(cos_angle);
        let lit = blinn_phong(n, v, l, radiance, m);
        if lit != DVec3::ZERO {
            color += lit * visible(LightIndex::Spot(i), l, d2.sqrt());
        }
    }
    let mut emission = material.emission().as_dvec3();
    if let Some(t) = &material.emissive_texture {
        emission *= sample_bilinear(t.data(), p.uv_of(sets.emissive), t.data().srgb).truncate();
    }
    (color + emission).clamp(DVec3::ZERO, DVec3::splat(65504.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glint_scene::DirectionalLight;

    fn scene_with(light: DirectionalLight) -> RenderScene {
        RenderScene {
            directional_lights: vec![light],
            ..Default::default()
        }
    }

    #[test]
    fn head_on_light_gives_albedo_plus_specular() {
        let m = Material::default();
        let scene = scene_with(DirectionalLight {
            direction: DVec3::NEG_Y.as_vec3(),
            color: glam::Vec3::ONE,
            intensity: 1.0,
            shadows: None,
        });
        let p = SurfacePoint {
            position: DVec3::ZERO,
            normal: DVec3::Y,
            material: &m,
            uv: DVec2::ZERO,
            uv1: DVec2::ZERO,
            color: DVec4::ONE,
            tangent: DVec4::X,
            ambient_occlusion: None,
        };
        let c = shade(&scene, &p, DVec3::new(0.0, 5.0, 0.0));
        // n·l = 1, n·h = 1: (ambient + 1) × albedo + specular strength.
        let want = (m.ambient as f64 + 1.0) * m.base_color.x as f64 + m.specular_strength as f64;
        assert!((c.x - want).abs() < 1e-6, "{c:?} vs {want}");
    }

    #[test]
    fn light_behind_surface_gives_only_ambient() {
        let m = Material::default();
        let scene = scene_with(DirectionalLight {
            direction: glam::Vec3::Y,
            ..Default::default()
        });
        let p = SurfacePoint {
            position: DVec3::ZERO,
            normal: DVec3::Y,
            material: &m,
            uv: DVec2::ZERO,
            uv1: DVec2::ZERO,
            color: DVec4::ONE,
            tangent: DVec4::X,
            ambient_occlusion: None,
        };
        let c = shade(&scene, &p, DVec3::new(0.0, 5.0, 0.0));
        let want = m.ambient as f64 * m.base_color.x as f64;
        assert!((c.x - want).abs() < 1e-6);
    }

    #[test]
    fn attenuation_is_inverse_square_inside_range_and_zero_past_it() {
        let a1 = point_attenuation(1.0, f64::INFINITY);
        let a2 = point_attenuation(4.0, f64::INFINITY);
        assert!((a1 / a2 - 4.0).abs() < 1e-12);
        assert_eq!(point_attenuation(100.0, 10.0), 0.0);
        assert!(point_attenuation(0.0, 10.0).is_finite());
    }
}
