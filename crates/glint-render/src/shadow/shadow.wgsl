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

@vertex
fn vs_shadow(@location(0) position: vec3<f32>, @builtin(instance_index) object: u32) -> @builtin(position) vec4<f32> {
    let world = vec4<f32>(position, 1.0) * objects[object].model;
    return view_proj * vec4<f32>(world, 1.0);
}
