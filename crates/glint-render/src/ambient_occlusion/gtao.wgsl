// Ground-truth-based ambient occlusion (Jimenez et al. 2016), over the depth prepass.
//
// For each pixel: the view-space point and its normal (rebuilt from the depth around it), then
// SLICES planes through the view vector, rotated per pixel in a 3 × 3 pattern; in each, the
// highest horizon on either side among STEPS depth samples out to the radius on screen, each
// sample's height faded out by its distance (the falloff); then the cosine-weighted visible arc
// between the two horizons, in closed form. The denoise pass averages each 3 × 3 block of the
// pattern, where the depths agree. glint_reference::ambient_occlusion is the same integral in f64.
//
// SLICES and STEPS are generated constants (structure, not uniforms).

struct Occlusion {
    // xy: the depth's size in texels, zw: the occlusion target's.
    sizes: vec4<f32>,
    // xy: tan of the half field of view × aspect, and tan of it; z: near, w: far (world units).
    view: vec4<f32>,
    // x: radius (world units), y: the falloff's width (world units), z: pixels per world unit at
    // distance 1, w: depth texels per occlusion texel (1 or 2).
    params: vec4<f32>,
    // xy: 1 / the depth's size, z: 1 / the falloff's width (multiplications where the samples
    // would divide).
    inverse: vec4<f32>,
}

@group(0) @binding(0) var<uniform> occlusion: Occlusion;
@group(0) @binding(1) var depth: texture_depth_2d;
// The search's result (denoise pass only): visibility, and the view distance it was found at.
@group(0) @binding(2) var raw: texture_2d<f32>;

const PI: f32 = 3.14159265358979;
const HALF_PI: f32 = 1.57079632679490;

@vertex
fn vs_fullscreen(@builtin(vertex_index) index: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

// Reverse-Z depth → distance along the view axis: near at 1, far at 0 (as Camera::projection).
fn view_distance(d: f32) -> f32 {
    let near = occlusion.view.z;
    let far = occlusion.view.w;
    return near * far / (near + d * (far - near));
}

// The view-space point (x right, y up, looking down −z) at depth texel `p`, and whether a
// surface is there (the cleared far plane and anything not finite are none).
fn view_point(p: vec2<i32>) -> vec4<f32> {
    let d = textureLoad(depth, p, 0);
    let z = view_distance(d);
    let surface = d > 0.0 && d <= 1.0 && z < 3.0e38;
    return vec4<f32>(point_at_distance(vec2<f32>(p), z), select(0.0, 1.0, surface));
}

// Of two neighbours' differences from the centre, the one nearer in depth (the same surface,
// where the other crosses an edge); one without a surface loses.
fn nearer(centre: vec3<f32>, a: vec4<f32>, b: vec4<f32>) -> vec3<f32> {
    let da = select(3.0e38, abs(a.z - centre.z), a.w > 0.0);
    let db = select(3.0e38, abs(b.z - centre.z), b.w > 0.0);
    return select(a.xyz - centre, centre - b.xyz, db < da);
}

// The point of the texel `step` from `p`; none (w = 0) off the frame.
fn neighbour(p: vec2<i32>, step: vec2<i32>) -> vec4<f32> {
    let q = p + step;
    let edge = vec2<i32>(occlusion.sizes.xy) - vec2<i32>(1);
    let inside = all(q >= vec2<i32>(0)) && all(q <= edge);
    let found = view_point(clamp(q, vec2<i32>(0), edge));
    return vec4<f32>(found.xyz, select(0.0, found.w, inside));
}

// The 3 × 3 pattern's index of a texel: each block of 3 × 3 holds every one once.
fn pattern(p: vec2<i32>) -> vec2<f32> {
    let x = u32(p.x) % 3u;
    let y = u32(p.y) % 3u;
    let i = x + 3u * y;
    // The slice rotation steps through the nine in order; the step offset in another order, so
    // the two do not repeat together.
    let j = (i * 4u + 2u) % 9u;
    return (vec2<f32>(f32(i), f32(j)) + 0.5) / 9.0;
}

// acos, to 7e-5 rad (Abramowitz and Stegun 4.4.45): a visibility off by about 1e-4, at a
// fraction of the built-in's cost on a software rasteriser. Clamped to [−1, 1].
fn arc(c: f32) -> f32 {
    let x = min(abs(c), 1.0);
    let a = sqrt(1.0 - x) * (1.5707288 + x * (-0.2121144 + x * (0.0742610 - 0.0187293 * x)));
    return select(a, PI - a, c < 0.0);
}

// The view-space point at texel position `pos` (texel centres at integers) of depth `d`.
fn point_at(pos: vec2<f32>, d: f32) -> vec3<f32> {
    return point_at_distance(pos, view_distance(d));
}

// The view-space point at texel position `pos` at distance `z` along the view axis.
fn point_at_distance(pos: vec2<f32>, z: f32) -> vec3<f32> {
    let uv = (pos + 0.5) * occlusion.inverse.xy;
    let ndc = vec2<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0);
    return vec3<f32>(ndc * occlusion.view.xy * z, -z);
}

