// Scales by 2^stops.
fn fx_exposure(c: vec4<f32>, uv: vec2<f32>, px: vec2<u32>, p: ExposureParams) -> vec4<f32> {
    return vec4<f32>(c.rgb * p.scale, c.a);
}
