//! The report's studies: one registration each in [`STUDIES`] (a name, what it measures
//! against, which pixels matter, and the function that measures it), so a new effect adds its
//! rows without touching the others. Each function returns its settings in order of rising
//! quality, the default marked.

use glint::ground_truth::{
    aa_error, motion_blur, motion_blur_of_world, shadow_error, supersampled, thin_lens,
};
use glint::prelude::*;
use glint::reference::post::{Image, bloom_ideal, box_blur, gaussian_blur, run_stack};
use glint::reference::{image_error, raycast, render_reference};
use glint::render::Frame;
use glint::scene::{ShadowFilter, ShadowSettings};
use glint::scenes::{MotionScene, motion_scene};
use glint::test_images::{hdr_spots, photo_like};

use super::{Bench, Row};

/// What a study's settings are, which decides its verdict line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Settings {
    /// Steps of one quality against one truth: time traded for error.
    Qualities,
    /// Sizes of an effect (a blur's radius, a tile size): each its own result.
    Sizes,
    /// Looks (bloom's reach): each setting against its own ideal.
    Looks,
    /// Different methods against one truth (anti-aliasing modes, shadow filters).
    Methods,
    /// One row per scene, not a setting to choose.
    Scenes,
}

impl Settings {
    /// Whether the settings trade time for error along one axis.
    pub fn is_tradeoff(self) -> bool {
        self == Settings::Qualities
    }

    /// The report's line for settings that are not a trade-off.
    pub fn verdict(self) -> &'static str {
        match self {
            Settings::Qualities => "",
            Settings::Sizes => {
                "These settings are sizes, not qualities: each is an effect of its own, so there is no front to lie on."
            }
            Settings::Looks => {
                "These settings are looks, not qualities: each is measured against its own ideal, so there is no front to lie on."
            }
            Settings::Methods => {
                "These settings are methods, not steps of one quality: each is measured against the same truth, so compare their rows (time against error) directly; a method off the front still has what the others lack."
            }
            Settings::Scenes => {
                "One row per scene: a measurement of precision, not a setting to choose."
            }
        }
    }
}

pub struct Study {
    pub name: &'static str,
    /// File name of its plot.
    pub slug: &'static str,
    pub about: &'static str,
    pub truth: &'static str,
    /// What "RMSE where it matters" is measured over.
    pub region: &'static str,
    /// What its settings are: steps of one quality (a front, a default on it, error falling
    /// with quality), or sizes, looks, methods or scenes to compare row by row.
    pub kind: Settings,
    pub run: fn(&mut Bench) -> Vec<Row>,
}

/// Pixels an effect changes: where the truth differs from the effect's input.
const CHANGED: &str = "pixels the truth changes by over 0.01 from the effect's input";

