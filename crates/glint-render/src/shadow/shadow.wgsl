// A shadow cascade's depth: the casters, camera-relative as in the lit pass, through the
// cascade's light view (orthographic; depth 0 nearest the light). No fragment stage.

struct Object {
    // As in lit.wgsl: the camera-relative model matrix's three rows, then last frame's, then the
    // material (unused here).
    model: mat3x4<f32>,
    prev_model: mat3x4<f32>,
    material: vec4<u32>,
}

@group(0) @binding(0) var<uniform> view_proj: mat4x4<f32>;
@group(0) @binding(1) var<storage, read> objects: array<Object>;
// The joint table of skinned casters (`compose` and `skin` are skinning.wgsl's, appended).
@group(0) @binding(3) var<storage, read> joint_matrices: array<mat3x4<f32>>;
// The morph tables of morphed casters (`morph` is morphing.wgsl's, appended).
@group(0) @binding(4) var<storage, read> morph_deltas: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read> morph_words: array<u32>;
// The casters this square draws, as indices into `objects` (each square draws only those that
// reach its frustum; an object is stored once however many squares draw it).
@group(0) @binding(6) var<storage, read> caster_order: array<u32>;

// The caster's vertex with its morph targets' offsets where it has a row (uniform across a
// draw: one branch per vertex, no pipeline per case).
fn caster_position(o: Object, position: vec3<f32>, vertex: u32) -> vec3<f32> {
    let base = Morphed(position, vec3<f32>(0.0), vec3<f32>(0.0));
    return morph(o.material.y, vertex, base).position;
}

@vertex
fn vs_shadow(
    @location(0) position: vec3<f32>,
    @builtin(instance_index) object: u32,
    @builtin(vertex_index) vertex: u32,
) -> @builtin(position) vec4<f32> {
    let o = objects[caster_order[object]];
    let world = vec4<f32>(caster_position(o, position, vertex), 1.0) * o.model;
    return view_proj * vec4<f32>(world, 1.0);
}

// A skinned caster: its vertex's blended joints, then its model, as in the lit pass.
@vertex
fn vs_shadow_skinned(
    @location(0) position: vec3<f32>,
    @location(6) joints: vec4<u32>,
    @location(7) weights: vec4<f32>,
    @builtin(instance_index) object: u32,
    @builtin(vertex_index) vertex: u32,
) -> @builtin(position) vec4<f32> {
    let o = objects[caster_order[object]];
    let p = caster_position(o, position, vertex);
    let world = vec4<f32>(p, 1.0) * compose(o.model, skin(o.material.w, joints, weights));
    return view_proj * vec4<f32>(world, 1.0);
}

// Masked casters (alpha-mask materials with a base colour map): the map's opacity decides,
// as in the lit pass, which fragments cast. The material as lit.wgsl lays it out.
struct Material {
    base_ambient: vec4<f32>,
    specular_shininess: vec4<f32>,
    params: vec4<f32>,
    // y: opacity, z: the mask's cutoff.
    extra: vec4<f32>,
    uv_row0: vec4<f32>,
    uv_row1: vec4<f32>,
}

@group(0) @binding(2) var<storage, read> materials: array<Material>;
@group(1) @binding(0) var base_map: texture_2d<f32>;
@group(1) @binding(1) var base_sampler: sampler;

struct MaskedOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
    @location(1) @interpolate(flat) opacity_cutoff: vec2<f32>,
}

fn masked_out(o: Object, model: mat3x4<f32>, position: vec3<f32>, uv: vec2<f32>) -> MaskedOut {
    let m = materials[o.material.x];
    var out: MaskedOut;
    let world = vec4<f32>(position, 1.0) * model;
    out.clip = view_proj * vec4<f32>(world, 1.0);
    let p = vec3<f32>(uv, 1.0);
    out.uv = vec2<f32>(dot(m.uv_row0.xyz, p), dot(m.uv_row1.xyz, p));
    out.opacity_cutoff = m.extra.yz;
    return out;
}

@vertex
fn vs_masked(
    @location(0) position: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @builtin(instance_index) object: u32,
    @builtin(vertex_index) vertex: u32,
) -> MaskedOut {
    let o = objects[caster_order[object]];
    return masked_out(o, o.model, caster_position(o, position, vertex), uv);
}

@vertex
fn vs_masked_skinned(
    @location(0) position: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(6) joints: vec4<u32>,
    @location(7) weights: vec4<f32>,
    @builtin(instance_index) object: u32,
    @builtin(vertex_index) vertex: u32,
) -> MaskedOut {
    let o = objects[caster_order[object]];
    let model = compose(o.model, skin(o.material.w, joints, weights));
    return masked_out(o, model, caster_position(o, position, vertex), uv);
}

@fragment
fn fs_masked(in: MaskedOut) {
    let alpha = textureSample(base_map, base_sampler, in.uv).a * in.opacity_cutoff.x;
    if alpha < in.opacity_cutoff.y {
        discard;
    }
}
