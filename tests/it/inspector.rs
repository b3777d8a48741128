//! The inspector as a user sees it: headless frames of the showcase with the inspector open on
//! each of its panels (goldens), text that is really drawn, live edits that change the next
//! frame the way they say, and F1 through the real winit event path in a window under Xvfb.

use crate::common;

use common::{Tolerance, assert_golden, renderer, window};
use glint::app::inspector::{self, Edit, Panel, StackEdit};
use glint::app::{App, Options};
use glint::prelude::*;
use image::RgbaImage;

/// As the other goldens (tests/it/golden.rs): lavapipe renders byte-identically, the slack is for
/// another conformant driver's rasterisation of edges and glyphs.
const TOLERANCE: Tolerance = Tolerance {
    flip_mean: 0.005,
    flip_p99: 0.1,
    max_abs: 24,
};

/// Big enough for the whole inspector window (8 + 520 points tall at one pixel per point).
const SIZE: (u32, u32) = (640, 560);
/// Frames per golden: the panel request (8 frames) and egui's open animation have settled.
const FRAMES: u64 = 12;

/// The showcase with its full post stack and the inspector open on `panels`, after [`FRAMES`]
/// headless frames, measurements hidden so the picture is the same on every machine.
fn showcase_with_inspector(panels: impl FnOnce(&World, Entity) -> Vec<Panel>) -> RgbaImage {
    let (mut app, camera) = glint::showcase::app(Options::headless(FRAMES, SIZE.0, SIZE.1), false);
    app.inspector.visible = true;
    app.inspector.hide_measurements = true;
    let panels = panels(&app.world, camera);
    app.inspector.show_panels(panels);
    app.run_headless_on(&mut renderer(), FRAMES)
        .expect("showcase with the inspector renders headless")
}

fn first_point_light(world: &World) -> Entity {
    world
        .query::<(Entity, &PointLight)>()
        .iter()
        .map(|(e, _)| e)
        .next()
        .expect("the showcase has point lights")
}

/// The sphere of shininess 128 (the third of four).
fn shiny_sphere(world: &World) -> Entity {
    world
        .query::<(Entity, &Material)>()
        .iter()
        .find(|(_, m)| m.shininess == 128.0)
        .map(|(e, _)| e)
        .expect("the showcase has a sphere of shininess 128")
}

/// Widths of the glyph-like blobs in a region: runs of columns holding "ink", pixels more than
/// 48 levels from the region's most common colour (its background). Real text gives many blobs of
/// many widths; a row of missing-glyph boxes (or no text) gives one width or none.
fn text_blobs(img: &RgbaImage, x0: u32, y0: u32, x1: u32, y1: u32) -> Vec<u32> {
    let mut counts = std::collections::HashMap::new();
    for y in y0..y1 {
        for x in x0..x1 {
            *counts.entry(img.get_pixel(x, y).0).or_insert(0u32) += 1;
        }
    }
    let background = counts.into_iter().max_by_key(|(_, n)| *n).unwrap().0;
    let ink = |x: u32| {
        (y0..y1).any(|y| {
            let p = img.get_pixel(x, y).0;
            (0..3).any(|c| p[c].abs_diff(background[c]) > 48)
        })
    };
    let mut blobs = Vec::new();
    let mut run = 0;
    for x in x0..x1 {
        if ink(x) {
            run += 1;
        } else if run > 0 {
            blobs.push(run);
            run = 0;
        }
    }
    if run > 0 {
        blobs.push(run);
    }
    blobs
}

fn distinct(widths: &[u32]) -> usize {
    let mut w = widths.to_vec();
    w.sort();
    w.dedup();
    w.len()
}

/// The inspector's title bar in pixels, inside its frame: the collapse button, then the title
/// "Inspector (F1)" centred over the window's width.
fn title_region(img: &RgbaImage) -> (u32, u32, u32, u32) {
    let [x, y] = inspector::DEFAULT_POS.map(|v| v as u32);
    (x + 3, y + 3, (x + 400).min(img.width() - 4), y + 21)
}

