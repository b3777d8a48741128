// p0: brightness, contrast, saturation, hue (radians); p1..p3: rows of the 3×4 matrix.
fn fx_color_correction(c: vec4<f32>, uv: vec2<f32>, px: vec2<u32>, p0: vec4<f32>, p1: vec4<f32>, p2: vec4<f32>, p3: vec4<f32>) -> vec4<f32> {
    var x = c.rgb + p0.x;
    x = (x - 0.18) * p0.y + 0.18;
    let l = luminance(x);
    x = l + (x - l) * p0.z;
    // Rodrigues rotation about the grey axis.
    let k = vec3<f32>(0.57735026919);
    let cs = cos(p0.w);
    let sn = sin(p0.w);
    x = x * cs + cross(k, x) * sn + k * dot(k, x) * (1.0 - cs);
    let h = vec4<f32>(x, 1.0);
    return vec4<f32>(dot(p1, h), dot(p2, h), dot(p3, h), c.a);
}
