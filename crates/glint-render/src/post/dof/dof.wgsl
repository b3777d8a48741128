// Depth of field. fs_coc: colour + signed circle-of-confusion radius in pixels (negative in front
// of the focus plane) from the thin-lens model. fs_gather: scatter-as-gather over a disc of
// samples: a sample nearer than the pixel spreads by its own CoC (a blurred foreground covers what
// is behind it), a sample farther spreads by the pixel's CoC (a sharp object does not smear a
// halo onto the blurred background, and background cannot bleed over a sharp foreground).

fn linear_depth(d: f32, near: f32, far: f32) -> f32 {
    return near * far / (d * (far - near) + near);
}

// The signed CoC radius (px) of a reverse-Z depth value.
fn coc_of(depth: f32) -> f32 {
    let params = dof_params(0u);
    let d = linear_depth(depth, params.near, params.far);
    let r = params.max_radius;
    return clamp(params.coc_scale * (d - params.focus_distance) / d, -r, r);
}

@fragment
fn fs_coc(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(pos.xy);
    let c = sanitize(load0(p));
    return vec4<f32>(c.rgb, coc_of(load1(p).x));
}

// Tile size of the CoC max passes (pixels).
const TILE: i32 = 8;

// The largest |CoC| in each TILE × TILE tile of t0's alpha (the colour + CoC target).
@fragment
fn fs_tile_max(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let base = vec2<i32>(pos.xy) * TILE;
    var m = 0.0;
    for (var y = 0; y < TILE; y = y + 1) {
        for (var x = 0; x < TILE; x = x + 1) {
            m = max(m, abs(load0(base + vec2<i32>(x, y)).a));
        }
    }
    return vec4<f32>(m, 0.0, 0.0, 1.0);
}

// The same from t0's depth, where there is no CoC target: the CoC falls as the stored depth
// rises, so the largest |CoC| is at the tile's nearest or farthest depth, and two CoCs are
// worked out per tile, not one per pixel.
@fragment
fn fs_tile_max_depth(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let base = vec2<i32>(pos.xy) * TILE;
    var lo = 1.0;
    var hi = 0.0;
    for (var y = 0; y < TILE; y = y + 1) {
        for (var x = 0; x < TILE; x = x + 1) {
            let d = load0(base + vec2<i32>(x, y)).x;
            lo = min(lo, d);
            hi = max(hi, d);
        }
    }
    return vec4<f32>(max(abs(coc_of(lo)), abs(coc_of(hi))), 0.0, 0.0, 1.0);
}

// The largest tile value among a tile and its 8 neighbours: how far any CoC can reach here.
@fragment
fn fs_neighbour_max(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(pos.xy);
    var m = 0.0;
    for (var i = 0; i < 9; i = i + 1) {
        m = max(m, load0(p + vec2<i32>(i % 3 - 1, i / 3 - 1)).x);
    }
    return vec4<f32>(m, 0.0, 0.0, 1.0);
}

// Sample `i` of `n` on a disc of `radius`: a golden-angle spiral turned by `rotation`, rounded
// to whole pixels.
fn disc_offset(i: u32, n: u32, radius: f32, rotation: f32) -> vec2<i32> {
    let r = radius * sqrt((f32(i) + 0.5) / f32(n));
    let a = f32(i) * 2.39996323 + rotation;
    return vec2<i32>(round(vec2<f32>(cos(a), sin(a)) * r));
}

fn cover(coc: f32, r: f32) -> f32 {
    let c = abs(coc);
    return clamp(c - r + 0.5, 0.0, 1.0) / max(c * c, 0.25);
}

// The gather is drawn tile by tile (tiles.wgsl, TILE pixels): where no CoC of half a pixel or
// more reaches a tile, every sample offset rounds to the pixel itself and the gather returns
// the pixel's colour, so fs_in_focus copies it instead.
// A drawn tile spans DRAW_TILES × DRAW_TILES CoC tiles (fewer, larger quads cost the
// rasteriser less) and gathers if any of them does.
const DRAW_TILES: i32 = 4;

