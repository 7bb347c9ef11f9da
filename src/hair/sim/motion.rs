//! The head's rigid transform and the scripted, deterministic head motions (`--motion`).
//!
//! A [`HeadPose`] maps a rest-pose point `p` to `R·p + t`; guide roots, the collision shape
//! and the head mesh all move with it. Scripted motions rotate about a pivot (the collision
//! shape's centre) by an angle that is a pure function of time, so frame `T` of a run is the
//! same on every machine.

use glam::{Quat, Vec3, Vec4};
use std::fmt;

/// A rigid transform `p ↦ R·p + t` (rotation as a unit quaternion `xyzw`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadPose {
    /// The rotation `R`, a unit quaternion.
    pub rotation: Quat,
    /// The translation `t`, scene units.
    pub translation: Vec3,
}

impl Default for HeadPose {
    fn default() -> Self {
        HeadPose::IDENTITY
    }
}

impl HeadPose {
    /// The rest pose: no rotation, no translation.
    pub const IDENTITY: HeadPose = HeadPose {
        rotation: Quat::IDENTITY,
        translation: Vec3::ZERO,
    };

    /// Rotation `rotation` about `pivot`, then a shift by `offset`.
    pub fn about(pivot: Vec3, rotation: Quat, offset: Vec3) -> HeadPose {
        HeadPose {
            rotation,
            translation: pivot - rotate(rotation.into(), pivot) + offset,
        }
    }

    /// Moves the rest-pose point `p`: `R·p + t`.
    pub fn apply(&self, p: Vec3) -> Vec3 {
        rotate(self.rotation.into(), p) + self.translation
    }

    /// The pose a fraction `f` of the way from `self` to `to`: normalized quaternion lerp
    /// (shortest arc) and linear translation, exactly as `glsl/simulation/step.comp` does per substep.
    pub fn lerp(&self, to: &HeadPose, f: f32) -> HeadPose {
        let a: Vec4 = self.rotation.into();
        let mut b: Vec4 = to.rotation.into();
        if a.dot(b) < 0.0 {
            b = -b;
        }
        let q = (a + (b - a) * f).normalize();
        HeadPose {
            rotation: Quat::from_vec4(q),
            translation: self.translation + (to.translation - self.translation) * f,
        }
    }

    /// The pose as the simulation's push constants: rotation `xyzw`, translation `xyz0`.
    pub fn packed(&self) -> [Vec4; 2] {
        [self.rotation.into(), self.translation.extend(0.0)]
    }

    /// Column-major 4×4 matrix of the pose (the head mesh's model matrix).
    pub fn matrix(&self) -> glam::Mat4 {
        glam::Mat4::from_rotation_translation(self.rotation, self.translation)
    }
}

/// `q · v · q⁻¹` for a unit quaternion `q` (xyzw), written as `glsl/common/quat.glsl` does.
pub fn rotate(q: Vec4, v: Vec3) -> Vec3 {
    let u = q.truncate();
    let t = 2.0 * u.cross(v);
    v + q.w * t + u.cross(t)
}

/// Hamilton product `a · b` (apply `b`, then `a`), as in `glsl/common/quat.glsl`.
pub fn quat_mul(a: Vec4, b: Vec4) -> Vec4 {
    let (av, bv) = (a.truncate(), b.truncate());
    let v = a.w * bv + b.w * av + av.cross(bv);
    v.extend(a.w * b.w - av.dot(bv))
}

/// The shortest rotation taking the direction of `a` onto that of `b` (identity when either
/// is degenerate or they are opposite: a strand folding back on itself keeps its frame).
pub fn rotation_between(a: Vec3, b: Vec3) -> Vec4 {
    let w = (a.length_squared() * b.length_squared()).sqrt() + a.dot(b);
    let q = a.cross(b).extend(w);
    let len2 = q.length_squared();
    if w <= 1e-6 * (a.length_squared() + b.length_squared()) || len2 <= 1e-30 {
        return Vec4::W;
    }
    q / len2.sqrt()
}

/// Scripted head motions (`--motion`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "renderer", derive(clap::ValueEnum))]
pub enum Motion {
    /// The head stays in its rest pose.
    #[default]
    None,
    /// Nodding: ±20° about the horizontal axis at 0.8 Hz.
    Nod,
    /// Turning to look left and right: ±45° about the up axis at 0.4 Hz.
    Turn,
    /// Shaking "no": ±30° about the up axis at 2 Hz (the hardest test of the constraints).
    Shake,
}

