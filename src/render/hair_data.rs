//! GPU copies of the guide strands and the uniforms of the hair passes (descriptor set 1,
//! `glsl/common/hair.glsl`).

use super::tess_pass::LodParams;
use crate::gpu::{
    vk, Binding, BindingResource, Buffer, Context, DescriptorSet, MemoryLocation, Result,
};
use crate::hair::follow::{FollowParams, GuideSet};
use bytemuck::{Pod, Zeroable};
use glam::{UVec4, Vec4};

/// Mirrors `Hair` in `glsl/common/hair.glsl` (std140, vec4s only).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct HairUniforms {
    /// x: disc radius, y: tip spread, z: length jitter, w: width scale.
    pub follow: Vec4,
    /// x: minimum ribbon width (pixels), y: color jitter, z: opacity, w: taper.
    pub ribbon: Vec4,
    /// x: points per guide, y: segments per patch.
    pub counts: UVec4,
    /// x: distance LOD on, y: full-detail distance, z: minimum fraction, w: frustum culling on.
    pub lod: Vec4,
}

/// How ribbons look.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RibbonParams {
    /// Multiplies the fiber diameter.
    pub width_scale: f32,
    /// Ribbons are at least this wide, in pixels (narrower ones fade instead).
    pub min_pixels: f32,
    /// Relative per-strand brightness variation.
    pub color_jitter: f32,
    pub opacity: f32,
    /// Fraction of the width the ribbon loses from root (s = 0) to tip (s = 1), on top of the
    /// groom's own thickness taper.
    pub taper: f32,
}

impl Default for RibbonParams {
    fn default() -> Self {
        RibbonParams {
            width_scale: 2.5,
            min_pixels: 1.0,
            color_jitter: 0.3,
            opacity: 1.0,
            taper: 0.5,
        }
    }
}

impl HairUniforms {
    pub fn new(
        guides: &GuideSet,
        follow: &FollowParams,
        ribbon: &RibbonParams,
        segments_per_patch: u32,
        lod: &LodParams,
    ) -> Self {
        HairUniforms {
            follow: Vec4::new(
                follow.radius,
                follow.tip_spread,
                follow.length_jitter,
                ribbon.width_scale,
            ),
            ribbon: Vec4::new(
                ribbon.min_pixels,
                ribbon.color_jitter,
                ribbon.opacity,
                ribbon.taper.clamp(0.0, 1.0),
            ),
            counts: UVec4::new(guides.points_per_guide as u32, segments_per_patch, 0, 0),
            lod: lod.uniform(),
        }
    }
}

/// Guide buffers shared by every patch table: control points, per-guide normal and color, and
/// the growth-mesh triangles.
pub struct GuideBuffers {
    pub control_points: Buffer,
    pub guide_data: Buffer,
    pub triangles: Buffer,
    pub fans: Buffer,
}

impl GuideBuffers {
    pub fn new(ctx: &Context, guides: &GuideSet) -> Result<GuideBuffers> {
        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
        let control_points = Buffer::with_data(
            ctx,
            "guide control points",
            bytemuck::cast_slice(&guides.control_points()),
            storage,
        )?;
        let data: Vec<Vec4> = (0..guides.guide_count())
            .flat_map(|g| [guides.normals[g].extend(0.0), guides.colors[g].extend(1.0)])
            .collect();
        let guide_data =
            Buffer::with_data(ctx, "guide data", bytemuck::cast_slice(&data), storage)?;
        let tris: Vec<UVec4> = guides
            .triangles
            .iter()
            .map(|t| UVec4::new(t[0], t[1], t[2], 0))
            .collect();
        let triangles = Buffer::with_data(
            ctx,
            "growth mesh triangles",
            bytemuck::cast_slice(&tris),
            storage,
        )?;
        let fans = Buffer::with_data(
            ctx,
            "guide fans",
            bytemuck::cast_slice(&guides.fans()),
            storage,
        )?;
        Ok(GuideBuffers {
            control_points,
            guide_data,
            triangles,
            fans,
        })
    }
}

/// A uniform buffer with the hair uniforms and the set binding it with a patch table.
pub struct HairBindings {
    pub set: DescriptorSet,
    /// Kept alive for the set, which refers to them.
    _uniforms: Buffer,
    _patches: Buffer,
}

impl HairBindings {
    pub fn new(
        ctx: &Context,
        guides: &GuideBuffers,
        uniforms: &HairUniforms,
        patches: &[[u32; 4]],
    ) -> Result<HairBindings> {
        let ubo = Buffer::new(
            ctx,
            "hair uniforms",
            std::mem::size_of::<HairUniforms>() as u64,
            vk::BufferUsageFlags::UNIFORM_BUFFER,
            MemoryLocation::CpuToGpu,
        )?;
        ubo.write(0, bytemuck::bytes_of(uniforms))?;
        let patches = Buffer::with_data(
            ctx,
            "patch table",
            bytemuck::cast_slice(patches),
            vk::BufferUsageFlags::STORAGE_BUFFER,
        )?;
        let stages = vk::ShaderStageFlags::ALL_GRAPHICS;
        // Binding order of `glsl/common/hair.glsl`: the uniforms, then the storage buffers.
        let storage = [
            &guides.control_points,
            &patches,
            &guides.guide_data,
            &guides.triangles,
            &guides.fans,
        ];
        let mut bindings = vec![Binding {
            binding: 0,
            stages,
            resource: BindingResource::UniformBuffer(&ubo),
        }];
        bindings.extend(storage.iter().zip(1..).map(|(b, binding)| Binding {
            binding,
            stages,
            resource: BindingResource::StorageBuffer(b),
        }));
        let set = DescriptorSet::new(ctx, &bindings)?;
        Ok(HairBindings {
            set,
            _uniforms: ubo,
            _patches: patches,
        })
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn hair_uniforms_match_glsl() {
        assert_eq!(std::mem::size_of::<super::HairUniforms>(), 64);
    }
}