// The surface point `along` texels from texel `p` along the slice's screen direction `omega`:
// the distance rounded so that the step lands on a whole column (or row, along the axis omega
// leans to), the depth between the two texels the line crosses there interpolated. Reverse-Z
// depth is affine on screen over a plane, so a plane's points come out on the plane and on the
// slice (rounding to the nearest texel would lift them off the slice, and a plane would occlude
// itself, most at grazing views). Where one of the two holds no surface, the nearer of the two
// to the line. w: whether there is a surface.
fn slice_point(p: vec2<i32>, walk: Walk, steps: f32) -> vec4<f32> {
    let edge = vec2<i32>(occlusion.sizes.xy) - vec2<i32>(1);
    let pos = vec2<f32>(p) + walk.stride * steps;
    let minor = select(pos.x, pos.y, walk.major_x);
    let below = floor(minor);
    let t = minor - below;
    let major = round(select(pos.y, pos.x, walk.major_x));
    let q0 = vec2<i32>(select(vec2<f32>(below, major), vec2<f32>(major, below), walk.major_x));
    let q1 = q0 + select(vec2<i32>(1, 0), vec2<i32>(0, 1), walk.major_x);
    let inside = all(q0 >= vec2<i32>(0)) && all(q1 <= edge);
    let d0 = textureLoad(depth, clamp(q0, vec2<i32>(0), edge), 0);
    let d1 = textureLoad(depth, clamp(q1, vec2<i32>(0), edge), 0);
    // Interpolated wherever both hold a surface: the depth buffer is taken as one surface
    // (GTAO's heightfield), and a gap test would fail grazing planes, whose rows step far.
    let same = d0 > 0.0 && d1 > 0.0;
    let d = select(select(d0, d1, t >= 0.5), mix(d0, d1, t), same);
    let surface = inside && d > 0.0 && d <= 1.0;
    return vec4<f32>(point_at(pos, d), select(0.0, 1.0, surface));
}

// A slice's walk on screen: one whole column (or row) a step along the axis it leans to.
struct Walk {
    // The screen direction scaled so that its leaning component is ±1.
    stride: vec2<f32>,
    // How many steps of the stride a distance in texels is.
    lean: f32,
    major_x: bool,
}

fn walk_along(omega: vec2<f32>) -> Walk {
    let lean = max(abs(omega.x), abs(omega.y));
    return Walk(omega / lean, lean, abs(omega.x) >= abs(omega.y));
}

// The horizon cosine the surface `steps` strides from `p` makes with the view vector `v` seen
// from `c`, faded toward the side's bound `low` by its distance; `low` where it is off the
// frame or on no surface.
fn sample_horizon(c: vec3<f32>, v: vec3<f32>, p: vec2<i32>, walk: Walk, steps: f32, low: f32) -> f32 {
    let found = slice_point(p, walk, steps);
    let delta = found.xyz - c;
    let len2 = dot(delta, delta);
    let inverse_len = inverseSqrt(max(len2, 1e-30));
    let cos_h = dot(delta, v) * inverse_len;
    let fade = clamp((occlusion.params.x - len2 * inverse_len) * occlusion.inverse.z, 0.0, 1.0);
    let weight = select(0.0, fade, found.w > 0.0 && len2 > 0.0);
    return mix(low, cos_h, weight);
}

