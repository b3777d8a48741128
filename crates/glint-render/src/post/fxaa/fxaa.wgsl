// FXAA on display-referred colour (t0), as the head of the fused pass that follows it.
// p0: relative edge threshold, absolute edge threshold, sub-pixel amount, search steps.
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

// sqrt of the luminance: close to the sRGB encoding (a perceptual scale, so one threshold means
// the same visible contrast in the dark and the bright) at a fraction of its cost.
fn fxaa_luma(c: vec4<f32>) -> f32 {
    return sqrt(clamp(luminance(c.rgb), 0.0, 1.0));
}

fn luma_at(p: vec2<i32>) -> f32 {
    return fxaa_luma(sanitize(load0(p)));
}

// Luma interpolated between texel centres (at +0.5) around `x`, clamp to edge.
fn luma_between(x: vec2<f32>) -> f32 {
    let g = x - 0.5;
    let i = vec2<i32>(floor(g));
    let f = g - floor(g);
    let a = mix(luma_at(i), luma_at(i + vec2<i32>(1, 0)), f.x);
    let b = mix(luma_at(i + vec2<i32>(0, 1)), luma_at(i + vec2<i32>(1, 1)), f.x);
    return mix(a, b, f.y);
}

// Pixels the search's step `i` moves (`Fxaa::step_length`).
fn search_step(i: u32) -> f32 {
    return select(select(select(select(8.0, 4.0, i <= 11u), 2.0, i <= 9u), 1.5, i == 5u), 1.0, i <= 4u);
}

fn fxaa_at(pos: vec2<f32>) -> vec4<f32> {
    let p = vec2<i32>(pos);
    let c = sanitize(load0(p));
    let m = fxaa_luma(c);
    let n = luma_at(p + vec2<i32>(0, -1));
    let s = luma_at(p + vec2<i32>(0, 1));
    let e = luma_at(p + vec2<i32>(1, 0));
    let w = luma_at(p + vec2<i32>(-1, 0));
    let lo = min(m, min(min(n, s), min(e, w)));
    let hi = max(m, max(max(n, s), max(e, w)));
    let range = hi - lo;
    if range < max(u.p[0].y, hi * u.p[0].x) {
        return c;
    }
    let nw = luma_at(p + vec2<i32>(-1, -1));
    let ne = luma_at(p + vec2<i32>(1, -1));
    let sw = luma_at(p + vec2<i32>(-1, 1));
    let se = luma_at(p + vec2<i32>(1, 1));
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
    let across = select(vec2<f32>(1.0, 0.0), vec2<f32>(0.0, 1.0), horizontal);
    let along = select(vec2<f32>(0.0, 1.0), vec2<f32>(1.0, 0.0), horizontal);
    let side = select(1.0, -1.0, toward_1);
    let start = pos + across * (0.5 * side);

    var d_neg = 0.0;
    var d_pos = 0.0;
    var end_neg = 0.0;
    var end_pos = 0.0;
    var done_neg = false;
    var done_pos = false;
    let steps = u32(u.p[0].w);
    for (var i = 0u; i < steps; i = i + 1u) {
        let step = search_step(i);
        let next_neg = d_neg + step;
        let next_pos = d_pos + step;
        let l_neg = luma_between(start - along * next_neg) - average;
        let l_pos = luma_between(start + along * next_pos) - average;
        d_neg = select(next_neg, d_neg, done_neg);
        d_pos = select(next_pos, d_pos, done_pos);
        end_neg = select(l_neg, end_neg, done_neg);
        end_pos = select(l_pos, end_pos, done_pos);
        done_neg = done_neg || abs(l_neg) >= gradient;
        done_pos = done_pos || abs(l_pos) >= gradient;
    }
    let nearer_neg = d_neg < d_pos;
    let nearest = min(d_neg, d_pos);
    // The pixel lies `nearest` from the nearer end of an edge `d_neg + d_pos` long: the edge
    // crosses it halfway at an end and not at all at the middle.
    let edge_offset = 0.5 - nearest / (d_neg + d_pos);
    // Only where the nearer end steps the other way from this pixel's side of the average is
    // this pixel on the edge's sloped side.
    let end = select(end_pos, end_neg, nearer_neg);
    let sloped = (end < 0.0) != (m < average);
    let around = (2.0 * (n + s + e + w) + nw + ne + sw + se) / 12.0;
    let speck = clamp(abs(around - m) / range, 0.0, 1.0);
    let smooth_speck = (3.0 - 2.0 * speck) * speck * speck;
    let offset = max(select(0.0, edge_offset, sloped), smooth_speck * smooth_speck * u.p[0].z);
    let other = sanitize(load0(p + vec2<i32>(across * side)));
    return vec4<f32>(mix(c.rgb, other.rgb, offset), c.a);
}