fn assert_text_in_title(img: &RgbaImage) {
    let (x0, y0, x1, y1) = title_region(img);
    let blobs = text_blobs(img, x0, y0, x1, y1);
    println!("title blob widths: {blobs:?}");
    assert!(
        blobs.len() >= 8 && distinct(&blobs) >= 4,
        "the inspector's title shows no text (blob widths {blobs:?})"
    );
}

#[test]
fn the_text_check_tells_text_from_boxes() {
    // What a missing font looks like: a row of identical hollow boxes.
    let mut boxes = RgbaImage::from_pixel(120, 20, image::Rgba([30, 30, 30, 255]));
    for i in 0..10 {
        let x0 = 4 + i * 11;
        for y in 4..16 {
            for x in x0..x0 + 7 {
                if y == 4 || y == 15 || x == x0 || x == x0 + 6 {
                    boxes.put_pixel(x, y, image::Rgba([200, 200, 200, 255]));
                }
            }
        }
    }
    let blobs = text_blobs(&boxes, 0, 0, 120, 20);
    assert_eq!(blobs.len(), 10);
    assert_eq!(distinct(&blobs), 1);
}

#[test]
fn golden_inspector_frame_section() {
    let img = showcase_with_inspector(|_, _| vec![]);
    assert_text_in_title(&img);
    assert_golden("inspector_frame", &img, TOLERANCE);
}

#[test]
fn golden_inspector_frame_plans() {
    let img = showcase_with_inspector(|_, _| vec![Panel::Plans]);
    assert_golden("inspector_plans", &img, TOLERANCE);
}

#[test]
fn golden_inspector_entities() {
    let img = showcase_with_inspector(|_, _| vec![Panel::Entities]);
    assert_golden("inspector_entities", &img, TOLERANCE);
}

#[test]
fn golden_inspector_tree_with_names() {
    let mut world = World::new();
    glint::scenes::cart(&mut world, SIZE.0, SIZE.1);
    let cart = common::named(&world, "cart");
    let mut app = App::new(world)
        .with_options(Options::headless(FRAMES, SIZE.0, SIZE.1))
        .add_system(|world, time, _| animate(world, time));
    app.inspector.visible = true;
    app.inspector.hide_measurements = true;
    // The cart folded open: its local and global transforms, its parent field, and its
    // children (the body and the four wheels) listed by name below it.
    app.inspector
        .show_panels([Panel::Entities, Panel::Entity(cart)]);
    let img = app
        .run_headless_on(&mut renderer(), FRAMES)
        .expect("the cart with the inspector renders headless");
    assert_text_in_title(&img);
    assert_golden("inspector_tree", &img, TOLERANCE);
}

#[test]
fn golden_inspector_light() {
    let img =
        showcase_with_inspector(|w, _| vec![Panel::Entities, Panel::Entity(first_point_light(w))]);
    assert_golden("inspector_light", &img, TOLERANCE);
}

#[test]
fn golden_inspector_material() {
    let img = showcase_with_inspector(|w, _| vec![Panel::Entities, Panel::Entity(shiny_sphere(w))]);
    assert_golden("inspector_material", &img, TOLERANCE);
}

#[test]
fn golden_inspector_post_stack_with_depth_of_field_parameters() {
    // Effect 2 of the showcase's stack is depth of field.
    let img = showcase_with_inspector(|_, _| vec![Panel::PostStack, Panel::Effect(2)]);
    assert_golden("inspector_post_stack", &img, TOLERANCE);
}

#[test]
fn inspector_frames_are_identical_across_runs_and_show_from_the_first_frame() {
    // One frame: the inspector shows in full on the first frame it is drawn.
    let small = |visible: bool| {
        let (mut app, _) = glint::showcase::app(Options::headless(1, 640, 300), true);
        app.inspector.visible = visible;
        app.run_headless_on(&mut renderer(), 1).unwrap()
    };
    let (a, b, plain) = (small(true), small(true), small(false));
    assert!(a == b, "two runs with the inspector differ");
    // Beside the inspector (and its shadow) the screen is the scene, byte for byte: the screen
    // is drawn by copying each camera's output, as a capture writes it.
    let beside = (0..a.height())
        .flat_map(|y| (520..a.width()).map(move |x| (x, y)))
        .filter(|&(x, y)| a.get_pixel(x, y) != plain.get_pixel(x, y))
        .count();
    assert_eq!(
        beside, 0,
        "the scene beside the inspector differs from the capture"
    );
    let (x0, y0, x1, y1) = title_region(&a);
    let changed = (y0..y1)
        .flat_map(|y| (x0..x1).map(move |x| (x, y)))
        .filter(|&(x, y)| a.get_pixel(x, y) != plain.get_pixel(x, y))
        .count();
    assert!(
        changed > ((x1 - x0) * (y1 - y0) / 2) as usize,
        "the inspector is not drawn over the scene ({changed} pixels changed)"
    );
    assert_text_in_title(&a);
}