pub static STUDIES: &[Study] = &[
    Study {
        name: "Gaussian blur",
        slug: "gaussian",
        about: "Separable Gaussian, σ = 6 px, its kernel cut at extent × σ (the setting).",
        truth: "an f64 convolution with taps to 8σ",
        region: CHANGED,
        kind: Settings::Qualities,
        run: gaussian,
    },
    Study {
        name: "Box blur",
        slug: "box_blur",
        about: "Separable box blur of radius r: exact by construction, so its error is the HDR target's f16 rounding; the radius is a size, not a quality.",
        truth: "an f64 box average",
        region: CHANGED,
        kind: Settings::Sizes,
        run: box_blur_study,
    },
    Study {
        name: "Kawase blur",
        slug: "kawase",
        about: "The dual-filter Kawase blur (offset 1): a chain of half-size downsamples and upsamples, a cheap stand-in for a wide Gaussian. Each iteration count is a width of its own, measured against the Gaussian of the same spread (its f64 version's second moment), so the error says how Gaussian the look is; compare its time with the Gaussian study's.",
        truth: "an f64 Gaussian of the same second moment (taps to 8σ)",
        region: CHANGED,
        kind: Settings::Looks,
        run: kawase_study,
    },
    Study {
        name: "Bloom",
        slug: "bloom",
        about: "Threshold, a downsampled chain of `levels` Gaussian levels and an additive composite, on an image of HDR spots. The levels set the glow's reach, so each setting has its own truth: a look, not a quality. (Measured: the cost hardly grows with the levels, as the full-resolution threshold and composite dominate, and each setting's error against its own ideal falls as the chain gets longer.)",
        truth: "the same bloom computed at full resolution in f64 (`bloom_ideal`)",
        region: CHANGED,
        kind: Settings::Looks,
        run: bloom,
    },
    Study {
        name: "Depth of field",
        slug: "dof",
        about: "Gather depth of field (focus 8, aperture 0.5, radius ≤ 12 px): samples per pixel, at half or full resolution.",
        truth: "the average of many thin-lens renders (aperture samples)",
        region: CHANGED,
        kind: Settings::Qualities,
        run: dof,
    },
    Study {
        name: "Motion blur: translation",
        slug: "motion_translation",
        about: "True motion blur (shutter 1, per-object velocity, tile max 16 px) on a cube crossing 16 px a frame: gather samples per pixel.",
        truth: "the average of many sub-frame renders over the open shutter",
        region: "the streaks: pixels the truth changes by over 0.01 from the sharp frame",
        kind: Settings::Qualities,
        run: |b| {
            motion(
                b,
                MotionScene::TranslatingCube {
                    pixels_per_frame: 16,
                },
                3,
            )
        },
    },
    Study {
        name: "Motion blur: rotation",
        slug: "motion_rotation",
        about: "The same on a spinning wheel (velocity varies along each spoke).",
        truth: "the average of many sub-frame renders over the open shutter",
        region: "the streaks: pixels the truth changes by over 0.01 from the sharp frame",
        kind: Settings::Qualities,
        run: |b| motion(b, MotionScene::SpinningWheel, 3),
    },
    Study {
        name: "Motion blur: toward the camera",
        slug: "motion_toward",
        about: "The same on an object moving toward the camera (radial streaks, scale change).",
        truth: "the average of many sub-frame renders over the open shutter",
        region: "the streaks: pixels the truth changes by over 0.01 from the sharp frame",
        kind: Settings::Qualities,
        run: |b| motion(b, MotionScene::TowardCamera, 5),
    },
    Study {
        name: "Motion blur: thin fast object",
        slug: "motion_thin",
        about: "The same on a thin bar moving much farther than its width in a frame.",
        truth: "the average of many sub-frame renders over the open shutter",
        region: "the streaks: pixels the truth changes by over 0.01 from the sharp frame",
        kind: Settings::Qualities,
        run: |b| motion(b, MotionScene::ThinFastObject, 2),
    },
    Study {
        name: "Motion blur: crossing limbs",
        slug: "motion_limbs",
        about: "The same on two skinned legs running, seen from the side: each swings at the hip and bends at the knee, and they cross each other, moving opposite ways, during the shutter. The first row is the sharp frame, for scale.",
        truth: "the average of many sub-frame renders of the animated world over the open shutter (the skeleton posed at each instant)",
        region: "the streaks: pixels the truth changes by over 0.01 from the sharp frame",
        kind: Settings::Qualities,
        run: |b| motion(b, MotionScene::CrossingLimbs, 3),
    },
    Study {
        name: "Motion blur: a walking character",
        slug: "motion_walker",
        about: "The same on CesiumMan (a glTF sample by others: real skinned limbs on a textured body) walking, seen from the side, pooled over a stretch of its walk (every 8th frame from 8 to 64). Much of what moves moves under a pixel a frame. Left out where `../shared/gltf-samples/CesiumMan` is absent. The first row is the sharp frame, for scale.",
        truth: "the average of many sub-frame renders of the animated world over the open shutter (the skeleton posed at each instant)",
        region: "the streaks: pixels the truth changes by over 0.01 from the sharp frame",
        kind: Settings::Qualities,
        run: motion_walker,
    },
    Study {
        name: "Motion blur: tile size",
        slug: "motion_tiles",
        about: "Tile size of the velocity max passes on the spinning wheel at 16 samples: a streak reaches one tile into its neighbours.",
        truth: "the average of many sub-frame renders over the open shutter",
        region: "the streaks: pixels the truth changes by over 0.01 from the sharp frame",
        kind: Settings::Sizes,
        run: motion_tiles,
    },
    Study {
        name: "Shadows: resolution",
        slug: "shadows_resolution",
        about: "Cascaded shadow maps (3 cascades, 3×3 PCF) of a sphere, a cube and a thin pole over a plane: the map's resolution. Time: shadow pass + lit pass.",
        truth: "ray-traced shadows in f64 (a shadow ray per pixel)",
        region: "the fraction of pixels, away from edges, in the wrong lit/shadowed state",
        kind: Settings::Qualities,
        run: shadows_resolution,
    },
    Study {
        name: "Shadows: filter",
        slug: "shadows_filter",
        about: "The same at 2048²: hard, 3×3 PCF and a 16-tap rotated Poisson disc.",
        truth: "ray-traced shadows in f64 (a shadow ray per pixel)",
        region: "the fraction of pixels, away from edges, in the wrong lit/shadowed state",
        kind: Settings::Methods,
        run: shadows_filter,
    },
    Study {
        name: "Anti-aliasing: showcase",
        slug: "antialiasing",
        about: "The showcase scene tonemapped, errors in sRGB-encoded units: no AA, FXAA, SMAA 1×, MSAA 2× (where the adapter has it) and 4×, MSAA 4× + FXAA or SMAA. Time: the whole frame. Modes, not one quality axis: FXAA on top of MSAA trades detail for smoother edges.",
        truth: "the output supersampled 16× (4 × 4 per pixel)",
        region: "the edge pixels (whose samples differ: edges, wires, highlights)",
        kind: Settings::Methods,
        run: |b| antialiasing(b, glint::scenes::showcase, 30),
    },
    Study {
        name: "Anti-aliasing: wires",
        slug: "antialiasing_wires",
        about: "The same on thin wires and a turning bar, where FXAA smears what MSAA keeps.",
        truth: "the output supersampled 16× (4 × 4 per pixel)",
        region: "the edge pixels (whose samples differ: edges, wires, highlights)",
        kind: Settings::Methods,
        run: |b| antialiasing(b, glint::scenes::wires, 40),
    },
    Study {
        name: "Anti-aliasing: arena",
        slug: "antialiasing_arena",
        about: "The same on the game's arena (its walls, pillars and ship from above): which mode the game uses is chosen here.",
        truth: "the output supersampled 16× (4 × 4 per pixel)",
        region: "the edge pixels (whose samples differ: edges, wires, highlights)",
        kind: Settings::Methods,
        run: |b| antialiasing(b, glint::app::demos::arena::build, 30),
    },
    Study {
        name: "Temporal anti-aliasing",
        slug: "temporal_antialiasing",
        about: "TAA (blend 0.1, Halton 2, 3 jitter over 16 frames, a Catmull-Rom history along the nearest surface's velocity, dropped where reprojected depth disagrees) with variance or min/max clipping in YCoCg, against no anti-aliasing, every frame of a run: the showcase held still (only the jitter moves), a cube translating 2 px a frame over black, the showcase and the wires with the camera turning at 0.1 rad/s (a quarter pixel a frame) and their things still, a wheel turning at 2 rad/s, skinned legs swinging, a bar 3 px wide moving 3 px a frame (the motion scenes' camera rolled 4° so the backdrop's tiles do not line up with the pixels; 76 frames each; the first 16, the history's warm-up, are not counted), a cube that stops (the 9 frames from its stop on) and the background the translating cube uncovered in the last 4 frames (the aliased frame is exact there: black). Errors in sRGB-encoded units; flicker is the mean absolute difference between the output's change from one frame to the next and the truth's (rounded to 8 bits), less one 8-bit step (two roundings disagreeing on the frame a slow pixel steps on). Time: the whole frame.",
        truth: "each frame supersampled 16× (4 × 4 per pixel, no jitter)",
        region: "the edge pixels of each frame's truth (for the uncovered background: those pixels)",
        kind: Settings::Methods,
        run: temporal_antialiasing,
    },
    Study {
        name: "Auto exposure",
        slug: "auto_exposure",
        about: "A floor and boxes under a sun and an ambient light that fade from daylight to a dim room (eight stops down over two seconds), hold, and come back; every frame rendered (eight seconds at 60 Hz). Errors in stops of the exposure applied: its default speeds (up 1/s, down 3/s), faster and slower ones. Time: the histogram, adapt and store passes at the study's size.",
        truth: "the exposure metered in f64 over every pixel of each frame's HDR scene colour (the GPU meters at most 16,384 samples, the centre of each s × s cell: every 2nd pixel each way at 320×180, every 8th at 1280×720), adapted by the same closed form",
        region: "the frames where the truth has settled (within 0.05 stop of what it meters)",
        kind: Settings::Methods,
        run: auto_exposure,
    },
    Study {
        name: "Environment lighting",
        slug: "environment",
        about: "Five spheres (diffuse; shininess 1, 30, 400, 5000) on a plane lit by the project's sky alone: the irradiance's spherical-harmonic order, the prefiltered cube's size (its levels follow: down to 2² faces) and its prefilter samples per texel. Time: the prefilter, paid once when the environment changes (a frame costs the same at every setting).",
        truth: "the same terms integrated against the map itself in f64 (cells of the map for the diffuse and wide lobes, 4096 stratified lobe samples for sharp ones)",
        region: "the spheres' interior pixels",
        kind: Settings::Qualities,
        run: environment,
    },
    Study {
        name: "Ambient occlusion: quality",
        slug: "ambient_occlusion",
        about: "GTAO (radius 1, falloff 0.2) on the corner scene (a crease, a sphere in a corner, a cube on the floor, a thin pole): slices × steps per side, at half or full resolution, each denoised by its 3 × 3 rotation block. Errors are of the occlusion term itself (visibility 0–1, as the lit pass reads it), not of colour. Time: the depth prepass, the search and the denoise.",
        truth: "f64 ambient occlusion by 144 stratified cosine-weighted rays per pixel against the scene's triangles, with the same radius and falloff",
        region: "pixels whose true visibility is under 0.95 (where occlusion shows)",
        kind: Settings::Qualities,
        run: ambient_occlusion_quality,
    },
    Study {
        name: "Ambient occlusion: what screen space sees",
        slug: "ambient_occlusion_scenes",
        about: "Per scene, at the default setting (time: the occlusion passes and the lit pass): the exact horizon integral over the GPU's own depth (64 slices, every texel: the best a depth buffer allows, so its error is what screen space cannot see — surfaces behind the first, off screen, and the thickness of what it sees), GTAO as the GPU computes it, and no occlusion. Region: the occlusion term's RMSE; whole frame: the lit image's (HDR) against the reference shaded with the rays' occlusion.",
        truth: "the f64 reference shading with the ray-traced occlusion (144 rays per pixel)",
        region: "the occlusion term, on pixels whose true visibility is under 0.95",
        kind: Settings::Scenes,
        run: ambient_occlusion_scenes,
    },
    Study {
        name: "Lighting precision",
        slug: "lighting",
        about: "The lit pass into its f16 HDR target, per scene (a mode, not a quality: the engine has one HDR format; f32 is not offered, so there is no f16-against-f32 row).",
        truth: "the f64 ray-cast reference shading",
        region: "interior pixels (the 3×3 neighbourhood meets one surface: no silhouette)",
        kind: Settings::Scenes,
        run: lighting,
    },
];

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(0.0)
}

