// Motion blur reconstruction (after McGuire, Hennessy, Bukowski and Osman, "A Reconstruction
// Filter for Plausible Motion Blur", I3D 2012, and Guertin, McGuire and Nowrouzezahrai, "A Fast
// and Stable Feature-Aware Motion Blur Filter", HPG 2014), with the shutter closing at the
// frame's time, so each streak trails behind what made it.
//
// Velocities are in pixels per frame; the passes scale them by the shutter angle and clamp their
// length to the maximum radius. fs_tile_max: per tile, the longest velocity and the longest
// pointing elsewhere. fs_neighbour_max: the same over the neighbour tiles whose streaks reach
// this one. fs_gather: samples forward along two lines (see there), weighing each sample by
// whether it is in front of the pixel (then its own streak must reach back to the pixel), on
// the pixel's surface, or behind it.

// A velocity as the blur takes it: scaled by the shutter, its length clamped to the max radius.
fn blur_velocity(v: vec2<f32>) -> vec2<f32> {
    let params = motion_params(0u);
    let s = v * params.shutter;
    let len = length(s);
    if len > params.max_radius {
        return s * (params.max_radius / len);
    }
    return s;
}

// Two directions a tile keeps: whether b points more than 45° away from a (either being
// still counts as no). dot(a, b) < cos 45° |a| |b|, squared where the dot is positive: no
// square root in the tile max's inner loop (the tile max clamps what it reads to f16's range,
// so the squares stay finite in f32).
fn differs(a: vec2<f32>, b: vec2<f32>) -> bool {
    let d = dot(a, b);
    let aa = dot(a, a);
    let bb = dot(b, b);
    return aa > 0.0 && bb > 0.0 && (d < 0.0 || d * d < 0.5 * aa * bb);
}

// Keeps `best` the longest of the velocities offered and `second` the longest of those more
// than 45° from `best` (where two things in one neighbourhood move different ways: legs
// swinging opposite ways, a wheel's spokes).
struct TwoWays {
    best: vec2<f32>,
    second: vec2<f32>,
}

fn offer(w: TwoWays, v: vec2<f32>) -> TwoWays {
    var out = w;
    if dot(v, v) > dot(w.best, w.best) {
        out.best = v;
        // The old best becomes the second if it points elsewhere and is the longer one.
        if differs(v, w.best) && dot(w.best, w.best) > dot(w.second, w.second) {
            out.second = w.best;
        }
        if !differs(v, out.second) {
            out.second = vec2<f32>(0.0);
        }
    } else if differs(w.best, v) && dot(v, v) > dot(w.second, w.second) {
        out.second = v;
    }
    return out;
}

// Per tile: the longest velocity (xy) and the longest of those pointing elsewhere (zw). The
// velocities are compared as stored (an infinite one clamped to f16's largest) and scaled and
// clamped to the max radius once, at the end: the shutter's scale keeps their order and the
// clamp their directions. Of two longer than the max radius the longer is kept (compared
// after the clamp, both would tie).
@fragment
fn fs_tile_max(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let tile = i32(motion_params(0u).tile_size);
    let base = vec2<i32>(pos.xy) * tile;
    var w = TwoWays(vec2<f32>(0.0), vec2<f32>(0.0));
    for (var y = 0; y < tile; y = y + 1) {
        for (var x = 0; x < tile; x = x + 1) {
            let v = clamp(load0(base + vec2<i32>(x, y)).xy, vec2<f32>(-65504.0), vec2<f32>(65504.0));
            w = offer(w, v);
        }
    }
    return vec4<f32>(blur_velocity(w.best), blur_velocity(w.second));
}

