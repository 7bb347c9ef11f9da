//! Per-frame uniforms and the CPU-side state they are made from.

use crate::scene::camera::Camera;
use crate::scene::light::OrbitLight;
use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec4};

/// Mirrors `Frame` in `glsl/common/frame.glsl` (std140: only mat4 and vec4 members, so the
/// Rust layout is identical without padding).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct FrameUniforms {
    pub view: Mat4,
    pub proj: Mat4,
    pub view_proj: Mat4,
    pub camera_pos: Vec4,
    pub light_pos: Vec4,
    pub light_color: Vec4,
    pub viewport: Vec4,
    pub time: Vec4,
}

/// What changes from frame to frame.
#[derive(Debug, Clone, Copy)]
pub struct FrameState {
    pub camera: Camera,
    pub light: OrbitLight,
    /// Seconds.
    pub time: f32,
    pub width: u32,
    pub height: u32,
}

impl FrameUniforms {
    /// Identity matrices and a unit viewport: for passes whose image is not looked at.
    pub fn zeroed_identity() -> FrameUniforms {
        FrameUniforms {
            view: Mat4::IDENTITY,
            proj: Mat4::IDENTITY,
            view_proj: Mat4::IDENTITY,
            camera_pos: Vec4::W,
            light_pos: Vec4::W,
            light_color: Vec4::ONE,
            viewport: Vec4::ONE,
            time: Vec4::ZERO,
        }
    }
}

impl FrameState {
    pub fn uniforms(&self) -> FrameUniforms {
        let aspect = self.width as f32 / self.height.max(1) as f32;
        let view = self.camera.view();
        let proj = self.camera.projection(aspect);
        let (w, h) = (self.width as f32, self.height as f32);
        FrameUniforms {
            view,
            proj,
            view_proj: proj * view,
            camera_pos: self.camera.eye.extend(1.0),
            light_pos: self.light.position(self.time).extend(1.0),
            light_color: self.light.color.extend(self.light.ambient),
            viewport: Vec4::new(w, h, 1.0 / w, 1.0 / h),
            time: Vec4::new(self.time, 0.0, 0.0, 0.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_uniforms_match_the_glsl_std140_size() {
        // 3 mat4 (64 B each) + 5 vec4 (16 B each), see glsl/common/frame.glsl.
        assert_eq!(std::mem::size_of::<FrameUniforms>(), 3 * 64 + 5 * 16);
        assert_eq!(std::mem::offset_of!(FrameUniforms, camera_pos), 192);
        assert_eq!(std::mem::offset_of!(FrameUniforms, time), 256);
    }
}
