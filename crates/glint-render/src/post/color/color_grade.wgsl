// The LUT is an Rgba32Float 3D texture
// read with textureLoad and interpolated here (trilinear), so every driver gives the same result.
fn grade_lookup(lut: texture_3d<f32>, x: vec3<f32>, n: f32) -> vec3<f32> {
    let g = clamp(x, vec3<f32>(0.0), vec3<f32>(1.0)) * (n - 1.0);
    let i = vec3<i32>(min(floor(g), vec3<f32>(n - 2.0)));
    let f = g - vec3<f32>(i);
    let c000 = textureLoad(lut, i, 0).rgb;
    let c100 = textureLoad(lut, i + vec3<i32>(1, 0, 0), 0).rgb;
    let c010 = textureLoad(lut, i + vec3<i32>(0, 1, 0), 0).rgb;
    let c110 = textureLoad(lut, i + vec3<i32>(1, 1, 0), 0).rgb;
    let c001 = textureLoad(lut, i + vec3<i32>(0, 0, 1), 0).rgb;
    let c101 = textureLoad(lut, i + vec3<i32>(1, 0, 1), 0).rgb;
    let c011 = textureLoad(lut, i + vec3<i32>(0, 1, 1), 0).rgb;
    let c111 = textureLoad(lut, i + vec3<i32>(1, 1, 1), 0).rgb;
    let x00 = mix(c000, c100, f.x);
    let x10 = mix(c010, c110, f.x);
    let x01 = mix(c001, c101, f.x);
    let x11 = mix(c011, c111, f.x);
    return mix(mix(x00, x10, f.y), mix(x01, x11, f.y), f.z);
}

fn fx_color_grade(lut: texture_3d<f32>, c: vec4<f32>, p: ColorGradeParams) -> vec4<f32> {
    let x = (c.rgb - p.domain_min) / max(p.domain_max - p.domain_min, vec3<f32>(1e-6));
    return vec4<f32>(mix(c.rgb, grade_lookup(lut, x, p.size), p.strength), c.a);
}
