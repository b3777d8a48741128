//! Brute-force ground truths that need the renderer itself: many renders averaged in f64.
//! They take the same inputs as the GPU effects (a `RenderScene`) and return linear HDR.

use glam::{DMat4, DVec2, DVec3};
use glint_reference::{Hit, linear_to_srgb, render_reference, srgb_to_linear};
use glint_render::{RenderError, Renderer};
use glint_scene::post::DepthOfField;
use glint_scene::{HdrImage, PostStack, RenderScene, Time, extract, propagate_transforms};
use hecs::World;

/// Points on the unit disc (Vogel's golden-angle spiral): an even, deterministic spread.
pub fn disc_samples(n: u32) -> Vec<DVec2> {
    (0..n.max(1))
        .map(|i| {
            let r = ((i as f64 + 0.5) / n.max(1) as f64).sqrt();
            let a = i as f64 * 2.399_963_229_728_653;
            DVec2::new(a.cos(), a.sin()) * r
        })
        .collect()
}

/// Averages `samples` renders of `scene` through camera `camera_index` seen from points spread
/// over a thin lens of diameter `dof.aperture` focused at `dof.focus_distance`: each render moves
/// the camera across the lens and shears the frustum so the focus plane stays fixed. This is what
/// depth of field approximates. Returns linear HDR (× the camera's exposure, before its stack).
pub fn thin_lens(
    renderer: &mut Renderer,
    scene: &RenderScene,
    camera_index: usize,
    dof: &DepthOfField,
    samples: u32,
) -> Result<HdrImage, RenderError> {
    let base = scene
        .cameras
        .get(camera_index)
        .ok_or(RenderError::NoCamera)?
        .clone();
    let tan = (base.camera.fov_y as f64 * 0.5).tan();
    let aspect = base.camera.aspect();
    let focus = dof.focus_distance.max(1e-4) as f64;
    let views = disc_samples(samples).into_iter().map(|p| {
        let offset = p * (dof.aperture as f64 * 0.5);
        let mut view = base.clone();
        view.position = base.position + base.rotation * DVec3::new(offset.x, offset.y, 0.0);
        view.prev_position = view.position;
        // A point on the focus plane keeps its image position: shift NDC by offset / (F tan).
        view.lens_shift = DVec2::new(offset.x / (focus * tan * aspect), offset.y / (focus * tan));
        RenderScene {
            cameras: vec![view],
            ..scene.clone()
        }
    });
    average_renders(renderer, views)
}

/// Renders each scene through its first camera (with no post stack) and averages the linear
/// HDR scene colours in f64.
fn average_renders(
    renderer: &mut Renderer,
    scenes: impl Iterator<Item = RenderScene>,
) -> Result<HdrImage, RenderError> {
    let readable = renderer.scene_color_readable();
    renderer.set_scene_color_readable(true);
    let sum = sum_renders(renderer, scenes);
    renderer.set_scene_color_readable(readable);
    let (sum, width, height, n) = sum?;
    let n = n.max(1) as f64;
    Ok(HdrImage {
        width,
        height,
        pixels: sum.iter().map(|p| p.map(|v| (v / n) as f32)).collect(),
    })
}

/// The sum of the renders' HDR scene colours in f64, their size and count.
#[allow(clippy::type_complexity)]
fn sum_renders(
    renderer: &mut Renderer,
    scenes: impl Iterator<Item = RenderScene>,
) -> Result<(Vec<[f64; 4]>, u32, u32, u32), RenderError> {
    let mut sum: Vec<[f64; 4]> = Vec::new();
    let (mut width, mut height, mut n) = (0, 0, 0u32);
    for mut scene in scenes {
        scene.cameras.truncate(1);
        let view = scene.cameras.first_mut().ok_or(RenderError::NoCamera)?;
        view.camera.post = PostStack::default();
        let frames = renderer.render(&scene)?;
        let hdr = renderer.read_scene_color(frames[0].camera)?;
        if sum.is_empty() {
            (width, height) = (hdr.width, hdr.height);
            sum = vec![[0.0; 4]; hdr.pixels.len()];
        }
        for (acc, px) in sum.iter_mut().zip(&hdr.pixels) {
            for c in 0..4 {
                acc[c] += px[c] as f64;
            }
        }
        n += 1;
    }
    Ok((sum, width, height, n))
}

