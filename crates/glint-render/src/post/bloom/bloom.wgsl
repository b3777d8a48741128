// Bloom. fs_prefilter: scene → ½ size: each output texel averages its 2×2 source texels after the
// bright-pass, weighted by 1 / (1 + luminance) (Karis), so one extreme texel cannot dominate;
// inputs are sanitised first (NaN → 0, Inf → 65504). fs_down: 2×2 box. fs_up: this level plus
// the bilinear upsample of the level below. fs_composite: the scene and the bloom (sum of levels
// / level count), additive or energy-preserving.

// p0.x: threshold, p0.y: knee (fraction of threshold).
fn bright_pass(c: vec3<f32>) -> vec3<f32> {
    let threshold = u.p[0].x;
    let knee = threshold * u.p[0].y;
    let brightness = max(c.r, max(c.g, c.b));
    var soft = clamp(brightness - threshold + knee, 0.0, 2.0 * knee);
    soft = soft * soft / (4.0 * knee + 1e-5);
    let contribution = max(soft, brightness - threshold) / max(brightness, 1e-5);
    return c * max(contribution, 0.0);
}

@fragment
fn fs_prefilter(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(pos.xy) * 2;
    var acc = vec3<f32>(0.0);
    var weight = 0.0;
    for (var i = 0; i < 4; i = i + 1) {
        let c = bright_pass(max(sanitize(load0(p + vec2<i32>(i % 2, i / 2))).rgb, vec3<f32>(0.0)));
        let w = 1.0 / (1.0 + luminance(c));
        acc += c * w;
        weight += w;
    }
    return vec4<f32>(acc / weight, 1.0);
}

@fragment
fn fs_down(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(pos.xy) * 2;
    let c = load0(p) + load0(p + vec2<i32>(1, 0)) + load0(p + vec2<i32>(0, 1)) + load0(p + vec2<i32>(1, 1));
    return c * 0.25;
}

@fragment
fn fs_up(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let scale = vec2<f32>(textureDimensions(t1)) / vec2<f32>(textureDimensions(t0));
    return load0(vec2<i32>(pos.xy)) + bilinear1(pos.xy * scale);
}

// p0: intensity, blend (0 additive, 1 energy-preserving), level count.
@fragment
fn fs_composite(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let scene = sanitize(load0(vec2<i32>(pos.xy)));
    let scale = vec2<f32>(textureDimensions(t1)) / vec2<f32>(textureDimensions(t0));
    let bloom = bilinear1(pos.xy * scale).rgb / u.p[0].z;
    var c = scene.rgb + bloom * u.p[0].x;
    if u.p[0].y > 0.5 {
        c = mix(scene.rgb, bloom, u.p[0].x);
    }
    return vec4<f32>(c, scene.a);
}
