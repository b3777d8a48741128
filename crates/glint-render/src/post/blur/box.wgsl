// Box blurs. fs_box4: the 4-sample box, i.e. four bilinear taps at (±½, ±½) texel, written out as
// its equivalent 3×3 kernel [1 2 1]ᵀ[1 2 1] / 16. fs_box: one axis of a (2r+1) box.

@fragment
fn fs_box4(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(pos.xy);
    var acc = vec4<f32>(0.0);
    for (var dy = -1; dy <= 1; dy = dy + 1) {
        for (var dx = -1; dx <= 1; dx = dx + 1) {
            let w = f32((2 - abs(dx)) * (2 - abs(dy)));
            acc += sanitize(load0(p + vec2<i32>(dx, dy))) * w;
        }
    }
    return acc / 16.0;
}

@fragment
fn fs_box(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(pos.xy);
    let params = box_blur_params(0u);
    let r = i32(params.radius);
    let dir = vec2<i32>(params.direction);
    var acc = vec4<f32>(0.0);
    for (var i = -r; i <= r; i = i + 1) {
        acc += sanitize(load0(p + dir * i));
    }
    return acc / f32(2 * r + 1);
}
