//! Per-frame uniforms and the CPU-side state they are made from.

use crate::gpu::DescriptorSet;
use crate::render::shading::volume_color::VolumeTable;
use crate::render::shading::HairShadingParams;
use crate::scene::camera::Camera;
use crate::scene::light::OrbitLight;
use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec4};

/// Mirrors `Frame` in `glsl/common/frame.glsl` (std140: only mat4 and vec4 members, so the
/// Rust layout is identical without padding).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct FrameUniforms {
    /// World to eye.
    pub view: Mat4,
    /// Eye to clip (Vulkan's: depth 0 to 1, y down).
    pub proj: Mat4,
    /// `proj * view`.
    pub view_proj: Mat4,
    /// The eye's world position, w 1.
    pub camera_pos: Vec4,
    /// The light's world position; w its intensity.
    pub light_pos: Vec4,
    /// The light's linear RGB color; w the ambient fraction.
    pub light_color: Vec4,
    /// `(width, height, 1 / width, 1 / height)`, pixels.
    pub viewport: Vec4,
    /// x: the scene time, seconds.
    pub time: Vec4,
    /// The light's shadow maps and their parameters.
    pub shadows: ShadowUniforms,
    /// Hair shading parameters and `(model index, light gain, strand shift, 0)`.
    pub hair_shading: HairShadingParams,
    /// `(model index, light gain, strand shift, 1 = the hair color override)`.
    pub hair_model: Vec4,
    /// Transparency (`glsl/common/frame.glsl`): x mode, y 1 = analytic coverage, z the WBOIT
    /// near depth (scene units), w 1 / the hair's mean free path (per scene unit).
    pub oit: Vec4,
    /// The head's rigid transform (the simulation's head pose; identity at rest).
    pub head_model: Mat4,
    /// Multiple scattering's volume color -> fiber color table ([`crate::render::shading::volume_color`]).
    pub hair_volume: VolumeTable,
}

/// The shadow part of [`FrameUniforms`], the same in the camera's and the light's frame
/// (field meanings in `glsl/common/frame.glsl`).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, Pod, Zeroable)]
pub struct ShadowUniforms {
    pub light_view_proj: Mat4,
    pub shadow: Vec4,
    pub light_axis: Vec4,
    pub light_range: Vec4,
    pub dom_layers: Vec4,
    pub dom_params: Vec4,
}

impl FrameUniforms {
    /// These uniforms with `shadows` in place of their shadow part.
    pub fn with_shadows(self, shadows: &ShadowUniforms) -> FrameUniforms {
        FrameUniforms {
            shadows: *shadows,
            ..self
        }
    }
}

/// What changes from frame to frame.
#[derive(Debug, Clone, Copy)]
pub struct FrameState {
    /// The camera (for [`FrameState::from_matrices`], the application's eye and direction).
    pub camera: Camera,
    /// The point light.
    pub light: OrbitLight,
    /// Seconds: the light's orbit and the simulation's clock.
    pub time: f32,
    /// The frame's size, pixels.
    pub width: u32,
    /// (see `width`)
    pub height: u32,
    /// An application's view and projection (Vulkan's clip space: depth 0 to 1, y down),
    /// drawn instead of `camera`'s; `camera` then stands for the same eye and view direction
    /// ([`FrameState::from_matrices`]).
    pub matrices: Option<ViewMatrices>,
}

/// A view matrix (world to eye, right-handed, looking down -z) and a projection matrix.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewMatrices {
    /// World to eye.
    pub view: Mat4,
    /// Eye to clip.
    pub proj: Mat4,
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
            head_model: Mat4::IDENTITY,
            ..FrameUniforms::zeroed()
        }
    }
}

impl FrameState {
    /// The frame an application's `view` and `proj` see, lit by `light` at `time`.
    pub fn from_matrices(
        view: Mat4,
        proj: Mat4,
        light: OrbitLight,
        time: f32,
        (width, height): (u32, u32),
    ) -> FrameState {
        let to_world = view.inverse();
        let eye = to_world.transform_point3(glam::Vec3::ZERO);
        let forward = to_world
            .transform_vector3(-glam::Vec3::Z)
            .normalize_or_zero();
        let up = to_world
            .transform_vector3(glam::Vec3::Y)
            .normalize_or_zero();
        FrameState {
            camera: Camera {
                eye,
                target: eye + forward,
                up,
                // Stand-ins: the projection is the application's.
                fov_y: 1.0,
                near: 0.01,
                far: 100.0,
            },
            light,
            time,
            width,
            height,
            matrices: Some(ViewMatrices { view, proj }),
        }
    }

