// Auto exposure (mod.rs). `auto_exposure` in glint-reference is the same in f64.

const BINS: u32 = 64u;
// log2 of middle grey, 0.18: the level the metered mean is brought to.
const KEY_LOG2: f32 = -2.4739312;

// The histogram bin of a texel: its luminance's log2 placed in [min, max] stops, in BINS bins;
// black, negative and NaN (sanitised to 0) count in the darkest, anything brighter than the
// range in the brightest.
fn exposure_bin(c: vec4<f32>, lo: f32, hi: f32) -> u32 {
    let l = luminance(sanitize(c).rgb);
    let t = (log2(max(l, 1e-30)) - lo) / (hi - lo);
    return u32(clamp(floor(t * f32(BINS)), 0.0, f32(BINS - 1u)));
}

// The centre of bin b, in stops.
fn bin_centre(b: u32, lo: f32, hi: f32) -> f32 {
    return lo + (f32(b) + 0.5) * (hi - lo) / f32(BINS);
}

// Histogram (t0 = the frame): the fragment at (g, s) counts the samples of slice s of the sample
// rows that fall in bins 4g..4g + 3. A sample is the centre texel of each stride × stride cell.
@fragment
fn fs_histogram(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let params = auto_exposure_params(0u);
    let size = textureDimensions(t0);
    let stride = max(params.stride, 1u);
    let cols = (size.x + stride - 1u) / stride;
    let rows = (size.y + stride - 1u) / stride;
    let slices = u32(u.out_size.y);
    let per_slice = (rows + slices - 1u) / slices;
    let group = u32(pos.x);
    let first = u32(pos.y) * per_slice;
    let last = min(first + per_slice, rows);
    var counts = vec4<f32>(0.0);
    for (var r = first; r < last; r = r + 1u) {
        for (var i = 0u; i < cols; i = i + 1u) {
            let p = min(vec2<u32>(i, r) * stride + stride / 2u, size - 1u);
            let b = exposure_bin(textureLoad(t0, p, 0), params.min_stops, params.max_stops);
            let lane = vec4<u32>(0u, 1u, 2u, 3u) == vec4<u32>(b % 4u);
            counts = counts + select(vec4<f32>(0.0), vec4<f32>(1.0), lane & vec4<bool>(b / 4u == group));
        }
    }
    return counts;
}

// Adapt (t0 = the histogram, t1 = last frame's exposure): one fragment. The mean of the bins
// between the two percentiles (a bin the percentile cuts counts in part), the exposure that
// brings it to middle grey, and one fixed step toward it from last frame's (or it, where there
// is no last frame).
@fragment
fn fs_adapt(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let params = auto_exposure_params(0u);
    var hist: array<f32, 64>;
    let dims = textureDimensions(t0);
    for (var s = 0u; s < dims.y; s = s + 1u) {
        for (var g = 0u; g < dims.x; g = g + 1u) {
            let v = textureLoad(t0, vec2<u32>(g, s), 0);
            hist[4u * g] += v.x;
            hist[4u * g + 1u] += v.y;
            hist[4u * g + 2u] += v.z;
            hist[4u * g + 3u] += v.w;
        }
    }
    var total = 0.0;
    for (var b = 0u; b < BINS; b = b + 1u) {
        total += hist[b];
    }
    let lo = params.low_percentile * total;
    let hi = params.high_percentile * total;
    var below = 0.0;
    var weight = 0.0;
    var sum = 0.0;
    for (var b = 0u; b < BINS; b = b + 1u) {
        let n = hist[b];
        let kept = max(0.0, min(below + n, hi) - max(below, lo));
        sum += kept * bin_centre(b, params.min_stops, params.max_stops);
        weight += kept;
        below += n;
    }
    let mean = select(KEY_LOG2, sum / weight, weight > 0.0);
    let target_stops = KEY_LOG2 - mean + params.compensation;
    let last = textureLoad(t1, vec2<u32>(0u), 0).x;
    let speed = select(params.speed_down, params.speed_up, target_stops > last);
    let adapted = last + (target_stops - last) * (1.0 - exp(-speed * params.dt));
    return vec4<f32>(select(target_stops, adapted, params.history_valid && !is_nan_or_inf(last)), 0.0, 0.0, 1.0);
}

// Store (t0 = this frame's exposure): next frame's history.
@fragment
fn fs_store(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    return textureLoad(t0, vec2<u32>(0u), 0);
}

// The scale (t0 = the frame, t1 = this frame's exposure), leading the fused pass after it.
fn auto_exposed(pos: vec2<f32>) -> vec4<f32> {
    let c = sanitize(load0(vec2<i32>(pos)));
    let stops = load1(vec2<i32>(0)).x;
    // Sanitised again: a bright texel scaled up must stay within f16 where it is stored.
    return sanitize(vec4<f32>(c.rgb * exp2(stops), c.a));
}
