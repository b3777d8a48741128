// Linear blend skinning, shared by the lit and shadow passes' skinned variants. The including
// shader declares `joint_matrices`: its joint table, each matrix as three rows like an
// object's model.

// The affine product a × b of two matrices given as three rows each.
fn compose(a: mat3x4<f32>, b: mat3x4<f32>) -> mat3x4<f32> {
    var c: mat3x4<f32>;
    for (var r = 0u; r < 3u; r++) {
        c[r] = a[r].x * b[0] + a[r].y * b[1] + a[r].z * b[2] + vec4<f32>(0.0, 0.0, 0.0, a[r].w);
    }
    return c;
}

// The weighted sum of a vertex's four joint matrices (its weights sum to 1), the first of its
// object's joints at `first`.
fn skin(first: u32, joints: vec4<u32>, weights: vec4<f32>) -> mat3x4<f32> {
    return joint_matrices[first + joints.x] * weights.x + joint_matrices[first + joints.y] * weights.y
        + joint_matrices[first + joints.z] * weights.z + joint_matrices[first + joints.w] * weights.w;
}
