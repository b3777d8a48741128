// Resolves the lit pass's multisampled depth and velocity for the effects that read them: each
// pixel takes both from its sample nearest the camera (the greatest reverse-Z depth). Averaging
// would make depths and motions that belong to no surface at all (halfway between a near edge
// and the far background); the nearest sample keeps the foreground's, so depth of field and
// motion blur treat an edge pixel as part of the surface in front, as they do without MSAA.
// The colour is resolved by the lit pass itself (the average of the samples).

@group(0) @binding(0) var depth_ms: texture_depth_multisampled_2d;
@group(0) @binding(1) var velocity_ms: texture_multisampled_2d<f32>;

@vertex
fn vs_fullscreen(@builtin(vertex_index) index: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

// The sample of pixel `p` nearest the camera, and its depth (the first of equals).
fn nearest(p: vec2<i32>) -> vec2<f32> {
    var best = 0u;
    var depth = textureLoad(depth_ms, p, 0);
    for (var s = 1u; s < textureNumSamples(depth_ms); s = s + 1u) {
        let d = textureLoad(depth_ms, p, s);
        best = select(best, s, d > depth);
        depth = max(depth, d);
    }
    return vec2<f32>(f32(best), depth);
}

@fragment
fn fs_depth(@builtin(position) pos: vec4<f32>) -> @builtin(frag_depth) f32 {
    return nearest(vec2<i32>(pos.xy)).y;
}

struct DepthAndVelocity {
    @builtin(frag_depth) depth: f32,
    @location(0) velocity: vec2<f32>,
}

@fragment
fn fs_depth_velocity(@builtin(position) pos: vec4<f32>) -> DepthAndVelocity {
    let p = vec2<i32>(pos.xy);
    let n = nearest(p);
    return DepthAndVelocity(n.y, textureLoad(velocity_ms, p, u32(n.x)).xy);
}

@fragment
fn fs_velocity(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(pos.xy);
    return vec4<f32>(textureLoad(velocity_ms, p, u32(nearest(p).x)).xy, 0.0, 0.0);
}