/// Linear interpolation of a world matrix between last frame (`t = 0`) and this one (`t = 1`):
/// translation and scale lerp, rotation slerps. Matrices that do not decompose (a zero scale)
/// interpolate element-wise.
pub fn interpolate_matrix(prev: &DMat4, now: &DMat4, t: f64) -> DMat4 {
    if prev == now {
        return *now;
    }
    let decomposable = |m: &DMat4| m.determinant().abs() > 1e-12 && m.is_finite();
    if decomposable(prev) && decomposable(now) {
        let (s0, r0, t0) = prev.to_scale_rotation_translation();
        let (s1, r1, t1) = now.to_scale_rotation_translation();
        DMat4::from_scale_rotation_translation(s0.lerp(s1, t), r0.slerp(r1, t), t0.lerp(t1, t))
    } else {
        *prev * (1.0 - t) + *now * t
    }
}

/// The scene at fraction `t` of the way from last frame to this one: every draw's model matrix
/// (and joint matrices) and every camera's placement interpolated.
pub fn scene_at(scene: &RenderScene, t: f64) -> RenderScene {
    let mut out = scene.clone();
    for d in &mut out.draws {
        d.model = interpolate_matrix(&d.prev_model, &d.model, t);
        d.prev_model = d.model;
        if let Some(skin) = &mut d.skin {
            let joints: Vec<glam::Mat4> = skin
                .previous
                .iter()
                .zip(&skin.joints)
                .map(|(p, n)| interpolate_matrix(&p.as_dmat4(), &n.as_dmat4(), t).as_mat4())
                .collect();
            skin.previous.clone_from(&joints);
            skin.joints = joints;
        }
        if let Some(morph) = &mut d.morph {
            // Weights blend linearly between the two frames, as the vertices they move do.
            for (w, p) in morph.weights.iter_mut().zip(&morph.previous) {
                *w = (*p as f64 + (*w - *p) as f64 * t) as f32;
            }
            morph.previous.clone_from(&morph.weights);
        }
    }
    for c in &mut out.cameras {
        c.position = c.prev_position.lerp(c.position, t);
        c.rotation = c.prev_rotation.slerp(c.rotation, t);
        c.prev_position = c.position;
        c.prev_rotation = c.rotation;
    }
    out
}

/// True motion blur's ground truth: `samples` sub-frames spread evenly over the open shutter —
/// the last `shutter_angle` of the interval from last frame to this one — rendered and averaged
/// in linear HDR (before the camera's stack).
pub fn motion_blur(
    renderer: &mut Renderer,
    scene: &RenderScene,
    camera_index: usize,
    shutter_angle: f64,
    samples: u32,
) -> Result<HdrImage, RenderError> {
    if camera_index >= scene.cameras.len() {
        return Err(RenderError::NoCamera);
    }
    let n = samples.max(1);
    let subframes = (0..n).map(|i| {
        let t = 1.0 - shutter_angle.clamp(0.0, 1.0) * (i as f64 + 0.5) / n as f64;
        let mut sub = scene_at(scene, t);
        sub.cameras = vec![sub.cameras[camera_index].clone()];
        sub
    });
    average_renders(renderer, subframes)
}

