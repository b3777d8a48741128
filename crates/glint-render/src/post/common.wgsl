// Shared by every post pass: the bindings, a full-screen triangle, clamp-to-edge loads and a few
// colour helpers. A pass reads up to four textures (t0 is its main input) and one uniform block.

struct PostUniforms {
    // xy: output size in pixels, zw: 1 / size.
    out_size: vec4<f32>,
    // xy: size of t0 in pixels.
    in_size: vec4<f32>,
    // x: frame index, y: tile size of a tiled pass.
    frame: vec4<u32>,
    p: array<vec4<f32>, 60>,
}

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

// Bilinear sample of t1 at continuous texel coordinate `x` (texel centres at +0.5), clamp to edge.
// Written out rather than using a sampler, so every driver computes exactly the same thing.
fn bilinear1(x: vec2<f32>) -> vec4<f32> {
    let g = x - 0.5;
    let i = vec2<i32>(floor(g));
    let f = g - floor(g);
    let a = mix(load1(i), load1(i + vec2<i32>(1, 0)), f.x);
    let b = mix(load1(i + vec2<i32>(0, 1)), load1(i + vec2<i32>(1, 1)), f.x);
    return mix(a, b, f.y);
}

fn luminance(c: vec3<f32>) -> f32 {
    return dot(c, vec3<f32>(0.2126, 0.7152, 0.0722));
}

fn is_nan_or_inf(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) == 0x7f800000u;
}

// NaN → 0, ±Inf and values past f16 → ±65504: what every pass reads from an HDR target.
fn sanitize(c: vec4<f32>) -> vec4<f32> {
    var o = c;
    for (var i = 0; i < 4; i = i + 1) {
        let x = c[i];
        if (bitcast<u32>(x) & 0x7fffffffu) > 0x7f800000u {
            o[i] = 0.0;
        } else {
            o[i] = clamp(x, -65504.0, 65504.0);
        }
    }
    return o;
}

// A 32-bit integer hash (PCG output permutation); the CPU reference uses the same.
fn hash_u32(v: u32) -> u32 {
    let state = v * 747796405u + 2891336453u;
    let word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

fn hash3(x: u32, y: u32, z: u32) -> u32 {
    return hash_u32(x ^ hash_u32(y ^ hash_u32(z)));
}
