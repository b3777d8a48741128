// The lit pass: Blinn-Phong in linear light, in camera-relative world space (the camera sits at
// the origin, so f32 stays precise at huge world coordinates).
//
//   ambient  = material.ambient × light × albedo
//   diffuse  = max(n·l, 0) × light × albedo
//   specular = clamp(n·h, 0, 1)^shininess × light × specular, only where n·l > 0
//   point light = colour × intensity / max(d², d_min²) × clamp(1 − (d/range)⁴, 0, 1)²
//
// The stable forms: d_min = 1 cm keeps a touching light finite, and l = n when d ≈ 0; h is
// undefined when l + v = 0 (light exactly opposite the view), where the specular term is 0;
// 0^0 = 1 and x^s for huge s goes to 0 without Inf; the result is clamped to the f16 range.

struct FrameUniforms {
    view_proj: mat4x4<f32>,
    // Last frame's camera-relative view-projection, relative to this frame's camera position.
    prev_view_proj: mat4x4<f32>,
    // rgb: ambient light, a: the camera's exposure scale 2^stops.
    ambient: vec4<f32>,
    // x: directional light count, y: point light count.
    counts: vec4<u32>,
    // xy: viewport size in pixels.
    viewport: vec4<f32>,
}

struct DirectionalLight {
    // Unit vector from the surface towards the light.
    to_light: vec4<f32>,
    // rgb: colour × intensity.
    radiance: vec4<f32>,
}

struct PointLight {
    // xyz: camera-relative position, w: range.
    position_range: vec4<f32>,
    radiance: vec4<f32>,
}

struct Object {
    // Camera-relative model matrix.
    model: mat4x4<f32>,
    // Last frame's model matrix, relative to this frame's camera position.
    prev_model: mat4x4<f32>,
    // Columns of the cofactor (adjugate-transpose) normal matrix, sign-corrected.
    normal_x: vec4<f32>,
    normal_y: vec4<f32>,
    normal_z: vec4<f32>,
    // x: material index.
    material: vec4<u32>,
}

struct Material {
    // rgb: albedo, a: ambient factor.
    base_ambient: vec4<f32>,
    // rgb: specular colour × strength, a: shininess.
    specular_shininess: vec4<f32>,
}

@group(0) @binding(0) var<uniform> frame: FrameUniforms;
@group(0) @binding(1) var<storage, read> directional_lights: array<DirectionalLight>;
@group(0) @binding(2) var<storage, read> point_lights: array<PointLight>;
@group(0) @binding(3) var<storage, read> objects: array<Object>;
@group(0) @binding(4) var<storage, read> materials: array<Material>;

const MIN_LIGHT_DISTANCE: f32 = 0.01;
const F16_MAX: f32 = 65504.0;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(3) tangent: vec4<f32>,
}

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world_position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(3) @interpolate(flat) material: u32,
    @location(4) clip_now: vec4<f32>,
    @location(5) clip_prev: vec4<f32>,
}

@vertex
fn vs_main(in: VertexIn, @builtin(instance_index) object_index: u32) -> VertexOut {
    let object = objects[object_index];
    let world = object.model * vec4<f32>(in.position, 1.0);
    let normal_matrix = mat3x3<f32>(object.normal_x.xyz, object.normal_y.xyz, object.normal_z.xyz);
    var out: VertexOut;
    out.clip = frame.view_proj * world;
    out.world_position = world.xyz;
    out.normal = normal_matrix * in.normal;
    out.uv = in.uv;
    out.material = object.material.x;
    out.clip_now = out.clip;
    out.clip_prev = frame.prev_view_proj * (object.prev_model * vec4<f32>(in.position, 1.0));
    return out;
}

fn is_nan_or_inf(x: f32) -> bool {
    // Bit test rather than x != x, which a fast-math compiler may fold away.
    return (bitcast<u32>(x) & 0x7f800000u) == 0x7f800000u;
}

fn safe_normalize(v: vec3<f32>, fallback: vec3<f32>) -> vec3<f32> {
    let len2 = dot(v, v);
    if len2 > 1e-30 && !is_nan_or_inf(len2) {
        return v * inverseSqrt(len2);
    }
    return fallback;
}