/// True motion blur's ground truth from the world itself: `update` (a function of absolute
/// time, as `animate` is) runs at `samples` instants spread over the open shutter before
/// `time`'s frame, the hierarchy is propagated, and each instant is rendered sharp and averaged
/// in linear HDR. [`motion_blur`] interpolates each draw's two matrices instead; this is exact
/// for any motion, a child's on a moving parent included, and independent of the velocities the
/// engine keeps. The world is left as it was at `time` (its previous transforms untouched).
pub fn motion_blur_of_world(
    renderer: &mut Renderer,
    world: &mut World,
    time: &Time,
    mut update: impl FnMut(&mut World, &Time),
    camera_index: usize,
    shutter_angle: f64,
    samples: u32,
) -> Result<HdrImage, RenderError> {
    if camera_index >= extract(world, time).cameras.len() {
        return Err(RenderError::NoCamera);
    }
    // Links made since the last step settle first, so no sample is an entity's first frame.
    propagate_transforms(world);
    let n = samples.max(1);
    let mut scenes = Vec::with_capacity(n as usize);
    for i in 0..n {
        let fraction = 1.0 - shutter_angle.clamp(0.0, 1.0) * (i as f64 + 0.5) / n as f64;
        // A clock whose frame 1 is at that instant.
        let mut instant = Time::with_step(time.seconds_at(fraction - 1.0));
        instant.frame = 1;
        update(world, &instant);
        propagate_transforms(world);
        let mut scene = extract(world, &instant);
        match scene.cameras.get(camera_index) {
            Some(camera) => scene.cameras = vec![camera.clone()],
            None => break, // the camera left the picture at that instant (checked below)
        }
        scenes.push(scene);
    }
    update(world, time);
    propagate_transforms(world);
    if scenes.len() < n as usize {
        return Err(RenderError::NoCamera);
    }
    average_renders(renderer, scenes.into_iter())
}

/// Shadow maps against ray-traced shadows (`glint_reference::render_reference` casts a shadow
/// ray per pixel) on one frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowError {
    /// Pixels whose lit/shadowed state differs from the rays', of those compared: pixels where
    /// the sun makes a visible difference, at least 2 pixels from a shadow or silhouette edge
    /// (where filtering and rasterisation rightly differ).
    pub wrong: usize,
    /// Pixels compared (see `wrong`).
    pub compared: usize,
    /// Of the compared pixels, those the rays shadow.
    pub shadowed: usize,
    /// RMSE of the linear colour over the whole frame.
    pub rmse: f64,
}

impl ShadowError {
    /// `wrong` / `compared`, 0 to 1 (0 where nothing was compared).
    pub fn wrong_fraction(&self) -> f64 {
        self.wrong as f64 / self.compared.max(1) as f64
    }
}

/// Whether every neighbour within `r` pixels has the same surface and the same state.
fn interior(hits: &[Option<Hit>], state: &[bool], w: u32, h: u32, x: u32, y: u32) -> bool {
    let r = 2;
    let at = |x: i32, y: i32| (y * w as i32 + x) as usize;
    let (x, y) = (x as i32, y as i32);
    if x < r || y < r || x + r >= w as i32 || y + r >= h as i32 {
        return false;
    }
    let c = at(x, y);
    (-r..=r).all(|dy| {
        (-r..=r).all(|dx| {
            let n = at(x + dx, y + dy);
            hits[n].map(|h| h.draw) == hits[c].map(|h| h.draw) && state[n] == state[c]
        })
    })
}

/// Compares `gpu`, the renderer's HDR scene colour of `scene`'s first camera, with the f64
/// reference with shadow rays. A pixel is shadowed where its luminance is nearer the reference
/// without the shadow-casting lights than the unshadowed one.
pub fn shadow_error(scene: &RenderScene, gpu: &HdrImage) -> Result<ShadowError, RenderError> {
    let camera = scene.cameras.first().ok_or(RenderError::NoCamera)?;
    let (truth, hits) = render_reference(scene, camera);
    let mut unshadowed = scene.clone();
    for l in &mut unshadowed.directional_lights {
        l.shadows = None;
    }
    for p in &mut unshadowed.point_lights {
        p.light.shadows = None;
    }
    for s in &mut unshadowed.spot_lights {
        s.light.shadows = None;
    }
    let (lit, _) = render_reference(&unshadowed, camera);
    // Without the lights that cast shadows: what a fully shadowed pixel shows.
    let mut dark_scene = scene.clone();
    dark_scene
        .directional_lights
        .retain(|l| l.shadows.is_none());
    dark_scene
        .point_lights
        .retain(|p| p.light.shadows.is_none());
    dark_scene.spot_lights.retain(|s| s.light.shadows.is_none());
    let (dark, _) = render_reference(&dark_scene, camera);
    let exposure = camera.camera.exposure_scale();
    let lum = |p: [f32; 4]| 0.2126 * p[0] as f64 + 0.7152 * p[1] as f64 + 0.0722 * p[2] as f64;
    let (w, h) = (truth.width, truth.height);
    let n = (w * h) as usize;
    let shadowed = |v: f64, i: usize| v < (lum(lit.pixels[i]) + lum(dark.pixels[i])) * 0.5;
    let ref_shadowed: Vec<bool> = (0..n).map(|i| shadowed(lum(truth.pixels[i]), i)).collect();
    let (mut wrong, mut compared, mut shadowed_compared, mut sq) = (0, 0, 0, 0.0);
    for y in 0..h {
        for x in 0..w {
            let i = (y * w + x) as usize;
            let g = gpu.pixels[i].map(|v| (v as f64 / exposure) as f32);
            for (a, b) in g.iter().zip(&truth.pixels[i]).take(3) {
                sq += (*a as f64 - *b as f64).powi(2);
            }
            let light_share = lum(lit.pixels[i]) - lum(dark.pixels[i]);
            if hits[i].is_none()
                || light_share < 0.02
                || !interior(&hits, &ref_shadowed, w, h, x, y)
            {
                continue;
            }
            compared += 1;
            shadowed_compared += usize::from(ref_shadowed[i]);
            wrong += usize::from(shadowed(lum(g), i) != ref_shadowed[i]);
        }
    }
    Ok(ShadowError {
        wrong,
        compared,
        shadowed: shadowed_compared,
        rmse: (sq / (3 * n).max(1) as f64).sqrt(),
    })
}