/// GPU ms of the passes whose names start with one of `prefixes` (all passes for none).
fn prefixes_ms(frame: &Frame, prefixes: &[&str]) -> f64 {
    frame
        .timings
        .iter()
        .filter(|t| prefixes.is_empty() || prefixes.iter().any(|p| t.pass.starts_with(p)))
        .map(|t| t.gpu_ms)
        .sum()
}

/// (RMSE, max) of `out` against `truth`, and the RMSE over the pixels where `truth` differs
/// from `input` by over 0.01 (0 where there are none).
fn errors(out: &HdrImage, truth: &HdrImage, input: &HdrImage) -> (f64, f64, f64) {
    let e = image_error(out, truth);
    let (mut sum, mut n) = (0.0, 0usize);
    for y in 0..truth.height {
        for x in 0..truth.width {
            let (t, i, o) = (truth.get(x, y), input.get(x, y), out.get(x, y));
            let changed = (0..3).any(|c| (t[c] - i[c]).abs() > 0.01);
            if changed {
                for c in 0..3 {
                    let d = (o[c] - t[c]) as f64;
                    sum += d * d;
                }
                n += 3;
            }
        }
    }
    (
        e.rmse,
        e.max,
        if n > 0 { (sum / n as f64).sqrt() } else { 0.0 },
    )
}

fn camera(size: u32, effects: Vec<PostEffect>) -> Camera {
    Camera {
        post: PostStack::new(effects),
        ..Camera::default().with_size(size, size)
    }
}

/// One setting to time: a stack run on a fixed image, or a scene rendered.
enum Case<'a> {
    Image { camera: Camera, input: &'a HdrImage },
    Scene(RenderScene),
}

/// Times every case `b.runs` times, interleaved (run k of every case before run k + 1, after a
/// warm-up round; each timed frame after an untimed one of the same case), so that a slow phase of the machine weighs on every setting alike: per
/// case, the median GPU ms of the passes whose names start with one of `prefixes` (all passes
/// for none), and its last frame. Each case renders as a camera of its own, so its plan stays steady.
fn time_cases<T>(
    b: &mut Bench,
    cases: &mut [Case],
    prefixes: &[&str],
    read: impl Fn(&Renderer, &Frame) -> T,
) -> Vec<(f64, T)> {
    let mut ids = World::new();
    let keys: Vec<Entity> = cases.iter().map(|_| ids.spawn(())).collect();
    for (case, &key) in cases.iter_mut().zip(&keys) {
        if let Case::Scene(scene) = case {
            scene.cameras.truncate(1);
            scene.cameras[0].entity = key;
        }
    }
    let r = &mut b.renderer;
    let render = |r: &mut Renderer, case: &Case, key: Entity| match case {
        Case::Image { camera, input } => r.render_image(key, camera, input, None, 0).unwrap(),
        Case::Scene(scene) => r.render(scene).unwrap().remove(0),
    };
    let mut times = vec![Vec::new(); cases.len()];
    for run in 0..b.runs + 1 {
        for (i, case) in cases.iter().enumerate() {
            // A frame that settles the case (a scene's renderer state follows the cameras of
            // its last frame, so switching remakes targets), then the timed one.
            render(r, case, keys[i]);
            let frame = render(r, case, keys[i]);
            if run >= 1 {
                times[i].push(prefixes_ms(&frame, prefixes));
            }
        }
    }
    // The renderer keeps the targets of the cameras its last frame drew: each case's result is
    // read right after one more frame of it.
    let results: Vec<T> = cases
        .iter()
        .enumerate()
        .map(|(i, case)| {
            let frame = render(r, case, keys[i]);
            read(r, &frame)
        })
        .collect();
    times.into_iter().map(median).zip(results).collect()
}

/// A case's HDR result: its stack's final target.
fn hdr_result(r: &Renderer, frame: &Frame) -> HdrImage {
    r.read_target(frame.camera, frame.plan.final_hdr_target())
        .unwrap()
}

fn scene_color(r: &Renderer, frame: &Frame) -> HdrImage {
    r.read_scene_color(frame.camera).unwrap()
}

fn gaussian(b: &mut Bench) -> Vec<Row> {
    let (size, sigma) = b.pick((256, 6.0), (128, 4.0));
    let photo = photo_like(size, size);
    let truth =
        gaussian_blur(&Image::from_hdr(&photo), sigma as f64, (8.0 * sigma) as u32).to_hdr();
    let default = GaussianBlur::default().extent;
    let extents = [1.0, 1.5, 2.0, 3.0, 4.0];
    let mut cases: Vec<Case> = extents
        .iter()
        .map(|&extent| Case::Image {
            camera: camera(
                size,
                vec![
                    GaussianBlur {
                        sigma,
                        extent,
                        ..Default::default()
                    }
                    .into(),
                ],
            ),
            input: &photo,
        })
        .collect();
    let timed = time_cases(b, &mut cases, &["gaussian"], hdr_result);
    extents
        .iter()
        .zip(&timed)
        .map(|(&extent, (gpu_ms, out))| {
            let (rmse, max, region_rmse) = errors(out, &truth, &photo);
            let taps = 2 * (sigma * extent).ceil() as u32 + 1;
            Row {
                setting: format!("extent {extent}σ ({taps} taps)"),
                gpu_ms: *gpu_ms,
                rmse,
                max,
                region_rmse,
                default: extent == default,
                flicker: None,
            }
        })
        .collect()
}

fn box_blur_study(b: &mut Bench) -> Vec<Row> {
    let size = b.pick(256, 64);
    let photo = photo_like(size, size);
    let radii = [1, 2, 4, 8];
    let mut cases: Vec<Case> = radii
        .iter()
        .map(|&radius| Case::Image {
            camera: camera(
                size,
                vec![
                    BoxBlur {
                        radius,
                        ..Default::default()
                    }
                    .into(),
                ],
            ),
            input: &photo,
        })
        .collect();
    let timed = time_cases(b, &mut cases, &["box"], hdr_result);
    radii
        .iter()
        .zip(&timed)
        .map(|(&radius, (gpu_ms, out))| {
            let truth = box_blur(&Image::from_hdr(&photo), radius).to_hdr();
            let (rmse, max, region_rmse) = errors(out, &truth, &photo);
            Row {
                setting: format!("radius {radius}"),
                gpu_ms: *gpu_ms,
                rmse,
                max,
                region_rmse,
                default: false,
                flicker: None,
            }
        })
        .collect()
}

/// σ per axis of the f64 Kawase blur of `iterations`: half the second moment of a blurred dot.
fn kawase_sigma(iterations: u32) -> f64 {
    let n = 256u32;
    let mut dot = HdrImage::new(n, n);
    dot.pixels[(n / 2 * n + n / 2) as usize] = [1.0, 1.0, 1.0, 1.0];
    let stack = PostStack::new([kawase(iterations)]);
    let cam = camera(n, stack.effects.clone());
    let out = run_stack(&stack, &cam, &dot, None, 0, None).expect("the f64 Kawase blur");
    let centre = n as f64 / 2.0 + 0.5;
    let (mut sum, mut m2) = (0.0, 0.0);
    for y in 0..n {
        for x in 0..n {
            let v = out.pixels[(y * n + x) as usize][1] as f64;
            sum += v;
            m2 += v * ((x as f64 + 0.5 - centre).powi(2) + (y as f64 + 0.5 - centre).powi(2));
        }
    }
    (m2 / sum / 2.0).sqrt()
}

