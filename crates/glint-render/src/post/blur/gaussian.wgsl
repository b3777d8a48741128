// One axis of a separable Gaussian.
// Weights are computed here, so any radius fits without a weight table.

@fragment
fn fs_gaussian(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(pos.xy);
    let params = gaussian_params(0u);
    let sigma = params.sigma;
    let r = i32(params.radius);
    let norm = params.norm;
    let dir = vec2<i32>(params.direction);
    if r == 0 || sigma <= 0.0 {
        return sanitize(load0(p));
    }
    let k = -0.5 / (sigma * sigma);
    var acc = vec4<f32>(0.0);
    for (var i = -r; i <= r; i = i + 1) {
        let x = f32(i);
        acc += sanitize(load0(p + dir * i)) * exp(k * x * x);
    }
    return acc * norm;
}
