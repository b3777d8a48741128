// SMAA 1× in four passes (mod.rs). `smaa` in glint-reference is the same, term for term, in f64.
//
// Edges (t0 = colour): a pixel has an edge at its left (top) side where its luma and its left
// (top) neighbour's differ by the threshold or more, unless a step next to it is more than
// `local_contrast` times as strong (local contrast adaptation: of a double edge only the
// stronger counts).
//
// Weights (t0 = edges, t1 = edge tiles): from a pixel with an edge at its top, walk left and right along the
// edge until it ends or an edge crosses it. At each end the crossing edge says where the
// aliased step goes: into the pixel's own row (the line there is half a pixel on this side),
// into the row across (half a pixel on that side), or nowhere (on the edge). The reconstructed
// line joins the two ends' heights, through the middle of the run at height 0 where both ends
// step (Z and U shapes), straight to the other end where only one does (L). The area between
// the line and the edge over this pixel, on each side, is how much colour crosses the edge
// each way. The same with columns for an edge at the pixel's left.
//
// Blend (t0 = colour, t1 = weights): each pixel mixes in its two neighbours along the axis
// whose edges weigh more, by the weights of the edges between them.

// The lumas the edges need: this pixel's, its left and top neighbours', their left and top
// neighbours', and its right and bottom neighbours'. Stored in alpha, four gathers of 2×2 blocks
// fetch them (gather order: x (0, 1), y (1, 1), z (1, 0), w (0, 0) of the block).
struct Lumas {
    here: f32,
    left: f32,
    top: f32,
    right: f32,
    bottom: f32,
    left_left: f32,
    top_top: f32,
}

fn lumas(pos: vec2<f32>, stored: bool) -> Lumas {
    if stored {
        let size = vec2<f32>(textureDimensions(t0));
        let up_left = textureGather(3, t0, linear_clamp, (pos - 0.5) / size);
        let down_right = textureGather(3, t0, linear_clamp, (pos + 0.5) / size);
        let left = textureGather(3, t0, linear_clamp, (pos - vec2<f32>(1.5, 0.5)) / size);
        let top = textureGather(3, t0, linear_clamp, (pos - vec2<f32>(0.5, 1.5)) / size);
        return Lumas(up_left.y, up_left.x, up_left.z, down_right.z, down_right.x, left.x, top.z);
    }
    let p = vec2<i32>(pos);
    return Lumas(
        fxaa_luma(load0(p)),
        fxaa_luma(load0(p + vec2<i32>(-1, 0))),
        fxaa_luma(load0(p + vec2<i32>(0, -1))),
        fxaa_luma(load0(p + vec2<i32>(1, 0))),
        fxaa_luma(load0(p + vec2<i32>(0, 1))),
        fxaa_luma(load0(p + vec2<i32>(-2, 0))),
        fxaa_luma(load0(p + vec2<i32>(0, -2))),
    );
}

fn edges_at(pos: vec2<f32>, stored: bool) -> vec4<f32> {
    let params = smaa_params(0u);
    let l = lumas(pos, stored);
    let delta = abs(vec2<f32>(l.here - l.left, l.here - l.top));
    // Steps beside the two: this pixel's right and bottom, the left neighbour's left, the top
    // neighbour's top.
    let beside = max(
        max(abs(l.here - l.right), abs(l.here - l.bottom)),
        max(abs(l.left - l.left_left), abs(l.top - l.top_top)),
    );
    let strongest = max(max(delta.x, delta.y), beside);
    let edge = delta >= vec2<f32>(params.threshold) & delta * params.local_contrast >= vec2<f32>(strongest);
    return vec4<f32>(select(vec2<f32>(0.0), vec2<f32>(1.0), edge), 0.0, 0.0);
}

@fragment
fn fs_edges(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    return edges_at(pos.xy, false);
}

@fragment
fn fs_edges_stored_luma(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    return edges_at(pos.xy, true);
}

// Edge tiles (t0 = edges): 1 where a pixel of the tile has an edge. One bilinear tap at the
// centre of each 2×2 block is the mean of its four flags, non-zero where any is set.
@fragment
fn fs_edge_tiles(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let t = i32(smaa_params(0u).tile_size);
    let base = vec2<i32>(pos.xy) * t;
    var any = 0.0;
    for (var y = 0; y < t; y = y + 2) {
        for (var x = 0; x < t; x = x + 2) {
            let e = sample0(vec2<f32>(base + vec2<i32>(x, y)) + 1.0);
            any = max(any, e.r + e.g);
        }
    }
    return vec4<f32>(select(0.0, 1.0, any > 0.0), 0.0, 0.0, 0.0);
}

