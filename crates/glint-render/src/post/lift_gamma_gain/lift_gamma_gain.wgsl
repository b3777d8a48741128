// Lift, gamma, gain per channel.
fn fx_lift_gamma_gain(c: vec4<f32>, uv: vec2<f32>, px: vec2<u32>, p: LiftGammaGainParams) -> vec4<f32> {
    let x = max(c.rgb, vec3<f32>(0.0));
    let y = max(p.gain * (x + p.lift * (vec3<f32>(1.0) - x)), vec3<f32>(0.0));
    // The exponent is positive (gamma is clamped), so pow(0, e) = 0 is defined.
    return vec4<f32>(pow(y, p.exponent), c.a);
}