    /// The view and projection matrices drawn.
    pub fn view_matrices(&self) -> ViewMatrices {
        self.matrices.unwrap_or_else(|| {
            let aspect = self.width as f32 / self.height.max(1) as f32;
            ViewMatrices {
                view: self.camera.view(),
                proj: self.camera.projection(aspect),
            }
        })
    }

    /// The frame uniforms of this state (without the renderer's shading and shadow parts).
    pub fn uniforms(&self) -> FrameUniforms {
        let ViewMatrices { view, proj } = self.view_matrices();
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
            head_model: Mat4::IDENTITY,
            ..FrameUniforms::zeroed()
        }
    }
}

/// Per-frame bindings every pass reads.
pub struct Frame<'a> {
    pub set: &'a DescriptorSet,
    pub state: &'a FrameState,
}

/// GPU timestamps of one frame. The time between a mark and the one recorded just before it is
/// the pass that ends at it (e.g. `Head - Shade` is the head pass); the marks are recorded in
/// this order, except that the main pass may draw the hair before the head (and then `Hair -
/// Shade` is the hair pass, `Head - Hair` the head's), so the passes are told apart by time
/// ([`Mark::passes`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mark {
    /// Before anything.
    Start,
    /// After the guide simulation's steps (nothing without `--simulate`).
    Simulate,
    /// After the compute generation of follow strands (nothing for the other techniques).
    Generate,
    /// After the light's passes (nothing without shadows).
    Shadow,
    /// After per-vertex shading (lines and ribbons), or the raster technique's rasterization,
    /// covered-pixel list and per-pixel shading.
    Shade,
    /// After the head (its pass in the main pass).
    Head,
    /// After the hair (its pass in the main pass).
    Hair,
    /// After rendering ends, including the MSAA resolve.
    End,
}

impl Mark {
    /// The number of marks (timestamps per frame).
    pub const COUNT: u32 = 8;
    /// The pass that ends at each mark after `Start`.
    pub const PASSES: [&'static str; 7] = [
        "simulate", "generate", "shadow", "shade", "head", "hair", "resolve",
    ];

    /// The duration of each pass in [`Mark::PASSES`], in ticks, from one frame's timestamps
    /// (indexed by mark): each mark's time since the latest mark at or before it, other than
    /// itself (a pass that recorded nothing takes 0). Timestamps may wrap around; they are
    /// taken relative to `Start`.
    pub fn passes(ticks: &[u64; Mark::COUNT as usize]) -> [u64; Mark::PASSES.len()] {
        let at = ticks.map(|t| t.wrapping_sub(ticks[0]));
        std::array::from_fn(|p| {
            let end = p + 1;
            let since = (0..at.len())
                .filter(|&m| m != end && at[m] <= at[end])
                .map(|m| at[m])
                .max()
                .unwrap_or(0);
            at[end] - since
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_uniforms_match_the_glsl_std140_size() {
        // 5 mat4 (64 B each) + 18 vec4 (16 B each) + the 16-vec4 volume table, see
        // glsl/common/frame.glsl.
        assert_eq!(std::mem::size_of::<FrameUniforms>(), 5 * 64 + 18 * 16 + 256);
        assert_eq!(std::mem::offset_of!(FrameUniforms, hair_volume), 608);
        assert_eq!(std::mem::offset_of!(FrameUniforms, hair_model), 416 + 96);
        assert_eq!(std::mem::offset_of!(FrameUniforms, head_model), 544);
        assert_eq!(std::mem::offset_of!(FrameUniforms, hair_shading), 416);
        assert_eq!(std::mem::offset_of!(FrameUniforms, camera_pos), 192);
        assert_eq!(std::mem::offset_of!(FrameUniforms, time), 256);
        assert_eq!(std::mem::offset_of!(FrameUniforms, shadows), 272);
        assert_eq!(std::mem::size_of::<ShadowUniforms>(), 64 + 5 * 16);
    }

    #[test]
    fn passes_are_told_apart_by_time_in_either_main_pass_order() {
        // Start, simulate, generate, shadow, shade, head, hair, end; the simulation and the
        // generation record nothing.
        let in_order = [100, 100, 100, 130, 150, 160, 190, 191];
        assert_eq!(Mark::passes(&in_order), [0, 0, 30, 20, 10, 30, 1]);
        // The hair drawn before the head: Hair at 180, Head at 190.
        let hair_first = [100, 100, 100, 130, 150, 190, 180, 191];
        assert_eq!(Mark::passes(&hair_first), [0, 0, 30, 20, 10, 30, 1]);
        // Timestamps that wrap around between Start and the shadow pass.
        let wrapped = [u64::MAX - 9, u64::MAX - 9, u64::MAX - 9, 20, 40, 50, 80, 81];
        assert_eq!(Mark::passes(&wrapped), [0, 0, 30, 20, 10, 30, 1]);
    }
}
