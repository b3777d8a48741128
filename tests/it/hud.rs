//! The game's UI (`App::with_ui`): the arena's HUD in each state of the game, as goldens at
//! 640×360 (the whole frame) and 1280×720 (the HUD's own pixels), drawn over the camera output
//! after the post stack, headless as in the window (a real window under Xvfb, compared with the
//! headless frame).
//!
//! Tolerance: as the other goldens (FLIP mean ≤ 0.005, p99 ≤ 0.1, no channel over 24/255 off).
//! The goldens were made on lavapipe, where frames are byte-identical from run to run.

use glint::app::demos::arena::{self, Arena, GameState};
use glint::app::{App, Options};
use image::RgbaImage;

use crate::common::{Tolerance, assert_golden, window};

const TOLERANCE: Tolerance = Tolerance {
    flip_mean: 0.005,
    flip_p99: 0.1,
    max_abs: 24,
};

/// The screens a player meets, and how a run reaches each.
#[derive(Clone, Copy, Debug)]
enum Screen {
    /// Nothing pressed yet.
    Start,
    /// The scripted player, some way in.
    Playing,
    /// Health ran out.
    GameOver,
    /// The winning score reached.
    Win,
}

const FRAMES: u64 = 150;

/// The arena at `size` after [`FRAMES`] steps, at `screen`.
fn arena_at(screen: Screen, size: (u32, u32)) -> (App, RgbaImage) {
    arena_with_ui(screen, size, true)
}

/// [`arena_at`], with the game's UI drawn or not.
fn arena_with_ui(screen: Screen, size: (u32, u32), ui_visible: bool) -> (App, RgbaImage) {
    let options = Options {
        size,
        frames: Some(FRAMES),
        ..Options::default()
    };
    // Unscripted, nothing presses Enter: the start screen stays.
    let scripted = !matches!(screen, Screen::Start);
    let mut app = arena::app(options, scripted);
    let end: Option<fn(&mut Arena)> = match screen {
        Screen::GameOver => Some(|a| {
            a.health = 0;
            a.hits = arena::MAX_HEALTH;
            a.state = GameState::Lost;
        }),
        Screen::Win => Some(|a| {
            a.score = arena::WIN_SCORE;
            a.state = GameState::Won;
        }),
        _ => None,
    };
    if let Some(end) = end {
        // The game ends a few steps before the picture, as it would: shots still in the air.
        app = app.add_system(move |world, time, _| {
            if time.frame == FRAMES - 5 {
                for a in world.query_mut::<&mut Arena>() {
                    end(a);
                }
            }
        });
    }
    app.ui_visible = ui_visible;
    let image = app
        .run_headless(FRAMES)
        .expect("the arena renders headless");
    (app, image)
}

/// The HUD's own pixels: `with_ui` where it differs from `scene`, black elsewhere. The large
/// goldens keep only these (a 1280×720 frame of the arena is about 250 KB as PNG, its HUD alone
/// a fifth of that), and a change of the scene outside the panels cannot touch them.
fn hud_pixels(with_ui: &RgbaImage, scene: &RgbaImage) -> RgbaImage {
    RgbaImage::from_fn(with_ui.width(), with_ui.height(), |x, y| {
        let (a, b) = (with_ui.get_pixel(x, y), scene.get_pixel(x, y));
        if a == b {
            image::Rgba([0, 0, 0, 255])
        } else {
            *a
        }
    })
}

#[test]
fn arena_hud_at_each_screen_and_size() {
    for size in [(640, 360), (1280, 720)] {
        for screen in [
            Screen::Start,
            Screen::Playing,
            Screen::GameOver,
            Screen::Win,
        ] {
            let (app, image) = arena_at(screen, size);
            let state = arena::state(&app.world).unwrap();
            let expected = match screen {
                Screen::Start => GameState::Ready,
                Screen::Playing => GameState::Playing,
                Screen::GameOver => GameState::Lost,
                Screen::Win => GameState::Won,
            };
            assert_eq!(state.state, expected, "{screen:?}: {state:?}");
            let name = format!("arena_hud_{screen:?}_{}x{}", size.0, size.1).to_lowercase();
            if size.0 > 640 {
                let (_, scene) = arena_with_ui(screen, size, false);
                assert_golden(
                    &format!("{name}_hud"),
                    &hud_pixels(&image, &scene),
                    TOLERANCE,
                );
            } else {
                assert_golden(&name, &image, TOLERANCE);
            }
        }
    }
}