/// `scene` held still and seen on frame `frame`: every draw, skin, morph and camera where it is
/// now, as it was last frame too (nothing moves), and each camera's jitter that of `frame`. What
/// TAA converges on, frame after frame, where nothing moves.
pub fn still_at(scene: &RenderScene, frame: u64) -> RenderScene {
    let mut out = scene.clone();
    for d in &mut out.draws {
        d.prev_model = d.model;
        if let Some(skin) = &mut d.skin {
            skin.previous.clone_from(&skin.joints);
        }
        if let Some(morph) = &mut d.morph {
            morph.previous.clone_from(&morph.weights);
        }
    }
    for c in &mut out.cameras {
        c.lens_shift += glint_scene::jitter_shift(&c.camera, frame)
            - glint_scene::jitter_shift(&c.camera, scene.time.frame);
        c.prev_position = c.position;
        c.prev_rotation = c.rotation;
        c.cut = false;
    }
    out.time.frame = frame;
    out
}

/// Anti-aliasing's ground truth: the camera's output with `factor`² samples per pixel.
#[derive(Clone, Debug)]
pub struct Supersampled {
    /// Linear display colour per pixel (the output's sRGB decoded), the average of the samples.
    pub image: HdrImage,
    /// Pixels whose samples differ by more than [`Supersampled::EDGE_SPREAD`] in sRGB-encoded
    /// luma: where an edge, a wire or a highlight crosses the pixel, and aliasing shows.
    pub edges: Vec<bool>,
}

impl Supersampled {
    /// The spread of a pixel's samples (sRGB-encoded luma, 0 to 1) that makes it an edge pixel.
    pub const EDGE_SPREAD: f64 = 0.1;
}

/// Renders camera `camera_index` of `scene` at `factor` times its width and height, one sample
/// per pixel (no MSAA, no FXAA), and box-filters the output down to the camera's size in f64,
/// averaging in linear light: `factor`² samples per pixel. The stack is kept otherwise, so this
/// is the truth for stacks of per-pixel effects (a tonemap, colour grading); a neighbourhood
/// effect's reach in pixels would differ at the larger size.
pub fn supersampled(
    renderer: &mut Renderer,
    scene: &RenderScene,
    camera_index: usize,
    factor: u32,
) -> Result<Supersampled, RenderError> {
    let base = scene
        .cameras
        .get(camera_index)
        .ok_or(RenderError::NoCamera)?;
    let big = RenderScene {
        cameras: vec![supersampled_view(base, scene.time.frame, factor)],
        ..scene.clone()
    };
    let frames = renderer.render(&big)?;
    let out = renderer.read_output(frames[0].camera)?;
    Ok(box_down(&out, base.camera.size, factor.max(1)))
}

/// `view` rendered `factor` times as wide and high, one sample per pixel: no MSAA, no
/// anti-aliasing filter (FXAA, SMAA, TAA) and no jitter, the rest of its stack as it is.
fn supersampled_view(
    view: &glint_scene::CameraView,
    frame: u64,
    factor: u32,
) -> glint_scene::CameraView {
    let mut big = without_antialiasing(view, frame);
    big.camera.size = view.camera.size * factor.max(1);
    big
}

