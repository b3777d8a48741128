// TAA's resolve and store. t0: this frame's colour (the lit pass jittered by the camera's lens
// shift), t1: the history (rgb: last frame's resolve, a: its inverse view depth, 0 for the
// background), t2: velocity (xy: motion in pixels since last frame, y down; z: inverse view
// depth). Colours are blended and clipped as c / (1 + luma) (Karis 2014), which keeps a bright
// outlier from ruling the mean the way the tonemapped truth would not let it, in YCoCg.

fn taa_weighted(c: vec3<f32>) -> vec3<f32> {
    return c / (1.0 + luminance(c));
}

// The inverse of `taa_weighted` (exact up to f16's largest value, whose weighted luma is
// 1 − 1.5e-5), kept within f16's range.
fn taa_unweighted(c: vec3<f32>) -> vec3<f32> {
    return min(c / max(1.0 - luminance(c), 1e-6), vec3<f32>(65504.0));
}

fn to_ycocg(c: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(
        dot(c, vec3<f32>(0.25, 0.5, 0.25)),
        dot(c, vec3<f32>(0.5, 0.0, -0.5)),
        dot(c, vec3<f32>(-0.25, 0.5, -0.25)),
    );
}

fn from_ycocg(c: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(c.x + c.y - c.z, c.x + c.z, c.x - c.y - c.z);
}

// The history's colour at texel coordinate `x` (centres at +0.5) through a Catmull-Rom filter,
// as five bilinear taps (the four corner taps' weights are small and dropped): sharper than one
// bilinear tap where the history moves by a fraction of a pixel, exact at a texel centre.
fn taa_history_at(x: vec2<f32>) -> vec3<f32> {
    let centre = floor(x - 0.5) + 0.5;
    let f = x - centre;
    let w0 = f * (-0.5 + f * (1.0 - 0.5 * f));
    let w1 = 1.0 + f * f * (-2.5 + 1.5 * f);
    let w2 = f * (0.5 + f * (2.0 - 1.5 * f));
    let w3 = f * f * (-0.5 + 0.5 * f);
    let w12 = w1 + w2;
    let t12 = centre + w2 / w12;
    let t0 = centre - 1.0;
    let t3 = centre + 2.0;
    let wa = w12.x * w0.y;
    let wb = w0.x * w12.y;
    let wc = w12.x * w12.y;
    let wd = w3.x * w12.y;
    let we = w12.x * w3.y;
    let sum = sample1(vec2<f32>(t12.x, t0.y)).rgb * wa
        + sample1(vec2<f32>(t0.x, t12.y)).rgb * wb
        + sample1(t12).rgb * wc
        + sample1(vec2<f32>(t3.x, t12.y)).rgb * wd
        + sample1(vec2<f32>(t12.x, t3.y)).rgb * we;
    return max(sum / (wa + wb + wc + wd + we), vec3<f32>(0.0));
}

// `h` moved toward `centre` until it lies in the box of half-extent `extent` about it.
fn clip_to_box(h: vec3<f32>, centre: vec3<f32>, extent: vec3<f32>) -> vec3<f32> {
    let d = h - centre;
    let reach = abs(d) / max(extent, vec3<f32>(1e-6));
    let most = max(reach.x, max(reach.y, reach.z));
    return select(h, centre + d / most, most > 1.0);
}

// Whether the history at texel coordinate `x` is of the surface this pixel follows: the nearest
// of the history's surfaces about `x` (the largest inverse depth of the seven texels two
// gathers reach) is that surface as last frame's camera saw it (`expected`, 0 for the
// background), within the tolerance. Nearest against nearest, because at an edge the jitter
// puts a pixel's own sample on one side one frame and on the other the next.
fn taa_same_surface(x: vec2<f32>, expected: f32, tolerance: f32) -> bool {
    let size = vec2<f32>(textureDimensions(t1));
    let a = textureGather(3, t1, linear_clamp, (x - 0.5) / size);
    let b = textureGather(3, t1, linear_clamp, (x + 0.5) / size);
    if expected <= 0.0 {
        return any(a <= vec4<f32>(0.0)) || any(b <= vec4<f32>(0.0));
    }
    return any(abs(a / expected - 1.0) <= vec4<f32>(tolerance)) || any(abs(b / expected - 1.0) <= vec4<f32>(tolerance));
}

