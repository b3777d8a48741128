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
//
// Lines between `//#if FEATURE` and `//#endif` exist only in the variants that have the feature
// (BASE_MAP, NORMAL_MAP, SPECULAR_MAP, VELOCITY): a plain material's shader has no texture code.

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
    // x: normal map scale.
    params: vec4<f32>,
}

@group(0) @binding(0) var<uniform> frame: FrameUniforms;
@group(0) @binding(1) var<storage, read> directional_lights: array<DirectionalLight>;
@group(0) @binding(2) var<storage, read> point_lights: array<PointLight>;
@group(0) @binding(3) var<storage, read> objects: array<Object>;
@group(0) @binding(4) var<storage, read> materials: array<Material>;
//#if BASE_MAP
@group(1) @binding(0) var base_map: texture_2d<f32>;
@group(1) @binding(1) var base_sampler: sampler;
//#endif
//#if NORMAL_MAP
@group(1) @binding(2) var normal_map: texture_2d<f32>;
@group(1) @binding(3) var normal_sampler: sampler;
//#endif
//#if SPECULAR_MAP
@group(1) @binding(4) var specular_map: texture_2d<f32>;
@group(1) @binding(5) var specular_sampler: sampler;
//#endif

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
//#if VELOCITY
    @location(4) clip_now: vec4<f32>,
    @location(5) clip_prev: vec4<f32>,
//#endif
//#if NORMAL_MAP
    // xyz: world tangent, w: bitangent sign (handedness × the model's determinant sign).
    @location(6) tangent: vec4<f32>,
//#endif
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
//#if VELOCITY
    out.clip_now = out.clip;
    out.clip_prev = frame.prev_view_proj * (object.prev_model * vec4<f32>(in.position, 1.0));
//#endif
//#if NORMAL_MAP
    let model3 = mat3x3<f32>(object.model[0].xyz, object.model[1].xyz, object.model[2].xyz);
    out.tangent = vec4<f32>(model3 * in.tangent.xyz, in.tangent.w * object.normal_x.w);
//#endif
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

// The surface at a fragment: albedo, specular colour and shininess after the maps.
struct Surface {
    albedo: vec3<f32>,
    ambient: f32,
    specular: vec3<f32>,
    shininess: f32,
}

// One light's contribution; `radiance` is its colour × intensity × attenuation.
fn blinn_phong(n: vec3<f32>, v: vec3<f32>, l: vec3<f32>, radiance: vec3<f32>, m: Surface) -> vec3<f32> {
    let albedo = m.albedo;
    let n_dot_l = max(dot(n, l), 0.0);
    var specular = 0.0;
    let half_sum = l + v;
    let half_len2 = dot(half_sum, half_sum);
    if n_dot_l > 0.0 && half_len2 > 1e-12 {
        let h = half_sum * inverseSqrt(half_len2);
        specular = safe_pow(clamp(dot(n, h), 0.0, 1.0), m.shininess);
    }
    return radiance * (m.ambient * albedo + n_dot_l * albedo + specular * m.specular);
}

//#if NORMAL_MAP
// Tangent-space normal (glTF convention: n = T x + B y + N z, B = cross(N, T) × w) to world.
// A degenerate tangent falls back to a stable basis around the normal.
fn perturb(n: vec3<f32>, tangent: vec4<f32>, texel: vec3<f32>, scale: f32) -> vec3<f32> {
    var t = tangent.xyz - n * dot(n, tangent.xyz);
    if dot(t, t) < 1e-12 || is_nan_or_inf(dot(t, t)) {
        // Duff et al., "Building an Orthonormal Basis, Revisited".
        let s = select(-1.0, 1.0, n.z >= 0.0);
        let a = -1.0 / (s + n.z);
        t = vec3<f32>(1.0 + s * n.x * n.x * a, s * n.x * n.y * a, -s * n.x);
    }
    t = normalize(t);
    let w = select(-1.0, 1.0, tangent.w >= 0.0);
    let b = cross(n, t) * w;
    let m = vec3<f32>((texel.xy * 2.0 - 1.0) * scale, texel.z * 2.0 - 1.0);
    return safe_normalize(t * m.x + b * m.y + n * m.z, n);
}
//#endif

fn point_attenuation(d2: f32, range: f32) -> f32 {
    let falloff = 1.0 / max(d2, MIN_LIGHT_DISTANCE * MIN_LIGHT_DISTANCE);
    let ratio2 = d2 / (range * range);
    let window = clamp(1.0 - ratio2 * ratio2, 0.0, 1.0);
    return falloff * window * window;
}

fn shade(in: VertexOut) -> vec4<f32> {
    let material = materials[in.material];
    var m = Surface(material.base_ambient.rgb, material.base_ambient.a, material.specular_shininess.rgb, material.specular_shininess.a);
//#if BASE_MAP
    m.albedo *= textureSample(base_map, base_sampler, in.uv).rgb;
//#endif
//#if SPECULAR_MAP
    m.specular *= textureSample(specular_map, specular_sampler, in.uv).rgb;
//#endif
    let v = safe_normalize(-in.world_position, vec3<f32>(0.0, 0.0, 1.0));
    var n = safe_normalize(in.normal, v);
//#if NORMAL_MAP
    n = perturb(n, in.tangent, textureSample(normal_map, normal_sampler, in.uv).xyz, material.params.x);
//#endif

    var color = frame.ambient.rgb * m.ambient * m.albedo;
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

//#if VELOCITY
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
//#endif