#[test]
fn the_ui_draws_over_the_scene_and_nowhere_else() {
    let size = (640, 360);
    let (_, with_ui) = arena_at(Screen::Playing, size);
    let options = Options {
        size,
        frames: Some(FRAMES),
        ..Options::default()
    };
    let mut app = arena::app(options, true);
    app.ui_visible = false;
    assert!(!app.draws_ui());
    let scene = app.run_headless(FRAMES).unwrap();
    // The HUD's panels sit in the top corners; below them the frame is the scene's, untouched.
    let (w, h) = size;
    let mut changed_top = 0;
    for y in 0..h {
        for x in 0..w {
            let (a, b) = (with_ui.get_pixel(x, y), scene.get_pixel(x, y));
            if y >= h / 3 {
                assert_eq!(a, b, "the HUD changed ({x}, {y}), below its panels");
            } else if a != b {
                changed_top += 1;
            }
        }
    }
    // Two panels of text: thousands of pixels, not a stray few.
    assert!(
        changed_top > 5_000,
        "the HUD changed only {changed_top} pixels"
    );
}

const WINDOW_ENV: &str = "GLINT_HUD_WINDOW_DIR";
/// The window: the arena at the HUD's smaller size.
const WINDOW: (u32, u32) = (640, 360);
/// Frames presented when the start screen is dumped and Enter pressed, and when the game is
/// dumped.
const AT_START: u64 = 20;
const PLAYING: u64 = 80;

#[test]
fn the_hud_shows_in_a_real_window_and_enter_starts_the_game() {
    if !window::have_window_tools(&["xvfb-run", "xdotool", "xwd"], "the HUD window test") {
        return;
    }
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/hud-window-test");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let log = window::run_child_under_xvfb(
        "hud::hud_window_child",
        "800x600",
        &[(WINDOW_ENV, dir.as_os_str())],
    );
    assert!(
        log.contains("arena state: Playing"),
        "Enter did not start the game:\n{log}"
    );
    let crop =
        |img: RgbaImage| image::imageops::crop_imm(&img, 0, 0, WINDOW.0, WINDOW.1).to_image();
    let start = crop(window::read_xwd(&dir.join("start.xwd")));
    let playing = crop(window::read_xwd(&dir.join("playing.xwd")));
    start.save(dir.join("start.png")).unwrap();
    playing.save(dir.join("playing.png")).unwrap();
    // The window's start screen is the headless one of the same frame: one drawing path.
    let options = Options {
        size: WINDOW,
        frames: Some(AT_START),
        ..Options::default()
    };
    let headless = arena::app(options, false).run_headless(AT_START).unwrap();
    headless.save(dir.join("start_headless.png")).unwrap();
    let (w, h) = WINDOW;
    let whole = window::mean_abs_diff(&start, &headless, (0, 0, w, h));
    assert!(
        whole < 1.0,
        "the window's start screen is {whole:.2} off the headless one; pictures in {}",
        dir.display()
    );
    // After Enter: the card in the middle has gone and the score panel has come (top left).
    let card = (w / 4, h / 3, 3 * w / 4, 2 * h / 3);
    let score = (16, 16, 150, 80);
    for (name, rect) in [("card", card), ("score panel", score)] {
        let changed = window::mean_abs_diff(&start, &playing, rect);
        assert!(
            changed > 10.0,
            "the {name} region changed by only {changed:.1} after Enter; pictures in {}",
            dir.display()
        );
    }
}

/// Runs in the child process under Xvfb: the arena in a real window, unscripted. After frame
/// [`AT_START`] the screen is dumped and Enter is pressed through XTEST; after [`PLAYING`] it
/// is dumped again and the game's state printed.
#[test]
#[ignore = "run by the_hud_shows_in_a_real_window_and_enter_starts_the_game in a child process"]
fn hud_window_child() {
    let Some(dir) = std::env::var_os(WINDOW_ENV).map(std::path::PathBuf::from) else {
        return;
    };
    let options = Options {
        frames: Some(PLAYING + 2),
        size: WINDOW,
        out: Some(dir.join("last.png")),
        ..Options::default()
    };
    let app = arena::app(options, false)
        .with_window_hook(move |_, frames| {
            if frames == AT_START {
                window::dump_screen(&dir.join("start.xwd"));
                window::press_key_in("Glint arena", "Return");
            } else if frames == PLAYING {
                window::dump_screen(&dir.join("playing.xwd"));
            }
        })
        .add_system(|world, time, _| {
            if time.frame == PLAYING + 1 {
                let state = arena::state(world).unwrap();
                println!("arena state: {:?}", state.state);
            }
        });
    app.run().expect("windowed run");
}
