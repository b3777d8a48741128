// p0.x: 2^stops.
fn fx_exposure(c: vec4<f32>, uv: vec2<f32>, px: vec2<u32>, p0: vec4<f32>) -> vec4<f32> {
    return vec4<f32>(c.rgb * p0.x, c.a);
}
