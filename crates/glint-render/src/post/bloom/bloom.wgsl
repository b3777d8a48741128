// Bloom. fs_prefilter: scene → ½ size: the bright-pass per texel and a Karis average (weights
// 1 / (1 + luminance)) per 2×2 block, so one extreme texel cannot dominate; inputs are sanitised
// first (NaN → 0, Inf → 65504). fs_quarter: ½ → ¼ size, a tent over 4×4 blocks (the chain's
// first level; two passes read 4× fewer texels than one pass straight to ¼).
// fs_down: the classic 13-tap filter over 6×6 source texels. fs_up: this level (with its
// make-up blur) plus the bilinear upsample of the level below. bloom_composite: the scene and the
// bloom (sum of levels / level count), additive or energy-preserving.
// Every read past the prefilter is a bilinear tap through the hardware sampler (`sample0`,
// `sample1`): the prefilter sanitised what they read, and the downsamples' taps sit at quarter
// and half texel offsets, where the hardware's weights are exact.

// A soft knee (a fraction of the threshold) below the threshold.
fn bright_pass(c: vec3<f32>) -> vec3<f32> {
    let params = bloom_params(0u);
    let threshold = params.threshold;
    let knee = threshold * params.knee;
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

// ½ → ¼ size: a [1,3,3,1]² tent over the 4×4 blocks around each texel, as 2×2 bilinear taps:
// each pair of tent weights (1/8, 3/8) is one tap of weight 1/2, 3/4 of the way to the heavier
// texel. The output texel's centre 2p + 1 in input texels sits between the middle pair.
@fragment
fn fs_quarter(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let c = pos.xy * 2.0;
    var acc = sample0(c + vec2<f32>(-0.75, -0.75));
    acc += sample0(c + vec2<f32>(0.75, -0.75));
    acc += sample0(c + vec2<f32>(-0.75, 0.75));
    acc += sample0(c + vec2<f32>(0.75, 0.75));
    return acc * 0.25;
}

// The 13 taps: half a 4×4 box (4 taps between texel pairs, ±1 texel from the centre) plus half
// the box spread by ±1 texel more ([1, 1, 2, 2, 1, 1] / 8 per axis: 9 taps of weights
// (1, 2, 1) ⊗ (1, 2, 1) / 16 at 0 and ±2 texels).
@fragment
fn fs_down(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let c = pos.xy * 2.0;
    var inner = sample0(c + vec2<f32>(-1.0, -1.0));
    inner += sample0(c + vec2<f32>(1.0, -1.0));
    inner += sample0(c + vec2<f32>(-1.0, 1.0));
    inner += sample0(c + vec2<f32>(1.0, 1.0));
    var corners = sample0(c + vec2<f32>(-2.0, -2.0));
    corners += sample0(c + vec2<f32>(2.0, -2.0));
    corners += sample0(c + vec2<f32>(-2.0, 2.0));
    corners += sample0(c + vec2<f32>(2.0, 2.0));
    var edges = sample0(c + vec2<f32>(0.0, -2.0));
    edges += sample0(c + vec2<f32>(-2.0, 0.0));
    edges += sample0(c + vec2<f32>(2.0, 0.0));
    edges += sample0(c + vec2<f32>(0.0, 2.0));
    let centre = sample0(c);
    return inner * 0.125 + (corners + 2.0 * edges + 4.0 * centre) * (0.5 / 16.0);
}

// The separable [a, 1 − 2a, a] make-up blur (a = 0: none), its taps `blur_spacing` whole texels
// apart, then the level below (t1) where there is one.
@fragment
fn fs_up(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let params = bloom_params(0u);
    let a = params.blur_weight;
    let spacing = i32(params.blur_spacing);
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
    if params.has_below {
        let scale = vec2<f32>(textureDimensions(t1)) / vec2<f32>(textureDimensions(t0));
        acc += sample1(pos.xy * scale);
    }
    return acc;
}

// The head of a fused pass (FusedHead): t0 the scene, t1 the bloom (the sum of the levels),
// added or blended in (energy-preserving).
fn bloom_composite(pos: vec2<f32>) -> vec4<f32> {
    let params = bloom_params(0u);
    let scene = sanitize(load0(vec2<i32>(pos)));
    let scale = vec2<f32>(textureDimensions(t1)) / vec2<f32>(textureDimensions(t0));
    let bloom = sample1(pos * scale).rgb / f32(params.levels);
    var c = scene.rgb + bloom * params.intensity;
    if params.energy_preserving {
        c = mix(scene.rgb, bloom, params.intensity);
    }
    return vec4<f32>(c, scene.a);
}
