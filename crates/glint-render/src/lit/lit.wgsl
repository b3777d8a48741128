// The lit pass: Blinn-Phong in linear light, in camera-relative world space (the camera sits at
// the origin, so f32 stays precise at huge world coordinates).
//
//   ambient  = material.ambient × light × albedo
//   diffuse  = max(n·l, 0) × light × albedo
//   specular = clamp(n·h, 0, 1)^shininess × light × specular, only where n·l > 0
//   point light = colour × intensity / max(d², d_min²) × clamp(1 − (d/range)⁴, 0, 1)²
//                 (d/range)² as d² × (1/range²), precomputed per light
//   emission = the material's emissive × strength (× its emissive map), added after lighting
//
// The stable forms: d_min = 1 cm keeps a touching light finite, and l = n when d ≈ 0; h is
// undefined when l + v = 0 (light exactly opposite the view), where the specular term is 0;
// 0^0 = 1 and x^s for huge s goes to 0 without Inf; the result is clamped to the f16 range.
//
// Lines between `//#if FEATURE` and `//#endif` exist only in the variants that have the feature
// (BASE_MAP, NORMAL_MAP, SPECULAR_MAP, EMISSIVE, EMISSIVE_MAP, OCCLUSION_MAP, ALPHA (either
// ALPHA_MASK or ALPHA_BLEND), DOUBLE_SIDED, VERTEX_EXTRA (a second UV set and vertex colours),
// UV_TRANSFORM, SKINNED, MORPHED, VELOCITY, CLOSING, SHADOWS, SPOT_LIGHTS, ENVIRONMENT and SKYBOX (light
// from the scene's sky, and the sky drawn behind); MATERIAL_PARAMS where the
// normal map or emission reads the material's third vector, MATERIAL_EXTRA where occlusion or
// opacity read its fourth): a plain material's shader has no texture code, and a scene without
// shadows no shadow lookup.
// The light counts are compiled in (`DIRECTIONAL_COUNT`, `POINT_COUNT`, `SPOT_COUNT` and the array sizes
// `*_SLOTS`, prepended by the Rust side): the loops have constant bounds, a kind of light the
// scene lacks costs nothing, and the light data sits in uniform arrays (UNIFORM_LIGHTS) unless
// there are too many lights for one uniform block.

struct FrameUniforms {
    view_proj: mat4x4<f32>,
    // Last frame's camera-relative view-projection, relative to this frame's camera position.
    prev_view_proj: mat4x4<f32>,
    // rgb: ambient light, a: the camera's exposure scale 2^stops.
    ambient: vec4<f32>,
    // rgb: the background (clear colour × exposure), which the HDR target is cleared to, or which
    // the background draw shades where the lit pass closes the frame.
    clear: vec4<f32>,
    // xy: viewport size in pixels.
    viewport: vec4<f32>,
    // Where the light clusters sit (CLUSTERED): xyz the camera's unit forward, w the view depth
    // the first slice starts at; x, y tiles across and down, z slices, w slices per unit of
    // ln(depth); x a tile's side in pixels.
    cluster_view: vec4<f32>,
    cluster_grid: vec4<f32>,
    cluster_tile: vec4<f32>,
}

struct DirectionalLight {
    // Unit vector from the surface towards the light.
    to_light: vec4<f32>,
    // rgb: colour × intensity.
    radiance: vec4<f32>,
}

struct PointLight {
    // xyz: camera-relative position, w: 1 / range² (f32::MAX for a light of no range, whose
    // radiance is 0).
    position_inv_range2: vec4<f32>,
    radiance: vec4<f32>,
}

//#if SPOT_LIGHTS
struct SpotLight {
    // xyz: camera-relative position, w: 1 / range² (f32::MAX for padding: out of reach).
    position_inv_range2: vec4<f32>,
    // rgb: colour × intensity, w: 1 / (cos inner − cos outer).
    radiance_cone: vec4<f32>,
    // xyz: unit direction the light shines along, w: cos outer.
    direction_cos_outer: vec4<f32>,
}
//#endif

struct Object {
    // Camera-relative model matrix, affine: its three rows (as the columns of a mat3x4, so
    // that `vec4(p, 1) * model` is the transformed point).
    model: mat3x4<f32>,
    // Last frame's model matrix, relative to this frame's camera position, the same way.
    prev_model: mat3x4<f32>,
    // x: material index, y: 1 where the model mirrors (negative determinant), z: 1 where
    // shadows fall on it, w: its first joint in the joint table (skinned objects).
    material: vec4<u32>,
}

// The normal matrix of a model's linear part (rows r0, r1, r2): its cofactor matrix, sign-
// corrected, from columns scaled to at most unit length first, so that tiny or huge scales
// neither underflow nor overflow (the direction is all that matters; the result is normalised
// later).
fn normal_matrix(model: mat3x4<f32>, mirrored: bool) -> mat3x3<f32> {
    var c0 = vec3<f32>(model[0].x, model[1].x, model[2].x);
    var c1 = vec3<f32>(model[0].y, model[1].y, model[2].y);
    var c2 = vec3<f32>(model[0].z, model[1].z, model[2].z);
    let largest = max(dot(c0, c0), max(dot(c1, c1), dot(c2, c2)));
    if largest > 0.0 && largest < 3.4e38 {
        let k = inverseSqrt(largest);
        c0 *= k;
        c1 *= k;
        c2 *= k;
    }
    let sign = select(1.0, -1.0, mirrored);
    return mat3x3<f32>(cross(c1, c2) * sign, cross(c2, c0) * sign, cross(c0, c1) * sign);
}

struct Material {
    // rgb: albedo, a: ambient factor.
    base_ambient: vec4<f32>,
    // rgb: specular colour × strength, a: shininess.
    specular_shininess: vec4<f32>,
    // x: normal map scale, yzw: emission (linear HDR, finite).
    params: vec4<f32>,
    // x: occlusion strength, y: opacity, z: a mask's alpha cutoff, w: the maps reading the
    // second UV set (bits: base 1, normal 2, specular 4, emissive 8, occlusion 16).
    extra: vec4<f32>,
    // The UV transform's rows: uv' = (dot(row0.xyz, (uv, 1)), dot(row1.xyz, (uv, 1))); row0.w:
    // the specular strength, which the environment's reflection reaches at grazing views;
    // row1.w: how far vertex colours tint the highlight.
    uv_row0: vec4<f32>,
    uv_row1: vec4<f32>,
}