// Looks as many tiles away as the longest streak can reach (max radius / tile size, at least
// one), so a tile size smaller than the streaks still catches them, and keeps only the streaks
// that do reach this tile: a neighbour's fastest velocity counts where the neighbour tile, swept
// back along it, overlaps this one. Without that test the one fastest thing within the reach
// steers every tile around it, whichever way it moves (a wheel's spokes all gathered along the
// one fastest tip).
fn streak_reaches(offset: vec2<f32>, v: vec2<f32>, tile: f32) -> bool {
    // The segment from the neighbour's centre (offset, in pixels) back along -v, against the
    // square of half-size `tile` about this tile's centre (the two tiles' Minkowski sum).
    var t0 = 0.0;
    var t1 = 1.0;
    for (var axis = 0; axis < 2; axis = axis + 1) {
        let start = offset[axis];
        let dir = -v[axis];
        if abs(dir) < 1e-6 {
            if abs(start) > tile {
                return false;
            }
        } else {
            let a = (-tile - start) / dir;
            let b = (tile - start) / dir;
            t0 = max(t0, min(a, b));
            t1 = min(t1, max(a, b));
        }
    }
    return t0 <= t1;
}

@fragment
fn fs_neighbour_max(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(pos.xy);
    let params = motion_params(0u);
    let tile = f32(params.tile_size);
    let reach = max(i32(ceil(params.max_radius / tile)), 1);
    var w = TwoWays(vec2<f32>(0.0), vec2<f32>(0.0));
    for (var y = -reach; y <= reach; y = y + 1) {
        for (var x = -reach; x <= reach; x = x + 1) {
            let both = load0(p + vec2<i32>(x, y));
            let offset = vec2<f32>(f32(x), f32(y)) * tile;
            if streak_reaches(offset, both.xy, tile) {
                w = offer(w, both.xy);
            }
            if streak_reaches(offset, both.zw, tile) {
                w = offer(w, both.zw);
            }
        }
    }
    return vec4<f32>(w.best, w.second);
}