// ---- live edits ----------------------------------------------------------------------------

/// The showcase, paused (dt = 0: only the edits change a frame), with a stack where order and
/// each effect visibly matter: Reinhard tonemap, +1.5 stops of exposure, a strong vignette.
fn paused_showcase() -> (App, Entity) {
    let (mut app, camera) = glint::showcase::app(Options::headless(1, 160, 96), false);
    app.world.get::<&mut Camera>(camera).unwrap().post = PostStack::new([
        Tonemap {
            operator: TonemapOperator::Reinhard,
            ..Default::default()
        }
        .into(),
        Exposure {
            stops: 1.5,
            ..Default::default()
        }
        .into(),
        Vignette {
            intensity: 0.8,
            ..Default::default()
        }
        .into(),
    ]);
    app.time.set_step(0.0);
    (app, camera)
}

fn mean(img: &RgbaImage, channel: usize, pick: impl Fn(u32, u32) -> bool) -> f64 {
    let (mut sum, mut n) = (0.0, 0.0);
    for (x, y, p) in img.enumerate_pixels() {
        if pick(x, y) {
            sum += p[channel] as f64;
            n += 1.0;
        }
    }
    sum / n
}

fn corners(img: &RgbaImage) -> f64 {
    let (w, h) = img.dimensions();
    let pick = |x: u32, y: u32| (x < w / 8 || x >= w - w / 8) && (y < h / 8 || y >= h - h / 8);
    (0..3).map(|c| mean(img, c, pick)).sum::<f64>() / 3.0
}

