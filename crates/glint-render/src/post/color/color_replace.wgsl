// Replaces colours within `tolerance` of `source` by `replacement`, blending over `softness`.
fn fx_color_replace(c: vec4<f32>, uv: vec2<f32>, px: vec2<u32>, p: ColorReplaceParams) -> vec4<f32> {
    let d = distance(c.rgb, p.source);
    var w = select(0.0, 1.0, d <= p.tolerance);
    if p.softness > 0.0 {
        w = 1.0 - smoothstep(p.tolerance, p.tolerance + p.softness, d);
    }
    return vec4<f32>(mix(c.rgb, p.replacement, w), c.a);
}