fn tile_is_costly(tile: vec2<i32>) -> bool {
    var m = 0.0;
    for (var i = 0; i < DRAW_TILES * DRAW_TILES; i = i + 1) {
        m = max(m, load1(tile * DRAW_TILES + vec2<i32>(i % DRAW_TILES, i / DRAW_TILES)).x);
    }
    return min(dof_params(0u).max_radius, m) >= 0.5;
}

// Two classes of tile (tiles.wgsl): the gather's, and the copy's.
fn tile_class(tile: vec2<i32>) -> u32 {
    return select(0u, 2u, tile_is_costly(tile));
}

@fragment
fn fs_in_focus(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    return vec4<f32>(load0(vec2<i32>(pos.xy)).rgb, 1.0);
}

// t1: neighbour-max CoC per tile. The samples spread over the
// largest CoC that can reach this pixel, so a small blur gets all its samples nearby.
@fragment
fn fs_gather(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(pos.xy);
    let centre = load0(p);
    let params = dof_params(0u);
    let radius = min(params.max_radius, load1(p / TILE).x);
    // A disc of radius r holds about πr² texels: more samples than that only repeat texels
    // (DepthOfField::samples_for_radius).
    let n = min(params.samples, max(4u, u32(ceil(3.1415927 * radius * radius))));
    var w = cover(centre.a, 0.0);
    var acc = centre.rgb * w;
    let rotation = f32(hash3(u32(p.x), u32(p.y), 7u) >> 8u) / 16777216.0 * 6.2831853;
    for (var i = 0u; i < n; i = i + 1u) {
        let o = disc_offset(i, n, radius, rotation);
        let s = load0(p + o);
        let dist = length(vec2<f32>(o));
        let cw = select(cover(centre.a, dist), cover(s.a, dist), s.a < centre.a);
        acc += s.rgb * cw;
        w += cw;
    }
    return vec4<f32>(acc / w, 1.0);
}

// ---- Half resolution (DepthOfField::half_resolution): downsample, gather at half size,
// composite at full size. CoC stays in full-resolution pixels in every target. ----

// Colour (t0) and CoC (from depth, t1) of a full-size pixel.
fn color_coc(p: vec2<i32>) -> vec4<f32> {
    return vec4<f32>(sanitize(load0(p)).rgb, coc_of(load1(p).x));
}

// Of a 2×2 block of full-size pixels the nearest sample (smallest signed CoC) decides: the
// samples within 1 px of its CoC are averaged, so a foreground edge keeps its own colour and
// CoC rather than a mix of near and far.
@fragment
fn fs_downsample(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let base = vec2<i32>(pos.xy) * 2;
    let s0 = color_coc(base);
    let s1 = color_coc(base + vec2<i32>(1, 0));
    let s2 = color_coc(base + vec2<i32>(0, 1));
    let s3 = color_coc(base + vec2<i32>(1, 1));
    let nearest = min(min(s0.a, s1.a), min(s2.a, s3.a));
    let k = vec4<f32>(
        select(0.0, 1.0, s0.a - nearest <= 1.0),
        select(0.0, 1.0, s1.a - nearest <= 1.0),
        select(0.0, 1.0, s2.a - nearest <= 1.0),
        select(0.0, 1.0, s3.a - nearest <= 1.0),
    );
    return (s0 * k.x + s1 * k.y + s2 * k.z + s3 * k.w) / (k.x + k.y + k.z + k.w);
}