#[test]
fn inspector_edits_change_the_next_frame_as_they_say() {
    // `edited` changes through the inspector's edits, `direct` by writing the components; every
    // frame of the two must match, differ from the frame before, and move the way the edit says.
    let (mut edited, camera) = paused_showcase();
    let (mut direct, _) = paused_showcase();
    let (mut gpu, mut gpu_direct) = (renderer(), renderer());
    let mut frame = |edited: &mut App, direct: &mut App| {
        let a = edited.run_headless_on(&mut gpu, 1).unwrap();
        let b = direct.run_headless_on(&mut gpu_direct, 1).unwrap();
        assert!(
            a == b,
            "an edit through the inspector differs from the same change made directly"
        );
        a
    };
    let before = frame(&mut edited, &mut direct);
    assert!(
        before == frame(&mut edited, &mut direct),
        "a paused frame changed by itself"
    );

    // 1. Toggle the vignette off: the corners brighten; the plan is rebuilt (structure).
    assert!(inspector::apply(
        &mut edited.world,
        Edit::Stack(camera, StackEdit::SetEnabled(2, false))
    ));
    direct
        .world
        .get::<&mut Camera>(camera)
        .unwrap()
        .post
        .effects[2]
        .set_enabled(false);
    let no_vignette = frame(&mut edited, &mut direct);
    assert!(
        corners(&no_vignette) > corners(&before) + 5.0,
        "vignette off: corners {:.1} → {:.1}",
        corners(&before),
        corners(&no_vignette)
    );

    // 2. Move exposure before the tonemap: a different picture (exposure now acts in HDR).
    assert!(inspector::apply(
        &mut edited.world,
        Edit::Stack(camera, StackEdit::Move { from: 1, to: 0 })
    ));
    direct
        .world
        .get::<&mut Camera>(camera)
        .unwrap()
        .post
        .effects
        .swap(0, 1);
    let reordered = frame(&mut edited, &mut direct);
    assert!(
        reordered != no_vignette,
        "reordering two effects changed nothing"
    );

    // 3. The directional light turns red: less green, relatively more red.
    let sun = edited
        .world
        .query::<(Entity, &DirectionalLight)>()
        .iter()
        .map(|(e, l)| (e, *l))
        .next()
        .unwrap();
    let red = DirectionalLight {
        color: Vec3::new(1.0, 0.0, 0.0),
        intensity: 3.0,
        ..sun.1
    };
    assert!(inspector::apply(
        &mut edited.world,
        Edit::DirectionalLight(sun.0, red)
    ));
    *direct.world.get::<&mut DirectionalLight>(sun.0).unwrap() = red;
    let red_light = frame(&mut edited, &mut direct);
    let all = |_, _| true;
    let ratio = |img: &RgbaImage| mean(img, 0, all) / mean(img, 1, all).max(1.0);
    assert!(
        ratio(&red_light) > ratio(&reordered) * 1.1,
        "a red light: r/g {:.3} → {:.3}",
        ratio(&reordered),
        ratio(&red_light)
    );

    // 4. The shiny sphere's shininess drops from 128 to 2: a broad highlight instead of a point.
    let sphere = shiny_sphere(&edited.world);
    let mut material = (*edited.world.get::<&Material>(sphere).unwrap()).clone();
    material.shininess = 2.0;
    assert!(inspector::apply(
        &mut edited.world,
        Edit::Material(sphere, Box::new(material.clone()))
    ));
    *direct.world.get::<&mut Material>(sphere).unwrap() = material;
    let dull = frame(&mut edited, &mut direct);
    assert!(dull != red_light, "changing shininess changed nothing");

    // 5. The sun's shadows off: the shadowed ground is lit, so the frame brightens.
    assert!(sun.1.shadows.is_some(), "the showcase's sun casts shadows");
    let unshadowed = DirectionalLight {
        shadows: None,
        ..red
    };
    assert!(inspector::apply(
        &mut edited.world,
        Edit::DirectionalLight(sun.0, unshadowed)
    ));
    *direct.world.get::<&mut DirectionalLight>(sun.0).unwrap() = unshadowed;
    let no_shadows = frame(&mut edited, &mut direct);
    assert!(
        mean(&no_shadows, 0, all) > mean(&dull, 0, all) + 0.2,
        "shadows off: red mean {:.2} → {:.2}",
        mean(&dull, 0, all),
        mean(&no_shadows, 0, all)
    );
}

#[test]
fn only_structural_edits_rebuild_the_frame_plan() {
    let (mut app, camera) = paused_showcase();
    let mut gpu = renderer();
    app.run_headless_on(&mut gpu, 1).unwrap();
    let mut builds_after = |app: &mut App, edit: Edit| {
        let before = gpu.stats().plans_built;
        assert!(
            inspector::apply(&mut app.world, edit.clone()),
            "{edit:?} was refused"
        );
        app.run_headless_on(&mut gpu, 1).unwrap();
        gpu.stats().plans_built - before
    };
    let toggle = Edit::Stack(camera, StackEdit::SetEnabled(2, false));
    assert_eq!(
        builds_after(&mut app, toggle),
        1,
        "toggling an effect is structural"
    );
    let reorder = Edit::Stack(camera, StackEdit::Move { from: 1, to: 0 });
    assert_eq!(
        builds_after(&mut app, reorder),
        1,
        "reordering is structural"
    );
    let exposure = Edit::Stack(
        camera,
        StackEdit::Set(
            0,
            Exposure {
                stops: -1.0,
                ..Default::default()
            }
            .into(),
        ),
    );
    assert_eq!(
        builds_after(&mut app, exposure),
        0,
        "a parameter is a uniform"
    );
    let (light, mut point) = app
        .world
        .query::<(Entity, &PointLight)>()
        .iter()
        .map(|(e, l)| (e, *l))
        .next()
        .unwrap();
    point.color = Vec3::new(0.0, 0.0, 1.0);
    assert_eq!(
        builds_after(&mut app, Edit::PointLight(light, point)),
        0,
        "a light's colour"
    );
    let sphere = shiny_sphere(&app.world);
    let mut material = (*app.world.get::<&Material>(sphere).unwrap()).clone();
    material.shininess = 2.0;
    let shininess = Edit::Material(sphere, Box::new(material));
    assert_eq!(
        builds_after(&mut app, shininess),
        0,
        "a material's shininess"
    );
}