// The weights pass is drawn tile by tile (tiles.wgsl): tiles without an edge take the cheap
// entry, which writes the zero weights every pixel of theirs would get.
fn tile_class(tile: vec2<i32>) -> u32 {
    return select(0u, 2u, load1(tile).x > 0.5);
}

@fragment
fn fs_no_weights(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    return vec4<f32>(0.0);
}

fn inside(q: vec2<i32>) -> bool {
    return all(q >= vec2<i32>(0)) && all(q < vec2<i32>(textureDimensions(t0)));
}

// The edge flags at q as (along, crossing): for a run along rows (`rows`) the top flag and the
// left flag, for a run along columns the left flag and the top flag. Outside the image: none.
fn flags(q: vec2<i32>, rows: bool) -> vec2<bool> {
    let e = load0(q).xy > vec2<f32>(0.5);
    let f = select(e.xy, e.yx, rows);
    return f & vec2<bool>(inside(q));
}

// The height of the reconstructed line at an end: -1/2 where the step goes into the pixel's
// own side of the edge, +1/2 where it goes across, 0 where it goes both ways or neither.
fn end_height(own: bool, across: bool) -> f32 {
    return select(0.0, 0.5, across && !own) - select(0.0, 0.5, own && !across);
}

// Walks from p toward -along over pixels with the edge (`n` points across it, from the row or
// column across to p's): returns the distance to the run's last pixel that way and the height
// of the line at that end.
fn search_back(p: vec2<i32>, along: vec2<i32>, n: vec2<i32>, rows: bool, steps: u32) -> vec2<f32> {
    var d = 0u;
    var h = 0.0;
    for (var i = 0u; i <= steps; i = i + 1u) {
        let q = p - along * i32(i);
        let own = flags(q, rows);
        if !own.x {
            break;
        }
        d = i;
        // Crossing edges at q's back side: in p's row (or column) and in the one across.
        let across = flags(q - n, rows).y;
        if own.y || across {
            h = end_height(own.y, across);
            break;
        }
    }
    return vec2<f32>(f32(d), h);
}

// The same toward +along: the crossing edges at q's far side are stored at q + along.
fn search_forward(p: vec2<i32>, along: vec2<i32>, n: vec2<i32>, rows: bool, steps: u32) -> vec2<f32> {
    var d = 0u;
    var h = 0.0;
    for (var i = 0u; i <= steps; i = i + 1u) {
        let q = p + along * i32(i);
        d = i;
        let next = flags(q + along, rows);
        let across = flags(q + along - n, rows).y;
        if next.y || across {
            h = end_height(next.y, across);
            break;
        }
        if !next.x {
            break;
        }
    }
    return vec2<f32>(f32(d), h);
}

// E[max(h + u, 0)] for u uniform in [-s, s] (s > 0), and an antiderivative in h, without
// branches (a branch costs its body on lavapipe whether taken or not): c is h + s clamped to
// the interval where the expectation is a parabola; past it the line is certainly above 0.
fn expected_pos(h: f32, s: f32) -> f32 {
    let c = clamp(h + s, 0.0, 2.0 * s);
    return c * c / (4.0 * s) + max(h - s, 0.0);
}

fn expected_pos_integral(h: f32, s: f32) -> f32 {
    let c = clamp(h + s, 0.0, 2.0 * s);
    let m = max(h, s);
    return c * c * c / (12.0 * s) + 0.5 * (m * m - s * s);
}

// (∫ E max(h, 0), ∫ E max(-h, 0)) over a segment of width w along which the line's height runs
// linearly from a to b, uncertain by ±s.
fn expected_areas(a: f32, b: f32, w: f32, s: f32) -> vec2<f32> {
    let m = 0.5 * (a + b);
    let flat = vec2<f32>(expected_pos(m, s), expected_pos(-m, s));
    let pos = (expected_pos_integral(b, s) - expected_pos_integral(a, s)) / (b - a);
    let neg = (expected_pos_integral(-b, s) - expected_pos_integral(-a, s)) / (a - b);
    return select(vec2<f32>(pos, neg), flat, abs(b - a) < 1e-4) * w;
}

