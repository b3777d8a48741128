//! Yes/no switches read from the environment (`GLINT_REQUIRE_SAMPLES`, `GLINT_REQUIRE_XVFB`):
//! `1`, `true`, `yes`, `on` turn one on; unset, empty, `0`, `false`, `no`, `off` leave it off;
//! anything else fails with a message rather than being read either way. Shared with
//! `crates/glint-assets/tests/samples.rs` through `#[path]`.

/// Whether the switch `name` is on (see the module's values).
pub fn env_flag(name: &str) -> bool {
    flag_value(name, &std::env::var(name).unwrap_or_default())
}

/// What `value` of the switch `name` means.
fn flag_value(name: &str, value: &str) -> bool {
    match value.trim().to_ascii_lowercase().as_str() {
        "" | "0" | "false" | "no" | "off" => false,
        "1" | "true" | "yes" | "on" => true,
        other => panic!("{name}={other:?}: use 1 (on) or 0 (off)"),
    }
}

#[test]
fn zero_turns_a_switch_off_and_nonsense_is_refused() {
    for off in ["", "0", "false", "No", " off "] {
        assert!(!flag_value("GLINT_X", off), "{off:?}");
    }
    for on in ["1", "TRUE", "yes", "on"] {
        assert!(flag_value("GLINT_X", on), "{on:?}");
    }
    assert!(std::panic::catch_unwind(|| flag_value("GLINT_X", "maybe")).is_err());
}