// The gather of fs_gather on the half-size image (t0: half colour + CoC, t1: neighbour-max CoC
// per full-size tile), radii and distances in half-size pixels. Alpha: the share of the result
// that came from samples clearly in front of the pixel (a blurred foreground over it), which
// the composite needs where the pixel itself is sharp.
@fragment
fn fs_gather_half(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let q = vec2<i32>(pos.xy);
    let centre = load0(q);
    let coc = centre.a * 0.5;
    let params = dof_params(0u);
    let radius = min(params.max_radius, load1(q / (TILE / 2)).x) * 0.5;
    let n = min(params.samples, max(4u, u32(ceil(3.1415927 * radius * radius))));
    var w = cover(coc, 0.0);
    var acc = centre.rgb * w;
    var front = 0.0;
    let rotation = f32(hash3(u32(q.x), u32(q.y), 7u) >> 8u) / 16777216.0 * 6.2831853;
    for (var i = 0u; i < n; i = i + 1u) {
        let o = disc_offset(i, n, radius, rotation);
        let s = load0(q + o);
        let dist = length(vec2<f32>(o));
        let nearer = s.a < centre.a;
        let cw = select(cover(coc, dist), cover(s.a * 0.5, dist), nearer);
        acc += s.rgb * cw;
        w += cw;
        front += select(0.0, cw, s.a < centre.a - 1.0);
    }
    return vec4<f32>(acc / w, front / w);
}

@fragment
fn fs_in_focus_half(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    return vec4<f32>(load0(vec2<i32>(pos.xy)).rgb, 0.0);
}

// t0: full colour, t1: half blur (alpha: foreground share), t2: half colour + CoC, t3: depth. The
// blur is upsampled bilinearly with each half texel weighed down by how far its CoC is from
// this pixel's (no halo of a sharp foreground on the blurred background behind it), then mixed
// with the sharp pixel by the pixel's own CoC or the foreground over it, whichever is larger.
const FOREGROUND_GAIN: f32 = 8.0;

// The head of a fused pass (FusedHead).
fn dof_composite(pos: vec2<f32>) -> vec4<f32> {
    let p = vec2<i32>(pos);
    let full = vec4<f32>(sanitize(load0(p)).rgb, coc_of(load3(p).x));
    let x = pos * 0.5 - 0.5;
    let i = vec2<i32>(floor(x));
    let f = x - floor(x);
    // The four half texels' CoCs in one gather of t2's alpha, at the corner they share (the
    // gather returns texel values, no filtering, so this is exactly four loads' worth).
    // Gather order: x (0, 1), y (1, 1), z (1, 0), w (0, 0) of the 2×2 block.
    let cocs = textureGather(3, t2, linear_clamp, vec2<f32>(i + 1) / vec2<f32>(textureDimensions(t2)));
    let k = vec4<f32>(1.0) / (vec4<f32>(1.0) + abs(cocs - full.a));
    // The four texels' weights (bilinear × CoC) in two hardware taps, one per row: a tap
    // between two texels at the offset b / (a + b) is their mean weighted a, b (to the filter's
    // sub-texel precision: 1/256 of a texel on lavapipe), and the two rows then mix by their
    // weights' sums. t1 is the half gather's output, finite everywhere: safe to filter.
    let top = vec2<f32>((1.0 - f.x) * k.w, f.x * k.z);
    let bottom = vec2<f32>((1.0 - f.x) * k.x, f.x * k.y);
    let at = vec2<f32>(i) + 0.5;
    let tap_top = sample1(vec2<f32>(at.x + top.y / (top.x + top.y), at.y));
    let tap_bottom = sample1(vec2<f32>(at.x + bottom.y / (bottom.x + bottom.y), at.y + 1.0));
    let rows = vec2<f32>((1.0 - f.y) * (top.x + top.y), f.y * (bottom.x + bottom.y));
    let blur = (tap_top * rows.x + tap_bottom * rows.y) / max(rows.x + rows.y, 1e-6);
    // The foreground share is a fraction of the gathered weight, where the sharp centre weighs
    // most: a share of 1/8 already means the blurred foreground is visible over the pixel.
    let t = max(smoothstep(0.5, 2.0, abs(full.a)), saturate(blur.a * FOREGROUND_GAIN));
    return vec4<f32>(mix(full.rgb, blur.rgb, t), 1.0);
}
