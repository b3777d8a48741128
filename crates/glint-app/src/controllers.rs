//! Camera controllers: components read by [`camera_controllers`], a system like any other.

use glam::{EulerRot, Quat, Vec3};
use glint_scene::{Time, Transform};
use hecs::World;
use winit::keyboard::KeyCode;

use crate::input::{Input, MouseButton};

/// Orbits `target`: drag with `button` to turn (yaw, pitch), scroll to zoom.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitController {
    /// The world-space point orbited and looked at.
    pub target: Vec3,
    /// Distance from `target` to the camera, in world units.
    pub distance: f32,
    /// Radians about +Y; 0 looks from +Z.
    pub yaw: f32,
    /// Radians above the horizon.
    pub pitch: f32,
    /// Radians per pixel dragged.
    pub sensitivity: f32,
    /// Fraction of the distance per scroll line.
    pub zoom_speed: f32,
    /// Smallest distance scrolling zooms in to, in world units.
    pub min_distance: f32,
    /// Largest distance scrolling zooms out to, in world units.
    pub max_distance: f32,
    /// The mouse button held to drag.
    pub button: MouseButton,
}

impl Default for OrbitController {
    fn default() -> Self {
        Self {
            target: Vec3::ZERO,
            distance: 8.0,
            yaw: 0.0,
            pitch: 0.4,
            sensitivity: 0.005,
            zoom_speed: 0.1,
            min_distance: 0.5,
            max_distance: 500.0,
            button: MouseButton::Left,
        }
    }
}

impl OrbitController {
    /// The camera position for the current angles and distance.
    pub fn eye(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        self.target + Vec3::new(sy * cp, sp, cy * cp) * self.distance
    }

    /// The camera transform: at `eye()`, looking at `target`, +Y up.
    pub fn transform(&self) -> Transform {
        Transform::looking_at(self.eye(), self.target, Vec3::Y)
    }

    /// Applies one step of input.
    pub fn update(&mut self, input: &Input) {
        if input.mouse_pressed(self.button) {
            self.yaw -= input.mouse_delta.x * self.sensitivity;
            self.pitch += input.mouse_delta.y * self.sensitivity;
        }
        let limit = std::f32::consts::FRAC_PI_2 - 0.01;
        self.pitch = self.pitch.clamp(-limit, limit);
        if input.scroll != 0.0 {
            let factor = (1.0 - self.zoom_speed).powf(input.scroll);
            self.distance = (self.distance * factor).clamp(self.min_distance, self.max_distance);
        }
    }
}

/// Flies: WASD moves along the view, Space / Left Shift (or E / Q) up and down, the mouse looks
/// while `look_button` is held (always, if None). Left Control moves faster.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlyController {
    /// Radians about +Y; 0 looks along -Z, positive turns left.
    pub yaw: f32,
    /// Radians above the horizon; positive looks up.
    pub pitch: f32,
    /// Units per second.
    pub speed: f32,
    /// Radians per pixel.
    pub sensitivity: f32,
    /// The mouse button held to look around; None looks all the time.
    pub look_button: Option<MouseButton>,
}

impl Default for FlyController {
    fn default() -> Self {
        Self {
            yaw: 0.0,
            pitch: 0.0,
            speed: 4.0,
            sensitivity: 0.003,
            look_button: Some(MouseButton::Right),
        }
    }
}

impl FlyController {
    /// The camera rotation for the current yaw and pitch (no roll).
    pub fn rotation(&self) -> Quat {
        Quat::from_euler(EulerRot::YXZ, self.yaw, self.pitch, 0.0)
    }

    /// Applies one step of input to the controller and `transform`.
    pub fn update(&mut self, transform: &mut Transform, input: &Input, dt: f32) {
        let looking = self.look_button.is_none_or(|b| input.mouse_pressed(b));
        if looking {
            self.yaw -= input.mouse_delta.x * self.sensitivity;
            self.pitch -= input.mouse_delta.y * self.sensitivity;
            let limit = std::f32::consts::FRAC_PI_2 - 0.01;
            self.pitch = self.pitch.clamp(-limit, limit);
        }
        let rotation = self.rotation();
        let forward = rotation * Vec3::NEG_Z;
        let right = rotation * Vec3::X;
        let mut dir = Vec3::ZERO;
        let keys = [
            (KeyCode::KeyW, forward),
            (KeyCode::KeyS, -forward),
            (KeyCode::KeyD, right),
            (KeyCode::KeyA, -right),
            (KeyCode::Space, Vec3::Y),
            (KeyCode::KeyE, Vec3::Y),
            (KeyCode::ShiftLeft, Vec3::NEG_Y),
            (KeyCode::KeyQ, Vec3::NEG_Y),
        ];
        for (key, v) in keys {
            if input.pressed(key) {
                dir += v;
            }
        }
        let boost = if input.pressed(KeyCode::ControlLeft) {
            4.0
        } else {
            1.0
        };
        transform.translation += dir.normalize_or_zero() * self.speed * boost * dt;
        transform.rotation = rotation;
    }
}

/// Runs every [`OrbitController`] and [`FlyController`] on its entity's [`Transform`].
pub fn camera_controllers(world: &mut World, time: &Time, input: &Input) {
    for (transform, orbit) in world.query_mut::<(&mut Transform, &mut OrbitController)>() {
        orbit.update(input);
        let t = orbit.transform();
        transform.translation = t.translation;
        transform.rotation = t.rotation;
    }
    let dt = time.dt() as f32;
    for (transform, fly) in world.query_mut::<(&mut Transform, &mut FlyController)>() {
        fly.update(transform, input, dt);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec2;

    #[test]
    fn orbit_drags_and_zooms() {
        let mut world = World::new();
        let orbit = OrbitController::default();
        let e = world.spawn((orbit.transform(), orbit));
        let mut input = Input::default();
        input.press_button(MouseButton::Left);
        input.mouse_delta = Vec2::new(100.0, 0.0);
        input.scroll = 2.0;
        camera_controllers(&mut world, &Time::default(), &input);
        let o = *world.get::<&OrbitController>(e).unwrap();
        assert!((o.yaw + 0.5).abs() < 1e-6);
        assert!(o.distance < 8.0);
        let t = *world.get::<&Transform>(e).unwrap();
        assert!((t.translation - o.target).length() - o.distance < 1e-4);
    }

    #[test]
    fn fly_moves_forward() {
        let mut world = World::new();
        let e = world.spawn((Transform::IDENTITY, FlyController::default()));
        let mut input = Input::default();
        input.press(KeyCode::KeyW);
        for _ in 0..60 {
            camera_controllers(&mut world, &Time::default(), &input);
        }
        let t = *world.get::<&Transform>(e).unwrap();
        assert!((t.translation - Vec3::new(0.0, 0.0, -4.0)).length() < 1e-3);
    }
}
