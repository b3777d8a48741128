// Resolves the lit pass's multisampled targets, one pixel at a time.
//
// Colour: the samples weighted by 1 / (1 + max(r, g, b)) (Karis). A plain average lets one
// sample of a bright highlight, far past 1 in HDR, outweigh the others, so the tonemapped edge
// stays as bright (and as aliased) as without MSAA; the weights average the samples roughly as
// they will look after a tonemap, which is what the eye sees of the pixel. A pixel whose samples
// are equal (all but edge pixels) resolves to exactly that colour.
//
// Depth and velocity (only where an effect reads them): those of the sample nearest the camera
// (the greatest reverse-Z depth). Averaging would make depths and motions of no surface at all,
// halfway between a near edge and the far background; the nearest sample keeps the foreground's,
// so depth of field and motion blur treat an edge pixel as part of the surface in front, as they
// do without MSAA.

// `SAMPLES`, the sample count, is prepended by the Rust side: the loops have constant bounds.

@group(0) @binding(0) var color_ms: texture_multisampled_2d<f32>;
@group(0) @binding(1) var depth_ms: texture_depth_multisampled_2d;
@group(0) @binding(2) var velocity_ms: texture_multisampled_2d<f32>;

@vertex
fn vs_fullscreen(@builtin(vertex_index) index: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

fn resolved_color(p: vec2<i32>) -> vec4<f32> {
    var sum = vec4<f32>(0.0);
    var weights = 0.0;
    for (var s = 0u; s < SAMPLES; s = s + 1u) {
        let c = textureLoad(color_ms, p, s);
        // The lit pass writes finite colours in [0, 65504].
        let w = 1.0 / (1.0 + max(c.r, max(c.g, c.b)));
        sum += c * w;
        weights += w;
    }
    return sum / weights;
}

// The sample of pixel `p` nearest the camera (the first of equals), and its depth.
fn nearest(p: vec2<i32>) -> vec2<f32> {
    var best = 0u;
    var depth = textureLoad(depth_ms, p, 0);
    for (var s = 1u; s < SAMPLES; s = s + 1u) {
        let d = textureLoad(depth_ms, p, s);
        best = select(best, s, d > depth);
        depth = max(depth, d);
    }
    return vec2<f32>(f32(best), depth);
}

@fragment
fn fs_color(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    return resolved_color(vec2<i32>(pos.xy));
}

struct ColorDepth {
    @location(0) color: vec4<f32>,
    @builtin(frag_depth) depth: f32,
}

@fragment
fn fs_color_depth(@builtin(position) pos: vec4<f32>) -> ColorDepth {
    let p = vec2<i32>(pos.xy);
    return ColorDepth(resolved_color(p), nearest(p).y);
}

struct ColorVelocity {
    @location(0) color: vec4<f32>,
    @location(1) velocity: vec4<f32>,
}

@fragment
fn fs_color_velocity(@builtin(position) pos: vec4<f32>) -> ColorVelocity {
    let p = vec2<i32>(pos.xy);
    let v = textureLoad(velocity_ms, p, u32(nearest(p).x));
    return ColorVelocity(resolved_color(p), v);
}

struct ColorDepthVelocity {
    @location(0) color: vec4<f32>,
    @location(1) velocity: vec4<f32>,
    @builtin(frag_depth) depth: f32,
}

@fragment
fn fs_color_depth_velocity(@builtin(position) pos: vec4<f32>) -> ColorDepthVelocity {
    let p = vec2<i32>(pos.xy);
    let n = nearest(p);
    let v = textureLoad(velocity_ms, p, u32(n.x));
    return ColorDepthVelocity(resolved_color(p), v, n.y);
}
