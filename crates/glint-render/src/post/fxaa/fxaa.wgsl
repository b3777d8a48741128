// FXAA on display-referred colour (t0), as the head of the fused pass that follows it.
//
// A pixel is an edge pixel where the luma range of it and its four neighbours exceeds both
// thresholds. The edge runs horizontally or vertically (whichever the second differences say
// is stronger); it lies between the pixel and the neighbour across it with the steeper step.
// From the point halfway to that neighbour, the search walks both ways along the edge until the
// luma there leaves the edge's average by a quarter of the step: those are the edge's ends.
// The nearer end says how far the true (sloped) edge crosses this pixel, and the pixel blends
// that far toward its neighbour; a pixel whose luma stands out from all eight neighbours (a
// speck, a thin wire) also blends by the sub-pixel amount. `cpu_fxaa` in glint-reference is
// the same, term for term, in f64.

// Luma: `fxaa_luma` (pixel.wgsl) worked out per load, or, where the fused pass before stored it
// in alpha (`stored`), read from there: four at once by a gather, the mean of two by one
// bilinear tap halfway between them (the hardware's weights are exact at one half). `stored` is
// a constant of each entry point, so each compiles to one path.
fn luma_at(p: vec2<i32>, stored: bool) -> f32 {
    if stored {
        return load0(p).a;
    }
    return fxaa_luma(load0(p));
}

// The mean luma of texel q and texel q + beside.
fn pair_luma(q: vec2<i32>, beside: vec2<i32>, stored: bool) -> f32 {
    if stored {
        return sample0(vec2<f32>(q) + 0.5 + 0.5 * vec2<f32>(beside)).a;
    }
    return 0.5 * (luma_at(q, false) + luma_at(q + beside, false));
}

// Pixels the search's step `i` moves (`Fxaa::step_length`): whole pixels, so each sample lies
// on a texel centre along the edge and halfway across it, where bilinear filtering is the mean
// of two texels.
fn search_step(i: u32) -> i32 {
    return select(select(select(8, 4, i <= 10u), 2, i <= 8u), 1, i <= 4u);
}

fn fxaa_at(pos: vec2<f32>) -> vec4<f32> {
    return fxaa(pos, false);
}

fn fxaa_at_stored_luma(pos: vec2<f32>) -> vec4<f32> {
    return fxaa(pos, true);
}

fn fxaa(pos: vec2<f32>, stored: bool) -> vec4<f32> {
    let params = fxaa_params(0u);
    let p = vec2<i32>(pos);
    let c = sanitize(load0(p));
    var m: f32;
    var n: f32;
    var s: f32;
    var e: f32;
    var w: f32;
    var nw: f32;
    var se: f32;
    if stored {
        // The 2×2 blocks up-left and down-right of this pixel: its 3×3 but for NE and SW.
        // Gather order: x (0, 1), y (1, 1), z (1, 0), w (0, 0) of the block.
        let size = vec2<f32>(textureDimensions(t0));
        let up_left = textureGather(3, t0, linear_clamp, (pos - 0.5) / size);
        let down_right = textureGather(3, t0, linear_clamp, (pos + 0.5) / size);
        nw = up_left.w;
        n = up_left.z;
        w = up_left.x;
        m = up_left.y;
        e = down_right.z;
        s = down_right.x;
        se = down_right.y;
    } else {
        m = luma_at(p, false);
        n = luma_at(p + vec2<i32>(0, -1), false);
        s = luma_at(p + vec2<i32>(0, 1), false);
        e = luma_at(p + vec2<i32>(1, 0), false);
        w = luma_at(p + vec2<i32>(-1, 0), false);
    }
    // Stored, the pass after sees an alpha of 1, not the luma.
    let alpha = select(c.a, 1.0, stored);
    let lo = min(m, min(min(n, s), min(e, w)));
    let hi = max(m, max(max(n, s), max(e, w)));
    let range = hi - lo;
    if range < max(params.edge_threshold_min, hi * params.edge_threshold) {
        return vec4<f32>(c.rgb, alpha);
    }
    if !stored {
        nw = luma_at(p + vec2<i32>(-1, -1), false);
        se = luma_at(p + vec2<i32>(1, 1), false);
    }
    let ne = luma_at(p + vec2<i32>(1, -1), stored);
    let sw = luma_at(p + vec2<i32>(-1, 1), stored);
    // Second differences across rows (a horizontal edge) and across columns (a vertical one).
    let across_rows = abs(nw - 2.0 * w + sw) + 2.0 * abs(n - 2.0 * m + s) + abs(ne - 2.0 * e + se);
    let across_cols = abs(nw - 2.0 * n + ne) + 2.0 * abs(w - 2.0 * m + e) + abs(sw - 2.0 * s + se);
    let horizontal = across_rows >= across_cols;
    let l1 = select(w, n, horizontal);
    let l2 = select(e, s, horizontal);
    let g1 = abs(l1 - m);
    let g2 = abs(l2 - m);
    let toward_1 = g1 >= g2;
    let gradient = 0.25 * max(g1, g2);
    let average = 0.5 * (m + select(l2, l1, toward_1));
    let across = select(vec2<i32>(1, 0), vec2<i32>(0, 1), horizontal);
    let along = select(vec2<i32>(0, 1), vec2<i32>(1, 0), horizontal);
    let side = select(1, -1, toward_1);
    // The search samples halfway between this row (or column) and the neighbour's across.
    let beside = across * side;

    var d_neg = 0;
    var d_pos = 0;
    var end_neg = 0.0;
    var end_pos = 0.0;
    var done_neg = false;
    var done_pos = false;
    let steps = params.search_steps;
    for (var i = 0u; i < steps; i = i + 1u) {
        let step = search_step(i);
        let next_neg = d_neg + step;
        let next_pos = d_pos + step;
        let q_neg = p - along * next_neg;
        let q_pos = p + along * next_pos;
        let l_neg = pair_luma(q_neg, beside, stored) - average;
        let l_pos = pair_luma(q_pos, beside, stored) - average;
        d_neg = select(next_neg, d_neg, done_neg);
        d_pos = select(next_pos, d_pos, done_pos);
        end_neg = select(l_neg, end_neg, done_neg);
        end_pos = select(l_pos, end_pos, done_pos);
        done_neg = done_neg || abs(l_neg) >= gradient;
        done_pos = done_pos || abs(l_pos) >= gradient;
        if done_neg && done_pos {
            break;
        }
    }
    let nearer_neg = d_neg < d_pos;
    let nearest = f32(min(d_neg, d_pos));
    // The pixel lies `nearest` from the nearer end of an edge `d_neg + d_pos` long: the edge
    // crosses it halfway at an end and not at all at the middle.
    let edge_offset = 0.5 - nearest / f32(d_neg + d_pos);
    // Only where the nearer end steps the other way from this pixel's side of the average is
    // this pixel on the edge's sloped side.
    let end = select(end_pos, end_neg, nearer_neg);
    let sloped = (end < 0.0) != (m < average);
    let around = (2.0 * (n + s + e + w) + nw + ne + sw + se) / 12.0;
    let speck = clamp(abs(around - m) / range, 0.0, 1.0);
    let smooth_speck = (3.0 - 2.0 * speck) * speck * speck;
    let offset = max(select(0.0, edge_offset, sloped), smooth_speck * smooth_speck * params.subpixel);
    let other = sanitize(load0(p + beside));
    return vec4<f32>(mix(c.rgb, other.rgb, offset), alpha);
}
