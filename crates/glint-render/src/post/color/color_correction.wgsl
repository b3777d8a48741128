// Brightness, contrast about mid grey, saturation, a hue rotation, then the 3×4 matrix.
fn fx_color_correction(c: vec4<f32>, uv: vec2<f32>, px: vec2<u32>, p: ColorCorrectionParams) -> vec4<f32> {
    var x = c.rgb + p.brightness;
    x = (x - 0.18) * p.contrast + 0.18;
    let l = luminance(x);
    x = l + (x - l) * p.saturation;
    // Rodrigues rotation about the grey axis.
    let k = vec3<f32>(0.57735026919);
    let cs = cos(p.hue);
    let sn = sin(p.hue);
    x = x * cs + cross(k, x) * sn + k * dot(k, x) * (1.0 - cs);
    let h = vec4<f32>(x, 1.0);
    return vec4<f32>(dot(p.row0, h), dot(p.row1, h), dot(p.row2, h), c.a);
}
