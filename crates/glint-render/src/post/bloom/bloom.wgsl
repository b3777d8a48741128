// Bloom. fs_prefilter: scene → ½ size: the bright-pass per texel and a Karis average (weights
// 1 / (1 + luminance)) per 2×2 block, so one extreme texel cannot dominate; inputs are sanitised
// first (NaN → 0, Inf → 65504). fs_quarter: ½ → ¼ size, a tent over 4×4 blocks (the chain's
// first level; two passes read 4× fewer texels than one pass straight to ¼).
// fs_down: the 13-tap filter as weights over 6×6 source texels. fs_up: this level (with its
// make-up blur) plus the bilinear upsample of the level below. bloom_composite: the scene and the
// bloom (sum of levels / level count), additive or energy-preserving.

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

// ½ size: the Karis average of the 2×2 block under each texel.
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

// ½ → ¼ size: a [1,3,3,1]² tent over the 4×4 blocks around each texel.
@fragment
fn fs_quarter(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    var tent = array<f32, 4>(0.125, 0.375, 0.375, 0.125);
    let base = vec2<i32>(pos.xy) * 2 - 1;
    var acc = vec4<f32>(0.0);
    for (var j = 0; j < 4; j = j + 1) {
        for (var i = 0; i < 4; i = i + 1) {
            acc += load0(base + vec2<i32>(i, j)) * (tent[i] * tent[j]);
        }
    }
    return acc;
}

@fragment
fn fs_down(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    // Half a 4×4 box plus half the box spread by ±1 texel diagonally: the 13 bilinear taps of the
    // classic filter, written as the texel weights they add up to.
    var inner = array<f32, 6>(0.0, 0.25, 0.25, 0.25, 0.25, 0.0);
    var wide = array<f32, 6>(0.125, 0.125, 0.25, 0.25, 0.125, 0.125);
    let base = vec2<i32>(pos.xy) * 2 - 2;
    var acc = vec4<f32>(0.0);
    for (var j = 0; j < 6; j = j + 1) {
        for (var i = 0; i < 6; i = i + 1) {
            let w = 0.5 * inner[i] * inner[j] + 0.5 * wide[i] * wide[j];
            acc += load0(base + vec2<i32>(i, j)) * w;
        }
    }
    return acc;
}

// p0.x: a of the separable [a, 1 − 2a, a] make-up blur (0: none), p0.y: its tap spacing in
// whole texels, p0.z: 1 where a level below is summed in (t1).
@fragment
fn fs_up(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let a = u.p[0].x;
    let spacing = i32(u.p[0].y);
    var acc = load0(vec2<i32>(pos.xy));
    if a > 0.0 {
        var w = array<f32, 3>(a, 1.0 - 2.0 * a, a);
        acc = vec4<f32>(0.0);
        for (var j = 0; j < 3; j = j + 1) {
            for (var i = 0; i < 3; i = i + 1) {
                let d = (vec2<i32>(i, j) - 1) * spacing;
                acc += load0(vec2<i32>(pos.xy) + d) * (w[i] * w[j]);
            }
        }
    }
    if u.p[0].z > 0.5 {
        let scale = vec2<f32>(textureDimensions(t1)) / vec2<f32>(textureDimensions(t0));
        acc += bilinear1(pos.xy * scale);
    }
    return acc;
}

// The head of a fused pass (FusedHead): t0 the scene, t1 the bloom. p0: intensity, blend
// (0 additive, 1 energy-preserving), level count.
fn bloom_composite(pos: vec2<f32>) -> vec4<f32> {
    let scene = sanitize(load0(vec2<i32>(pos)));
    let scale = vec2<f32>(textureDimensions(t1)) / vec2<f32>(textureDimensions(t0));
    let bloom = bilinear1(pos * scale).rgb / u.p[0].z;
    var c = scene.rgb + bloom * u.p[0].x;
    if u.p[0].y > 0.5 {
        c = mix(scene.rgb, bloom, u.p[0].x);
    }
    return vec4<f32>(c, scene.a);
}
