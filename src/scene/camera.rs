//! A perspective camera, and automatic framing of a scene's bounds.

use glam::{Mat4, Vec3};

/// A right-handed, y-up perspective camera. Projection is Vulkan's: depth in [0, 1], NDC y down.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Eye position, world (scene) units.
    pub eye: Vec3,
    /// The point looked at, at the image centre.
    pub target: Vec3,
    /// The direction that appears up in the image; need not be unit or orthogonal to the view.
    pub up: Vec3,
    /// Vertical field of view, radians.
    pub fov_y: f32,
    /// Near clipping plane distance from the eye, scene units (> 0).
    pub near: f32,
    /// Far clipping plane distance from the eye, scene units.
    pub far: f32,
}

impl Camera {
    /// Frames the box `[min, max]` from the front (+z), slightly above, so the whole bounding
    /// sphere fits the smaller of the two fields of view at `aspect` (width / height).
    pub fn frame_bounds(min: Vec3, max: Vec3, aspect: f32) -> Camera {
        Camera::frame_bounds_along(min, max, aspect, Vec3::new(0.0, 0.25, 1.0), Vec3::Y)
    }

    /// Frames the box `[min, max]` from direction `dir` (from the center toward the eye) with
    /// `up` as the image's up (it must not be parallel to `dir`); the whole bounding sphere fits.
    pub fn frame_bounds_along(min: Vec3, max: Vec3, aspect: f32, dir: Vec3, up: Vec3) -> Camera {
        let center = (min + max) * 0.5;
        let radius = ((max - min).length() * 0.5).max(1e-3);
        let fov_y = 35f32.to_radians();
        // The horizontal half-angle follows from the vertical one and the aspect ratio.
        let half_x = ((fov_y * 0.5).tan() * aspect.max(1e-3)).atan();
        let half = (fov_y * 0.5).min(half_x);
        // Distance at which the bounding sphere is tangent to the narrower frustum planes,
        // with a small margin.
        let distance = radius / half.sin() * 1.02;
        let dir = dir.normalize_or(Vec3::Z);
        Camera {
            eye: center + dir * distance,
            target: center,
            up,
            fov_y,
            near: (distance - radius * 1.5).max(distance * 0.01),
            far: distance + radius * 1.5,
        }
    }

    /// The same view from `factor` times as far (near and far planes follow).
    pub fn moved_away(&self, factor: f32) -> Camera {
        let d = (self.eye - self.target).length();
        let extra = d * (factor - 1.0);
        Camera {
            eye: self.target + (self.eye - self.target) * factor,
            near: (self.near + extra).max(d * factor * 0.01),
            far: self.far + extra,
            ..*self
        }
    }

    /// World-to-view matrix (right-handed, looking down -z).
    pub fn view(&self) -> Mat4 {
        glam::camera::rh::view::look_at_mat4(self.eye, self.target, self.up)
    }

    /// View-to-clip matrix for `aspect` (width / height): Vulkan depth in [0, 1], NDC y down.
    pub fn projection(&self, aspect: f32) -> Mat4 {
        glam::camera::rh::proj::vulkan::perspective(self.fov_y, aspect, self.near, self.far)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn framing_keeps_every_box_corner_on_screen() {
        let (min, max) = (Vec3::new(-10.0, -20.0, -12.0), Vec3::new(12.0, 15.0, 9.0));
        for aspect in [0.5, 1.0, 16.0 / 9.0] {
            let cam = Camera::frame_bounds(min, max, aspect);
            let vp = cam.projection(aspect) * cam.view();
            for i in 0..8 {
                let corner = Vec3::new(
                    if i & 1 == 0 { min.x } else { max.x },
                    if i & 2 == 0 { min.y } else { max.y },
                    if i & 4 == 0 { min.z } else { max.z },
                );
                let clip = vp * corner.extend(1.0);
                let ndc = clip.truncate() / clip.w;
                assert!(clip.w > 0.0, "corner behind the camera");
                assert!(
                    ndc.x.abs() <= 1.0 && ndc.y.abs() <= 1.0,
                    "corner {corner} off screen: {ndc}"
                );
                assert!(
                    (0.0..=1.0).contains(&ndc.z),
                    "corner {corner} clipped in depth: {}",
                    ndc.z
                );
            }
        }
    }

    #[test]
    fn projection_is_vulkan_convention() {
        let cam = Camera::frame_bounds(Vec3::splat(-1.0), Vec3::splat(1.0), 1.0);
        let vp = cam.projection(1.0) * cam.view();
        // A point above the target lands in the upper half of the image: NDC y < 0 in Vulkan.
        let above = vp * (cam.target + Vec3::Y * 0.5).extend(1.0);
        assert!(above.y / above.w < 0.0);
        // Near plane maps to 0, far plane to 1.
        let near = vp * (cam.eye + (cam.target - cam.eye).normalize() * cam.near).extend(1.0);
        assert!((near.z / near.w).abs() < 1e-4);
    }
}