@group(0) @binding(0) var<uniform> frame: FrameUniforms;
//#if UNIFORM_LIGHTS
@group(0) @binding(1) var<uniform> directional_lights: array<DirectionalLight, DIRECTIONAL_SLOTS>;
@group(0) @binding(2) var<uniform> point_lights: array<PointLight, POINT_SLOTS>;
//#if SPOT_LIGHTS
@group(0) @binding(7) var<uniform> spot_lights: array<SpotLight, SPOT_SLOTS>;
//#endif
//#else
@group(0) @binding(1) var<storage, read> directional_lights: array<DirectionalLight>;
@group(0) @binding(2) var<storage, read> point_lights: array<PointLight>;
//#if SPOT_LIGHTS
@group(0) @binding(7) var<storage, read> spot_lights: array<SpotLight>;
//#endif
//#endif
@group(0) @binding(3) var<storage, read> objects: array<Object>;
@group(0) @binding(4) var<storage, read> materials: array<Material>;
//#if SKINNED
// Joint matrices relative to their object's model, as rows (like `Object.model`): this
// frame's, and last frame's for velocity.
@group(0) @binding(5) var<storage, read> joint_matrices: array<mat3x4<f32>>;
//#if VELOCITY
@group(0) @binding(6) var<storage, read> previous_joint_matrices: array<mat3x4<f32>>;
//#endif
//#endif
//#if MORPHED
// The morph tables (morphing.wgsl, appended to morphed variants, reads them).
@group(0) @binding(8) var<storage, read> morph_deltas: array<vec4<f32>>;
@group(0) @binding(9) var<storage, read> morph_words: array<u32>;
//#endif
//#if CLUSTERED
// The light clusters (clusters.rs), one buffer read two ways: per cluster four words (its first entry, its point and spot
// counts, flags: the shadow-casting point lights that reach it in bits 0–7, the spot lights in
// 8–15, CLUSTER_EVERY where it lists every light), one empty header past the grid, then the
// lists of light slots, points first.
@group(0) @binding(10) var<storage, read> cluster_headers: array<vec4<u32>>;
@group(0) @binding(11) var<storage, read> cluster_lists: array<u32>;
const CLUSTER_EVERY: u32 = 0x80000000u;
//#endif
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
//#if EMISSIVE_MAP
@group(1) @binding(6) var emissive_map: texture_2d<f32>;
@group(1) @binding(7) var emissive_sampler: sampler;
//#endif
//#if OCCLUSION_MAP
@group(1) @binding(8) var occlusion_map: texture_2d<f32>;
@group(1) @binding(9) var occlusion_sampler: sampler;
//#endif
//#if SHADOWS
struct ShadowCascade {
    // Camera-relative world → the map (x, y in [−1, 1], y up; depth 0 nearest the light).
    view_proj: mat4x4<f32>,
    // x: the view depth where the cascade ends, y: a texel's world size.
    params: vec4<f32>,
}

struct Shadows {
    cascades: array<ShadowCascade, 4>,
    // x: depth bias, y: normal offset, both in texels of the receiver's cascade or cube face; z:
    // the side of a cascade's square, in texels.
    bias: vec4<f32>,
    // Per shadow-casting point light (the first point slots): x near, y far, z its row's first
    // texel, w its faces' side in texels.
    points: array<vec4<f32>, 4>,
    // Per shadow-casting spot light (the first spot slots): its frustum, camera-relative world
    // → the map (standard depth), and x, y its square's first texel, z its side, w the tangent
    // of the frustum's half-angle.
    spot_view_proj: array<mat4x4<f32>, 4>,
    spots: array<vec4<f32>, 4>,
}

@group(3) @binding(0) var<uniform> shadows: Shadows;
// The cascades side by side, each `bias.z` texels square, then a row of cube faces per
// shadow-casting point light.
@group(3) @binding(1) var shadow_map: texture_depth_2d;
// Lit where the receiver is no deeper than the map, bilinear.
@group(3) @binding(2) var shadow_sampler: sampler_comparison;
//#endif
//#if ENVIRONMENT
// Light from the sky (glint_scene::environment): irradiance as spherical harmonics, specular as
// the sky averaged over the lobe (a cube prefiltered per lobe width, one mip level each).
struct Environment {
    // rgb: the irradiance's coefficients × intensity, for `sh_basis`.
    sh: array<vec4<f32>, 9>,
    // World → the map's frame, as rows.
    to_map: array<vec4<f32>, 3>,
    // Camera-relative clip position → a point on the pixel's ray, in the map's frame.
    clip_to_map: mat4x4<f32>,
    // x: intensity × the stored texels' scale, y: the cube's last level, z: its level-0 face
    // size in texels.
    params: vec4<f32>,
}

@group(3) @binding(3) var<uniform> environment: Environment;
@group(3) @binding(4) var environment_cube: texture_cube<f32>;
@group(3) @binding(5) var environment_sampler: sampler;
//#if SKYBOX
@group(3) @binding(7) var sky_map: texture_2d<f32>;
@group(3) @binding(8) var sky_sampler: sampler;
//#endif
//#endif
//#if AMBIENT_OCCLUSION
// The camera's ambient occlusion (ambient_occlusion/gtao.wgsl): visibility of the light from
// around, at the camera's or half its resolution, read bilinearly at the fragment's pixel.
@group(3) @binding(9) var ao_target: texture_2d<f32>;
@group(3) @binding(10) var ao_sampler: sampler;

// Where pixel `pixel` (its centre, in pixels) reads the occlusion target: at half resolution a
// texel holds the occlusion of the pixel at the top left of its 2 × 2 (gtao.wgsl), whose centre
// is a quarter texel up and left of the texel's.
fn occlusion_uv(pixel: vec2<f32>) -> vec2<f32> {
    let size = vec2<f32>(textureDimensions(ao_target));
    let scale = max(round(frame.viewport.xy / size), vec2<f32>(1.0));
    return (pixel / scale + 0.5 - 0.5 / scale) / size;
}
//#endif

const MIN_LIGHT_DISTANCE: f32 = 0.01;
const F16_MAX: f32 = 65504.0;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(3) tangent: vec4<f32>,
//#if VERTEX_EXTRA
    @location(4) uv1: vec2<f32>,
    @location(5) color: vec4<f32>,
//#endif
//#if SKINNED
    @location(6) joints: vec4<u32>,
    @location(7) weights: vec4<f32>,
//#endif
}

