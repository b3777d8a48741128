// The curve: 0 none, 1 Reinhard, 2 extended Reinhard on luminance (to the white point),
// 3 ACES filmic. Output in [0, 1].
fn fx_tonemap(c: vec4<f32>, uv: vec2<f32>, px: vec2<u32>, p: TonemapParams) -> vec4<f32> {
    let x = max(c.rgb, vec3<f32>(0.0));
    var o = x;
    let op = p.curve;
    if op == 1u {
        o = x / (1.0 + x);
    } else if op == 2u {
        let l = luminance(x);
        if l > 0.0 {
            let w2 = p.white * p.white;
            let ld = l * (1.0 + l / w2) / (1.0 + l);
            o = x * (ld / l);
        }
    } else if op == 3u {
        let a = x * 0.6;
        o = (a * (2.51 * a + 0.03)) / (a * (2.43 * a + 0.59) + 0.14);
    }
    return vec4<f32>(clamp(o, vec3<f32>(0.0), vec3<f32>(1.0)), c.a);
}
