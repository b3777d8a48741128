// Tiled passes: a pass drawn as one quad per tile of `u.frame.y` pixels, once per class of
// tile. The effect's `tile_class(tile)` says which entry a tile needs (2: the costly one, 1: the
// middle one, where the pass has three, 0: the cheap one); each draw places the quads of its
// class and collapses the others to a point (nothing is rasterised). Every pixel is shaded
// exactly once, by the entry its tile needs: a gather where something is blurred, a copy where
// nothing is. Appended to an effect's shader only for its tiled passes.

fn tile_vertex(instance: u32, vertex: u32, kind: u32) -> vec4<f32> {
    let t = u.frame.y;
    let tiles_x = (u32(u.out_size.x) + t - 1u) / t;
    let tile = vec2<u32>(instance % tiles_x, instance / tiles_x);
    if tile_class(vec2<i32>(tile)) != kind {
        return vec4<f32>(2.0, 2.0, 0.0, 1.0);
    }
    // Two triangles: (0,0) (1,0) (0,1) and (0,1) (1,0) (1,1).
    let right = vertex == 1u || vertex == 4u || vertex == 5u;
    let down = vertex == 2u || vertex == 3u || vertex == 5u;
    let corner = vec2<u32>(select(0u, 1u, right), select(0u, 1u, down));
    let px = min(vec2<f32>((tile + corner) * t), u.out_size.xy);
    let ndc = px * u.out_size.zw * 2.0 - 1.0;
    return vec4<f32>(ndc.x, -ndc.y, 0.0, 1.0);
}

@vertex
fn vs_tile_costly(@builtin(vertex_index) v: u32, @builtin(instance_index) i: u32) -> @builtin(position) vec4<f32> {
    return tile_vertex(i, v, 2u);
}

@vertex
fn vs_tile_middle(@builtin(vertex_index) v: u32, @builtin(instance_index) i: u32) -> @builtin(position) vec4<f32> {
    return tile_vertex(i, v, 1u);
}

@vertex
fn vs_tile_cheap(@builtin(vertex_index) v: u32, @builtin(instance_index) i: u32) -> @builtin(position) vec4<f32> {
    return tile_vertex(i, v, 0u);
}