impl Motion {
    /// Every motion, in declaration order.
    pub const ALL: [Motion; 4] = [Motion::None, Motion::Nod, Motion::Turn, Motion::Shake];

    /// The CLI spelling: "none", "nod", "turn" or "shake".
    pub fn name(self) -> &'static str {
        match self {
            Motion::None => "none",
            Motion::Nod => "nod",
            Motion::Turn => "turn",
            Motion::Shake => "shake",
        }
    }

    /// `(amplitude in radians, frequency in Hz, about the up axis)`.
    fn script(self) -> Option<(f32, f32, bool)> {
        match self {
            Motion::None => None,
            Motion::Nod => Some((20f32.to_radians(), 0.8, false)),
            Motion::Turn => Some((45f32.to_radians(), 0.4, true)),
            Motion::Shake => Some((30f32.to_radians(), 2.0, true)),
        }
    }

    /// The head's pose at `time` seconds, rotating about `pivot`; `up` is the scene's up axis
    /// (unit). The amplitude eases in over the first half second so the hair, at rest at
    /// t = 0, is not hit by a jump in angular velocity.
    pub fn pose(self, time: f32, pivot: Vec3, up: Vec3) -> HeadPose {
        let Some((amplitude, hz, about_up)) = self.script() else {
            return HeadPose::IDENTITY;
        };
        let axis = if about_up { up } else { horizontal_axis(up) };
        let ease = smoothstep((time / 0.5).clamp(0.0, 1.0));
        let angle = amplitude * ease * (std::f32::consts::TAU * hz * time).sin();
        HeadPose::about(pivot, Quat::from_axis_angle(axis, angle), Vec3::ZERO)
    }
}

/// A unit axis perpendicular to `up`: the scene's x axis made orthogonal to it (the nodding
/// axis of a head facing +z or -z, the usual framing), or z when up is along x.
pub fn horizontal_axis(up: Vec3) -> Vec3 {
    let x = Vec3::X - up * up.dot(Vec3::X);
    if x.length_squared() > 1e-6 {
        x.normalize()
    } else {
        (Vec3::Z - up * up.dot(Vec3::Z)).normalize()
    }
}

fn smoothstep(x: f32) -> f32 {
    x * x * (3.0 - 2.0 * x)
}

impl fmt::Display for Motion {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pose_rotates_about_the_pivot() {
        let pivot = Vec3::new(1.0, 2.0, 3.0);
        let pose = HeadPose::about(pivot, Quat::from_rotation_y(0.7), Vec3::ZERO);
        assert!(pose.apply(pivot).distance(pivot) < 1e-6);
        let p = Vec3::new(4.0, -1.0, 0.5);
        let expect = Quat::from_rotation_y(0.7) * (p - pivot) + pivot;
        assert!(pose.apply(p).distance(expect) < 1e-5);
    }

    #[test]
    fn quaternion_helpers_match_glam() {
        let a = Quat::from_euler(glam::EulerRot::XYZ, 0.3, -1.1, 0.4);
        let b = Quat::from_euler(glam::EulerRot::XYZ, -0.8, 0.2, 2.0);
        let v = Vec3::new(0.3, -2.0, 1.5);
        assert!(rotate(a.into(), v).distance(a * v) < 1e-5);
        let ab = Quat::from_vec4(quat_mul(a.into(), b.into()));
        assert!((ab * v).distance(a * (b * v)) < 1e-5);
        let (x, y) = (Vec3::new(1.0, 0.2, 0.0), Vec3::new(-0.3, 1.0, 0.4));
        let r = rotation_between(x, y);
        assert!(rotate(r, x.normalize()).distance(y.normalize()) < 1e-5);
        assert_eq!(rotation_between(x, -x), Vec4::W);
    }

    #[test]
    #[cfg(feature = "renderer")]
    fn motions_start_at_rest_and_are_deterministic() {
        for m in Motion::ALL {
            let p = m.pose(0.0, Vec3::ONE, Vec3::Y);
            assert!(p.apply(Vec3::ZERO).distance(Vec3::ZERO) < 1e-6, "{m}");
            assert_eq!(
                m.pose(1.3, Vec3::ONE, Vec3::Y),
                m.pose(1.3, Vec3::ONE, Vec3::Y)
            );
            assert_eq!(
                <Motion as clap::ValueEnum>::from_str(m.name(), false),
                Ok(m)
            );
        }
        let turned = Motion::Turn.pose(0.625, Vec3::ZERO, Vec3::Y);
        assert!((turned.rotation.angle_between(Quat::IDENTITY) - 45f32.to_radians()).abs() < 1e-3);
    }
}