// x^s for x in [0, 1], s ≥ 0, with 0^0 = 1 and no NaN or Inf for any s.
fn safe_pow(x: f32, s: f32) -> f32 {
    if s <= 0.0 {
        return 1.0;
    }
    if x <= 0.0 {
        return 0.0;
    }
    return exp2(s * log2(min(x, 1.0)));
}

// One light's contribution; `radiance` is its colour × intensity × attenuation.
fn blinn_phong(n: vec3<f32>, v: vec3<f32>, l: vec3<f32>, radiance: vec3<f32>, m: Material) -> vec3<f32> {
    let albedo = m.base_ambient.rgb;
    let n_dot_l = max(dot(n, l), 0.0);
    var specular = 0.0;
    let half_sum = l + v;
    let half_len2 = dot(half_sum, half_sum);
    if n_dot_l > 0.0 && half_len2 > 1e-12 {
        let h = half_sum * inverseSqrt(half_len2);
        specular = safe_pow(clamp(dot(n, h), 0.0, 1.0), m.specular_shininess.a);
    }
    return radiance * (m.base_ambient.a * albedo + n_dot_l * albedo + specular * m.specular_shininess.rgb);
}

fn point_attenuation(d2: f32, range: f32) -> f32 {
    let falloff = 1.0 / max(d2, MIN_LIGHT_DISTANCE * MIN_LIGHT_DISTANCE);
    let ratio2 = d2 / (range * range);
    let window = clamp(1.0 - ratio2 * ratio2, 0.0, 1.0);
    return falloff * window * window;
}

fn shade(in: VertexOut) -> vec4<f32> {
    let m = materials[in.material];
    let v = safe_normalize(-in.world_position, vec3<f32>(0.0, 0.0, 1.0));
    let n = safe_normalize(in.normal, v);

    var color = frame.ambient.rgb * m.base_ambient.a * m.base_ambient.rgb;
    for (var i = 0u; i < frame.counts.x; i = i + 1u) {
        let light = directional_lights[i];
        color += blinn_phong(n, v, light.to_light.xyz, light.radiance.rgb, m);
    }
    for (var i = 0u; i < frame.counts.y; i = i + 1u) {
        let light = point_lights[i];
        let to_light = light.position_range.xyz - in.world_position;
        let d2 = dot(to_light, to_light);
        let range = light.position_range.w;
        if d2 >= range * range {
            continue;
        }
        // A light touching the surface lights it head-on.
        let l = safe_normalize(to_light, n);
        color += blinn_phong(n, v, l, light.radiance.rgb * point_attenuation(d2, range), m);
    }

    var out = clamp(color * frame.ambient.a, vec3<f32>(0.0), vec3<f32>(F16_MAX));
    if is_nan_or_inf(out.r) || is_nan_or_inf(out.g) || is_nan_or_inf(out.b) {
        out = vec3<f32>(0.0);
    }
    return vec4<f32>(out, 1.0);
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    return shade(in);
}

struct LitWithVelocity {
    @location(0) color: vec4<f32>,
    // Screen-space motion from last frame to this one, in pixels (x right, y down).
    @location(1) velocity: vec2<f32>,
}

@fragment
fn fs_velocity(in: VertexOut) -> LitWithVelocity {
    var out: LitWithVelocity;
    out.color = shade(in);
    out.velocity = vec2<f32>(0.0);
    // A vertex behind last frame's camera has no meaningful previous position: no streak.
    if in.clip_prev.w > 1e-6 && in.clip_now.w > 1e-6 {
        let now = in.clip_now.xy / in.clip_now.w;
        let prev = in.clip_prev.xy / in.clip_prev.w;
        let v = (now - prev) * 0.5 * frame.viewport.xy * vec2<f32>(1.0, -1.0);
        if !(is_nan_or_inf(v.x) || is_nan_or_inf(v.y)) {
            out.velocity = clamp(v, vec2<f32>(-4096.0), vec2<f32>(4096.0));
        }
    }
    return out;
}