/// `view` without anti-aliasing: no MSAA, no FXAA, SMAA or TAA in its stack, and without the
/// jitter TAA gave it on frame `frame`.
pub fn without_antialiasing(view: &glint_scene::CameraView, frame: u64) -> glint_scene::CameraView {
    use glint_scene::post::PostEffect;
    let mut out = view.clone();
    out.camera.msaa = 1;
    out.lens_shift -= glint_scene::jitter_shift(&view.camera, frame);
    out.camera.post.effects.retain(|e| {
        !matches!(
            e,
            PostEffect::Fxaa(_) | PostEffect::Smaa(_) | PostEffect::Taa(_)
        )
    });
    out
}

/// The truth of a `size` frame from its render at `factor` times the size: each pixel the mean
/// of its `factor`² samples in linear light, and whether their luma spreads as an edge's does.
fn box_down(out: &image::RgbaImage, size: glam::UVec2, factor: u32) -> Supersampled {
    let (w, h) = (size.x, size.y);
    let mut image = HdrImage::new(w, h);
    let mut edges = vec![false; (w * h) as usize];
    let n = f64::from(factor * factor);
    for y in 0..h {
        for x in 0..w {
            let mut sum = [0.0f64; 3];
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for sy in 0..factor {
                for sx in 0..factor {
                    let p = out.get_pixel(x * factor + sx, y * factor + sy).0;
                    let encoded = [0, 1, 2].map(|c| f64::from(p[c]) / 255.0);
                    let luma = 0.2126 * encoded[0] + 0.7152 * encoded[1] + 0.0722 * encoded[2];
                    (lo, hi) = (lo.min(luma), hi.max(luma));
                    for c in 0..3 {
                        sum[c] += srgb_to_linear(encoded[c]);
                    }
                }
            }
            let i = (y * w + x) as usize;
            image.pixels[i] = [
                (sum[0] / n) as f32,
                (sum[1] / n) as f32,
                (sum[2] / n) as f32,
                1.0,
            ];
            edges[i] = hi - lo > Supersampled::EDGE_SPREAD;
        }
    }
    Supersampled { image, edges }
}

/// One frame of a TAA run ([`taa_run`]).
#[derive(Clone, Debug)]
pub struct TaaFrame {
    /// The output with TAA, one per setting run.
    pub taa: Vec<image::RgbaImage>,
    /// The output of the same camera with no anti-aliasing (and no jitter).
    pub aliased: image::RgbaImage,
    /// The frame supersampled 16×.
    pub truth: Supersampled,
}

/// Renders camera `camera` of `world` on `frames` frames from `time` on, the world stepped by
/// `update` between them: with each of `settings` leading its stack (the histories starting on
/// the first frame), without anti-aliasing, and supersampled 16× ([`supersampled`]). They are
/// cameras of one scene, so each frame renders them together and every history lives on from
/// frame to frame (a renderer keeps the state of the cameras its last frame drew).
pub fn taa_run(
    renderer: &mut Renderer,
    (world, time): (&mut World, &mut Time),
    camera: hecs::Entity,
    settings: &[glint_scene::post::Taa],
    frames: u64,
    mut update: impl FnMut(&mut World, &Time),
) -> Result<Vec<TaaFrame>, RenderError> {
    use glint_scene::post::PostEffect;
    let first = settings.first().ok_or(RenderError::NoCamera)?;
    {
        let mut cam = world
            .get::<&mut glint_scene::Camera>(camera)
            .map_err(|_| RenderError::NoCamera)?;
        cam.post.effects.insert(0, first.clone().into());
    }
    // A cut on the first frame: a camera this renderer drew before starts afresh.
    let _ = world.insert_one(camera, glint_scene::Teleported);
    // The other cameras, of entities no world hands out: each further setting, the aliased
    // frame and the supersampled one.
    let id = |k: usize| hecs::Entity::from_bits(u64::MAX - k as u64).expect("a valid entity");
    let (plain, big) = (id(0), id(1));
    let others: Vec<hecs::Entity> = (2..settings.len() + 1).map(id).collect();
    let mut out = Vec::new();
    for k in 0..frames {
        if k > 0 {
            glint_scene::step(world, time, &mut update);
        }
        let mut scene = extract(world, time);
        let view = scene
            .cameras
            .iter()
            .find(|c| c.entity == camera)
            .ok_or(RenderError::NoCamera)?
            .clone();
        let frame = scene.time.frame;
        let mut cameras = vec![view.clone()];
        for (setting, &entity) in settings[1..].iter().zip(&others) {
            let mut v = view.clone();
            v.entity = entity;
            v.camera.post.effects[0] = PostEffect::Taa(setting.clone());
            cameras.push(v);
        }
        let mut aliased = without_antialiasing(&view, frame);
        aliased.entity = plain;
        let mut truth = supersampled_view(&view, frame, 4);
        truth.entity = big;
        cameras.extend([aliased, truth]);
        scene.cameras = cameras;
        renderer.render(&scene)?;
        let mut taa = vec![renderer.read_output(camera)?];
        for &e in &others {
            taa.push(renderer.read_output(e)?);
        }
        out.push(TaaFrame {
            taa,
            aliased: renderer.read_output(plain)?,
            truth: box_down(&renderer.read_output(big)?, view.camera.size, 4),
        });
    }
    Ok(out)
}

