// Writes a given depth image into a depth target (copies cannot write depth formats).

@group(0) @binding(0) var depth_in: texture_2d<f32>;

@vertex
fn vs_fullscreen(@builtin(vertex_index) index: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

@fragment
fn fs_main(@builtin(position) pos: vec4<f32>) -> @builtin(frag_depth) f32 {
    return clamp(textureLoad(depth_in, vec2<i32>(pos.xy), 0).x, 0.0, 1.0);
}
