fn fx_greyscale(c: vec4<f32>, uv: vec2<f32>, px: vec2<u32>, p: AmountParams) -> vec4<f32> {
    return vec4<f32>(mix(c.rgb, vec3<f32>(luminance(c.rgb)), p.amount), c.a);
}
