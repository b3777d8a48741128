// The shadow filter of the lit pass's shadowed variants (appended to them): one of three,
// chosen by the frame's shadow settings (`ShadowFilter`). `shadow_filter(x, origin, size,
// depth, px)` is how much of a light reaches a receiver at `depth` looked up at `x` (in texels of
// the square whose first texel is `origin` and whose side is `size`), `px` its pixel. Written out
// tap by tap: straight-line code, no arrays to index.

//#if SHADOW_HARD
fn shadow_filter(x: vec2<f32>, origin: vec2<i32>, size: f32, depth: f32, px: vec2<f32>) -> f32 {
    return shadow_compare(x, origin, size, depth);
}
//#endif

//#if SHADOW_PCF
// Nine bilinear comparisons one texel apart are the 4×4 texels they cover, with column weights
// (1 − f, 1, 1, f), rows the same, over 9. Each pair of columns is one bilinear tap: (1 − f, 1)
// is weight 2 − f at 1/(2 − f) past the first texel's centre, (1, f) weight 1 + f at f/(1 + f);
// so four hardware taps. The block is clamped once, inside the square, and no tap leaves it.
fn shadow_filter(x: vec2<f32>, origin: vec2<i32>, size: f32, depth: f32, px: vec2<f32>) -> f32 {
    let t = x - 0.5;
    let f = t - floor(t);
    let corner = clamp(floor(t) - 1.0, vec2<f32>(0.0), vec2<f32>(size - 4.0)) + vec2<f32>(origin);
    let near = corner + 0.5 + 1.0 / (2.0 - f);
    let far = corner + 2.5 + f / (1.0 + f);
    let wn = 2.0 - f;
    let wf = 1.0 + f;
    var lit = wn.x * wn.y * shadow_bilinear(near, depth);
    lit += wf.x * wn.y * shadow_bilinear(vec2<f32>(far.x, near.y), depth);
    lit += wn.x * wf.y * shadow_bilinear(vec2<f32>(near.x, far.y), depth);
    lit += wf.x * wf.y * shadow_bilinear(far, depth);
    return lit / 9.0;
}
//#endif

//#if SHADOW_POISSON
// 16 points of a Poisson disc of radius 1.5 texels, turned per pixel by a hash of its position
// (not of the frame, so frames stay deterministic).
fn shadow_filter(x: vec2<f32>, origin: vec2<i32>, size: f32, depth: f32, px: vec2<f32>) -> f32 {
    let h = (u32(px.x) * 73856093u) ^ (u32(px.y) * 19349663u);
    let a = f32(h & 1023u) * (6.2831853 / 1024.0);
    let r = 1.5 * vec2<f32>(cos(a), sin(a));
    var lit = 0.0;
    lit += shadow_compare(x + vec2<f32>(-0.942 * r.x - -0.399 * r.y, -0.942 * r.y + -0.399 * r.x), origin, size, depth);
    lit += shadow_compare(x + vec2<f32>(0.946 * r.x - -0.769 * r.y, 0.946 * r.y + -0.769 * r.x), origin, size, depth);
    lit += shadow_compare(x + vec2<f32>(-0.094 * r.x - -0.929 * r.y, -0.094 * r.y + -0.929 * r.x), origin, size, depth);
    lit += shadow_compare(x + vec2<f32>(0.345 * r.x - 0.294 * r.y, 0.345 * r.y + 0.294 * r.x), origin, size, depth);
    lit += shadow_compare(x + vec2<f32>(-0.916 * r.x - 0.458 * r.y, -0.916 * r.y + 0.458 * r.x), origin, size, depth);
    lit += shadow_compare(x + vec2<f32>(-0.815 * r.x - -0.879 * r.y, -0.815 * r.y + -0.879 * r.x), origin, size, depth);
    lit += shadow_compare(x + vec2<f32>(-0.383 * r.x - 0.277 * r.y, -0.383 * r.y + 0.277 * r.x), origin, size, depth);
    lit += shadow_compare(x + vec2<f32>(0.975 * r.x - 0.756 * r.y, 0.975 * r.y + 0.756 * r.x), origin, size, depth);
    lit += shadow_compare(x + vec2<f32>(0.443 * r.x - -0.975 * r.y, 0.443 * r.y + -0.975 * r.x), origin, size, depth);
    lit += shadow_compare(x + vec2<f32>(0.537 * r.x - -0.474 * r.y, 0.537 * r.y + -0.474 * r.x), origin, size, depth);
    lit += shadow_compare(x + vec2<f32>(-0.265 * r.x - -0.419 * r.y, -0.265 * r.y + -0.419 * r.x), origin, size, depth);
    lit += shadow_compare(x + vec2<f32>(0.792 * r.x - 0.191 * r.y, 0.792 * r.y + 0.191 * r.x), origin, size, depth);
    lit += shadow_compare(x + vec2<f32>(-0.242 * r.x - 0.997 * r.y, -0.242 * r.y + 0.997 * r.x), origin, size, depth);
    lit += shadow_compare(x + vec2<f32>(-0.814 * r.x - 0.914 * r.y, -0.814 * r.y + 0.914 * r.x), origin, size, depth);
    lit += shadow_compare(x + vec2<f32>(0.2 * r.x - 0.786 * r.y, 0.2 * r.y + 0.786 * r.x), origin, size, depth);
    lit += shadow_compare(x + vec2<f32>(0.144 * r.x - -0.141 * r.y, 0.144 * r.y + -0.141 * r.x), origin, size, depth);
    return lit / 16.0;
}
//#endif