fn kawase(iterations: u32) -> PostEffect {
    KawaseBlur {
        iterations,
        offset: 1.0,
        ..Default::default()
    }
    .into()
}

fn kawase_study(b: &mut Bench) -> Vec<Row> {
    let size = b.pick(256, 64);
    let photo = photo_like(size, size);
    let counts = [1, 2, 3, 4, 5];
    let mut cases: Vec<Case> = counts
        .iter()
        .map(|&n| Case::Image {
            camera: camera(size, vec![kawase(n)]),
            input: &photo,
        })
        .collect();
    let timed = time_cases(b, &mut cases, &["kawase"], hdr_result);
    counts
        .iter()
        .zip(&timed)
        .map(|(&n, (gpu_ms, out))| {
            let sigma = kawase_sigma(n);
            let truth = gaussian_blur(&Image::from_hdr(&photo), sigma, (8.0 * sigma).ceil() as u32)
                .to_hdr();
            let (rmse, max, region_rmse) = errors(out, &truth, &photo);
            Row {
                setting: match n {
                    1 => format!("1 iteration (σ {sigma:.1} px)"),
                    _ => format!("{n} iterations (σ {sigma:.1} px)"),
                },
                gpu_ms: *gpu_ms,
                rmse,
                max,
                region_rmse,
                default: false,
                flicker: None,
            }
        })
        .collect()
}

fn bloom(b: &mut Bench) -> Vec<Row> {
    let size = b.pick(256, 64);
    let spots = hdr_spots(size, size);
    let default = Bloom::default().levels;
    let levels = [1, 2, 3, 4, 6];
    let bloom_of = |levels| Bloom {
        levels,
        ..Default::default()
    };
    let mut cases: Vec<Case> = levels
        .iter()
        .map(|&l| Case::Image {
            camera: camera(size, vec![bloom_of(l).into()]),
            input: &spots,
        })
        .collect();
    let timed = time_cases(b, &mut cases, &["bloom"], hdr_result);
    levels
        .iter()
        .zip(&timed)
        .map(|(&levels, (gpu_ms, out))| {
            let truth = bloom_ideal(&Image::from_hdr(&spots), &bloom_of(levels)).to_hdr();
            let (rmse, max, region_rmse) = errors(out, &truth, &spots);
            Row {
                setting: format!("{levels} levels"),
                gpu_ms: *gpu_ms,
                rmse,
                max,
                region_rmse,
                default: levels == default,
                flicker: None,
            }
        })
        .collect()
}

fn dof(b: &mut Bench) -> Vec<Row> {
    let dof = DepthOfField {
        focus_distance: 8.0,
        aperture: 0.5,
        max_radius: 12.0,
        ..Default::default()
    };
    // Quick mode keeps the full size: at 128² the half-resolution path's five passes cost
    // about what the full path's four do (each pass has a fixed cost on lavapipe), so the
    // default's place on the front would be decided by noise.
    let (size, truth_samples) = b.pick((192, 128), (192, 24));
    let (world, cam) = glint::scenes::dof_test_scene(size);
    let scene = extract(&world, &Time::default());
    let truth = thin_lens(&mut b.renderer, &scene, 0, &dof, truth_samples).unwrap();
    let sharp = {
        let f = b.renderer.render(&scene).unwrap();
        b.renderer.read_scene_color(f[0].camera).unwrap()
    };
    let default = DepthOfField::default();
    let settings = [(true, 8), (true, 16), (true, 32), (false, 32), (false, 64)];
    let mut cases: Vec<Case> = settings
        .iter()
        .map(|&(half_resolution, samples)| {
            world.get::<&mut Camera>(cam).unwrap().post = PostStack::new([DepthOfField {
                samples,
                half_resolution,
                ..dof.clone()
            }
            .into()]);
            Case::Scene(extract(&world, &Time::default()))
        })
        .collect();
    let timed = time_cases(b, &mut cases, &["dof"], hdr_result);
    settings
        .iter()
        .zip(&timed)
        .map(|(&(half_resolution, samples), (gpu_ms, out))| {
            let (rmse, max, region_rmse) = errors(out, &truth, &sharp);
            Row {
                setting: format!(
                    "{samples} samples, {} resolution",
                    if half_resolution { "half" } else { "full" }
                ),
                gpu_ms: *gpu_ms,
                rmse,
                max,
                region_rmse,
                default: samples == default.samples && half_resolution == default.half_resolution,
                flicker: None,
            }
        })
        .collect()
}

/// `world` stepped from frame 0 to `frame` on the fixed step, and its clock.
fn stepped(mut world: World, frame: u64) -> (World, Time) {
    let mut time = Time::default();
    while time.frame < frame {
        step(&mut world, &mut time, animate);
    }
    animate(&mut world, &time);
    (world, time)
}

fn motion_rows(
    b: &mut Bench,
    kind: MotionScene,
    frame: u64,
    settings: &[(u32, u32)],
    label: fn(u32, u32) -> String,
) -> Vec<Row> {
    let (w, h) = b.pick((256, 192), (96, 72));
    let mut world = World::new();
    let cam = motion_scene(&mut world, kind, w, h);
    let (mut world, time) = stepped(world, frame);
    let scene = extract(&world, &time);
    let subframes = b.pick(256, 32);
    let truth = if kind == MotionScene::CrossingLimbs {
        // Limbs turn about joints: pose the skeleton at each instant rather than interpolate
        // the two frames' joint matrices.
        motion_blur_of_world(
            &mut b.renderer,
            &mut world,
            &time,
            animate,
            0,
            1.0,
            subframes,
        )
    } else {
        motion_blur(&mut b.renderer, &scene, 0, 1.0, subframes)
    }
    .unwrap();
    let sharp = {
        let f = b.renderer.render(&scene).unwrap();
        b.renderer.read_scene_color(f[0].camera).unwrap()
    };
    let default = MotionBlur::default();
    let mut cases: Vec<Case> = settings
        .iter()
        .map(|&(samples, tile_size)| {
            world.get::<&mut Camera>(cam).unwrap().post = blur_stack(samples, tile_size);
            Case::Scene(extract(&world, &time))
        })
        .collect();
    let timed = time_cases(b, &mut cases, &["motion"], hdr_result);
    let sharp_row = (kind == MotionScene::CrossingLimbs).then(|| sharp_row(&sharp, &truth));
    let blurred = settings
        .iter()
        .zip(&timed)
        .map(|(&(samples, tile_size), (gpu_ms, out))| {
            let (rmse, max, region_rmse) = errors(out, &truth, &sharp);
            Row {
                setting: label(samples, tile_size),
                gpu_ms: *gpu_ms,
                rmse,
                max,
                region_rmse,
                default: samples == default.samples && tile_size == default.tile_size,
                flicker: None,
            }
        });
    sharp_row.into_iter().chain(blurred).collect()
}