//#if SKINNED
// `compose` and `skin` (this frame's joints) come from skinning.wgsl, appended to skinned
// variants; last frame's blend is the lit pass's alone.
//#if VELOCITY
fn previous_skin(first: u32, joints: vec4<u32>, weights: vec4<f32>) -> mat3x4<f32> {
    return previous_joint_matrices[first + joints.x] * weights.x
        + previous_joint_matrices[first + joints.y] * weights.y
        + previous_joint_matrices[first + joints.z] * weights.z
        + previous_joint_matrices[first + joints.w] * weights.w;
}
//#endif
//#endif

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world_position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    // The material, fetched once per vertex rather than once per fragment.
    @location(3) @interpolate(flat) base_ambient: vec4<f32>,
    @location(7) @interpolate(flat) specular_shininess: vec4<f32>,
//#if MATERIAL_PARAMS
    @location(8) @interpolate(flat) material_params: vec4<f32>,
//#endif
//#if MATERIAL_EXTRA
    @location(11) @interpolate(flat) material_extra: vec4<f32>,
//#endif
//#if VERTEX_EXTRA
    @location(12) uv1: vec2<f32>,
    @location(13) color: vec4<f32>,
    // mix(1, colour, the material's tint): linear in the colour, so interpolating it is exact.
    @location(15) specular_tint: vec3<f32>,
//#endif
//#if ENVIRONMENT
    @location(14) @interpolate(flat) grazing_reflectance: f32,
//#endif
//#if VELOCITY
    @location(4) clip_now: vec4<f32>,
    @location(5) clip_prev: vec4<f32>,
//#endif
//#if NORMAL_MAP
    // xyz: world tangent, w: bitangent sign (handedness × the model's determinant sign).
    @location(6) tangent: vec4<f32>,
//#endif
//#if SHADOWS
    // The camera's view depth (clip w), which picks the cascade.
    @location(9) view_depth: f32,
    @location(10) @interpolate(flat) receives_shadows: u32,
//#endif
}

