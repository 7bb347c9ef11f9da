//! The point light that orbits the head, as a pure function of time so a frame at a fixed time
//! is deterministic.

use glam::Vec3;

/// A point light circling `center` in the horizontal plane at a fixed height, one turn per
/// `period` seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitLight {
    /// The point the orbit circles, world (scene) units.
    pub center: Vec3,
    /// Orbit radius in the horizontal plane, scene units.
    pub radius: f32,
    /// Height above `center`.
    pub height: f32,
    /// Seconds per revolution.
    pub period: f32,
    /// Linear RGB intensity of the light.
    pub color: Vec3,
    /// Ambient term added to every lit surface, as a fraction of `color`.
    pub ambient: f32,
}

impl OrbitLight {
    /// An orbit around a scene of bounding radius `scene_radius`, starting in front-right.
    pub fn around(center: Vec3, scene_radius: f32) -> OrbitLight {
        OrbitLight {
            center,
            radius: scene_radius * 2.5,
            height: scene_radius * 1.2,
            period: 12.0,
            color: Vec3::ONE,
            ambient: 0.12,
        }
    }

    /// A light that stays at `position` (an orbit of radius 0), with vkhair's default color and
    /// ambient term.
    pub fn fixed(position: Vec3) -> OrbitLight {
        OrbitLight {
            center: position,
            radius: 0.0,
            height: 0.0,
            period: 1.0,
            color: Vec3::ONE,
            ambient: 0.12,
        }
    }

    /// World position at time `t` seconds. At t = 0 the light is at +x rotated 45° toward +z.
    pub fn position(&self, t: f32) -> Vec3 {
        let angle = std::f32::consts::FRAC_PI_4 + t / self.period * std::f32::consts::TAU;
        self.center
            + Vec3::new(
                self.radius * angle.cos(),
                self.height,
                self.radius * angle.sin(),
            )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orbit_is_periodic_and_keeps_its_radius() {
        let l = OrbitLight::around(Vec3::new(1.0, 2.0, 3.0), 10.0);
        let p0 = l.position(0.0);
        assert!((p0 - l.position(l.period)).length() < 1e-3);
        for t in [0.0, 1.0, 5.5] {
            let d = l.position(t) - l.center;
            assert!((Vec3::new(d.x, 0.0, d.z).length() - l.radius).abs() < 1e-3);
            assert!((d.y - l.height).abs() < 1e-6);
        }
        assert!((l.position(0.0) - l.position(l.period / 2.0)).length() > l.radius);
    }
}