/// The walking character's rows: at each frame of a stretch of its walk, the truth, the sharp
/// frame and each setting's blurred frame, stacked into one image apiece so that the errors pool
/// over every frame (the times are medians over the frames). None without the sample model.
fn motion_walker(b: &mut Bench) -> Vec<Row> {
    let Some(path) = glint::scenes::shared_sample("CesiumMan") else {
        return Vec::new();
    };
    let (w, h) = b.pick((256, 192), (96, 72));
    let frames: Vec<u64> = b.pick((8..=64).step_by(8).collect(), vec![16, 40, 56]);
    let subframes = b.pick(256, 32);
    let samples = [4, 8, 16, 32];
    let mut world = World::new();
    let cam = glint::scenes::walker_from_side(&mut world, &path, w, h).expect("the sample loads");
    let mut time = Time::default();
    let (mut truths, mut sharps) = (Vec::new(), Vec::new());
    let mut blurred: Vec<Vec<HdrImage>> = vec![Vec::new(); samples.len()];
    let mut times: Vec<Vec<f64>> = vec![Vec::new(); samples.len()];
    for &frame in &frames {
        while time.frame < frame {
            step(&mut world, &mut time, animate);
        }
        world.get::<&mut Camera>(cam).unwrap().post = PostStack::default();
        let truth = motion_blur_of_world(
            &mut b.renderer,
            &mut world,
            &time,
            animate,
            0,
            1.0,
            subframes,
        );
        truths.push(truth.unwrap());
        let f = b.renderer.render(&extract(&world, &time)).unwrap();
        sharps.push(b.renderer.read_scene_color(f[0].camera).unwrap());
        let mut cases: Vec<Case> = samples
            .iter()
            .map(|&samples| {
                world.get::<&mut Camera>(cam).unwrap().post = blur_stack(samples, 16);
                Case::Scene(extract(&world, &time))
            })
            .collect();
        let timed = time_cases(b, &mut cases, &["motion"], hdr_result);
        for (k, (gpu_ms, out)) in timed.into_iter().enumerate() {
            times[k].push(gpu_ms);
            blurred[k].push(out);
        }
    }
    let (truth, sharp) = (stacked(&truths), stacked(&sharps));
    let sharp_row = sharp_row(&sharp, &truth);
    let default = MotionBlur::default();
    let rows = samples
        .iter()
        .zip(blurred)
        .zip(times)
        .map(|((&n, out), mut ms)| {
            let (rmse, max, region_rmse) = errors(&stacked(&out), &truth, &sharp);
            ms.sort_by(f64::total_cmp);
            Row {
                setting: format!("{n} samples"),
                gpu_ms: ms[ms.len() / 2],
                rmse,
                max,
                region_rmse,
                default: n == default.samples && default.tile_size == 16,
                flicker: None,
            }
        });
    std::iter::once(sharp_row).chain(rows).collect()
}

/// The motion-blur studies' stack: an open shutter, `samples` and `tile_size`.
fn blur_stack(samples: u32, tile_size: u32) -> PostStack {
    PostStack::new([MotionBlur {
        shutter_angle: 1.0,
        samples,
        tile_size,
        max_radius: 48.0,
        ..Default::default()
    }
    .into()])
}

/// The row of the sharp frame against the truth, for scale.
fn sharp_row(sharp: &HdrImage, truth: &HdrImage) -> Row {
    let (rmse, max, region_rmse) = errors(sharp, truth, sharp);
    Row {
        setting: "the sharp frame (no blur)".into(),
        gpu_ms: 0.0,
        rmse,
        max,
        region_rmse,
        default: false,
        flicker: None,
    }
}

/// Images of one size, one above the other.
fn stacked(images: &[HdrImage]) -> HdrImage {
    HdrImage {
        width: images[0].width,
        height: images.iter().map(|i| i.height).sum(),
        pixels: images
            .iter()
            .flat_map(|i| i.pixels.iter().copied())
            .collect(),
    }
}

fn motion(b: &mut Bench, kind: MotionScene, frame: u64) -> Vec<Row> {
    let settings = [(4, 16), (8, 16), (16, 16), (32, 16)];
    motion_rows(b, kind, frame, &settings, |s, _| format!("{s} samples"))
}

fn motion_tiles(b: &mut Bench) -> Vec<Row> {
    let settings = [(16, 8), (16, 16), (16, 32), (16, 64)];
    motion_rows(b, MotionScene::SpinningWheel, 3, &settings, |_, t| {
        format!("tiles of {t} px")
    })
}

fn shadow_rows(
    b: &mut Bench,
    settings: &[ShadowSettings],
    label: fn(&ShadowSettings) -> String,
) -> Vec<Row> {
    let (w, h) = b.pick((640, 360), (160, 90));
    b.renderer.set_scene_color_readable(true);
    let default = ShadowSettings::default();
    let scenes: Vec<RenderScene> = settings
        .iter()
        .map(|settings| {
            let mut world = World::new();
            let sun = Vec3::new(-1.0, -0.7, -0.6);
            glint::scenes::shadow_scene(&mut world, sun, Some(*settings), Vec3::ZERO, w, h);
            extract(&world, &Time::default())
        })
        .collect();
    let mut cases: Vec<Case> = scenes.iter().cloned().map(Case::Scene).collect();
    let timed = time_cases(b, &mut cases, &["shadow", "lit"], scene_color);
    let rows = settings
        .iter()
        .zip(scenes.iter().zip(&timed))
        .map(|(settings, (scene, (gpu_ms, gpu)))| {
            let gpu_ms = *gpu_ms;
            let e = shadow_error(scene, gpu).unwrap();
            let truth = render_reference(scene, &scene.cameras[0]).0;
            Row {
                setting: label(settings),
                gpu_ms,
                rmse: e.rmse,
                max: image_error(gpu, &truth).max,
                region_rmse: e.wrong_fraction(),
                default: settings.resolution == default.resolution
                    && settings.filter == default.filter,
                flicker: None,
            }
        })
        .collect();
    b.renderer.set_scene_color_readable(false);
    rows
}

fn shadows_resolution(b: &mut Bench) -> Vec<Row> {
    let settings: Vec<ShadowSettings> = [512, 1024, 2048, 4096]
        .into_iter()
        .map(|resolution| ShadowSettings {
            resolution,
            ..Default::default()
        })
        .collect();
    shadow_rows(b, &settings, |s| format!("{0}² PCF 3×3", s.resolution))
}

fn shadows_filter(b: &mut Bench) -> Vec<Row> {
    let settings: Vec<ShadowSettings> = [
        ShadowFilter::Hard,
        ShadowFilter::Pcf3x3,
        ShadowFilter::Poisson16,
    ]
    .into_iter()
    .map(|filter| ShadowSettings {
        resolution: 2048,
        filter,
        ..Default::default()
    })
    .collect();
    shadow_rows(b, &settings, |s| format!("2048², {:?}", s.filter))
}