@vertex
fn vs_main(
    in: VertexIn,
    @builtin(instance_index) object_index: u32,
    @builtin(vertex_index) vertex_index: u32,
) -> VertexOut {
    let object = objects[object_index];
    var model = object.model;
    var mirrored = (object.material.y & 1u) == 1u;
    var prev_model = object.prev_model;
    var local_position = in.position;
    var vertex_normal = in.normal;
    var vertex_tangent = in.tangent.xyz;
    var prev_vertex = in.position;
//#if MORPHED
    // The targets' offsets first, then the joints (glTF's order).
    let morphed = morph(object.material.y, vertex_index, Morphed(in.position, in.normal, in.tangent.xyz));
    local_position = morphed.position;
    vertex_normal = morphed.normal;
    vertex_tangent = morphed.tangent;
//#if VELOCITY
    prev_vertex = morph_previous_position(object.material.y, vertex_index, in.position);
//#endif
//#endif
//#if SKINNED
    // The vertex's blended joints, then its object's model. A blend can mirror where the
    // model does not (the winding stays the model's; the normal follows the blend).
    model = compose(object.model, skin(object.material.w, in.joints, in.weights));
    let r0 = model[0].xyz;
    mirrored = dot(r0, cross(model[1].xyz, model[2].xyz)) < 0.0;
//#if VELOCITY
    prev_model = compose(object.prev_model, previous_skin(object.material.w, in.joints, in.weights));
//#endif
//#endif
    let world = vec4<f32>(vec4<f32>(local_position, 1.0) * model, 1.0);
    var out: VertexOut;
    out.clip = frame.view_proj * world;
    out.world_position = world.xyz;
    out.normal = normal_matrix(model, mirrored) * vertex_normal;
    let material = materials[object.material.x];
    out.uv = in.uv;
//#if VERTEX_EXTRA
    out.uv1 = in.uv1;
    out.color = in.color;
    out.specular_tint = mix(vec3<f32>(1.0), in.color.rgb, material.uv_row1.w);
//#endif
//#if UV_TRANSFORM
    // Affine, so transforming the vertices' coordinates is exact for every fragment.
    out.uv = vec2<f32>(dot(material.uv_row0.xyz, vec3<f32>(in.uv, 1.0)), dot(material.uv_row1.xyz, vec3<f32>(in.uv, 1.0)));
//#if VERTEX_EXTRA
    out.uv1 = vec2<f32>(dot(material.uv_row0.xyz, vec3<f32>(in.uv1, 1.0)), dot(material.uv_row1.xyz, vec3<f32>(in.uv1, 1.0)));
//#endif
//#endif
    out.base_ambient = material.base_ambient;
//#if ENVIRONMENT
    out.grazing_reflectance = material.uv_row0.w;
//#endif
    out.specular_shininess = material.specular_shininess;
//#if MATERIAL_PARAMS
    out.material_params = material.params;
//#endif
//#if MATERIAL_EXTRA
    out.material_extra = material.extra;
//#endif
//#if SHADOWS
    out.view_depth = out.clip.w;
    out.receives_shadows = object.material.z;
//#endif
//#if VELOCITY
    out.clip_now = out.clip;
    out.clip_prev = frame.prev_view_proj * vec4<f32>(vec4<f32>(prev_vertex, 1.0) * prev_model, 1.0);
//#endif
//#if NORMAL_MAP
    out.tangent = vec4<f32>(
        vec4<f32>(vertex_tangent, 0.0) * model,
        in.tangent.w * select(1.0, -1.0, mirrored),
    );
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

// x^s for x in [0, 1], s ≥ 0, with 0^0 = 1 and no NaN or Inf for any s: log2 of at least 1e-30
// is finite, s × it is finite or -Inf, exp2 of that is in [0, 1].
fn safe_pow(x: f32, s: f32) -> f32 {
    let p = exp2(s * log2(clamp(x, 1e-30, 1.0)));
    return select(p, 0.0, x <= 0.0 && s > 0.0);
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
    let half_sum = l + v;
    let half_len2 = dot(half_sum, half_sum);
    // Selects rather than branches: on a SIMD rasteriser both sides run anyway. With l = -v the
    // half vector is undefined (h_len2 = 0): its inverseSqrt is Inf, the product NaN, and the
    // select drops it.
    let n_dot_h = dot(n, half_sum) * inverseSqrt(max(half_len2, 1e-12));
    let lit = n_dot_l > 0.0 && half_len2 > 1e-12;
    let specular = select(0.0, safe_pow(clamp(n_dot_h, 0.0, 1.0), m.shininess), lit);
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

// The window (1 − (d/range)⁴)² over d², given ratio2 = (d/range)² < 1.
fn point_attenuation(d2: f32, ratio2: f32) -> f32 {
    let window = 1.0 - ratio2 * ratio2;
    return window * window / max(d2, MIN_LIGHT_DISTANCE * MIN_LIGHT_DISTANCE);
}

fn directional_light(i: u32, n: vec3<f32>, v: vec3<f32>, m: Surface) -> vec3<f32> {
    let light = directional_lights[i];
    return blinn_phong(n, v, light.to_light.xyz, light.radiance.rgb, m);
}

// A point or spot light seen from a surface point: the unit direction to it, the squared
// distance, and the falloff.
struct LocalLight {
    l: vec3<f32>,
    d2: f32,
    attenuation: f32,
}

// The light at camera-relative xyz, w = 1 / range², from `p` with normal `n`.
fn local_light(position_inv_range2: vec4<f32>, p: vec3<f32>, n: vec3<f32>) -> LocalLight {
    let to_light = position_inv_range2.xyz - p;
    let d2 = dot(to_light, to_light);
    let ratio2 = d2 * position_inv_range2.w;
    // A light touching the surface lights it head-on.
    let l = select(n, to_light * inverseSqrt(d2), d2 > 1e-30);
    // Out of range (padding slots are too): no light, and no branch to take.
    let attenuation = select(0.0, point_attenuation(d2, ratio2), ratio2 < 1.0);
    return LocalLight(l, d2, attenuation);
}

fn point_light(i: u32, p: vec3<f32>, n: vec3<f32>, v: vec3<f32>, m: Surface) -> vec3<f32> {
    let light = point_lights[i];
    let seen = local_light(light.position_inv_range2, p, n);
    return blinn_phong(n, v, seen.l, light.radiance.rgb * seen.attenuation, m);
}

//#if SPOT_LIGHTS
// A point light inside a cone: smooth from cos outer to cos inner (t² (3 − 2t)).
fn spot_light(i: u32, p: vec3<f32>, n: vec3<f32>, v: vec3<f32>, m: Surface) -> vec3<f32> {
    let light = spot_lights[i];
    let seen = local_light(light.position_inv_range2, p, n);
    let cos_angle = select(1.0, dot(-seen.l, light.direction_cos_outer.xyz), seen.d2 > 1e-30);
    let t = clamp((cos_angle - light.direction_cos_outer.w) * light.radiance_cone.w, 0.0, 1.0);
    let cone = t * t * (3.0 - 2.0 * t);
    return blinn_phong(n, v, seen.l, light.radiance_cone.rgb * (seen.attenuation * cone), m);
}
//#endif

//#if SHADOWS
// 1 where `depth` is no deeper than the map's at texel `x` (floored, clamped to the square)
// of the square whose first texel is `origin`. Clamped as a float before the conversion, so
// that no NaN or huge float is made an integer.
fn shadow_compare(x: vec2<f32>, origin: vec2<i32>, size: f32, depth: f32) -> f32 {
    let texel = clamp(floor(x), vec2<f32>(0.0), vec2<f32>(size - 1.0));
    return shadow_texel(vec2<i32>(texel) + origin, depth);
}

// 1 where `depth` is no deeper than the map's at texel `t` of the whole map (inside it).
fn shadow_texel(t: vec2<i32>, depth: f32) -> f32 {
    return select(0.0, 1.0, depth <= textureLoad(shadow_map, t, 0));
}

// The bilinear weighted mean of the comparisons of the 2×2 texels around `x` (in texels of
// the whole map), in one hardware tap.
fn shadow_bilinear(x: vec2<f32>, depth: f32) -> f32 {
    let size = vec2<f32>(textureDimensions(shadow_map));
    return textureSampleCompareLevel(shadow_map, shadow_sampler, x / size, depth);
}

// Cascade `c`, picked by selects among constant indices: indexing the uniform array with a
// per-fragment value or a loop's counter, or copying an element into a variable under a branch,
// crashes lavapipe (Mesa 22.3) while it draws.
fn pick(a: vec4<f32>, b: vec4<f32>, d: vec4<f32>, e: vec4<f32>, c: u32) -> vec4<f32> {
    return select(select(select(a, b, c == 1u), d, c == 2u), e, c == 3u);
}

fn cascade_at(c: u32) -> ShadowCascade {
    let a = shadows.cascades[0];
    let b = shadows.cascades[1];
    let d = shadows.cascades[2];
    let e = shadows.cascades[3];
    let m = mat4x4<f32>(
        pick(a.view_proj[0], b.view_proj[0], d.view_proj[0], e.view_proj[0], c),
        pick(a.view_proj[1], b.view_proj[1], d.view_proj[1], e.view_proj[1], c),
        pick(a.view_proj[2], b.view_proj[2], d.view_proj[2], e.view_proj[2], c),
        pick(a.view_proj[3], b.view_proj[3], d.view_proj[3], e.view_proj[3], c),
    );
    return ShadowCascade(m, pick(a.params, b.params, d.params, e.params, c));
}

// `p` moved toward the light `l` by the depth bias and along its geometric normal `n` by the
// normal offset, both in texels of `texel` world size: the surface's depth changes by tan θ
// per texel the filter reaches sideways, so the normal offset grows with sin θ and with the
// filter's reach (SHADOW_REACH texels).
fn biased(p: vec3<f32>, n: vec3<f32>, l: vec3<f32>, texel: f32) -> vec3<f32> {
    let cos_t = clamp(dot(n, l), 0.0, 1.0);
    let sin_t = sqrt(1.0 - cos_t * cos_t);
    let lift = shadows.bias.y * texel * sin_t * SHADOW_REACH;
    return p + n * lift + l * (shadows.bias.x * texel);
}

// How much of light 0 reaches camera-relative `p` (1: all), `n` its geometric normal, `l` the
// direction to the light, `view_depth` its depth along the camera's view, `px` its pixel. The
// filter, `shadow_filter`, is generated for the scene's setting (`ShadowShader::wgsl`).
fn shadow_factor(p: vec3<f32>, n: vec3<f32>, l: vec3<f32>, view_depth: f32, px: vec2<f32>) -> f32 {
    // The first cascade that reaches `view_depth` (ends grow with the index; unused ones are
    // never reached).
    var c = u32(view_depth > shadows.cascades[0].params.x);
    c += u32(SHADOW_CASCADES > 1u && view_depth > shadows.cascades[1].params.x);
    c += u32(SHADOW_CASCADES > 2u && view_depth > shadows.cascades[2].params.x);
    c += u32(SHADOW_CASCADES > 3u && view_depth > shadows.cascades[3].params.x);
    // Straight-line, no early return: divergent branches around this lookup crash lavapipe
    // (Mesa 22.3) while it draws, so every fragment computes it and a select keeps it.
    let cascade = cascade_at(min(c, SHADOW_CASCADES - 1u));
    let texel = cascade.params.y;
    // Moved by the biases, so a lit surface does not shadow itself.
    let q = biased(p, n, l, texel);
    let m = cascade.view_proj * vec4<f32>(q, 1.0);
    let uv = vec2<f32>(m.x * 0.5 + 0.5, 0.5 - m.y * 0.5);
    let inside = all(uv >= vec2<f32>(0.0)) && all(uv <= vec2<f32>(1.0)) && m.z < 1.0;
    // Nothing lies nearer the light than the map's near plane (it is fitted to the casters).
    let square = i32(min(c, SHADOW_CASCADES - 1u)) * i32(shadows.bias.z);
    let x = clamp(uv, vec2<f32>(0.0), vec2<f32>(1.0)) * shadows.bias.z;
    let lit = shadow_filter(x, vec2<i32>(square, 0), shadows.bias.z, max(m.z, 0.0), px);
    // Past the last cascade, or outside its map: unshadowed.
    return select(1.0, lit, c < SHADOW_CASCADES && inside);
}

// Cube face `face`'s axis, right and up (the table `shadow::CUBE_FACES` renders with), as the
// columns of a matrix; picked by selects (no branch, no indexing).
fn pick6(v0: vec3<f32>, v1: vec3<f32>, v2: vec3<f32>, v3: vec3<f32>, v4: vec3<f32>, v5: vec3<f32>, face: u32) -> vec3<f32> {
    var v = v0;
    v = select(v, v1, face == 1u);
    v = select(v, v2, face == 2u);
    v = select(v, v3, face == 3u);
    v = select(v, v4, face == 4u);
    v = select(v, v5, face == 5u);
    return v;
}

fn cube_face(face: u32) -> mat3x3<f32> {
    let x = vec3<f32>(1.0, 0.0, 0.0);
    let y = vec3<f32>(0.0, 1.0, 0.0);
    let z = vec3<f32>(0.0, 0.0, 1.0);
    return mat3x3<f32>(
        pick6(x, -x, y, -y, z, -z, face),
        pick6(-z, z, x, x, x, -x, face),
        pick6(y, y, -z, z, y, y, face),
    );
}

// How much of point light `i` (a shadow-casting slot) reaches camera-relative `p`, `n` its
// geometric normal: the light's cube map, looked up on the face `p` lies behind. Straight-line,
// like `shadow_factor`.
fn point_shadow(i: u32, p: vec3<f32>, n: vec3<f32>, px: vec2<f32>) -> f32 {
    let light = point_lights[i].position_inv_range2.xyz;
    let info = pick(shadows.points[0], shadows.points[1], shadows.points[2], shadows.points[3], i);
    let to_light = light - p;
    let d = max(length(to_light), 1e-6);
    let l = to_light / d;
    // A texel's world size at this distance (a face spans 90°: 2 d over its side).
    let size = info.w;
    let texel = 2.0 * d / size;
    let q = biased(p, n, l, texel);
    let v = q - light;
    let a = abs(v);
    let on_x = a.x >= a.y & a.x >= a.z;
    let on_y = !on_x & a.y >= a.z;
    let face = select(select(select(5u, 4u, v.z > 0.0), select(3u, 2u, v.y > 0.0), on_y), select(1u, 0u, v.x > 0.0), on_x);
    let axes = cube_face(face);
    let z = max(dot(v, axes[0]), 1e-6);
    let ndc = vec2<f32>(dot(v, axes[1]), dot(v, axes[2])) / z;
    let uv = clamp(vec2<f32>(0.5 + 0.5 * ndc.x, 0.5 - 0.5 * ndc.y), vec2<f32>(0.0), vec2<f32>(1.0));
    let near = info.x;
    let far = info.y;
    let depth = clamp(far / (far - near) * (1.0 - near / z), 0.0, 1.0);
    let origin = vec2<i32>(i32(face) * i32(size), i32(info.z));
    let lit = shadow_filter(uv * size, origin, size, depth, px);
    // Past its far plane (its range) the light reaches nothing anyway.
    return select(1.0, lit, z < far);
}
//#endif

//#if ENVIRONMENT
const ENV_PI: f32 = 3.14159265358979;

fn to_map(d: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(dot(environment.to_map[0].xyz, d), dot(environment.to_map[1].xyz, d), dot(environment.to_map[2].xyz, d));
}

// E(n) / π from the nine coefficients (glint_scene::environment::sh_basis), never negative:
// order 2 rings below zero opposite a bright sun.
fn environment_irradiance(n: vec3<f32>) -> vec3<f32> {
    let d = to_map(n);
    let sh = environment.sh;
    var e = sh[0].rgb * 0.2820948;
    e += (sh[1].rgb * d.y + sh[2].rgb * d.z + sh[3].rgb * d.x) * 0.4886025;
    e += (sh[4].rgb * (d.x * d.y) + sh[5].rgb * (d.y * d.z) + sh[7].rgb * (d.x * d.z)) * 1.0925484;
    e += sh[6].rgb * (0.3153916 * (3.0 * d.z * d.z - 1.0));
    e += sh[8].rgb * (0.5462742 * (d.x * d.x - d.y * d.y));
    return max(e, vec3<f32>(0.0));
}

// The sky averaged over the Blinn-Phong lobe, ∫ L w dω / ∫ w dω with w = clamp(n·h, 0, 1)^s
// over n·ω > 0: read about the mirror direction from the cube level prefiltered with a Phong
// lobe of exponent s/4 (glint_scene::environment::prefilter_level).
fn environment_specular(n: vec3<f32>, v: vec3<f32>, shininess: f32) -> vec3<f32> {
    let s = min(shininess, 1e6);
    // A wide lobe gathers about the normal more than about the mirror direction (at s = 0 it is
    // the hemisphere about n): the lookup leans from r toward n as the lobe widens (Lagarde and
    // de Rousiers' dominant direction, with their roughness taken as 2 / (s + 2)).
    let a = 2.0 / (s + 2.0);
    let lean = (1.0 - a) * (sqrt(1.0 - a) + a);
    let mirror = 2.0 * dot(n, v) * n - v;
    let r = to_map(safe_normalize(mix(n, mirror, lean), n));
    let p = max(s * 0.25, 1e-6);
    let level = clamp(log2(environment.params.z / (ENV_PI * sqrt(p))), 0.0, environment.params.y);
    return textureSampleLevel(environment_cube, environment_sampler, r, level).rgb * environment.params.x;
}

//#if SKYBOX
// glint_scene::environment::equirect_uv.
fn equirect_uv(d: vec3<f32>) -> vec2<f32> {
    return vec2<f32>(0.5 + atan2(d.x, -d.z) / (2.0 * ENV_PI), acos(clamp(d.y, -1.0, 1.0)) / ENV_PI);
}

// The sky seen through pixel `pos` (linear HDR, after exposure, in f16's range).
fn sky_color(pos: vec2<f32>) -> vec3<f32> {
    let ndc = vec2<f32>(pos.x / frame.viewport.x * 2.0 - 1.0, 1.0 - pos.y / frame.viewport.y * 2.0);
    // A point on the near plane (reverse-Z: depth 1) along the pixel's ray from the camera.
    let h = environment.clip_to_map * vec4<f32>(ndc, 1.0, 1.0);
    let d = safe_normalize(h.xyz / h.w, vec3<f32>(0.0, 0.0, -1.0));
    let radiance = textureSampleLevel(sky_map, sky_sampler, equirect_uv(d), 0.0).rgb * environment.params.x;
    var c = clamp(radiance * frame.ambient.a, vec3<f32>(0.0), vec3<f32>(F16_MAX));
    if is_nan_or_inf(c.r) || is_nan_or_inf(c.g) || is_nan_or_inf(c.b) {
        c = vec3<f32>(0.0);
    }
    return c;
}
//#endif
//#endif

//#if SPOT_LIGHTS
//#if SHADOWS
// Spot light `i`'s map frustum, picked by selects like `cascade_at` (never indexed by a value
// that differs between fragments).
fn spot_view_proj(i: u32) -> mat4x4<f32> {
    let a = shadows.spot_view_proj[0];
    let b = shadows.spot_view_proj[1];
    let d = shadows.spot_view_proj[2];
    let e = shadows.spot_view_proj[3];
    return mat4x4<f32>(
        pick(a[0], b[0], d[0], e[0], i),
        pick(a[1], b[1], d[1], e[1], i),
        pick(a[2], b[2], d[2], e[2], i),
        pick(a[3], b[3], d[3], e[3], i),
    );
}

// How much of spot light `i` (a shadow-casting slot) reaches camera-relative `p`, `n` its
// geometric normal: its one perspective map. Straight-line, like `shadow_factor`.
fn spot_shadow(i: u32, p: vec3<f32>, n: vec3<f32>, px: vec2<f32>) -> f32 {
    let light = spot_lights[i].position_inv_range2.xyz;
    let info = pick(shadows.spots[0], shadows.spots[1], shadows.spots[2], shadows.spots[3], i);
    let to_light = light - p;
    let d = max(length(to_light), 1e-6);
    let l = to_light / d;
    // A texel's world size at this distance: the frustum spans 2 d tan across its side.
    let size = info.z;
    let texel = 2.0 * d * info.w / size;
    let q = biased(p, n, l, texel);
    let m = spot_view_proj(i) * vec4<f32>(q, 1.0);
    let w = max(m.w, 1e-6);
    let ndc = m.xyz / w;
    let uv = vec2<f32>(0.5 + 0.5 * ndc.x, 0.5 - 0.5 * ndc.y);
    let inside = all(uv >= vec2<f32>(0.0)) && all(uv <= vec2<f32>(1.0)) && m.w > 1e-6 && ndc.z < 1.0;
    let x = clamp(uv, vec2<f32>(0.0), vec2<f32>(1.0)) * size;
    let lit = shadow_filter(x, vec2<i32>(i32(info.x), i32(info.y)), size, clamp(ndc.z, 0.0, 1.0), px);
    // Outside its frustum (outside its cone too) or past its range: nothing to shadow.
    return select(1.0, lit, inside);
}
//#endif
//#endif

//#if CLUSTERED
// The header of the cluster that camera-relative `p`, seen at pixel `px`, lies in: the empty
// one past the grid where it lies nearer or farther than every light reaches.
fn cluster_header(p: vec3<f32>, px: vec2<f32>) -> vec4<u32> {
    let grid = frame.cluster_grid;
    let depth = dot(p, frame.cluster_view.xyz);
    let slice = floor(log(max(depth, 1e-30) / frame.cluster_view.w) * grid.w);
    let tile = min(floor(px / frame.cluster_tile.x), grid.xy - 1.0);
    // False for NaN too.
    let inside = slice >= 0.0 && slice < grid.z;
    let c = select(u32(grid.x * grid.y * grid.z), u32((slice * grid.y + tile.y) * grid.x + tile.x), inside);
    return cluster_headers[c];
}

//#endif

//#if SHADOWS
// The shadow-casting point lights that reach `p` (bit i: slot i), so that a fragment looks up
// only their shadows: a light that does not reach adds exactly 0, shadowed or not.
fn reaching_point_casters(p: vec3<f32>, n: vec3<f32>) -> u32 {
    var bits = 0u;
    for (var i = 0u; i < POINT_SHADOWS; i = i + 1u) {
        let seen = local_light(point_lights[i].position_inv_range2, p, n);
        bits |= select(0u, 1u << i, seen.attenuation > 0.0);
    }
    return bits;
}

//#if SPOT_LIGHTS
// The shadow-casting spot lights whose range and cone reach `p`.
fn reaching_spot_casters(p: vec3<f32>, n: vec3<f32>) -> u32 {
    var bits = 0u;
    for (var i = 0u; i < SPOT_SHADOWS; i = i + 1u) {
        let light = spot_lights[i];
        let seen = local_light(light.position_inv_range2, p, n);
        let cos_angle = select(1.0, dot(-seen.l, light.direction_cos_outer.xyz), seen.d2 > 1e-30);
        let cone = (cos_angle - light.direction_cos_outer.w) * light.radiance_cone.w;
        bits |= select(0u, 1u << i, seen.attenuation > 0.0 && cone > 0.0);
    }
    return bits;
}
//#endif
//#endif

// The texture coordinates of the map whose bit is `map` (see `Material.extra.w`).
//#if VERTEX_EXTRA
fn map_uv(in: VertexOut, map: u32) -> vec2<f32> {
    return select(in.uv, in.uv1, (u32(in.material_extra.w) & map) != 0u);
}
//#else
fn map_uv(in: VertexOut, map: u32) -> vec2<f32> {
    return in.uv;
}
//#endif

// The fragment's colour (linear HDR, after exposure) and, for a blended surface, its opacity
// (1 otherwise); `front`: whether the fragment is of a front face.
fn shade(in: VertexOut, front: bool) -> vec4<f32> {
    var m = Surface(in.base_ambient.rgb, in.base_ambient.a, in.specular_shininess.rgb, in.specular_shininess.a);
//#if BASE_MAP
    let base_texel = textureSample(base_map, base_sampler, map_uv(in, 1u));
    m.albedo *= base_texel.rgb;
//#endif
//#if VERTEX_EXTRA
    m.albedo *= in.color.rgb;
    m.specular *= in.specular_tint;
//#endif
//#if SPECULAR_MAP
    let specular_texel = textureSample(specular_map, specular_sampler, map_uv(in, 4u));
    m.specular *= specular_texel.rgb;
    // Alpha is gloss: shininess (1 + s)^a − 1, exactly s where the map is opaque.
    let glossy = exp2(log2(1.0 + m.shininess) * specular_texel.a) - 1.0;
    m.shininess = select(max(glossy, 0.0), m.shininess, specular_texel.a >= 1.0);
//#endif
    // Occlusion darkens the light from around: the ambient term, and the environment's.
    var occlusion = 1.0;
//#if OCCLUSION_MAP
    let occlusion_texel = textureSample(occlusion_map, occlusion_sampler, map_uv(in, 16u)).r;
    occlusion = 1.0 + in.material_extra.x * (occlusion_texel - 1.0);
//#endif
//#if AMBIENT_OCCLUSION
    // The lesser of the map's and the screen's: a map bakes the occlusion the mesh casts on
    // itself, which the screen sees too, so a product would count a crease twice. An explicit
    // level: valid in non-uniform control flow.
    occlusion = min(occlusion, textureSampleLevel(ao_target, ao_sampler, occlusion_uv(in.clip.xy), 0.0).r);
//#endif
    m.ambient *= occlusion;
    let v = safe_normalize(-in.world_position, vec3<f32>(0.0, 0.0, 1.0));
    var n = safe_normalize(in.normal, v);
//#if DOUBLE_SIDED
    // A back face is lit as its front turned toward the viewer: its whole tangent frame flips.
    let facing = select(-1.0, 1.0, front);
//#else
    let facing = 1.0;
//#endif
//#if SHADOWS
    let geometric_normal = n * facing;
//#endif
//#if NORMAL_MAP
    n = perturb(n, in.tangent, textureSample(normal_map, normal_sampler, map_uv(in, 2u)).xyz, in.material_params.x);
//#endif
    n *= facing;

    var color = frame.ambient.rgb * m.ambient * m.albedo;
//#if ENVIRONMENT
    // Schlick's Fresnel: the specular colour head-on, the strength at grazing views.
    let rim = 1.0 - clamp(dot(n, v), 0.0, 1.0);
    let rim2 = rim * rim;
    let grazing = rim2 * rim2 * rim;
    let reflectance = m.specular + (vec3<f32>(in.grazing_reflectance) - m.specular) * grazing;
    color += occlusion * (environment_irradiance(n) * m.albedo + environment_specular(n, v, m.shininess) * reflectance);
//#endif
//#if SHADOWS
    let to_light = directional_lights[0].to_light.xyz;
    let shadow = shadow_factor(in.world_position, geometric_normal, to_light, in.view_depth, in.clip.xy);
    let shadowed = select(1.0, shadow, (in.receives_shadows != 0u) & DIRECTIONAL_SHADOW);
//#endif
    for (var i = 0u; i < DIRECTIONAL_COUNT; i = i + 1u) {
//#if SHADOWS
        color += directional_light(i, n, v, m) * select(1.0, shadowed, i == 0u);
//#else
        color += directional_light(i, n, v, m);
//#endif
    }
    // Point and spot lights in slot order (each kind's shadow-casting lights first): with
    // clusters only those whose bounds reach this fragment's cluster, the sum a loop over every
    // light makes (the others add exactly 0 here). Loops whose bounds differ between fragments
    // end when no fragment of a batch is still in them.
//#if CLUSTERED
    let cluster = cluster_header(in.world_position, in.clip.xy);
    let every = (cluster.w & CLUSTER_EVERY) != 0u;
    let cluster_casters = cluster.w;
//#else
    let cluster_casters = 0xffffu;
//#endif
//#if SHADOWS
    // A shadow is looked up only for a caster that reaches the fragment (and its cluster), and
    // only on a receiver; elsewhere a caster is lit unshadowed.
    let receives = in.receives_shadows != 0u;
    let point_casters_here = cluster_casters & ((1u << POINT_SHADOWS) - 1u);
    var point_casters = select(0u, point_casters_here & reaching_point_casters(in.world_position, n), receives);
    var point_lit = select(0u, point_casters_here, !receives);
    loop {
        if point_lit == 0u {
            break;
        }
        let i = firstTrailingBit(point_lit);
        point_lit &= point_lit - 1u;
        color += point_light(i, in.world_position, n, v, m);
    }
    loop {
        if point_casters == 0u {
            break;
        }
        let i = firstTrailingBit(point_casters);
        point_casters &= point_casters - 1u;
        let s = point_shadow(i, in.world_position, geometric_normal, in.clip.xy);
        color += point_light(i, in.world_position, n, v, m) * s;
    }
//#endif
//#if CLUSTERED
    for (var k = 0u; k < cluster.y; k = k + 1u) {
        let i = select(cluster_lists[cluster.x + k], CLUSTER_POINT_BASE + k, every);
        color += point_light(i, in.world_position, n, v, m);
    }
//#else
//#if SHADOWS
    for (var i = POINT_SHADOWS; i < POINT_COUNT; i = i + 1u) {
//#else
    for (var i = 0u; i < POINT_COUNT; i = i + 1u) {
//#endif
        color += point_light(i, in.world_position, n, v, m);
    }
//#endif

//#if SPOT_LIGHTS
//#if SHADOWS
    let spot_casters_here = (cluster_casters >> 8u) & ((1u << SPOT_SHADOWS) - 1u);
    var spot_casters = select(0u, spot_casters_here & reaching_spot_casters(in.world_position, n), receives);
    var spot_lit = select(0u, spot_casters_here, !receives);
    loop {
        if spot_lit == 0u {
            break;
        }
        let i = firstTrailingBit(spot_lit);
        spot_lit &= spot_lit - 1u;
        color += spot_light(i, in.world_position, n, v, m);
    }
    loop {
        if spot_casters == 0u {
            break;
        }
        let i = firstTrailingBit(spot_casters);
        spot_casters &= spot_casters - 1u;
        let s = spot_shadow(i, in.world_position, geometric_normal, in.clip.xy);
        color += spot_light(i, in.world_position, n, v, m) * s;
    }
//#endif
//#if CLUSTERED
    for (var k = 0u; k < cluster.z; k = k + 1u) {
        let i = select(cluster_lists[cluster.x + cluster.y + k], CLUSTER_SPOT_BASE + k, every);
        color += spot_light(i, in.world_position, n, v, m);
    }
//#else
//#if SHADOWS
    for (var i = SPOT_SHADOWS; i < SPOT_COUNT; i = i + 1u) {
//#else
    for (var i = 0u; i < SPOT_COUNT; i = i + 1u) {
//#endif
        color += spot_light(i, in.world_position, n, v, m);
    }
//#endif
//#endif

//#if EMISSIVE
    var emission = in.material_params.yzw;
//#if EMISSIVE_MAP
    emission *= textureSample(emissive_map, emissive_sampler, map_uv(in, 8u)).rgb;
//#endif
    color += emission;
//#endif

    var out = clamp(color * frame.ambient.a, vec3<f32>(0.0), vec3<f32>(F16_MAX));
    if is_nan_or_inf(out.r) || is_nan_or_inf(out.g) || is_nan_or_inf(out.b) {
        out = vec3<f32>(0.0);
    }
    var alpha = 1.0;
//#if ALPHA
    var opacity = in.material_extra.y;
//#if BASE_MAP
    opacity *= base_texel.a;
//#endif
//#if VERTEX_EXTRA
    opacity *= in.color.a;
//#endif
//#if ALPHA_BLEND
    alpha = opacity;
//#endif
//#if ALPHA_MASK
    // Last, after every texture sample (which wants the whole quad of fragments alive).
    if opacity < in.material_extra.z {
        discard;
    }
//#endif
//#endif
    return vec4<f32>(out, alpha);
}

//#if ALPHA_MASK
// The depth prepass of a masked surface: only its cut-out test (the prepass's depth matches
// the lit pass's, which discards the same fragments).
@fragment
fn fs_depth_mask(in: VertexOut) {
    var opacity = in.material_extra.y;
//#if BASE_MAP
    opacity *= textureSample(base_map, base_sampler, map_uv(in, 1u)).a;
//#endif
//#if VERTEX_EXTRA
    opacity *= in.color.a;
//#endif
    if opacity < in.material_extra.z {
        discard;
    }
}
//#endif

@fragment
fn fs_main(in: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    return shade(in, front);
}

struct LitWithVelocity {
    @location(0) color: vec4<f32>,
    // Screen-space motion from last frame to this one, in pixels (x right, y down), and the
    // inverse view depth (targets.rs, VELOCITY_FORMAT), which motion blur reads with it.
    @location(1) velocity: vec4<f32>,
}

//#if VELOCITY
@fragment
fn fs_velocity(in: VertexOut, @builtin(front_facing) front: bool) -> LitWithVelocity {
    var out: LitWithVelocity;
    out.color = shade(in, front);
    // A drawn fragment lies in front of the camera (clip w = view depth > 0).
    out.velocity = vec4<f32>(0.0, 0.0, 1.0 / max(in.clip_now.w, 1e-4), 0.0);
    // A vertex behind last frame's camera has no meaningful previous position: no streak.
    if in.clip_prev.w > 1e-6 && in.clip_now.w > 1e-6 {
        let now = in.clip_now.xy / in.clip_now.w;
        let prev = in.clip_prev.xy / in.clip_prev.w;
        let v = (now - prev) * 0.5 * frame.viewport.xy * vec2<f32>(1.0, -1.0);
        if !(is_nan_or_inf(v.x) || is_nan_or_inf(v.y)) {
            out.velocity = vec4<f32>(clamp(v, vec2<f32>(-4096.0), vec2<f32>(4096.0)), out.velocity.zw);
        }
    }
    return out;
}
//#endif

//#if CLOSING
// The lit pass closes the frame: the stack is per-pixel only, so its fused program (appended by
// the Rust side as `close_pixel`, from `post/pixel.wgsl` and the effects' functions) runs on each
// shaded fragment and the pass writes the output. The HDR colour is rounded to f16 first, as the
// scene-colour target would store it (toward zero, as lavapipe writes an f16 target), so the
// output has the bytes of lit pass + fused pass.

// Toward zero to f16's precision without a conversion (pack2x16float costs lavapipe as much as
// a full-screen pass): a normal f16 keeps 10 of f32's 23 mantissa bits; below f16's smallest
// normal (2⁻¹⁴) its step is 2⁻²⁴. Values past f16's range do not reach here (`shade` clamps).
fn as_stored(c: vec4<f32>) -> vec4<f32> {
    let normal = bitcast<vec4<f32>>(bitcast<vec4<u32>>(c) & vec4<u32>(0xffffe000u));
    let subnormal = trunc(c * 16777216.0) * (1.0 / 16777216.0);
    return select(normal, subnormal, abs(c) < vec4<f32>(6.103515625e-5));
}

@fragment
fn fs_closing(in: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    return close_pixel(as_stored(shade(in, front)), in.clip.xy);
}

// The background, drawn after the geometry as a full-screen triangle on the far plane: the
// depth test leaves it only the pixels nothing covers (whose depth is still the cleared far 0).
@vertex
fn vs_background(@builtin(vertex_index) index: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

// The clear colour comes rounded as the target would store it; the sky is rounded here.
@fragment
fn fs_background(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
//#if SKYBOX
    return close_pixel(as_stored(vec4<f32>(sky_color(pos.xy), 1.0)), pos.xy);
//#else
    return close_pixel(vec4<f32>(frame.clear.rgb, 1.0), pos.xy);
//#endif
}
//#endif

//#if SKYBOX
// The sky behind the geometry of a frame the lit pass does not close: a full-screen triangle
// on the far plane, drawn after the opaque geometry (the depth test keeps only the pixels
// nothing covers) and before the blended, which are seen over it.
@vertex
fn vs_sky(@builtin(vertex_index) index: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

@fragment
fn fs_sky(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    return vec4<f32>(sky_color(pos.xy), 1.0);
}

// With a velocity target, the sky writes what it was cleared to (no motion, no depth).
@fragment
fn fs_sky_velocity(@builtin(position) pos: vec4<f32>) -> LitWithVelocity {
    return LitWithVelocity(vec4<f32>(sky_color(pos.xy), 1.0), vec4<f32>(0.0));
}
//#endif
