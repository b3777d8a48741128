fn fx_vignette(c: vec4<f32>, uv: vec2<f32>, px: vec2<u32>, p: VignetteParams) -> vec4<f32> {
    let q = (uv - 0.5) * 2.0 * vec2<f32>(p.aspect, 1.0);
    let r = length(q) / length(vec2<f32>(p.aspect, 1.0));
    var edge = select(0.0, 1.0, r > p.radius);
    if p.softness > 0.0 {
        edge = smoothstep(p.radius, p.radius + p.softness, r);
    }
    return vec4<f32>(c.rgb * (1.0 - p.intensity * edge), c.a);
}
