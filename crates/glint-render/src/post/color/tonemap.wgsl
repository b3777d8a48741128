// The curves, one function each (`Tonemap::operator` picks which one a pass calls, so a pass
// compiles only its own: a branch on a uniform costs every side of it on a CPU rasteriser such
// as lavapipe, which runs both sides of any branch under a mask). Output in [0, 1].

fn fx_tonemap_out(o: vec3<f32>, a: f32) -> vec4<f32> {
    return vec4<f32>(clamp(o, vec3<f32>(0.0), vec3<f32>(1.0)), a);
}

fn fx_tonemap_none(c: vec4<f32>, uv: vec2<f32>, px: vec2<u32>, p: TonemapParams) -> vec4<f32> {
    return fx_tonemap_out(max(c.rgb, vec3<f32>(0.0)), c.a);
}

fn fx_tonemap_reinhard(c: vec4<f32>, uv: vec2<f32>, px: vec2<u32>, p: TonemapParams) -> vec4<f32> {
    let x = max(c.rgb, vec3<f32>(0.0));
    return fx_tonemap_out(x / (1.0 + x), c.a);
}

// Extended Reinhard on luminance, to the white point.
fn fx_tonemap_reinhard_extended(c: vec4<f32>, uv: vec2<f32>, px: vec2<u32>, p: TonemapParams) -> vec4<f32> {
    let x = max(c.rgb, vec3<f32>(0.0));
    let l = luminance(x);
    // Not `l <= 0`: a NaN luminance keeps the colour as it is, as the f64 reference does.
    if !(l > 0.0) {
        return fx_tonemap_out(x, c.a);
    }
    let ld = l * (1.0 + l / (p.white * p.white)) / (1.0 + l);
    return fx_tonemap_out(x * (ld / l), c.a);
}

// ACES filmic (Narkowicz's fit).
fn fx_tonemap_aces(c: vec4<f32>, uv: vec2<f32>, px: vec2<u32>, p: TonemapParams) -> vec4<f32> {
    let a = max(c.rgb, vec3<f32>(0.0)) * 0.6;
    return fx_tonemap_out((a * (2.51 * a + 0.03)) / (a * (2.43 * a + 0.59) + 0.14), c.a);
}

// Khronos PBR Neutral: a small offset takes the black level down, then only colours whose peak
// passes 0.76 are compressed (toward 1) and desaturated toward their new peak. Selects, not a
// branch: both sides cost the same on lavapipe, and the unused side's 0/0 at black is dropped.
fn fx_tonemap_pbr_neutral(c: vec4<f32>, uv: vec2<f32>, px: vec2<u32>, p: TonemapParams) -> vec4<f32> {
    let start = 0.76;
    let x = max(c.rgb, vec3<f32>(0.0));
    let low = min(x.r, min(x.g, x.b));
    let offset = select(0.04, low - 6.25 * low * low, low < 0.08);
    let shifted = x - offset;
    let peak = max(shifted.r, max(shifted.g, shifted.b));
    let d = 1.0 - start;
    let new_peak = 1.0 - d * d / (peak + d - start);
    let g = 1.0 - 1.0 / (0.15 * (peak - new_peak) + 1.0);
    let compressed = mix(shifted * (new_peak / peak), vec3<f32>(new_peak), g);
    return fx_tonemap_out(select(compressed, shifted, peak < start), c.a);
}

// AgX: the inset matrix, a log2 encoding from 2^-12.47 to 2^4.03 (0.18 sits at 0.61), the
// contrast sigmoid (a sixth-order polynomial fit of it), the outset matrix. Its output is the
// display's encoded value, so it is decoded with the sRGB curve the stack closes with: the
// byte written is AgX's own.
fn fx_tonemap_agx(c: vec4<f32>, uv: vec2<f32>, px: vec2<u32>, p: TonemapParams) -> vec4<f32> {
    let min_ev = -12.47393;
    let max_ev = 4.026069;
    let inset = transpose(mat3x3<f32>(
        vec3<f32>(0.842479062253094, 0.0784335999999992, 0.0792237451477643),
        vec3<f32>(0.0423282422610123, 0.878468636469772, 0.0791661274605434),
        vec3<f32>(0.0423756549057051, 0.0784336, 0.879142973793104),
    ));
    let outset = transpose(mat3x3<f32>(
        vec3<f32>(1.19687900512017, -0.0980208811401368, -0.0990297440797205),
        vec3<f32>(-0.0528968517574562, 1.15190312990417, -0.0989611768448433),
        vec3<f32>(-0.0529716355144438, -0.0980434501171241, 1.15107367264116),
    ));
    let v = inset * max(c.rgb, vec3<f32>(0.0));
    let e = (clamp(log2(max(v, vec3<f32>(1e-10))), vec3<f32>(min_ev), vec3<f32>(max_ev)) - min_ev) / (max_ev - min_ev);
    let e2 = e * e;
    let e4 = e2 * e2;
    let s = 15.5 * e4 * e2 - 40.14 * e4 * e + 31.96 * e4 - 6.868 * e2 * e + 0.4298 * e2 + 0.1191 * e - 0.00232;
    let display = clamp(outset * s, vec3<f32>(0.0), vec3<f32>(1.0));
    let linear = select(pow((display + 0.055) / 1.055, vec3<f32>(2.4)), display / 12.92, display <= vec3<f32>(0.04045));
    return fx_tonemap_out(linear, c.a);
}