fn antialiasing(b: &mut Bench, build: fn(&mut World, u32, u32) -> Entity, frame: u64) -> Vec<Row> {
    let (w, h) = b.pick((640, 360), (160, 90));
    let mut world = World::new();
    let cam = build(&mut world, w, h);
    world.get::<&mut Camera>(cam).unwrap().post = PostStack::new([Tonemap::default().into()]);
    let (world, time) = stepped(world, frame);
    let scene = extract(&world, &time);
    let truth = supersampled(&mut b.renderer, &scene, 0, 4).unwrap();
    // (label, MSAA samples, the filter after the tonemap)
    let modes: Vec<(&str, u32, Option<PostEffect>)> = [
        ("none", 1, None),
        ("FXAA", 1, Some(Fxaa::default().into())),
        ("SMAA", 1, Some(Smaa::default().into())),
        ("MSAA 2×", 2, None),
        ("MSAA 4×", 4, None),
        ("MSAA 4× + FXAA", 4, Some(Fxaa::default().into())),
        ("MSAA 4× + SMAA", 4, Some(Smaa::default().into())),
    ]
    .into_iter()
    .filter(|(_, msaa, _)| b.renderer.context().msaa_samples(*msaa) == *msaa)
    .collect();
    let mut cases: Vec<Case> = modes
        .iter()
        .map(|(_, msaa, filter)| {
            let mut s = scene.clone();
            s.cameras[0].camera.msaa = *msaa;
            s.cameras[0].camera.post.effects.extend(filter.clone());
            Case::Scene(s)
        })
        .collect();
    // TAA leads the stack, on the HDR colour; its row is the frame it converges to where the
    // scene holds still, after `TAA_FRAMES` jittered frames.
    let mut taa = scene.clone();
    let view = &mut taa.cameras[0];
    view.camera.post.effects.insert(0, Taa::default().into());
    // The jitter extract would have given this frame.
    view.lens_shift += glint::scene::jitter_shift(&view.camera, frame);
    cases.push(Case::Scene(taa.clone()));
    let timed = time_cases(b, &mut cases, &[], |r, f| r.read_output(f.camera).unwrap());
    let mut rows: Vec<Row> = modes
        .iter()
        .zip(&timed)
        .map(|((label, msaa, filter), (gpu_ms, out))| {
            let e = aa_error(&truth, out);
            Row {
                setting: (*label).into(),
                gpu_ms: *gpu_ms,
                rmse: e.rmse,
                max: e.max,
                region_rmse: e.edge_rmse,
                default: *msaa == Camera::default().msaa && filter.is_none(),
                flicker: None,
            }
        })
        .collect();
    let mut out = None;
    for k in 0..=TAA_FRAMES {
        let still = glint::ground_truth::still_at(&taa, frame + k);
        let frames = b.renderer.render(&still).unwrap();
        out = Some(b.renderer.read_output(frames[0].camera).unwrap());
    }
    let e = aa_error(&truth, &out.unwrap());
    rows.push(Row {
        setting: format!("TAA, still, after {TAA_FRAMES} frames"),
        gpu_ms: timed.last().unwrap().0,
        rmse: e.rmse,
        max: e.max,
        region_rmse: e.edge_rmse,
        default: false,
        flicker: None,
    });
    rows
}

/// The frames a still scene's TAA row of the anti-aliasing studies converges over: four
/// periods of the jitter, past where the error stops falling (the history's weight of its
/// first frame is then 0.9^64 = 0.1 %).
const TAA_FRAMES: u64 = 64;

/// TAA on scenes that hold still or move ([`glint::scenes::TaaScene`]), each frame against its
/// own supersampled truth: the error once the history has settled, and the flicker; on the
/// cube that stops, the frames after it stops; on the translating cube, also the background it
/// uncovered in the last four frames.
fn temporal_antialiasing(b: &mut Bench) -> Vec<Row> {
    use glint::ground_truth::{flicker, taa_run};
    use glint::scenes::{TAA_STOP_FRAME, TaaScene, taa_scene, taa_step};
    let (w, h) = b.pick((320, 180), (96, 54));
    let frames = b.pick(76, 40) as usize;
    // The first frames are the history's warm-up, not its settled state.
    let settle = 16;
    let settings = [
        Taa::default(),
        Taa {
            clip: TaaClip::MinMax,
            ..Default::default()
        },
    ];
    let labels = ["none", "TAA, variance clip", "TAA, min/max clip"];
    let rms = |v: &[f64]| (v.iter().map(|e| e * e).sum::<f64>() / v.len().max(1) as f64).sqrt();
    let mut rows = Vec::new();
    for kind in TaaScene::ALL {
        let mut world = World::new();
        let camera = taa_scene(&mut world, kind, w, h);
        let mut time = Time::default();
        let run = taa_run(
            &mut b.renderer,
            (&mut world, &mut time),
            camera,
            &settings,
            frames as u64,
            taa_step(kind),
        )
        .unwrap();
        // The whole frame's time with each setting and without, on the run's last frame.
        let scene = extract(&world, &time);
        let mut cases: Vec<Case> = vec![Case::Scene(glint::scene::RenderScene {
            cameras: vec![glint::ground_truth::without_antialiasing(
                &scene.cameras[0],
                scene.time.frame,
            )],
            ..scene.clone()
        })];
        for setting in &settings {
            let mut s = scene.clone();
            s.cameras[0].camera.post.effects[0] = setting.clone().into();
            cases.push(Case::Scene(s));
        }
        let timed = time_cases(b, &mut cases, &[], |_, _| ());
        let counted = match kind {
            TaaScene::Stopping => {
                let stop = TAA_STOP_FRAME as usize;
                &run[stop..(stop + 9).min(run.len())]
            }
            _ => &run[settle.min(run.len())..],
        };
        for (k, label) in labels.iter().enumerate() {
            let errors: Vec<_> = counted
                .iter()
                .map(|f| aa_error(&f.truth, output_of(f, k)))
                .collect();
            let outputs = counted.iter().map(|f| output_of(f, k));
            let rmse: Vec<f64> = errors.iter().map(|e| e.rmse).collect();
            let edge: Vec<f64> = errors.iter().map(|e| e.edge_rmse).collect();
            rows.push(Row {
                setting: format!("{}: {label}", kind.name()),
                gpu_ms: timed[k].0,
                rmse: rms(&rmse),
                max: errors.iter().map(|e| e.max).fold(0.0, f64::max),
                region_rmse: rms(&edge),
                default: false,
                flicker: Some(flicker(outputs.zip(counted.iter().map(|f| &f.truth)))),
            });
        }
        if kind == TaaScene::Translation {
            // Without a history nothing ghosts there (the aliased frame is exact on black).
            for (k, label) in labels.iter().enumerate().skip(1) {
                let (sq, n, max) =
                    uncovered_error(&run[settle.min(run.len())..], &run, |f| output_of(f, k));
                rows.push(Row {
                    setting: format!("uncovered background: {label}"),
                    gpu_ms: timed[k].0,
                    rmse: (sq / n.max(1) as f64).sqrt(),
                    max,
                    region_rmse: (sq / n.max(1) as f64).sqrt(),
                    default: false,
                    flicker: None,
                });
            }
        }
    }
    rows
}

/// Output `k` of a TAA run's frame: 0 the aliased one, then each setting's.
fn output_of(f: &glint::ground_truth::TaaFrame, k: usize) -> &image::RgbaImage {
    if k == 0 { &f.aliased } else { &f.taa[k - 1] }
}

/// The squared error summed (sRGB units, per channel), its count and its largest, over the
/// pixels of `frames` (the tail of `run`) that show the black background now and showed
/// something else in any of the four frames before, in each frame's truth.
fn uncovered_error<'a>(
    frames: &'a [glint::ground_truth::TaaFrame],
    run: &'a [glint::ground_truth::TaaFrame],
    pick: impl Fn(&'a glint::ground_truth::TaaFrame) -> &'a image::RgbaImage,
) -> (f64, usize, f64) {
    use glint::reference::linear_to_srgb;
    let first = run.len() - frames.len();
    let luma = |p: [f32; 4]| 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
    let (mut sq, mut n, mut max) = (0.0, 0, 0.0f64);
    for (j, f) in frames.iter().enumerate() {
        let at = first + j;
        let out = pick(f);
        for (i, t) in f.truth.image.pixels.iter().enumerate() {
            let before =
                (at.saturating_sub(4)..at).any(|b| luma(run[b].truth.image.pixels[i]) > 0.05);
            if luma(*t) > 0.002 || !before {
                continue;
            }
            let p = out.as_raw();
            for c in 0..3 {
                let e = f64::from(p[4 * i + c]) / 255.0 - linear_to_srgb(f64::from(t[c]));
                sq += e * e;
                max = max.max(e.abs());
                n += 1;
            }
        }
    }
    (sq, n, max)
}