@fragment
fn fs_search(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let scale = i32(occlusion.params.w);
    let size = vec2<i32>(occlusion.sizes.xy);
    let p = vec2<i32>(pos.xy) * scale;
    let centre = view_point(p);
    if centre.w == 0.0 {
        return vec4<f32>(1.0, 0.0, 0.0, 0.0);
    }
    let c = centre.xyz;
    let dx = nearer(c, neighbour(p, vec2<i32>(1, 0)), neighbour(p, vec2<i32>(-1, 0)));
    let dy = nearer(c, neighbour(p, vec2<i32>(0, -1)), neighbour(p, vec2<i32>(0, 1)));
    let v = normalize(-c);
    var n = cross(dx, dy);
    let n_len = length(n);
    n = select(v, n / max(n_len, 1e-30), n_len > 0.0);
    n = select(n, -n, dot(n, v) < 0.0);

    // The radius on screen, in depth texels; at most the frame's diagonal.
    let reach = min(occlusion.params.x * occlusion.params.z / -c.z, length(occlusion.sizes.xy));
    let noise = pattern(vec2<i32>(pos.xy));
    let side = cross(vec3<f32>(0.0, 1.0, 0.0), v);
    let around0 = select(vec3<f32>(1.0, 0.0, 0.0), normalize(side), length(side) > 1e-6);
    let around1 = cross(v, around0);
    var visibility = 0.0;
    for (var s = 0u; s < SLICES; s = s + 1u) {
        // Slices even in azimuth around v (not in screen angle: away from the image's centre
        // the two differ, and only the first weighs the hemisphere evenly). The slice plane
        // through v and u meets the image plane along `direction`; on screen y points down.
        let psi = (f32(s) + noise.x) * (PI / f32(SLICES));
        let u = around0 * cos(psi) + around1 * sin(psi);
        let line = cross(cross(v, u), vec3<f32>(0.0, 0.0, 1.0)).xy;
        let line_len = length(line);
        let flat = select(vec2<f32>(1.0, 0.0), line / line_len, line_len > 0.0);
        let direction = vec3<f32>(flat, 0.0);
        let omega = vec2<f32>(flat.x, -flat.y);
        let ortho = direction - dot(direction, v) * v;
        let axis = normalize(cross(ortho, v));
        let projected = n - axis * dot(n, axis);
        let projected_len = length(projected);
        let cos_n = clamp(dot(projected, v) / max(projected_len, 1e-30), -1.0, 1.0);
        let sign_n = select(-1.0, 1.0, dot(ortho, projected) >= 0.0);
        let n_angle = sign_n * arc(cos_n);
        let sin_n = sign_n * sqrt(max(1.0 - cos_n * cos_n, 0.0));
        // Below the tangent plane nothing occludes: each side starts at its bound,
        // cos(n ± π/2).
        let low0 = -sin_n;
        let low1 = sin_n;
        var horizon0 = low0;
        var horizon1 = low1;
        let ahead = walk_along(omega);
        let behind = Walk(-ahead.stride, ahead.lean, ahead.major_x);
        for (var k = 0u; k < STEPS; k = k + 1u) {
            let t = (f32(k) + noise.y) * (1.0 / f32(STEPS));
            // Denser near the point (t²), at least a texel further per step, on a whole column
            // or row.
            let along = max(t * t * reach, f32(k + 1u));
            let steps = max(round(along * ahead.lean), 1.0);
            horizon0 = max(horizon0, sample_horizon(c, v, p, ahead, steps, low0));
            horizon1 = max(horizon1, sample_horizon(c, v, p, behind, steps, low1));
        }
        let h0 = n_angle + max(-arc(horizon1) - n_angle, -HALF_PI);
        let h1 = n_angle + min(arc(horizon0) - n_angle, HALF_PI);
        let arc0 = cos_n + 2.0 * h0 * sin_n - cos(2.0 * h0 - n_angle);
        let arc1 = cos_n + 2.0 * h1 * sin_n - cos(2.0 * h1 - n_angle);
        visibility += projected_len * 0.25 * (arc0 + arc1);
    }
    // Not clamped to 1 yet: one slice's share is above 1 where the normal leans toward it and
    // below where it leans away, and only their mean over the rotations is the integral (a
    // clamp here would darken a plane seen at an angle).
    // With the view distance, which the denoise places its texels by.
    let result = clamp(visibility / f32(SLICES), 0.0, 4.0);
    return vec4<f32>(select(1.0, result, result == result), -c.z, 0.0, 0.0);
}

// The mean of the 3 × 3 block around each texel (one of each rotation), of the texels on this
// one's surface: within about 6° of its tangent plane (a crease or a silhouette keeps its two
// sides apart; a depth-ratio test would also part a plane seen at a grazing angle). The texels
// are placed by the distance the search stored with each, so this pass reads one texel each.
@fragment
fn fs_denoise(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let scale = occlusion.params.w;
    let p = vec2<i32>(pos.xy);
    let last = vec2<i32>(occlusion.sizes.zw) - vec2<i32>(1);
    var points: array<vec4<f32>, 9>;
    var values: array<f32, 9>;
    for (var k = 0; k < 9; k = k + 1) {
        let q = p + vec2<i32>(k % 3 - 1, k / 3 - 1);
        let inside = all(q >= vec2<i32>(0)) && all(q <= last);
        let texel = textureLoad(raw, clamp(q, vec2<i32>(0), last), 0);
        values[k] = texel.r;
        // Where the search looked: the depth texel at the top left of this one's block.
        let z = texel.g;
        points[k] = vec4<f32>(point_at_distance(vec2<f32>(q) * scale, z), select(0.0, 1.0, inside && z > 0.0));
    }
    let centre = points[4];
    if centre.w == 0.0 {
        return vec4<f32>(1.0);
    }
    let c = centre.xyz;
    let v = normalize(-c);
    let dx = nearer(c, points[5], points[3]);
    let dy = nearer(c, points[1], points[7]);
    var n = cross(dx, dy);
    let n_len = length(n);
    n = select(v, n / max(n_len, 1e-30), n_len > 0.0);
    var sum = 0.0;
    var weights = 0.0;
    for (var k = 0; k < 9; k = k + 1) {
        let delta = points[k].xyz - c;
        let on_plane = abs(dot(delta, n)) <= 0.1 * length(delta) + 1e-6 * abs(c.z);
        let w = select(0.0, 1.0, points[k].w > 0.0 && on_plane);
        sum += w * values[k];
        weights += w;
    }
    return vec4<f32>(clamp(sum / max(weights, 1.0), 0.0, 1.0));
}
