//! Keyboard and mouse state, a resource handed to every system.

use std::collections::HashSet;

use glam::Vec2;
pub use winit::event::MouseButton;
use winit::keyboard::KeyCode;

/// Input as seen by one simulation step.
///
/// Edges (`just_pressed`, `just_released`, `mouse_delta`, `scroll`) accumulate between steps and
/// are seen by exactly one step, then cleared: with several fixed steps in one displayed frame,
/// only the first sees them; with none, they wait for the next step.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Input {
    keys: HashSet<KeyCode>,
    just_pressed: HashSet<KeyCode>,
    just_released: HashSet<KeyCode>,
    buttons: HashSet<MouseButton>,
    buttons_just_pressed: HashSet<MouseButton>,
    /// Cursor position in physical pixels from the window's top-left (None outside it).
    pub mouse_position: Option<Vec2>,
    /// Mouse movement since the last step, physical pixels (raw device motion where available).
    pub mouse_delta: Vec2,
    /// Scroll since the last step, in lines (positive = away from the user / up).
    pub scroll: f32,
}

impl Input {
    /// Whether `key` is held.
    pub fn pressed(&self, key: KeyCode) -> bool {
        self.keys.contains(&key)
    }

    /// Whether `key` went down since the previous step.
    pub fn just_pressed(&self, key: KeyCode) -> bool {
        self.just_pressed.contains(&key)
    }

    /// Whether `key` went up since the previous step.
    pub fn just_released(&self, key: KeyCode) -> bool {
        self.just_released.contains(&key)
    }

    /// Whether mouse `button` is held.
    pub fn mouse_pressed(&self, button: MouseButton) -> bool {
        self.buttons.contains(&button)
    }

    /// Whether mouse `button` went down since the previous step.
    pub fn mouse_just_pressed(&self, button: MouseButton) -> bool {
        self.buttons_just_pressed.contains(&button)
    }

    /// Keys held now.
    pub fn pressed_keys(&self) -> impl Iterator<Item = KeyCode> + '_ {
        self.keys.iter().copied()
    }

    /// Records a key going down (repeats of a held key are not edges).
    pub fn press(&mut self, key: KeyCode) {
        if self.keys.insert(key) {
            self.just_pressed.insert(key);
        }
    }

    /// Records a key going up.
    pub fn release(&mut self, key: KeyCode) {
        if self.keys.remove(&key) {
            self.just_released.insert(key);
        }
    }

    /// Holds exactly `keys` (presses the new ones, releases the rest): what scripts use.
    pub fn set_keys(&mut self, keys: &[KeyCode]) {
        let held: Vec<KeyCode> = self.keys.iter().copied().collect();
        for key in held {
            if !keys.contains(&key) {
                self.release(key);
            }
        }
        for &key in keys {
            self.press(key);
        }
    }

    /// Records a mouse button going down.
    pub fn press_button(&mut self, button: MouseButton) {
        if self.buttons.insert(button) {
            self.buttons_just_pressed.insert(button);
        }
    }

    /// Records a mouse button going up.
    pub fn release_button(&mut self, button: MouseButton) {
        self.buttons.remove(&button);
    }

    /// Releases everything held (e.g. when the window loses focus).
    pub fn release_all(&mut self) {
        let held: Vec<KeyCode> = self.keys.iter().copied().collect();
        for key in held {
            self.release(key);
        }
        self.buttons.clear();
    }

    /// Clears the per-step edges; the app calls this after each step that saw them.
    pub fn end_step(&mut self) {
        self.just_pressed.clear();
        self.just_released.clear();
        self.buttons_just_pressed.clear();
        self.mouse_delta = Vec2::ZERO;
        self.scroll = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edges_last_one_step() {
        let mut input = Input::default();
        input.press(KeyCode::KeyW);
        assert!(input.pressed(KeyCode::KeyW) && input.just_pressed(KeyCode::KeyW));
        input.end_step();
        input.press(KeyCode::KeyW);
        assert!(input.pressed(KeyCode::KeyW) && !input.just_pressed(KeyCode::KeyW));
        input.set_keys(&[KeyCode::KeyA]);
        assert!(input.just_released(KeyCode::KeyW) && input.just_pressed(KeyCode::KeyA));
        assert!(!input.pressed(KeyCode::KeyW));
    }
}
