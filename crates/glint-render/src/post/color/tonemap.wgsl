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
