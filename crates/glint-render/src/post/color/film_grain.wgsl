// Noise depends on pixel, frame and seed only.
fn fx_film_grain(c: vec4<f32>, uv: vec2<f32>, px: vec2<u32>, p: FilmGrainParams) -> vec4<f32> {
    let h = hash3(px.x, px.y, u.frame.x ^ p.seed);
    let n = f32(h >> 8u) / 16777216.0;
    return vec4<f32>(c.rgb + (n - 0.5) * p.intensity, c.a);
}
