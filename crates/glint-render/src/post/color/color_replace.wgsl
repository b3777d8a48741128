// p0: source rgb, tolerance; p1: replacement rgb, softness.
fn fx_color_replace(c: vec4<f32>, uv: vec2<f32>, px: vec2<u32>, p0: vec4<f32>, p1: vec4<f32>) -> vec4<f32> {
    let d = distance(c.rgb, p0.rgb);
    var w = select(0.0, 1.0, d <= p0.w);
    if p1.w > 0.0 {
        w = 1.0 - smoothstep(p0.w, p0.w + p1.w, d);
    }
    return vec4<f32>(mix(c.rgb, p1.rgb, w), c.a);
}