/// The flicker of outputs against their truths over a run of frames: the mean absolute
/// difference, per channel in sRGB-encoded units (0 to 1), between an output's change from one
/// frame to the next and the truth's change, less one 8-bit step. The truth is rounded to 8
/// bits as an output is, and a difference of one step is the two roundings disagreeing on
/// which frame a slowly changing pixel steps: where everything moves a little each frame (a
/// panning camera), any output not bit-exact with the truth disagrees so on smooth shading,
/// and that invisible floor (one step, now and then, on every pixel) would hide the flicker
/// that shows. Aliased edges that crawl as the frames go by flicker; so does a history that
/// lags and catches up, or jitter that an average does not settle.
pub fn flicker<'a>(
    frames: impl IntoIterator<Item = (&'a image::RgbaImage, &'a Supersampled)>,
) -> f64 {
    let mut last: Option<(&image::RgbaImage, &Supersampled)> = None;
    let (mut sum, mut n) = (0.0, 0u64);
    for (out, truth) in frames {
        if let Some((last_out, last_truth)) = last {
            for (i, (now, before)) in out.pixels().zip(last_out.pixels()).enumerate() {
                for c in 0..3 {
                    let ours = (f64::from(now.0[c]) - f64::from(before.0[c])) / 255.0;
                    let want =
                        stored(truth.image.pixels[i][c]) - stored(last_truth.image.pixels[i][c]);
                    // A step of one is the two roundings disagreeing, not flicker.
                    sum += ((ours - want).abs() - 1.0 / 255.0).max(0.0);
                    n += 1;
                }
            }
        }
        last = Some((out, truth));
    }
    sum / n.max(1) as f64
}

/// Linear `v` as an 8-bit sRGB output stores it, in units of 0 to 1.
fn stored(v: f32) -> f64 {
    (linear_to_srgb(f64::from(v)) * 255.0).round() / 255.0
}

/// An anti-aliased output against [`supersampled`], in sRGB-encoded units (0 to 1, as the
/// output stores them).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AaError {
    /// Over the whole frame, every channel.
    pub rmse: f64,
    /// The largest difference of one channel over the whole frame.
    pub max: f64,
    /// Over the edge pixels only ([`Supersampled::edges`]).
    pub edge_rmse: f64,
    /// How many edge pixels `edge_rmse` is over.
    pub edge_pixels: usize,
}

