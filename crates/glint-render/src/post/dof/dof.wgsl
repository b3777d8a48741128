// Depth of field. fs_coc: colour + signed circle-of-confusion radius in pixels (negative in front
// of the focus plane) from the thin-lens model. fs_gather: scatter-as-gather over a disc of
// samples: a sample nearer than the pixel spreads by its own CoC (a blurred foreground covers what
// is behind it), a sample farther spreads by the pixel's CoC (a sharp object does not smear a
// halo onto the blurred background, and background cannot bleed over a sharp foreground).

fn linear_depth(d: f32, near: f32, far: f32) -> f32 {
    return near * far / (d * (far - near) + near);
}

// p0: near, far, focus distance, CoC radius scale (px); p1.x: max radius (px).
@fragment
fn fs_coc(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(pos.xy);
    let c = sanitize(load0(p));
    let d = linear_depth(load1(p).x, u.p[0].x, u.p[0].y);
    let coc = clamp(u.p[0].w * (d - u.p[0].z) / d, -u.p[1].x, u.p[1].x);
    return vec4<f32>(c.rgb, coc);
}

// Tile size of the CoC max passes (pixels).
const TILE: i32 = 8;

// The largest |CoC| in each TILE × TILE tile of t0's alpha.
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
    return min(u.p[0].x, m) >= 0.5;
}

@fragment
fn fs_in_focus(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    return vec4<f32>(load0(vec2<i32>(pos.xy)).rgb, 1.0);
}

// p0: max radius (px), sample count. t1: neighbour-max CoC per tile. The samples spread over the
// largest CoC that can reach this pixel, so a small blur gets all its samples nearby.
@fragment
fn fs_gather(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(pos.xy);
    let centre = load0(p);
    let radius = min(u.p[0].x, load1(p / TILE).x);
    // A disc of radius r holds about πr² texels: more samples than that only repeat texels
    // (DepthOfField::samples_for_radius).
    let n = min(u32(u.p[0].y), max(4u, u32(ceil(3.1415927 * radius * radius))));
    var w = cover(centre.a, 0.0);
    var acc = centre.rgb * w;
    let rotation = f32(hash3(u32(p.x), u32(p.y), 7u) >> 8u) / 16777216.0 * 6.2831853;
    for (var i = 0u; i < n; i = i + 1u) {
        let r = radius * sqrt((f32(i) + 0.5) / f32(n));
        let a = f32(i) * 2.39996323 + rotation;
        let o = vec2<i32>(round(vec2<f32>(cos(a), sin(a)) * r));
        let s = load0(p + o);
        let dist = length(vec2<f32>(o));
        let cw = select(cover(centre.a, dist), cover(s.a, dist), s.a < centre.a);
        acc += s.rgb * cw;
        w += cw;
    }
    return vec4<f32>(acc / w, 1.0);
}
