// The dual-filter Kawase blur. fs_down: this pass's input at about twice the output's size,
// 5 bilinear taps (the centre ×4 and four diagonal corners `offset` texels out) / 8. fs_up: the
// input at about half the output's size, 8 taps (four at 2 × offset along the axes ×1, four
// on the diagonals ×2) / 12, `offset` in texels of the input. The first downsample sanitises
// its taps (NaN → 0, Inf → 65504); the passes after it read only levels this blur wrote.

// Bilinear sample of t0 at continuous texel coordinate `x` (texel centres at +0.5), clamp to
// edge, as four sanitised loads: for the first downsample, whose input may hold NaN or Inf.
fn bilinear0(x: vec2<f32>) -> vec4<f32> {
    let g = x - 0.5;
    let i = vec2<i32>(floor(g));
    let f = g - floor(g);
    let a = mix(sanitize(load0(i)), sanitize(load0(i + vec2<i32>(1, 0))), f.x);
    let b = mix(sanitize(load0(i + vec2<i32>(0, 1))), sanitize(load0(i + vec2<i32>(1, 1))), f.x);
    return mix(a, b, f.y);
}

// One tap: through the hardware sampler where the input is a level this blur wrote (finite:
// sums of sanitised taps), else as four sanitised loads.
fn tap(x: vec2<f32>, filtered: bool) -> vec4<f32> {
    if filtered {
        return sample0(x);
    }
    return bilinear0(x);
}

// This output pixel's centre in the input's texel coordinates.
fn source(pos: vec2<f32>) -> vec2<f32> {
    return pos * u.in_size.xy * u.out_size.zw;
}

fn down(pos: vec2<f32>, filtered: bool) -> vec4<f32> {
    let x = source(pos);
    let o = kawase_params(0u).offset;
    var c = tap(x, filtered) * 4.0;
    c += tap(x + vec2<f32>(-o, -o), filtered);
    c += tap(x + vec2<f32>(o, -o), filtered);
    c += tap(x + vec2<f32>(-o, o), filtered);
    c += tap(x + vec2<f32>(o, o), filtered);
    return c / 8.0;
}

// The first downsample, from the image so far.
@fragment
fn fs_down(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    return down(pos.xy, false);
}

// The downsamples after it, from this blur's own levels.
@fragment
fn fs_down_filtered(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    return down(pos.xy, true);
}

// Every upsample reads a level this blur wrote.
@fragment
fn fs_up(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let x = source(pos.xy);
    let o = kawase_params(0u).offset;
    var c = sample0(x + vec2<f32>(-2.0 * o, 0.0));
    c += sample0(x + vec2<f32>(2.0 * o, 0.0));
    c += sample0(x + vec2<f32>(0.0, -2.0 * o));
    c += sample0(x + vec2<f32>(0.0, 2.0 * o));
    c += sample0(x + vec2<f32>(-o, -o)) * 2.0;
    c += sample0(x + vec2<f32>(o, -o)) * 2.0;
    c += sample0(x + vec2<f32>(-o, o)) * 2.0;
    c += sample0(x + vec2<f32>(o, o)) * 2.0;
    return c / 12.0;
}
