// Morph targets, shared by the lit and shadow passes' morphed variants. The including shader
// declares `morph_deltas` (every morphed mesh's offsets: per target, per vertex, three vec4s:
// position, normal, tangent) and `morph_words` (per morphed draw a row of four words: its
// first offset, target count, vertex count and where its weights start, this frame's then last
// frame's, as f32 bits). An object's row is in the high bits of `material.y` (plus one).

struct Morphed {
    position: vec3<f32>,
    normal: vec3<f32>,
    tangent: vec3<f32>,
}

// An object's row of `morph_words`: its first offset, target count, vertex count and where
// this frame's weights start (last frame's follow them).
struct MorphRow {
    first: u32,
    targets: u32,
    vertices: u32,
    weights: u32,
}

// Whether the object has a row (a draw the table left out has none: its mesh did not fit, so it
// is drawn unmorphed rather than read out of bounds).
fn has_morph_row(object_y: u32) -> bool {
    return (object_y >> 1u) != 0u;
}

fn morph_row(object_y: u32) -> MorphRow {
    let at = ((object_y >> 1u) - 1u) * 4u;
    return MorphRow(morph_words[at], morph_words[at + 1u], morph_words[at + 2u], morph_words[at + 3u]);
}

// Vertex `vertex` of the object's mesh plus each target's offsets times its weight (glTF:
// before skinning). A weight of 0 skips its target: the loop is uniform across a draw.
fn morph(object_y: u32, vertex: u32, base: Morphed) -> Morphed {
    if !has_morph_row(object_y) {
        return base;
    }
    let row = morph_row(object_y);
    var out = base;
    for (var t = 0u; t < row.targets; t++) {
        let w = bitcast<f32>(morph_words[row.weights + t]);
        if w != 0.0 {
            let d = row.first + (t * row.vertices + vertex) * 3u;
            out.position += w * morph_deltas[d].xyz;
            out.normal += w * morph_deltas[d + 1u].xyz;
            out.tangent += w * morph_deltas[d + 2u].xyz;
        }
    }
    return out;
}

// The vertex's position with last frame's weights (for velocity).
fn morph_previous_position(object_y: u32, vertex: u32, position: vec3<f32>) -> vec3<f32> {
    if !has_morph_row(object_y) {
        return position;
    }
    let row = morph_row(object_y);
    var out = position;
    for (var t = 0u; t < row.targets; t++) {
        let w = bitcast<f32>(morph_words[row.weights + row.targets + t]);
        if w != 0.0 {
            out += w * morph_deltas[row.first + (t * row.vertices + vertex) * 3u].xyz;
        }
    }
    return out;
}