// The view depth of the surface at q, from the inverse depth the lit pass stored beside the
// velocity (0 where nothing was drawn: the far plane, as the cleared depth target said).
fn depth_of(velocity: vec4<f32>) -> f32 {
    return 1.0 / max(velocity.z, 1.0 / motion_params(0u).far);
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

// Motion below this many pixels a frame is left as it is: its smear is below what 8-bit output
// shows of a texel step.
const SUBPIXEL_MIN: f32 = 0.0625;

// The gather is drawn tile by tile (tiles.wgsl, at the velocity tile size), in three classes: a
// tile whose neighbourhood moves half a pixel a frame or more gathers (fs_gather); one that moves
// less, but at least SUBPIXEL_MIN, only shifts what moves under a pixel (fs_subpixel); one that
// moves less than that is copied (fs_still). Each class is its own draw: an entry pays only for
// its own tiles (on lavapipe an untaken branch costs as much as a taken one).
fn tile_class(tile: vec2<i32>) -> u32 {
    let vn = load2(tile).xy;
    let len2 = dot(vn, vn);
    return select(select(0u, 1u, len2 >= SUBPIXEL_MIN * SUBPIXEL_MIN), 2u, len2 >= 0.25);
}

@fragment
fn fs_subpixel(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    // settled() and swept() in one read, without branches (which cost their whole body here
    // whether taken or not): the shift is p's own motion where p moves, else that of the front
    // surface ahead of it where one sweeps it, else none.
    let own = load1(vec2<i32>(pos.xy));
    let vp = blur_velocity(own.xy);
    let vn = load2(vec2<i32>(pos.xy) / i32(motion_params(0u).tile_size)).xy;
    let ahead = load1(vec2<i32>(round(pos.xy + vn / max(length(vn), 1e-6) - 0.5)));
    let vq = blur_velocity(ahead.xy);
    let zp = depth_of(own);
    let in_front = (depth_of(ahead) - zp) / max(zp, 1e-4) < -0.02;
    let moving = dot(vp, vp) >= SUBPIXEL_MIN * SUBPIXEL_MIN;
    let v = select(select(vec2<f32>(0.0), vq, in_front), vp, moving);
    let len2 = dot(v, v);
    let shifts = len2 >= SUBPIXEL_MIN * SUBPIXEL_MIN && len2 < 1.0;
    // Unshifted, the texel itself: the filter's read at a texel's centre is not always exact.
    let centre = load0(vec2<i32>(pos.xy));
    let moved = vec4<f32>(sanitize(sample0(pos.xy + 0.5 * v)).rgb, centre.a);
    return select(centre, moved, shifts);
}

// p's own surface as the open shutter saw it, where it moves less than a pixel: the gather's
// whole-pixel samples cannot shift it, but the shutter's average does (a textured surface
// moving 0.3 px a frame is smeared over 0.3 px), so its colour is read bilinearly half its
// motion ahead, where the surface was at the middle of the shutter.
fn settled(pos: vec2<f32>, centre: vec4<f32>, vp: vec2<f32>) -> vec4<f32> {
    let len2 = dot(vp, vp);
    if len2 < SUBPIXEL_MIN * SUBPIXEL_MIN || len2 >= 1.0 {
        return centre;
    }
    return vec4<f32>(sanitize(sample0(pos + 0.5 * vp)).rgb, centre.a);
}

// A still p beside a surface in front of it that moves less than a pixel a frame: that surface
// swept over p during the shutter where it moves away from p (its trailing edge), which the
// gather's streaks, shorter than a pixel, do not reach. Where the texel ahead along the
// neighbourhood's motion is such a surface, p is read half that surface's motion ahead, as
// settled() reads a moving p: the share of the front surface it gets is what the shutter saw.
fn swept(pos: vec2<f32>, centre: vec4<f32>, own: vec4<f32>, vn: vec2<f32>) -> vec4<f32> {
    let len_n = length(vn);
    if len_n < SUBPIXEL_MIN {
        return centre;
    }
    let ahead = load1(vec2<i32>(round(pos + vn / len_n - 0.5)));
    let vq = blur_velocity(ahead.xy);
    let zp = depth_of(own);
    let in_front = (depth_of(ahead) - zp) / max(zp, 1e-4) < -0.02;
    if !in_front || dot(vq, vq) >= 1.0 {
        return centre;
    }
    return settled(pos, centre, vq);
}

@fragment
fn fs_still(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    return load0(vec2<i32>(pos.xy));
}

// The colour under p's own moving surface, which the frame does not show: the nearest surface
// behind it, and not moving with it, on either side of it along its motion (ahead, where it is going, and back, where it
// came from), blended by nearness. One side only was wrong wherever an edge of the background
// lies under a moving object: a thin bar on a tile seam took the next tile's colour.
struct Hidden {
    ahead: vec3<f32>,
    ahead_d: f32,
    back: vec3<f32>,
    back_d: f32,
}

// Whether a surface moving at vq does not move with p's (at vp): only such a surface can be
// what p's surface hides (a face of the same cube farther back moves with it).
fn apart(vq: vec2<f32>, vp: vec2<f32>) -> bool {
    let d = vq - vp;
    return dot(d, d) > 0.0625 * dot(vp, vp) + 0.25;
}

// Where nothing behind p shows ahead within p's streak, p's surface covers p the whole time
// (its share falls short of 1 only by sampling), so it hides nothing: `fallback`, p's own.
fn hidden_color(h: Hidden, fallback: vec3<f32>) -> vec3<f32> {
    if h.ahead_d >= 1e8 {
        return fallback;
    }
    if h.back_d >= 1e8 {
        return h.ahead;
    }
    return mix(h.ahead, h.back, h.ahead_d / (h.ahead_d + h.back_d));
}

// What the samples along one line found in front of p: coverage and colour, and the velocity of
// the front surface whose streak passes nearest p (`steer`, zero where none came near).
struct Front {
    cover: f32,
    color: vec3<f32>,
    // What the halving for `other` left out (add it back to count every sample in full).
    halved_cover: f32,
    halved_color: vec3<f32>,
    steer: vec2<f32>,
    steer_miss: f32,
}

// Whether vq runs along `line` (within 25° of it, either way; a zero line runs along nothing).
fn along_line(vq: vec2<f32>, line: vec2<f32>) -> bool {
    return abs(dot(vq, line)) > 0.9063 * length(vq) * length(line);
}

// The share of a surface moving along vq that the line along `line` counts, the other line
// running along `other`: a surface is counted by the lines that run along its motion, half by
// each where both do (so two lines one way average, and two ways add up); one that runs along
// the other line only is that line's; one along neither is counted where it is found.
fn line_share(vq: vec2<f32>, line: vec2<f32>, other: vec2<f32>) -> f32 {
    let on_this = along_line(vq, line);
    let on_other = along_line(vq, other);
    if on_this && on_other {
        return 0.5;
    }
    return select(1.0, 0.0, on_other);
}

// `count` samples forward along v from pos (jittered): each surface in front of p (view depth
// zp) covers p for the time its streak reaches p. `other` is the other line's direction.
fn front_along(
    pos: vec2<f32>,
    v: vec2<f32>,
    other: vec2<f32>,
    count: u32,
    jitter: f32,
    zp: f32,
) -> Front {
    var f = Front(0.0, vec3<f32>(0.0), 0.0, vec3<f32>(0.0), vec2<f32>(0.0), 1e9);
    let spacing = length(v) / f32(count);
    for (var k = 0u; k < count; k = k + 1u) {
        let t = (f32(k) + jitter) / f32(count);
        let q = vec2<i32>(round(pos + v * t - 0.5));
        let o = vec2<f32>(q - vec2<i32>(pos));
        if dot(o, o) < 0.25 {
            continue;
        }
        let sample = load1(q);
        let relative = (depth_of(sample) - zp) / max(zp, 1e-4);
        let front = smoothstep(0.01, 0.03, -relative);
        if front <= 0.0 {
            continue;
        }
        let vq = blur_velocity(sample.xy);
        let full = front * reach(o, vq) * spacing;
        let cover = full * line_share(vq, v, other);
        let c = load0(q).rgb;
        f.cover += cover;
        f.color += cover * c;
        f.halved_cover += full - cover;
        f.halved_color += (full - cover) * c;
        // How far p lies off q's streak, in pixels (within the streak's length).
        let len2 = dot(vq, vq);
        if len2 >= 0.25 {
            let along = clamp(dot(o, vq) / len2, 0.0, 1.0);
            let miss = length(o - vq * along) + select(0.0, 1e3, dot(o, vq) < 0.0);
            if miss < f.steer_miss {
                f.steer_miss = miss;
                f.steer = vq;
            }
        }
    }
    return f;
}

// t0: colour, t1: velocity + inverse depth, t2: neighbour-max velocity (per tile): two fetches
// a sample, its colour and its motion with its depth.
// Samples forward (streaks trail, so what covers p during the shutter now lies ahead of it).
// The surfaces that cover p lie on a line through p along their own velocity, which is the
// neighbourhood's dominant velocity vn only where one thing moves one way; where things turn
// (a wheel, swinging limbs) a line along vn crosses that line at p alone. So, after Guertin et
// al. (2014), half the samples go along vn and half along a second direction: a moving pixel's
// own velocity, or, for a still one, the velocity of the front surface the first half found
// whose streak passes nearest p, or the neighbourhood's second direction (below). Each sample is
//   in front of p: it covers p for the time its streak reaches p, occluding the rest;
//   on p's surface (own-direction samples): p's surface covers p for its share of the time;
//   behind p (own-direction samples): the nearest stands in for what p's surface hides.
// A moving p also looks back along its own path for the nearest surface behind it there.
@fragment
fn fs_gather(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(pos.xy);
    let centre = load0(p);
    let params = motion_params(0u);
    let tile = i32(params.tile_size);
    let neighbourhood = load2(p / tile);
    var vn = neighbourhood.xy;
    let vn2 = neighbourhood.zw;
    let len_n = length(vn);
    if len_n < 0.5 {
        return centre;
    }
    let own_sample = load1(p);
    let vp = blur_velocity(own_sample.xy);
    let len_p = length(vp);
    let here = settled(pos.xy, centre, vp);
    let other_way = dot(vn2, vn2) >= 0.25;
    // A moving p samples its own direction anyway: its other half goes along whichever of the
    // neighbourhood's two directions is further from its own.
    if len_p >= 0.5 && other_way && dot(vn2, vp) * len_n < dot(vn, vp) * length(vn2) {
        vn = vn2;
    }
    let zp = depth_of(own_sample);
    // Samples closer than a pixel apart only repeat texels: about two per pixel of streak.
    let n = min(params.samples, 2u * u32(ceil(len_n)) + 2u);
    let split = n >= 2u;
    let own = len_p >= 0.5 && split;
    let jitter = f32(hash3(u32(p.x), u32(p.y), u.frame.x) >> 8u) / 16777216.0;
    let count = select(n, n / 2u, split);

    // The second line's direction, where it is known before the first runs: p's own, or the
    // neighbourhood's other one.
    let second_line = select(select(vec2<f32>(0.0), vn2, other_way), vp, own);
    // The first half: along vn.
    // A still pixel's two lines interleave: where both run along vn they sample it as one line
    // of n samples would.
    let first = front_along(pos.xy, vn, second_line, count, select(0.5 * jitter, jitter, own), zp);
    var front_cover = first.cover;
    var front_color = first.color;
    // A still p covers itself the whole time; a moving one for 1/L of it, plus what its own
    // surface ahead contributes.
    var same_cover = select(1.0 / max(len_p, 1.0), 1.0, !own);
    var same_color = here.rgb * same_cover;
    var hidden = Hidden(vec3<f32>(0.0), 1e9, vec3<f32>(0.0), 1e9);
    if own {
        let spacing = len_p / f32(count);
        var own_front = 0.0;
        var own_front_color = vec3<f32>(0.0);
        for (var k = 0u; k < count; k = k + 1u) {
            let t = (f32(k) + jitter) / f32(count);
            let q = vec2<i32>(round(pos.xy + vp * t - 0.5));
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
            let counted = front * cover * line_share(vq, vp, vn);
            own_front += counted;
            own_front_color += counted * c;
            let same = 1.0 - front - behind;
            same_cover += same * cover;
            same_color += same * cover * c;
            let d = length(o);
            if behind > 0.5 && d < hidden.ahead_d && apart(vq, vp) {
                hidden.ahead_d = d;
                hidden.ahead = c;
            }
        }
        front_cover += own_front;
        front_color += own_front_color;
        // Back along p's path, nearest first, until something behind p shows.
        for (var k = 0u; k < count; k = k + 1u) {
            let t = (f32(k) + jitter) / f32(count);
            let q = vec2<i32>(round(pos.xy - vp * t - 0.5));
            let o = vec2<f32>(q - p);
            let sample = load1(q);
            let relative = (depth_of(sample) - zp) / max(zp, 1e-4);
            if dot(o, o) >= 0.25 && relative > 0.02 && apart(blur_velocity(sample.xy), vp) {
                hidden.back_d = length(o);
                hidden.back = load0(q).rgb;
                break;
            }
        }
    } else if split {
        // A still p: the second half along the front surface's own direction where the first
        // found one near p that moves another way than vn; else along the neighbourhood's
        // other direction where it has one (the two lines count different surfaces, so their
        // coverage adds up); else along the front surface's direction or vn again (both lines
        // then count the same surfaces: average them).
        let steered = first.steer_miss < 3.0 + 0.25 * length(first.steer);
        let turned = steered && differs(vn, first.steer);
        let adds = other_way && !turned;
        let v = select(select(vn, first.steer, steered), vn2, adds);
        let second = front_along(pos.xy, v, select(vec2<f32>(0.0), vn, adds), count,
            0.5 * (jitter + 1.0), zp);
        if adds {
            front_cover += second.cover;
            front_color += second.color;
        } else {
            front_cover = 0.5 * (front_cover + first.halved_cover + second.cover);
            front_color = 0.5 * (front_color + first.halved_color + second.color);
        }
    }
    let alpha_front = min(front_cover, 1.0);
    let c_front = front_color / max(front_cover, 1e-6);
    let s = min(same_cover, 1.0);
    let c_same = same_color / max(same_cover, 1e-6);
    let c_behind = hidden_color(hidden, c_same);
    let rest = s * c_same + (1.0 - s) * c_behind;
    return vec4<f32>(alpha_front * c_front + (1.0 - alpha_front) * rest, centre.a);
}