// ---- F1 in a real window ------------------------------------------------------------------

const CHILD_ENV: &str = "GLINT_F1_TEST_DIR";
/// The window's size: the inspector opens in its left part.
const WINDOW: (u32, u32) = (640, 400);
/// Frames presented when the "before" screenshot is taken and F1 is pressed, and when the
/// "after" screenshot is taken.
const BEFORE: u64 = 10;
const AFTER: u64 = 30;

#[test]
fn f1_opens_the_inspector_in_a_real_window() {
    if !window::have_window_tools(&["xvfb-run", "xdotool", "xwd"], "the F1 window test") {
        return;
    }
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/f1-window-test");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let log = window::run_child_under_xvfb(
        "inspector::f1_window_child",
        "800x600",
        &[(CHILD_ENV, dir.as_os_str())],
    );
    let before = window::read_xwd(&dir.join("before.xwd"));
    let after = window::read_xwd(&dir.join("after.xwd"));
    before.save(dir.join("before.png")).unwrap();
    after.save(dir.join("after.png")).unwrap();
    // Where the inspector opens, and a strip of scene to its right that it does not cover: the
    // scene moves between the two screenshots, the inspector must change far more.
    let [x, y] = inspector::DEFAULT_POS.map(|v| v as u32);
    let inside = window::mean_abs_diff(&before, &after, (x + 4, y + 4, x + 340, WINDOW.1 - 8));
    let outside = window::mean_abs_diff(&before, &after, (420, 8, WINDOW.0 - 8, WINDOW.1 - 8));
    assert!(
        inside > 15.0 && inside > 3.0 * outside,
        "after F1 the inspector's region changed by {inside:.1} (the scene beside it by \
         {outside:.1}); screenshots in {}\n{log}",
        dir.display()
    );
    assert_text_in_title(&after);
}

/// Runs in the child process under Xvfb: the showcase in a real window; after frame [`BEFORE`]
/// the root window is dumped and F1 is sent through XTEST (a real key event for winit), after
/// frame [`AFTER`] the root window is dumped again.
#[test]
#[ignore = "run by f1_opens_the_inspector_in_a_real_window in a child process"]
fn f1_window_child() {
    let Some(dir) = std::env::var_os(CHILD_ENV).map(std::path::PathBuf::from) else {
        return;
    };
    let options = Options {
        frames: Some(AFTER + 2),
        size: WINDOW,
        out: Some(dir.join("last.png")),
        ..Options::default()
    };
    let (app, _) = glint::showcase::app(options, false);
    let mut app = app.with_window_hook(move |_, frames| {
        if frames == BEFORE {
            window::dump_screen(&dir.join("before.xwd"));
            window::press_key_in("Glint showcase", "F1");
        } else if frames == AFTER {
            window::dump_screen(&dir.join("after.xwd"));
        }
    });
    app.inspector.hide_measurements = true;
    app.run().expect("windowed run");
}

#[test]
fn reparenting_through_the_inspector_moves_the_child_and_refuses_cycles() {
    use glint::scene::{GlobalTransform, propagate_transforms};
    let mut world = World::new();
    let a = world.spawn((Transform::from_translation(Vec3::X * 2.0),));
    let b = world.spawn((Transform::from_translation(Vec3::Y),));
    assert!(inspector::apply(&mut world, Edit::Parent(b, Some(a))));
    propagate_transforms(&mut world);
    let at = world.get::<&GlobalTransform>(b).unwrap().matrix().w_axis;
    assert_eq!(
        (at.x, at.y),
        (2.0, 1.0),
        "its transform is now relative to a"
    );
    assert!(
        !inspector::apply(&mut world, Edit::Parent(a, Some(b))),
        "a cycle is refused"
    );
    assert!(world.get::<&glint::scene::Parent>(a).is_err());
    assert!(inspector::apply(&mut world, Edit::Parent(b, None)));
    assert!(
        !inspector::apply(&mut world, Edit::Parent(b, None)),
        "already a root"
    );
}