/// Compares `output` (the camera's 8-bit sRGB output) with the supersampled truth.
pub fn aa_error(truth: &Supersampled, output: &image::RgbaImage) -> AaError {
    let (mut sq, mut edge_sq, mut max, mut edge_pixels) = (0.0, 0.0, 0.0f64, 0);
    for (i, p) in output.pixels().enumerate() {
        let t = truth.image.pixels[i];
        let mut px = 0.0;
        for (&ours, &want) in p.0.iter().zip(&t).take(3) {
            let e = f64::from(ours) / 255.0 - linear_to_srgb(f64::from(want));
            px += e * e;
            max = max.max(e.abs());
        }
        sq += px;
        if truth.edges[i] {
            edge_sq += px;
            edge_pixels += 1;
        }
    }
    let n = (output.width() * output.height()) as f64;
    AaError {
        rmse: (sq / (3.0 * n).max(1.0)).sqrt(),
        max,
        edge_rmse: (edge_sq / (3.0 * edge_pixels as f64).max(1.0)).sqrt(),
        edge_pixels,
    }
}

/// How far a camera's ambient occlusion is from its truths (see [`OcclusionTruth::error`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct OcclusionError {
    /// RMSE of the GPU's occlusion (as the lit pass reads it) against the ray-traced truth,
    /// over the pixels whose true visibility is under 0.95 (where occlusion matters).
    pub gpu_rays: f64,
    /// The same for the exact horizon integral over the GPU's depth: what screen space cannot
    /// see (surfaces behind the first, off screen, the thickness of what it sees).
    pub horizon_rays: f64,
    /// The GPU's occlusion against the exact horizon integral over the same pixels: what its
    /// sampling, resolution and denoising add.
    pub gpu_horizon: f64,
    /// Pixels compared.
    pub occluded: usize,
    /// The largest difference of the GPU's from the ray-traced truth over every pixel.
    pub max_gpu_rays: f64,
}

/// The GPU's occlusion of the camera's last frame at each of its pixels, read from its
/// occlusion target as the lit pass reads it (bilinearly at half resolution, a quarter texel up
/// and left: `occlusion_uv` in `lit.wgsl`); `None` where the plan has no ambient occlusion.
pub fn gpu_occlusion(
    renderer: &Renderer,
    camera: hecs::Entity,
    size: glam::UVec2,
) -> Option<Vec<f64>> {
    let (ao_size, ao) = renderer.read_ambient_occlusion(camera).ok()?;
    let scale = (size.as_dvec2() / ao_size.as_dvec2())
        .round()
        .max(DVec2::ONE);
    let at = |x: i64, y: i64| {
        let x = x.clamp(0, ao_size.x as i64 - 1) as u32;
        let y = y.clamp(0, ao_size.y as i64 - 1) as u32;
        f64::from(ao[(y * ao_size.x + x) as usize])
    };
    let mut out = Vec::with_capacity((size.x * size.y) as usize);
    for y in 0..size.y {
        for x in 0..size.x {
            let p = DVec2::new(x as f64 + 0.5, y as f64 + 0.5) / scale + 0.5 - 0.5 / scale - 0.5;
            let (x0, y0) = (p.x.floor(), p.y.floor());
            let (fx, fy) = (p.x - x0, p.y - y0);
            let (x0, y0) = (x0 as i64, y0 as i64);
            let top = at(x0, y0) * (1.0 - fx) + at(x0 + 1, y0) * fx;
            let bottom = at(x0, y0 + 1) * (1.0 - fx) + at(x0 + 1, y0 + 1) * fx;
            out.push(top * (1.0 - fy) + bottom * fy);
        }
    }
    Some(out)
}

/// The truths of the first camera's ambient occlusion in `scene`, and the GPU's occlusion, as
/// rendered last by `renderer` (its frame of `scene`): the ray-traced truth by `strata`² rays per
/// pixel, the exact horizon integral by 64 slices over the GPU's prepass depth.
pub struct OcclusionTruth {
    /// The ray-traced visibility per pixel (`None`: no surface).
    pub rays: Vec<Option<f64>>,
    /// The exact horizon integral per pixel.
    pub horizon: Vec<Option<f64>>,
    /// The GPU's, as the lit pass reads it.
    pub gpu: Vec<f64>,
}

