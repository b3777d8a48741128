// p0: intensity, radius, softness, aspect (width / height).
fn fx_vignette(c: vec4<f32>, uv: vec2<f32>, px: vec2<u32>, p0: vec4<f32>) -> vec4<f32> {
    let q = (uv - 0.5) * 2.0 * vec2<f32>(p0.w, 1.0);
    let r = length(q) / length(vec2<f32>(p0.w, 1.0));
    var edge = select(0.0, 1.0, r > p0.y);
    if p0.z > 0.0 {
        edge = smoothstep(p0.y, p0.y + p0.z, r);
    }
    return vec4<f32>(c.rgb * (1.0 - p0.x * edge), c.a);
}
