// What a pixel's post-process functions may use, wherever they run: the uniform block's layout
// and the colour helpers. Post passes bind the block at group 0 (`common.wgsl`); the lit pass
// that closes a frame with the stack's per-pixel effects binds it at group 2.

struct PostUniforms {
    // xy: output size in pixels, zw: 1 / size.
    out_size: vec4<f32>,
    // xy: size of t0 in pixels.
    in_size: vec4<f32>,
    // x: frame index, y: tile size of a tiled pass.
    frame: vec4<u32>,
    // The effects' parameters, as bits: each reads its struct through its generated reader
    // (`post_params!`), which bitcasts the float fields.
    p: array<vec4<u32>, 60>,
}

fn luminance(c: vec3<f32>) -> f32 {
    return dot(c, vec3<f32>(0.2126, 0.7152, 0.0722));
}

// FXAA's luma: sqrt of the luminance, close to the sRGB encoding (a perceptual scale, so one
// threshold means the same visible contrast in the dark and the bright) at a fraction of its
// cost. NaN counts as 0 and the clamp takes infinities, so a texel needs no sanitising for it.
// A fused pass right before FXAA stores it in alpha (FusedProgram::luma_alpha).
fn fxaa_luma(c: vec4<f32>) -> f32 {
    let l = luminance(c.rgb);
    return sqrt(clamp(select(l, 0.0, (bitcast<u32>(l) & 0x7fffffffu) > 0x7f800000u), 0.0, 1.0));
}

// NaN → 0, ±Inf and values past f16 → ±65504: what every pass reads from an HDR target.
// Lane-wise selects, no loop and no branch: a pass runs it on every pixel.
fn sanitize(c: vec4<f32>) -> vec4<f32> {
    let nan = (bitcast<vec4<u32>>(c) & vec4<u32>(0x7fffffffu)) > vec4<u32>(0x7f800000u);
    return select(clamp(c, vec4<f32>(-65504.0), vec4<f32>(65504.0)), vec4<f32>(0.0), nan);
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
