//! A fly camera: yaw/pitch mouse look and movement in camera space, starting from (and reset
//! to) the camera that frames the scene.

use crate::scene::camera::Camera;
use glam::Vec3;

/// Radians of turn per pixel of mouse drag.
const LOOK_RADIANS_PER_PIXEL: f32 = 0.004;
/// Pitch stays this far (radians) from straight up or down, where yaw is undefined.
const PITCH_LIMIT: f32 = std::f32::consts::FRAC_PI_2 - 0.02;
/// Speed factor per wheel notch.
const SCROLL_FACTOR: f32 = 1.25;

#[derive(Debug, Clone)]
pub struct FlyCamera {
    /// The framed camera; `reset` returns to it exactly.
    home: Camera,
    camera: Camera,
    /// Radians: yaw 0 looks along -z, positive turns right (toward +x); pitch positive looks up.
    yaw: f32,
    pitch: f32,
    /// Scene units per second.
    speed: f32,
    /// Scene bounding radius, scene units: sets the default speed and the clip planes.
    radius: f32,
    /// Whether the user moved away from `home` (then a new home does not move the camera).
    moved: bool,
}

fn yaw_pitch(dir: Vec3) -> (f32, f32) {
    let d = dir.normalize_or(Vec3::NEG_Z);
    (d.x.atan2(-d.z), d.y.clamp(-1.0, 1.0).asin())
}

fn direction(yaw: f32, pitch: f32) -> Vec3 {
    Vec3::new(
        yaw.sin() * pitch.cos(),
        pitch.sin(),
        -yaw.cos() * pitch.cos(),
    )
}

impl FlyCamera {
    /// Starts at `home`; `radius` is the scene's bounding radius.
    pub fn new(home: Camera, radius: f32) -> FlyCamera {
        let radius = radius.max(1e-4);
        let (yaw, pitch) = yaw_pitch(home.target - home.eye);
        // Crossing the whole scene takes about two seconds by default.
        FlyCamera {
            home,
            camera: home,
            yaw,
            pitch,
            speed: radius,
            radius,
            moved: false,
        }
    }

    /// The camera to render with. Until the user moves, exactly the framed camera (so a
    /// scripted frame equals `vkhair render`).
    pub fn camera(&self) -> Camera {
        self.camera
    }

    /// Scene units per second.
    pub fn speed(&self) -> f32 {
        self.speed
    }

    /// A new framed camera (e.g. after a resize changed the aspect ratio); the view follows
    /// only if the user has not moved.
    pub fn set_home(&mut self, home: Camera) {
        self.home = home;
        if !self.moved {
            self.reset();
        }
    }

    pub fn reset(&mut self) {
        self.camera = self.home;
        (self.yaw, self.pitch) = yaw_pitch(self.home.target - self.home.eye);
        self.moved = false;
    }

    /// Moves by `local` (x right, y up, z forward; see `Input::movement`) at the current
    /// speed for `dt` seconds. Up is world up, so Q/E stay vertical whatever the pitch.
    pub fn fly(&mut self, local: Vec3, dt: f32) {
        if local == Vec3::ZERO || dt <= 0.0 {
            return;
        }
        let forward = direction(self.yaw, self.pitch);
        let right = forward.cross(Vec3::Y).normalize_or(Vec3::X);
        let step = (right * local.x + Vec3::Y * local.y + forward * local.z) * self.speed * dt;
        self.camera.eye += step;
        self.update();
    }

    /// Turns by a mouse drag of `dx` pixels right and `dy` pixels down.
    pub fn look(&mut self, dx: f32, dy: f32) {
        if dx == 0.0 && dy == 0.0 {
            return;
        }
        self.yaw += dx * LOOK_RADIANS_PER_PIXEL;
        self.pitch = (self.pitch - dy * LOOK_RADIANS_PER_PIXEL).clamp(-PITCH_LIMIT, PITCH_LIMIT);
        self.update();
    }

