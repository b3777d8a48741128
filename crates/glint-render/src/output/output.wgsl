// The output pass: HDR scene colour → the camera's 8-bit sRGB output. Exposure scales, then the
// colour is clamped to [0, 1]; the Rgba8UnormSrgb target encodes sRGB on write.

struct OutputUniforms {
    // x: exposure scale (2^stops).
    params: vec4<f32>,
}

@group(0) @binding(0) var scene_color: texture_2d<f32>;
@group(0) @binding(1) var<uniform> uniforms: OutputUniforms;

@vertex
fn vs_fullscreen(@builtin(vertex_index) index: u32) -> @builtin(position) vec4<f32> {
    // One triangle that covers the screen.
    let uv = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

fn finite_or_zero(x: f32) -> f32 {
    return select(x, 0.0, (bitcast<u32>(x) & 0x7f800000u) == 0x7f800000u);
}

@fragment
fn fs_main(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let texel = textureLoad(scene_color, vec2<i32>(position.xy), 0).rgb * uniforms.params.x;
    let c = vec3<f32>(finite_or_zero(texel.r), finite_or_zero(texel.g), finite_or_zero(texel.b));
    return vec4<f32>(clamp(c, vec3<f32>(0.0), vec3<f32>(1.0)), 1.0);
}
