// Lift, gamma, gain per channel. p0.rgb: lift, p1.rgb: 1 / gamma, p2.rgb: gain.
fn fx_lift_gamma_gain(c: vec4<f32>, uv: vec2<f32>, px: vec2<u32>, p0: vec4<f32>, p1: vec4<f32>, p2: vec4<f32>) -> vec4<f32> {
    let x = max(c.rgb, vec3<f32>(0.0));
    let y = max(p2.rgb * (x + p0.rgb * (vec3<f32>(1.0) - x)), vec3<f32>(0.0));
    // The exponent is positive (gamma is clamped), so pow(0, e) = 0 is defined.
    return vec4<f32>(pow(y, p1.rgb), c.a);
}
