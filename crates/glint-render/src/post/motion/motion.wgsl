// Motion blur reconstruction (after McGuire, Hennessy, Bukowski and Osman, "A Reconstruction
// Filter for Plausible Motion Blur", I3D 2012), with the shutter closing at the frame's time, so
// each streak trails behind what made it.
//
// Velocities are in pixels per frame; the passes scale them by the shutter angle and clamp their
// length to the maximum radius. fs_tile_max: per tile, the longest velocity. fs_neighbour_max:
// the longest among a tile and its 8 neighbours (how far any streak can reach into this tile).
// fs_gather: samples forward along that dominant velocity, weighing each by whether it is in
// front of the pixel (then its own streak must reach back to the pixel) or behind it (then the
// pixel's streak must reach it).

// p0: shutter angle, sample count, max radius (px), tile size (px); p1: near, far.
fn blur_velocity(v: vec2<f32>) -> vec2<f32> {
    let s = v * u.p[0].x;
    let len = length(s);
    if len > u.p[0].z {
        return s * (u.p[0].z / len);
    }
    return s;
}

@fragment
fn fs_tile_max(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let tile = i32(u.p[0].w);
    let base = vec2<i32>(pos.xy) * tile;
    var best = vec2<f32>(0.0);
    for (var y = 0; y < tile; y = y + 1) {
        for (var x = 0; x < tile; x = x + 1) {
            let v = blur_velocity(load0(base + vec2<i32>(x, y)).xy);
            if dot(v, v) > dot(best, best) {
                best = v;
            }
        }
    }
    return vec4<f32>(best, 0.0, 1.0);
}

// Looks as many tiles away as the longest streak can reach (max radius / tile size, at least
// one), so a tile size smaller than the streaks still catches them.
@fragment
fn fs_neighbour_max(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(pos.xy);
    let reach = max(i32(ceil(u.p[0].z / u.p[0].w)), 1);
    var best = vec2<f32>(0.0);
    for (var y = -reach; y <= reach; y = y + 1) {
        for (var x = -reach; x <= reach; x = x + 1) {
            let v = load0(p + vec2<i32>(x, y)).xy;
            if dot(v, v) > dot(best, best) {
                best = v;
            }
        }
    }
    return vec4<f32>(best, 0.0, 1.0);
}

// The view depth of the surface at q, from the inverse depth the lit pass stored beside the
// velocity (0 where nothing was drawn: the far plane, as the cleared depth target said).
fn depth_of(velocity: vec4<f32>) -> f32 {
    return 1.0 / max(velocity.z, 1.0 / u.p[1].y);
}

// How much of the shutter interval the surface seen at sample q (offset o = q - p, velocity vq)
// covers pixel p: its streak runs from q back along -vq, and a one-pixel footprint sweeping a
// streak of length L covers each pixel on it for 1/L of the time.
fn reach(o: vec2<f32>, vq: vec2<f32>) -> f32 {
    let len2 = dot(vq, vq);
    if len2 < 0.25 {
        return 0.0;
    }
    let along = dot(o, vq) / len2;
    if along < 0.0 || along > 1.0 + 0.5 / sqrt(len2) {
        return 0.0;
    }
    let off_line = length(o - vq * clamp(along, 0.0, 1.0));
    return clamp(1.5 - off_line, 0.0, 1.0) / max(sqrt(len2), 1.0);
}

// The gather is drawn tile by tile (tiles.wgsl, at the velocity tile size): a tile whose
// neighbourhood moves less than half a pixel is copied (fs_still), as the gather would leave
// it unchanged.
fn tile_is_costly(tile: vec2<i32>) -> bool {
    let vn = load2(tile).xy;
    return dot(vn, vn) >= 0.25;
}

@fragment
fn fs_still(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    return load0(vec2<i32>(pos.xy));
}

// t0: colour, t1: velocity + inverse depth, t2: neighbour-max velocity (per tile): two fetches
// a sample, its colour and its motion with its depth.
// Samples forward (streaks trail, so what covers p during the shutter now lies ahead of it):
// half along the neighbourhood's dominant velocity vn, half along the pixel's own velocity
// (after Guertin et al., 2014), or all along vn for a still pixel. Each sample is
//   in front of p: it covers p for the time its streak reaches p, occluding the rest;
//   on p's surface (own-direction samples): p's surface covers p for its share of the time;
//   behind p (own-direction samples): stands in for what p's surface moved over.
@fragment
fn fs_gather(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(pos.xy);
    let centre = load0(p);
    let tile = i32(u.p[0].w);
    let vn = load2(p / tile).xy;
    let len_n = length(vn);
    if len_n < 0.5 {
        return centre;
    }
    let own_sample = load1(p);
    let vp = blur_velocity(own_sample.xy);
    let len_p = length(vp);
    let zp = depth_of(own_sample);
    // Samples closer than a pixel apart only repeat texels: about two per pixel of streak.
    let n = min(u32(u.p[0].y), 2u * u32(ceil(len_n)) + 2u);
    let own = len_p >= 0.5 && n >= 2u;
    let jitter = f32(hash3(u32(p.x), u32(p.y), u.frame.x) >> 8u) / 16777216.0;

    var front_cover = 0.0;
    var front_color = vec3<f32>(0.0);
    // A still p covers itself the whole time; a moving one for 1/L of it, plus what its own
    // surface ahead contributes.
    var same_cover = select(1.0 / max(len_p, 1.0), 1.0, !own);
    var same_color = centre.rgb * same_cover;
    var behind_weight = 0.0;
    var behind_color = vec3<f32>(0.0);
    let count = select(n, n / 2u, own);
    for (var i = 0u; i < n; i = i + 1u) {
        let along_own = own && (i & 1u) == 1u;
        let v = select(vn, vp, along_own);
        let k = select(i, i / 2u, own);
        let spacing = length(v) / f32(count);
        let t = (f32(k) + jitter) / f32(count);
        let q = vec2<i32>(round(pos.xy + v * t - 0.5));
        let o = vec2<f32>(q - p);
        if dot(o, o) < 0.25 {
            continue;
        }
        let c = load0(q).rgb;
        let sample = load1(q);
        let vq = blur_velocity(sample.xy);
        let relative = (depth_of(sample) - zp) / max(zp, 1e-4);
        let front = smoothstep(0.01, 0.03, -relative);
        let behind = smoothstep(0.01, 0.03, relative);
        let cover = reach(o, vq) * spacing;
        // Both halves estimate the foreground's coverage: average them.
        let share = select(1.0, 0.5, own);
        front_cover += front * cover * share;
        front_color += front * cover * share * c;
        if along_own {
            let same = 1.0 - front - behind;
            same_cover += same * cover;
            same_color += same * cover * c;
            behind_weight += behind;
            behind_color += behind * c;
        }
    }
    let alpha_front = min(front_cover, 1.0);
    let c_front = front_color / max(front_cover, 1e-6);
    let s = min(same_cover, 1.0);
    let c_same = same_color / max(same_cover, 1e-6);
    let c_behind = select(c_same, behind_color / behind_weight, behind_weight > 1e-3);
    let rest = s * c_same + (1.0 - s) * c_behind;
    return vec4<f32>(alpha_front * c_front + (1.0 - alpha_front) * rest, centre.a);
}