impl OcclusionTruth {
    /// Computes the truths for `scene`'s first camera, which `renderer` rendered last.
    pub fn of(renderer: &Renderer, scene: &RenderScene, strata: u32) -> Result<Self, RenderError> {
        let camera = scene.cameras.first().ok_or(RenderError::NoCamera)?;
        let ao = camera.camera.ambient_occlusion.unwrap_or_default();
        let size = camera.camera.size;
        let gpu = gpu_occlusion(renderer, camera.entity, size)
            .ok_or_else(|| RenderError::Readback("the camera has no ambient occlusion".into()))?;
        let depth = renderer.read_prepass_depth(camera.entity)?;
        Ok(Self {
            rays: glint_reference::ambient_occlusion::ray_traced(scene, camera, &ao, strata),
            horizon: glint_reference::ambient_occlusion::horizon_integral(
                &depth,
                size,
                &camera.camera,
                &ao,
                64,
            ),
            gpu,
        })
    }

    /// The errors of [`OcclusionError`].
    pub fn error(&self) -> OcclusionError {
        let mut e = OcclusionError::default();
        let (mut gr, mut hr, mut gh) = (0.0, 0.0, 0.0);
        for ((g, r), h) in self.gpu.iter().zip(&self.rays).zip(&self.horizon) {
            let Some(r) = *r else { continue };
            e.max_gpu_rays = e.max_gpu_rays.max((g - r).abs());
            if r >= 0.95 {
                continue;
            }
            let h = h.unwrap_or(1.0);
            e.occluded += 1;
            gr += (g - r).powi(2);
            hr += (h - r).powi(2);
            gh += (g - h).powi(2);
        }
        let n = e.occluded.max(1) as f64;
        e.gpu_rays = (gr / n).sqrt();
        e.horizon_rays = (hr / n).sqrt();
        e.gpu_horizon = (gh / n).sqrt();
        e
    }
}

/// One frame of an auto-exposure run ([`exposure_fade_run`]).
#[derive(Clone, Copy, Debug)]
pub struct ExposureFrame {
    /// The exposure the GPU applied, in stops.
    pub gpu: f64,
    /// The truth: the same adaptation from the exposure metered in f64 over every pixel of each
    /// frame's HDR scene colour.
    pub truth: f64,
    /// What the truth metered this frame (where it is adapting toward).
    pub target: f64,
}

impl ExposureFrame {
    /// The GPU's error, in stops.
    pub fn error(&self) -> f64 {
        (self.gpu - self.truth).abs()
    }

    /// The truth has settled: it is within 0.05 stop of what it meters.
    pub fn settled(&self) -> bool {
        (self.truth - self.target).abs() < 0.05
    }
}

/// The scene [`crate::scenes::exposure_fade`] at `width` × `height` with `exposure` for its
/// auto exposure, every frame of `frames` rendered: the GPU's exposure against its truth, frame
/// by frame.
pub fn exposure_fade_run(
    renderer: &mut Renderer,
    exposure: &glint_scene::post::AutoExposure,
    frames: u64,
    (width, height): (u32, u32),
) -> Result<Vec<ExposureFrame>, RenderError> {
    use glint_reference::post::{Image, metered_exposure};
    let mut world = World::new();
    let camera = crate::scenes::exposure_fade(&mut world, width, height);
    if let Ok(mut cam) = world.get::<&mut glint_scene::Camera>(camera) {
        cam.post.effects[0] = exposure.clone().into();
    }
    // A cut on the first frame: a renderer that drew this camera entity before (another run's
    // world) starts afresh, as the truth does.
    world
        .insert_one(camera, glint_scene::Teleported)
        .expect("the camera was just spawned");
    let mut time = Time::default();
    let role = glint_render::post::auto_exposure::EXPOSURE;
    let mut out = Vec::new();
    let mut truth: Option<f64> = None;
    for frame in 0..=frames {
        if frame > 0 {
            glint_scene::step(&mut world, &mut time, crate::scenes::exposure_fade_step);
        } else {
            crate::scenes::exposure_fade_step(&mut world, &time);
        }
        let frames = renderer.render(&extract(&world, &time))?;
        let gpu = renderer.read_target(frames[0].camera, role)?.pixels[0][0];
        let scene = Image::from_hdr(&renderer.read_scene_color(frames[0].camera)?);
        let target = metered_exposure(&scene, exposure, 1);
        let adapted = match truth {
            Some(last) => exposure.adapt(last, target, time.dt()),
            None => target,
        };
        truth = Some(adapted);
        out.push(ExposureFrame {
            gpu: f64::from(gpu),
            truth: adapted,
            target,
        });
    }
    Ok(out)
}