// The line's height at t along a run of length `len` with end heights h0 and h1.
fn line_height(t: f32, h0: f32, h1: f32, len: f32) -> f32 {
    if h0 != 0.0 && h1 != 0.0 {
        let mid = 0.5 * len;
        return select(h1 * (t - mid) / mid, h0 * (mid - t) / mid, t <= mid);
    }
    return mix(h0, h1, t / len);
}

// How far (±) the true line may lie from the reconstructed one: half a pixel where nothing pins
// its height (a flat run, the apex of a U), half a pixel over the run's length where its steps
// pin it (Z, L: each step is known to half a pixel along the edge).
fn uncertainty(h0: f32, h1: f32, len: f32) -> f32 {
    return select(0.5 / len, 0.5, h0 == h1);
}

// The expected areas over the pixel [d0, d0 + 1] of a run of length len: (across takes from
// own, own takes from across).
fn pixel_areas(d0: f32, h0: f32, h1: f32, len: f32) -> vec2<f32> {
    let a = d0;
    let b = d0 + 1.0;
    let mid = 0.5 * len;
    let s = uncertainty(h0, h1, len);
    let ha = line_height(a, h0, h1, len);
    let hb = line_height(b, h0, h1, len);
    // A line that bends at the middle of the run is two segments over the pixel there.
    if h0 != 0.0 && h1 != 0.0 && a < mid && mid < b {
        return expected_areas(ha, 0.0, mid - a, s) + expected_areas(0.0, hb, b - mid, s);
    }
    return expected_areas(ha, hb, 1.0, s);
}

// The weights of the edge along `along` at p's side facing -n: (own from across, across from
// own).
fn edge_weights(p: vec2<i32>, along: vec2<i32>, n: vec2<i32>, rows: bool, steps: u32) -> vec2<f32> {
    let back = search_back(p, along, n, rows, steps);
    let forward = search_forward(p, along, n, rows, steps);
    return pixel_areas(back.x, back.y, forward.y, back.x + forward.x + 1.0).yx;
}

@fragment
fn fs_weights(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let params = smaa_params(0u);
    let p = vec2<i32>(pos.xy);
    let e = load0(p).xy > vec2<f32>(0.5);
    var w = vec4<f32>(0.0);
    if e.y {
        w = vec4<f32>(edge_weights(p, vec2<i32>(1, 0), vec2<i32>(0, 1), true, params.search_steps), w.zw);
    }
    if e.x {
        w = vec4<f32>(w.xy, edge_weights(p, vec2<i32>(0, 1), vec2<i32>(1, 0), false, params.search_steps));
    }
    return w;
}

fn smaa_blend(pos: vec2<f32>) -> vec4<f32> {
    return blend_at(pos, false);
}

fn smaa_blend_stored_luma(pos: vec2<f32>) -> vec4<f32> {
    return blend_at(pos, true);
}

fn blend_at(pos: vec2<f32>, stored: bool) -> vec4<f32> {
    let p = vec2<i32>(pos);
    let c = sanitize(load0(p));
    let here = load1(p);
    let from_top = here.x;
    let from_left = here.z;
    let from_bottom = load1(p + vec2<i32>(0, 1)).y;
    let from_right = load1(p + vec2<i32>(1, 0)).w;
    // One axis only, the one whose edges weigh more: a step of a staircase is an edge across
    // the staircase's run too, and blending both would count its area twice (SMAA's rule).
    let rows = max(from_top, from_bottom) >= max(from_left, from_right);
    let w_neg = select(from_left, from_top, rows);
    let w_pos = select(from_right, from_bottom, rows);
    let step = select(vec2<i32>(1, 0), vec2<i32>(0, 1), rows);
    // Weights from both sides can add past 1 on a one-pixel-wide line: then they share it.
    let k = 1.0 / max(w_neg + w_pos, 1.0);
    let mixed = c.rgb
        + k * (w_neg * (sanitize(load0(p - step)).rgb - c.rgb)
        + w_pos * (sanitize(load0(p + step)).rgb - c.rgb));
    // Stored, the pass after sees an alpha of 1, not the luma.
    return vec4<f32>(mixed, select(c.a, 1.0, stored));
}
