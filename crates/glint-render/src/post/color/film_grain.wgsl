// p0.x: intensity, p0.y: seed (bit pattern of a u32). Noise depends on pixel, frame and seed only.
fn fx_film_grain(c: vec4<f32>, uv: vec2<f32>, px: vec2<u32>, p0: vec4<f32>) -> vec4<f32> {
    let h = hash3(px.x, px.y, u.frame.x ^ bitcast<u32>(p0.y));
    let n = f32(h >> 8u) / 16777216.0;
    return vec4<f32>(c.rgb + (n - 0.5) * p0.x, c.a);
}
