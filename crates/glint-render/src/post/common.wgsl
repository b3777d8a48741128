// Shared by every post pass: the bindings, a full-screen triangle and clamp-to-edge loads (after
// `pixel.wgsl`, whose uniform block and colour helpers a post pass and the lit pass that closes
// a frame have in common). A pass reads up to four textures (t0 is its main input) and one
// uniform block.

@group(0) @binding(0) var t0: texture_2d<f32>;
@group(0) @binding(1) var t1: texture_2d<f32>;
@group(0) @binding(2) var t2: texture_2d<f32>;
@group(0) @binding(3) var t3: texture_2d<f32>;
@group(0) @binding(4) var<uniform> u: PostUniforms;

@vertex
fn vs_fullscreen(@builtin(vertex_index) index: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

fn clamp_coord(p: vec2<i32>, size: vec2<u32>) -> vec2<i32> {
    return clamp(p, vec2<i32>(0), vec2<i32>(size) - vec2<i32>(1));
}

fn load0(p: vec2<i32>) -> vec4<f32> {
    return textureLoad(t0, clamp_coord(p, textureDimensions(t0)), 0);
}

fn load1(p: vec2<i32>) -> vec4<f32> {
    return textureLoad(t1, clamp_coord(p, textureDimensions(t1)), 0);
}

fn load2(p: vec2<i32>) -> vec4<f32> {
    return textureLoad(t2, clamp_coord(p, textureDimensions(t2)), 0);
}

fn load3(p: vec2<i32>) -> vec4<f32> {
    return textureLoad(t3, clamp_coord(p, textureDimensions(t3)), 0);
}

// Bilinear filtering in one hardware tap: the sample of t0 or t1 at continuous texel coordinate
// `x` (texel centres at +0.5), clamp to edge, mip 0. Only inputs of a filterable format may be
// sampled (the runner declares just those filterable). The hardware's sub-texel weights have
// finite precision (8 bits on many GPUs and on lavapipe): exact at the quarter and half texel
// offsets the downsamples use, within 1/256 of a texel step elsewhere. A sampled texel must be
// finite (a NaN weighs into its neighbours), so only targets that sanitising passes wrote are
// sampled.
@group(0) @binding(15) var linear_clamp: sampler;

fn sample0(x: vec2<f32>) -> vec4<f32> {
    return textureSampleLevel(t0, linear_clamp, x / vec2<f32>(textureDimensions(t0)), 0.0);
}

fn sample1(x: vec2<f32>) -> vec4<f32> {
    return textureSampleLevel(t1, linear_clamp, x / vec2<f32>(textureDimensions(t1)), 0.0);
}

fn is_nan_or_inf(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) == 0x7f800000u;
}