@fragment
fn fs_resolve(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(pos.xy);
    let params = taa_params(0u);
    let current = sanitize(load0(p));
    if !params.history_valid {
        return current;
    }
    // The 3×3 neighbourhood's moments and box, weighted, in YCoCg; and the nearest surface
    // about the pixel, whose motion it follows (so an edge moves with the thing in front).
    var m1 = vec3<f32>(0.0);
    var m2 = vec3<f32>(0.0);
    var lo = vec3<f32>(1e30);
    var hi = vec3<f32>(-1e30);
    for (var dy = -1; dy <= 1; dy++) {
        for (var dx = -1; dx <= 1; dx++) {
            let c = to_ycocg(taa_weighted(sanitize(load0(p + vec2<i32>(dx, dy))).rgb));
            m1 += c;
            m2 += c * c;
            lo = min(lo, c);
            hi = max(hi, c);
        }
    }
    let motion = load2(p + nearest_surface(pos.xy));
    var moved = select(motion.xy, vec2<f32>(0.0), is_nan_or_inf(motion.x) || is_nan_or_inf(motion.y));
    let size = vec2<f32>(textureDimensions(t0));
    let ndc = vec2<f32>(pos.x / size.x * 2.0 - 1.0, 1.0 - pos.y / size.y * 2.0);
    if motion.z <= 0.0 {
        // The background writes no motion; where the camera turned, it moved all the same.
        let d = vec4<f32>(ndc * params.ray, -1.0, 0.0);
        let w = dot(params.background_w, d);
        let was = vec2<f32>(dot(params.background_x, d), dot(params.background_y, d)) / w;
        let at = vec2<f32>(was.x + 1.0, 1.0 - was.y) * 0.5 * size;
        if w > 1e-6 && all(abs(at) < vec2<f32>(1e6)) {
            moved = pos.xy - at;
        }
    }
    let previous = pos.xy - moved;
    if any(previous < vec2<f32>(0.0)) || any(previous > size) {
        return current;
    }
    // The followed surface's point in this frame's view space, and its inverse view depth as
    // last frame's camera saw it (a moving object's own motion in depth is left to the tolerance).
    var expected = 0.0;
    if motion.z > 0.0 {
        let depth = 1.0 / motion.z;
        let point = vec4<f32>(ndc * params.ray * depth, -depth, 1.0);
        expected = 1.0 / max(dot(params.previous_depth_row, point), 1e-6);
    }
    if !taa_same_surface(previous, expected, params.depth_tolerance) {
        return current;
    }
    let mean = m1 / 9.0;
    var centre = mean;
    var extent = sqrt(max(m2 / 9.0 - mean * mean, vec3<f32>(0.0)));
    if params.clip == 1u {
        centre = 0.5 * (lo + hi);
        extent = 0.5 * (hi - lo);
    }
    let history = clip_to_box(to_ycocg(taa_weighted(taa_history_at(previous))), centre, extent);
    let now = to_ycocg(taa_weighted(current.rgb));
    // This frame weighs more where the history is read between texels: each such read blurs a
    // little, and a history read so frame after frame would blur what moves.
    let between = fract(previous - 0.5);
    let off_centre = 4.0 * max(between.x * (1.0 - between.x), between.y * (1.0 - between.y));
    let weight = clamp(mix(params.blend, params.motion_blend, off_centre), 0.0, 1.0);
    let blended = mix(history, now, weight);
    return vec4<f32>(taa_unweighted(max(from_ycocg(blended), vec3<f32>(0.0))), current.a);
}


// The resolve with the inverse view depth of the nearest surface about the pixel (the seven
// texels `nearest_surface` reads), as next frame's history.
@fragment
fn fs_store(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let size = vec2<f32>(textureDimensions(t1));
    let a = textureGather(2, t1, linear_clamp, (pos.xy - 0.5) / size);
    let b = textureGather(2, t1, linear_clamp, (pos.xy + 0.5) / size);
    let nearest = max(max(max(a.x, a.y), max(a.z, a.w)), max(max(b.x, b.y), b.z));
    return vec4<f32>(load0(vec2<i32>(pos.xy)).rgb, max(nearest, 0.0));
}

// Where, about the pixel at `pixel` (its centre, in pixels), the velocity target holds the
// nearest surface (the largest inverse depth): of the pixel and its neighbours up, left, down,
// right and on the diagonal through it, the seven texels two gathers reach.
fn nearest_surface(pixel: vec2<f32>) -> vec2<i32> {
    let size = vec2<f32>(textureDimensions(t2));
    // Gathers at the pixel's top-left and bottom-right corners: x, y, z, w are the texels at
    // (−1, 0), (0, 0), (0, −1), (−1, −1), and (0, 1), (1, 1), (1, 0), (0, 0).
    let a = textureGather(2, t2, linear_clamp, (pixel - 0.5) / size);
    let b = textureGather(2, t2, linear_clamp, (pixel + 0.5) / size);
    var best = vec2<i32>(0);
    var z = a.y;
    let candidates = array<vec4<f32>, 6>(
        vec4<f32>(-1.0, 0.0, a.x, 0.0),
        vec4<f32>(0.0, -1.0, a.z, 0.0),
        vec4<f32>(-1.0, -1.0, a.w, 0.0),
        vec4<f32>(0.0, 1.0, b.x, 0.0),
        vec4<f32>(1.0, 1.0, b.y, 0.0),
        vec4<f32>(1.0, 0.0, b.z, 0.0),
    );
    for (var k = 0; k < 6; k++) {
        let c = candidates[k];
        if c.z > z {
            z = c.z;
            best = vec2<i32>(c.xy);
        }
    }
    return best;
}
