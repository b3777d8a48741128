fn fx_sepia(c: vec4<f32>, uv: vec2<f32>, px: vec2<u32>, p: AmountParams) -> vec4<f32> {
    let s = vec3<f32>(
        dot(c.rgb, vec3<f32>(0.393, 0.769, 0.189)),
        dot(c.rgb, vec3<f32>(0.349, 0.686, 0.168)),
        dot(c.rgb, vec3<f32>(0.272, 0.534, 0.131)),
    );
    return vec4<f32>(mix(c.rgb, s, p.amount), c.a);
}
