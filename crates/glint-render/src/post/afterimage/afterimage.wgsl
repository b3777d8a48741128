// Afterimage: out = mix(current, history, persistence); fs_copy stores the result as the next
// frame's history. The history is invalid right after a resize or a camera cut.

@fragment
fn fs_blend(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(pos.xy);
    let current = sanitize(load0(p));
    let params = afterimage_params(0u);
    if !params.history_valid {
        return current;
    }
    let history = sanitize(load1(p));
    return vec4<f32>(mix(current.rgb, history.rgb, clamp(params.persistence, 0.0, 0.999)), current.a);
}

@fragment
fn fs_copy(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    return load0(vec2<i32>(pos.xy));
}
