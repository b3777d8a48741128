// Prefilters an equirectangular environment into one face and mip level of a cube map: each
// texel is the environment's mean over a Phong lobe cos^p about its direction. Importance
// sampled (Hammersley points, the same for every texel, so the result depends on nothing but
// the map), each sample read from the source's mip level whose texels are as large as the
// sample's share of the lobe (Křivánek and Colbert's filtered importance sampling): a sun of
// 10⁵ in one texel is read already spread over the samples near it, and makes no fireflies.

struct Prefilter {
    // x: cube face (0 +X, 1 −X, 2 +Y, 3 −Y, 4 +Z, 5 −Z), y: samples.
    face_samples: vec4<u32>,
    // x: this level's face size in texels, y: the Phong exponent, z: the source's mip count,
    // w: the source's mean texel solid angle (4π / (width × height)).
    params: vec4<f32>,
}

@group(0) @binding(0) var<uniform> prefilter: Prefilter;
@group(0) @binding(1) var source: texture_2d<f32>;
@group(0) @binding(2) var source_sampler: sampler;

const PI: f32 = 3.14159265358979;

@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

// The direction through (s, t) ∈ [−1, 1]² of cube face `face` (t down), as the sampler
// selects faces (the Vulkan and D3D convention).
fn face_direction(face: u32, s: f32, t: f32) -> vec3<f32> {
    switch face {
        case 0u: { return vec3<f32>(1.0, -t, -s); }
        case 1u: { return vec3<f32>(-1.0, -t, s); }
        case 2u: { return vec3<f32>(s, 1.0, t); }
        case 3u: { return vec3<f32>(s, -1.0, -t); }
        case 4u: { return vec3<f32>(s, -t, 1.0); }
        default: { return vec3<f32>(-s, -t, -1.0); }
    }
}

// glint_scene::environment::equirect_uv.
fn equirect_uv(d: vec3<f32>) -> vec2<f32> {
    return vec2<f32>(0.5 + atan2(d.x, -d.z) / (2.0 * PI), acos(clamp(d.y, -1.0, 1.0)) / PI);
}

fn radical_inverse(i: u32) -> f32 {
    return f32(reverseBits(i)) * 2.3283064365386963e-10;
}

@fragment
fn fs_main(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let size = prefilter.params.x;
    let p = prefilter.params.y;
    let st = pos.xy / size * 2.0 - 1.0;
    let r = normalize(face_direction(prefilter.face_samples.x, st.x, st.y));
    // An orthonormal basis about r (Duff et al.).
    let sign = select(-1.0, 1.0, r.z >= 0.0);
    let a = -1.0 / (sign + r.z);
    let b = r.x * r.y * a;
    let tangent = vec3<f32>(1.0 + sign * r.x * r.x * a, sign * b, -sign * r.x);
    let bitangent = vec3<f32>(b, sign + r.y * r.y * a, -r.y);
    let n = prefilter.face_samples.y;
    let max_level = prefilter.params.z - 1.0;
    var sum = vec3<f32>(0.0);
    for (var i = 0u; i < n; i = i + 1u) {
        let u = (f32(i) + 0.5) / f32(n);
        let cos_t = pow(1.0 - u, 1.0 / (p + 1.0));
        let sin_t = sqrt(max(1.0 - cos_t * cos_t, 0.0));
        let phi = 2.0 * PI * radical_inverse(i);
        let d = tangent * (sin_t * cos(phi)) + bitangent * (sin_t * sin(phi)) + r * cos_t;
        // The sample's share of the lobe, 1 / (n pdf), against a source texel's.
        let pdf = (p + 1.0) / (2.0 * PI) * pow(cos_t, p);
        let share = 1.0 / (f32(n) * max(pdf, 1e-30));
        let level = clamp(0.5 * log2(share / prefilter.params.w) + 1.0, 0.0, max_level);
        sum += textureSampleLevel(source, source_sampler, equirect_uv(d), level).rgb;
    }
    return vec4<f32>(sum / f32(n), 1.0);
}
