// The floor passes: what one full-screen pass costs on this adapter, as a yardstick for the
// frame's passes. fs_copy reads and writes one HDR texel per pixel (into an HDR target, or into
// the 8-bit sRGB output, which encodes it). fs_lights shades a ground
// plane seen through the camera with the scene's lights compiled in as constants (the cheapest
// form of the lit pass's maths: no buffers, loop counts known, nothing to branch on but the
// maths itself). The Rust side prepends the `LIGHTS` constants.

@group(0) @binding(0) var src: texture_2d<f32>;

@vertex
fn vs_fullscreen(@builtin(vertex_index) index: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

@fragment
fn fs_copy(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    return textureLoad(src, vec2<i32>(pos.xy), 0);
}

fn attenuation(d2: f32, range: f32) -> f32 {
    let ratio2 = d2 / (range * range);
    let window = clamp(1.0 - ratio2 * ratio2, 0.0, 1.0);
    return window * window / max(d2, 1e-4);
}

fn blinn_phong(n: vec3<f32>, v: vec3<f32>, l: vec3<f32>, radiance: vec3<f32>) -> vec3<f32> {
    let n_dot_l = max(dot(n, l), 0.0);
    let h = normalize(l + v);
    let specular = select(0.0, exp2(SHININESS * log2(clamp(dot(n, h), 1e-8, 1.0))), n_dot_l > 0.0);
    return radiance * (AMBIENT * ALBEDO + n_dot_l * ALBEDO + specular * SPECULAR);
}

// The ground point under this pixel and its shading inputs (shared by both light passes).
struct Ground {
    p: vec3<f32>,
    n: vec3<f32>,
    v: vec3<f32>,
}

fn ground(pos: vec4<f32>) -> Ground {
    let ndc = vec2<f32>(pos.x / VIEWPORT.x * 2.0 - 1.0, 1.0 - pos.y / VIEWPORT.y * 2.0);
    let dir = normalize(RAY_X * ndc.x + RAY_Y * ndc.y + RAY_Z);
    let t = select(1e3, -EYE.y / dir.y, dir.y < -1e-4);
    let p = EYE + dir * min(t, 1e3);
    let n = normalize(vec3<f32>(pos.x * 1e-4, 1.0, pos.y * 1e-4));
    return Ground(p, n, normalize(EYE - p));
}

// fs_lights with the lights read from a uniform array in loops, as the lit pass reads them.
@fragment
fn fs_lights_uniform(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let g = ground(pos);
    let color = AMBIENT_LIGHT * AMBIENT * ALBEDO + scene_lights_uniform(g.p, g.n, g.v);
    return vec4<f32>(min(color, vec3<f32>(65504.0)), 1.0);
}

@fragment
fn fs_lights(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    // The ground point under this pixel: a ray from the camera through the pixel onto y = 0.
    let ndc = vec2<f32>(pos.x / VIEWPORT.x * 2.0 - 1.0, 1.0 - pos.y / VIEWPORT.y * 2.0);
    let dir = normalize(RAY_X * ndc.x + RAY_Y * ndc.y + RAY_Z);
    let t = select(1e3, -EYE.y / dir.y, dir.y < -1e-4);
    let p = EYE + dir * min(t, 1e3);
    // A normal that varies per pixel, as a lit surface's does, so no n·l folds to a constant.
    let n = normalize(vec3<f32>(pos.x * 1e-4, 1.0, pos.y * 1e-4));
    let v = normalize(EYE - p);
    let color = AMBIENT_LIGHT * AMBIENT * ALBEDO + scene_lights(p, n, v);
    return vec4<f32>(min(color, vec3<f32>(65504.0)), 1.0);
}

fn directional(n: vec3<f32>, v: vec3<f32>, to_light: vec3<f32>, radiance: vec3<f32>) -> vec3<f32> {
    return blinn_phong(n, v, to_light, radiance);
}

fn point(p: vec3<f32>, n: vec3<f32>, v: vec3<f32>, light: vec4<f32>, radiance: vec3<f32>) -> vec3<f32> {
    let to_light = light.xyz - p;
    let d2 = dot(to_light, to_light);
    let l = to_light * inverseSqrt(max(d2, 1e-8));
    return blinn_phong(n, v, l, radiance * attenuation(d2, light.w));
}
