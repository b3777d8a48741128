//! Real windows under Xvfb for the tests that need one: a test of this binary re-runs one of
//! its ignored tests (the child) under `xvfb-run`, and the child opens the window, dumps the
//! screen with `xwd` and types through XTEST with `xdotool`.

use std::ffi::OsStr;
use std::path::Path;

use image::RgbaImage;

/// Whether every one of `tools` is on the PATH. Where one is missing the caller skips, with a
/// note, unless `GLINT_REQUIRE_XVFB` is on (CI sets it), which fails instead.
pub fn have_window_tools(tools: &[&str], test: &str) -> bool {
    let Some(missing) = tools.iter().find(|t| !have_tool(t)) else {
        return true;
    };
    assert!(
        !super::env_flag("GLINT_REQUIRE_XVFB"),
        "{missing} is not installed, and GLINT_REQUIRE_XVFB is on"
    );
    println!("note: {missing} not found; {test} is skipped");
    false
}

/// Whether `tool` is on the PATH.
pub fn have_tool(tool: &str) -> bool {
    std::process::Command::new("sh")
        .args(["-c", &format!("command -v {tool}")])
        .output()
        .is_ok_and(|o| o.status.success())
}

/// Runs the ignored test `child` (its full path, e.g. `hud::hud_window_child`) of this binary
/// under Xvfb on a `screen` (e.g. "800x600") with `envs` set, and returns what it printed
/// (stdout, then stderr) after checking that it passed. At most 300 s.
pub fn run_child_under_xvfb(child: &str, screen: &str, envs: &[(&str, &OsStr)]) -> String {
    let runtime = std::env::temp_dir().join("glint-xdg");
    let _ = std::fs::create_dir_all(&runtime);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let _ = std::fs::set_permissions(&runtime, std::fs::Permissions::from_mode(0o700));
    }
    let mut command = std::process::Command::new("timeout");
    command
        .arg("300")
        .arg("xvfb-run")
        .args(["-a", "-s", &format!("-screen 0 {screen}x24")])
        .arg(std::env::current_exe().unwrap())
        .args([child, "--exact", "--ignored", "--nocapture"])
        .env("XDG_RUNTIME_DIR", &runtime)
        .env_remove("WAYLAND_DISPLAY");
    for (name, value) in envs {
        command.env(name, value);
    }
    let output = command.output().expect("xvfb-run starts");
    let log = format!(
        "{}\n{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(output.status.success(), "{child} failed under Xvfb:\n{log}");
    log
}

/// Dumps the whole X screen to `path` (an xwd file; [`read_xwd`] reads it).
pub fn dump_screen(path: &Path) {
    let status = std::process::Command::new("xwd")
        .args(["-root", "-silent", "-out"])
        .arg(path)
        .status()
        .expect("xwd runs");
    assert!(status.success(), "xwd failed");
}

/// Gives the window whose title contains `title` the focus (with no window manager nothing
/// has it, as a click would give it) and presses `key` on the virtual keyboard: a real key
/// event for winit.
pub fn press_key_in(title: &str, key: &str) {
    for args in [
        &["search", "--name", title, "windowfocus", "--sync"][..],
        &["key", key],
    ] {
        let status = std::process::Command::new("xdotool")
            .args(args)
            .status()
            .expect("xdotool runs");
        assert!(status.success(), "xdotool {args:?} failed");
    }
}

/// Mean absolute difference of two images over the rectangle `(x0, y0, x1, y1)`, per channel
/// in 8-bit steps.
pub fn mean_abs_diff(a: &RgbaImage, b: &RgbaImage, (x0, y0, x1, y1): (u32, u32, u32, u32)) -> f64 {
    let mut sum = 0.0;
    for y in y0..y1 {
        for x in x0..x1 {
            let (p, q) = (a.get_pixel(x, y), b.get_pixel(x, y));
            sum += (0..3).map(|c| p[c].abs_diff(q[c]) as f64).sum::<f64>() / 3.0;
        }
    }
    sum / ((x1 - x0) * (y1 - y0)) as f64
}

/// Reads an X window dump (xwd, ZPixmap, 24/32 bits per pixel) as RGBA.
pub fn read_xwd(path: &std::path::Path) -> RgbaImage {
    let b = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let field = |i: usize| u32::from_be_bytes(b[i * 4..i * 4 + 4].try_into().unwrap());
    let (header, width, height) = (field(0) as usize, field(4), field(5));
    let (lsb_first, bits, line) = (field(7) == 0, field(11), field(12) as usize);
    let masks = [field(14), field(15), field(16)];
    let start = header + field(19) as usize * 12;
    assert_eq!(bits, 32, "xwd with {bits} bits per pixel");
    RgbaImage::from_fn(width, height, |x, y| {
        let o = start + y as usize * line + x as usize * 4;
        let raw: [u8; 4] = b[o..o + 4].try_into().unwrap();
        let v = if lsb_first {
            u32::from_le_bytes(raw)
        } else {
            u32::from_be_bytes(raw)
        };
        let c = |m: u32| ((v & m) >> m.trailing_zeros()) as u8;
        image::Rgba([c(masks[0]), c(masks[1]), c(masks[2]), 255])
    })
}