    /// Changes the speed by `SCROLL_FACTOR` per notch (positive: faster).
    pub fn scroll(&mut self, notches: f32) {
        self.speed =
            (self.speed * SCROLL_FACTOR.powf(notches)).clamp(self.radius * 1e-3, self.radius * 1e3);
    }

    /// Rebuilds target and clip planes after a move or turn. The framed camera's planes hug
    /// the scene; a flying camera may be inside it, so near moves in and far out.
    fn update(&mut self) {
        self.moved = true;
        let distance = (self.home.target - self.home.eye).length().max(self.radius);
        self.camera.target = self.camera.eye + direction(self.yaw, self.pitch) * distance;
        self.camera.up = Vec3::Y;
        let from_center = (self.camera.eye - self.home.target).length();
        self.camera.near = self.radius * 0.005;
        self.camera.far = from_center + self.radius * 4.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn home() -> Camera {
        Camera::frame_bounds(Vec3::splat(-1.0), Vec3::splat(1.0), 1.5)
    }

    #[test]
    fn unmoved_camera_is_exactly_the_framed_one() {
        let mut fly = FlyCamera::new(home(), 1.7);
        assert_eq!(fly.camera(), home());
        fly.fly(Vec3::ZERO, 1.0);
        fly.look(0.0, 0.0);
        assert!(!fly.moved);
        let other = Camera::frame_bounds(Vec3::splat(-1.0), Vec3::splat(1.0), 0.5);
        fly.set_home(other);
        assert_eq!(fly.camera(), other);
    }

    #[test]
    fn flying_forward_moves_along_the_view_and_reset_returns() {
        let mut fly = FlyCamera::new(home(), 1.7);
        let dir = (home().target - home().eye).normalize();
        fly.fly(Vec3::Z, 0.5);
        let moved = fly.camera().eye - home().eye;
        assert!((moved.length() - 1.7 * 0.5).abs() < 1e-4, "{moved}");
        assert!(moved.normalize().dot(dir) > 0.9999);
        let view_dir = (fly.camera().target - fly.camera().eye).normalize();
        assert!(
            view_dir.dot(dir) > 0.9999,
            "moving must not turn the camera"
        );
        // A moved camera keeps its place when the framing changes.
        let eye = fly.camera().eye;
        fly.set_home(Camera::frame_bounds(
            Vec3::splat(-1.0),
            Vec3::splat(1.0),
            0.5,
        ));
        assert_eq!(fly.camera().eye, eye);
        fly.reset();
        assert!(!fly.moved);
        assert_eq!(
            fly.camera().eye,
            Camera::frame_bounds(Vec3::splat(-1.0), Vec3::splat(1.0), 0.5).eye
        );
    }

    #[test]
    fn looking_turns_right_and_down_and_keeps_the_eye() {
        let mut fly = FlyCamera::new(home(), 1.0);
        let before = (fly.camera().target - fly.camera().eye).normalize();
        fly.look(100.0, 0.0);
        let after = (fly.camera().target - fly.camera().eye).normalize();
        assert_eq!(fly.camera().eye, home().eye);
        // Turning right: the new direction is to the right of the old one.
        assert!(before.cross(after).y < 0.0);
        fly.look(0.0, 1.0e6);
        let down = (fly.camera().target - fly.camera().eye).normalize();
        assert!(
            down.y < -0.99 && down.y > -1.0,
            "pitch is clamped short of straight down: {down}"
        );
    }

    #[test]
    fn up_is_world_up_and_scroll_scales_speed() {
        let mut fly = FlyCamera::new(home(), 2.0);
        fly.look(0.0, -200.0);
        fly.fly(Vec3::Y, 1.0);
        let d = fly.camera().eye - home().eye;
        assert!(
            d.x.abs() < 1e-5 && (d.y - 2.0).abs() < 1e-5 && d.z.abs() < 1e-5,
            "{d}"
        );
        fly.scroll(2.0);
        assert!((fly.speed() - 2.0 * 1.5625).abs() < 1e-5);
        fly.scroll(-1000.0);
        assert!((fly.speed() - 2.0e-3).abs() < 1e-7);
    }
}