fn auto_exposure(b: &mut Bench) -> Vec<Row> {
    use glint::ground_truth::exposure_fade_run;
    use glint::scene::post::AutoExposure;
    let size = b.pick((320, 180), (64, 36));
    let frames = (glint::scenes::EXPOSURE_FADE_SECONDS * 60.0) as u64;
    let settings = [
        ("up 1/s, down 3/s", AutoExposure::default(), true),
        (
            "up 4/s, down 8/s",
            AutoExposure {
                speed_up: 4.0,
                speed_down: 8.0,
                ..Default::default()
            },
            false,
        ),
        (
            "up 0.5/s, down 1/s",
            AutoExposure {
                speed_up: 0.5,
                speed_down: 1.0,
                ..Default::default()
            },
            false,
        ),
    ];
    // The passes' time on one frame of the scene (the same for every speed).
    let mut world = World::new();
    glint::scenes::exposure_fade(&mut world, size.0, size.1);
    let scene = extract(&world, &Time::default());
    let timed = time_cases(b, &mut [Case::Scene(scene)], &["exposure"], |_, _| ());
    let gpu_ms = timed[0].0;
    settings
        .into_iter()
        .map(|(label, a, default)| {
            let run = exposure_fade_run(&mut b.renderer, &a, frames, size).unwrap();
            let rms = |errors: &[f64]| {
                (errors.iter().map(|e| e * e).sum::<f64>() / errors.len().max(1) as f64).sqrt()
            };
            let all: Vec<f64> = run.iter().map(|f| f.error()).collect();
            let settled: Vec<f64> = run
                .iter()
                .filter(|f| f.settled())
                .map(|f| f.error())
                .collect();
            Row {
                setting: label.into(),
                gpu_ms,
                rmse: rms(&all),
                max: all.iter().copied().fold(0.0, f64::max),
                region_rmse: rms(&settled),
                default,
                flicker: None,
            }
        })
        .collect()
}

fn lighting(b: &mut Bench) -> Vec<Row> {
    let (w, h) = b.pick((320, 180), (96, 54));
    b.renderer.set_scene_color_readable(true);
    let mut scenes: Vec<(&str, World)> = Vec::new();
    let mut showcase = World::new();
    glint::scenes::showcase(&mut showcase, w, h);
    scenes.push(("showcase", showcase));
    let mut scene_a = World::new();
    glint::scenes::scene_a(&mut scene_a, w, h);
    scenes.push(("scene A (9 lights)", scene_a));
    let mut plane = World::new();
    glint::scenes::shadow_scene(
        &mut plane,
        Vec3::new(-1.0, -0.7, -0.6),
        None,
        Vec3::ZERO,
        w,
        h,
    );
    scenes.push(("sphere, cube, pole", plane));
    let mut far = World::new();
    glint::scenes::shadow_scene(
        &mut far,
        Vec3::new(-1.0, -0.7, -0.6),
        None,
        Vec3::splat(1e5),
        w,
        h,
    );
    scenes.push(("the same at 10⁵", far));
    let snapshots: Vec<RenderScene> = scenes
        .iter()
        .map(|(_, world)| extract(world, &Time::default()))
        .collect();
    let mut cases: Vec<Case> = snapshots.iter().cloned().map(Case::Scene).collect();
    let timed = time_cases(b, &mut cases, &["lit"], scene_color);
    let rows = scenes
        .iter()
        .zip(snapshots.iter().zip(&timed))
        .map(|((name, _), (scene, (gpu_ms, gpu)))| {
            let gpu_ms = *gpu_ms;
            let camera = &scene.cameras[0];
            let (truth, _) = render_reference(scene, camera);
            let e = image_error(gpu, &truth);
            let hits = raycast(scene, camera);
            let (cw, ch) = (camera.camera.size.x, camera.camera.size.y);
            let surface = |x: u32, y: u32| hits[(y * cw + x) as usize].map(|h| h.draw);
            let (mut sum, mut n) = (0.0, 0usize);
            for y in 1..ch - 1 {
                for x in 1..cw - 1 {
                    let here = surface(x, y);
                    let interior = (0..9).all(|k| surface(x + k % 3 - 1, y + k / 3 - 1) == here);
                    if interior {
                        let (g, t) = (gpu.get(x, y), truth.get(x, y));
                        for c in 0..3 {
                            let d = (g[c] - t[c]) as f64;
                            sum += d * d;
                        }
                        n += 3;
                    }
                }
            }
            Row {
                setting: (*name).into(),
                gpu_ms,
                rmse: e.rmse,
                max: e.max,
                region_rmse: (sum / n.max(1) as f64).sqrt(),
                default: false,
                flicker: None,
            }
        })
        .collect();
    b.renderer.set_scene_color_readable(false);
    rows
}

/// Five spheres (diffuse, then shininess 1, 30, 400 and 5000) on a plane under the project's
/// sky, no other light: every pixel is the environment's.
fn environment_scene(w: u32, h: u32, quality: EnvironmentQuality) -> RenderScene {
    let mut world = World::new();
    world.spawn((
        Camera {
            clear_color: Vec3::ZERO,
            ..Camera::default().with_size(w, h)
        },
        Transform::looking_at(Vec3::new(0.0, 2.2, 7.5), Vec3::new(0.0, 0.9, 0.0), Vec3::Y),
    ));
    let mut sky = Environment::sky(Sky::default());
    sky.quality = quality;
    world.spawn((sky,));
    world.spawn((
        Transform::IDENTITY,
        Mesh::new(MeshData::plane(20.0, 4)),
        Material::matte(Vec3::new(0.5, 0.45, 0.4)),
    ));
    for (i, shininess) in [None, Some(1.0), Some(30.0), Some(400.0), Some(5000.0)]
        .into_iter()
        .enumerate()
    {
        let material = match shininess {
            None => Material::matte(Vec3::new(0.7, 0.5, 0.4)),
            Some(s) => Material {
                base_color: Vec3::splat(0.04),
                ambient: 0.0,
                specular_color: Vec3::new(0.95, 0.9, 0.8),
                specular_strength: 1.0,
                shininess: s,
                ..Material::default()
            },
        };
        world.spawn((
            Transform::from_translation(Vec3::new(-4.4 + 2.2 * i as f32, 1.0, 0.0)),
            Mesh::new(MeshData::uv_sphere(1.0, 64, 32)),
            material,
        ));
    }
    extract(&world, &Time::default())
}

fn environment(b: &mut Bench) -> Vec<Row> {
    let (w, h) = b.pick((480, 160), (150, 50));
    b.renderer.set_scene_color_readable(true);
    let default = EnvironmentQuality::default();
    let qualities = [
        (0, 16, 16),
        (1, 32, 16),
        (2, 64, 32),
        (2, 128, 64),
        (2, 256, 128),
    ]
    .map(
        |(irradiance_order, specular_size, prefilter_samples)| EnvironmentQuality {
            irradiance_order,
            specular_size,
            prefilter_samples,
        },
    );
    let scenes: Vec<RenderScene> = qualities
        .iter()
        .map(|&q| environment_scene(w, h, q))
        .collect();
    // The truth does not depend on the quality: one for all.
    let (truth, hits) = render_reference(&scenes[0], &scenes[0].cameras[0]);
    // The time is the prefilter's, paid once per environment change (the frame costs the same
    // at every setting): a frame that prefilters, less one that does not, each the median of
    // the runs, interleaved so that every setting prefilters anew each time.
    let r = &mut b.renderer;
    let mut times = vec![Vec::new(); scenes.len()];
    for run in 0..b.runs + 1 {
        for (i, scene) in scenes.iter().enumerate() {
            let started = std::time::Instant::now();
            r.render(scene).unwrap();
            r.wait_idle();
            let prefiltering = started.elapsed().as_secs_f64();
            let started = std::time::Instant::now();
            r.render(scene).unwrap();
            r.wait_idle();
            let steady = started.elapsed().as_secs_f64();
            if run >= 1 {
                times[i].push(((prefiltering - steady) * 1e3).max(0.0));
            }
        }
        b.progress.tick();
    }
    let (cw, ch) = (w, h);
    let surface = |x: u32, y: u32| hits[(y * cw + x) as usize].map(|h| h.draw);
    scenes
        .iter()
        .zip(qualities)
        .zip(times)
        .map(|((scene, q), t)| {
            let frame = r.render(scene).unwrap().remove(0);
            let gpu = r.read_scene_color(frame.camera).unwrap();
            let e = image_error(&gpu, &truth);
            // Over the spheres' interior pixels (not the plane, not silhouettes).
            let (mut sum, mut n) = (0.0, 0usize);
            for y in 1..ch - 1 {
                for x in 1..cw - 1 {
                    let here = surface(x, y);
                    let sphere = here.is_some_and(|d| d >= 1);
                    if sphere && (0..9).all(|k| surface(x + k % 3 - 1, y + k / 3 - 1) == here) {
                        let (g, tr) = (gpu.get(x, y), truth.get(x, y));
                        for c in 0..3 {
                            let d = (g[c] - tr[c]) as f64;
                            sum += d * d;
                        }
                        n += 3;
                    }
                }
            }
            Row {
                setting: format!(
                    "SH order {}, {}² cube, {} samples",
                    q.irradiance_order, q.specular_size, q.prefilter_samples
                ),
                gpu_ms: median(t),
                rmse: e.rmse,
                max: e.max,
                region_rmse: (sum / n.max(1) as f64).sqrt(),
                default: q == default,
                flicker: None,
            }
        })
        .collect()
}

