// Sobel edges on luminance, and optionally on linear depth (t1). An edge blends in over the
// quarter above its threshold, so a tiny change of input never flips a pixel outright.

fn linear_depth(d: f32, near: f32, far: f32) -> f32 {
    // Reverse-Z: depth 1 at near, 0 at far.
    return near * far / (d * (far - near) + near);
}

fn sobel_magnitude(s: array<f32, 9>) -> f32 {
    let gx = (s[2] + 2.0 * s[5] + s[8]) - (s[0] + 2.0 * s[3] + s[6]);
    let gy = (s[6] + 2.0 * s[7] + s[8]) - (s[0] + 2.0 * s[1] + s[2]);
    return sqrt(gx * gx + gy * gy);
}

fn ramp(threshold: f32, g: f32) -> f32 {
    return smoothstep(threshold, threshold * 1.25 + 1e-6, g);
}

@fragment
fn fs_edge(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(pos.xy);
    let params = edge_params(0u);
    var lum: array<f32, 9>;
    var dep: array<f32, 9>;
    for (var i = 0; i < 9; i = i + 1) {
        let q = p + vec2<i32>(i % 3 - 1, i / 3 - 1);
        lum[i] = luminance(sanitize(load0(q)).rgb);
        if params.use_depth {
            dep[i] = linear_depth(load1(q).x, params.near, params.far);
        }
    }
    var w = ramp(params.threshold, sobel_magnitude(lum));
    if params.use_depth {
        w = max(w, ramp(params.depth_threshold, sobel_magnitude(dep) / max(dep[4], 1e-6)));
    }
    let c = sanitize(load0(p));
    return vec4<f32>(mix(c.rgb, params.color, w), c.a);
}