/// The corner scene (or another) at `w × h` with `ao` on its camera, as a snapshot.
fn occlusion_scene(
    which: usize,
    ao: AmbientOcclusion,
    w: u32,
    h: u32,
) -> (&'static str, RenderScene) {
    let mut world = World::new();
    let (name, camera) = match which {
        0 => (
            "corner",
            glint::scenes::occlusion_corner(&mut world, Some(ao), w, h),
        ),
        1 => {
            let sun = Vec3::new(-1.0, -0.7, -0.6);
            let camera = glint::scenes::shadow_scene(&mut world, sun, None, Vec3::ZERO, w, h);
            ("sphere, cube and pole on a plane", camera)
        }
        _ => ("scene A", glint::scenes::scene_a(&mut world, w, h)),
    };
    world.get::<&mut Camera>(camera).unwrap().ambient_occlusion = Some(ao);
    (name, extract(&world, &Time::default()))
}

/// RMSE of `values` against `truth` over the pixels `keep` takes (by true visibility), and the
/// largest difference over every pixel with a surface.
fn occlusion_errors(
    values: &[f64],
    truth: &[Option<f64>],
    keep: impl Fn(f64) -> bool,
) -> (f64, f64) {
    let (mut sum, mut n, mut max) = (0.0, 0usize, 0.0f64);
    for (v, t) in values.iter().zip(truth) {
        let Some(t) = *t else { continue };
        max = max.max((v - t).abs());
        if keep(t) {
            sum += (v - t).powi(2);
            n += 1;
        }
    }
    ((sum / n.max(1) as f64).sqrt(), max)
}

fn ambient_occlusion_quality(b: &mut Bench) -> Vec<Row> {
    let (w, h) = b.pick((640, 360), (160, 90));
    let default = AmbientOcclusion::default();
    let settings: Vec<AmbientOcclusion> = [
        (1, 2, true),
        (2, 4, true),
        (4, 8, true),
        (4, 8, false),
        (8, 16, false),
    ]
    .into_iter()
    .map(|(slices, steps, half)| {
        default
            .with_quality(slices, steps)
            .with_half_resolution(half)
    })
    .collect();
    let scenes: Vec<RenderScene> = settings
        .iter()
        .map(|ao| occlusion_scene(0, *ao, w, h).1)
        .collect();
    let rays = glint::reference::ambient_occlusion::ray_traced(
        &scenes[0],
        &scenes[0].cameras[0],
        &default,
        12,
    );
    let mut cases: Vec<Case> = scenes.iter().cloned().map(Case::Scene).collect();
    let timed = time_cases(b, &mut cases, &["ao "], |r, f| {
        glint::ground_truth::gpu_occlusion(r, f.camera, f.plan.size()).unwrap()
    });
    settings
        .iter()
        .zip(timed)
        .map(|(ao, (gpu_ms, gpu))| {
            let (rmse, max) = occlusion_errors(&gpu, &rays, |_| true);
            let (region_rmse, _) = occlusion_errors(&gpu, &rays, |t| t < 0.95);
            Row {
                setting: format!(
                    "{} × {}, {} res",
                    ao.slices,
                    ao.steps,
                    if ao.half_resolution { "half" } else { "full" }
                ),
                gpu_ms,
                rmse,
                max,
                region_rmse,
                default: *ao == default,
                flicker: None,
            }
        })
        .collect()
}

fn ambient_occlusion_scenes(b: &mut Bench) -> Vec<Row> {
    use glint::reference::ambient_occlusion::{horizon_integral, ray_traced};
    use glint::reference::render_reference_occluded;
    let (w, h) = b.pick((640, 360), (160, 90));
    b.renderer.set_scene_color_readable(true);
    let ao = AmbientOcclusion::default();
    let mut rows = Vec::new();
    for which in 0..3 {
        let (name, scene) = occlusion_scene(which, ao, w, h);
        let mut off = scene.clone();
        off.cameras[0].camera.ambient_occlusion = None;
        let mut cases = [Case::Scene(scene.clone()), Case::Scene(off)];
        let timed = time_cases(b, &mut cases, &["ao ", "lit"], |r, f| {
            let gpu = glint::ground_truth::gpu_occlusion(r, f.camera, f.plan.size());
            let depth = r.read_prepass_depth(f.camera).ok();
            (gpu, depth, scene_color(r, f))
        });
        let camera = &scene.cameras[0];
        let rays = ray_traced(&scene, camera, &ao, 12);
        let (truth, _) = render_reference_occluded(&scene, camera, Some(&rays));
        let [(ms, (gpu, depth, lit)), (ms_off, (_, _, lit_off))] = timed.try_into().ok().unwrap();
        let (gpu, depth) = (gpu.unwrap(), depth.unwrap());
        let horizon = horizon_integral(&depth, camera.camera.size, &camera.camera, &ao, 64);
        let horizon_values: Vec<f64> = horizon.iter().map(|v| v.unwrap_or(1.0)).collect();
        let (horizon_lit, _) = render_reference_occluded(&scene, camera, Some(&horizon));
        let exposure = camera.camera.exposure_scale() as f32;
        let scaled = |img: &HdrImage| HdrImage {
            pixels: img
                .pixels
                .iter()
                .map(|p| [p[0] / exposure, p[1] / exposure, p[2] / exposure, p[3]])
                .collect(),
            ..img.clone()
        };
        let ones = vec![1.0; gpu.len()];
        // The horizon integral is a CPU truth over the GPU's depth: it has no GPU time.
        for (what, ms, values, lit) in [
            (
                "exact horizon integral (f64)",
                0.0,
                &horizon_values,
                &horizon_lit,
            ),
            ("GTAO, default", ms, &gpu, &scaled(&lit)),
            ("no occlusion", ms_off, &ones, &scaled(&lit_off)),
        ] {
            let (region_rmse, max) = occlusion_errors(values, &rays, |t| t < 0.95);
            rows.push(Row {
                setting: format!("{name}: {what}"),
                gpu_ms: ms,
                rmse: image_error(lit, &truth).rmse,
                max,
                region_rmse,
                default: what == "GTAO, default",
                flicker: None,
            });
        }
    }
    b.renderer.set_scene_color_readable(false);
    rows
}
