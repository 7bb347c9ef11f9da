//! GPU copies of the guide strands and the uniforms of the hair passes (descriptor set 1,
//! `glsl/common/hair.glsl`).

use crate::gpu::{
    vk, Binding, BindingResource, Buffer, BufferView, Context, DescriptorSet, MemoryLocation,
    Result,
};
use crate::hair::follow::GuideSet;
use crate::hair::follow_groom::FollowStrands;
use crate::render::strands::{FollowKind, LodParams, StrandSettings};
use bytemuck::{Pod, Zeroable};
use glam::{UVec4, Vec4};
use std::sync::Arc;

/// Mirrors `Hair` in `glsl/common/hair.glsl` (std140, vec4s only).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct HairUniforms {
    /// x: disc radius (< 0: each guide's own), y: tip spread, z: length jitter, w: width scale.
    pub follow: Vec4,
    /// x: minimum ribbon width (pixels), y: color jitter, z: opacity, w: taper.
    pub ribbon: Vec4,
    /// x: points per guide, y: segments per patch, z: [`FollowKind`] of the patch table.
    pub counts: UVec4,
    /// x: distance LOD on, y: full-detail distance, z: minimum fraction, w: frustum culling on.
    pub lod: Vec4,
    /// x: the least opacity of a ribbon widened to the minimum width; y, z, w: unused.
    pub coverage: Vec4,
}

/// How much of a strand's curve one patch (or one compute evaluation) covers: `Hair::counts.w`
/// and `.y` in `glsl/common/hair.glsl`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PatchSpan {
    /// Guide segments per patch.
    pub guide_segments: u32,
    /// Isoline segments of a full patch.
    pub segments: u32,
}

impl PatchSpan {
    /// One guide segment cut into `segments` (the compute generation's and the guides' span).
    pub fn per_guide_segment(segments: u32) -> PatchSpan {
        PatchSpan {
            guide_segments: 1,
            segments,
        }
    }
}

impl HairUniforms {
    /// The uniforms of a hair pass over `guides` with `params`, cutting curves as `span` says,
    /// LOD as `lod`, the patch table's owners `kind`.
    pub fn new(
        guides: &GuideSet,
        params: &StrandSettings,
        span: PatchSpan,
        lod: &LodParams,
        kind: FollowKind,
    ) -> Self {
        let (follow, ribbon) = (&params.follow, &params.ribbon);
        HairUniforms {
            follow: Vec4::new(
                follow.radius.unwrap_or(-1.0),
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
            counts: UVec4::new(
                guides.points_per_guide as u32,
                span.segments,
                kind as u32,
                span.guide_segments,
            ),
            lod: lod.uniform(),
            coverage: Vec4::new(ribbon.min_opacity.clamp(0.0, 1.0), 0.0, 0.0, 0.0),
        }
    }
}

/// How far outside the frustum a patch of guide `g` may start and still show: its follow
/// strands' reach (stored offsets, or the disc grown by the tip spread) plus a ribbon's width
/// (its widest fiber) and a hundredth of the guide's length for pixel-wide ribbons.
fn cull_margin(
    guides: &GuideSet,
    follow: &FollowStrands,
    params: &StrandSettings,
    g: usize,
) -> f32 {
    let reach = if follow.strand_count() > 0 {
        follow.reach(g)
    } else {
        guides.radius(g, &params.follow) * params.follow.tip_spread.max(1.0)
    };
    let n = guides.points_per_guide;
    let widest = guides.thickness[g * n..(g + 1) * n]
        .iter()
        .fold(0.0f32, |a, &b| a.max(b));
    let length: f32 = guides
        .guide(g)
        .windows(2)
        .map(|w| w[0].distance(w[1]))
        .sum();
    reach + widest * params.ribbon.width_scale.max(1.0) + 0.01 * length
}

/// The guide control points every hair pass reads and, per control point, the rotation from
/// the rest pose that follow strands' offsets turn by: uploaded once in the rest pose
/// ([`GuidePoints::rest`], identity frames), or written every frame by the simulation
/// (`render::sim_pass`), which every pass of a renderer then shares.
#[derive(Clone)]
pub struct GuidePoints {
    /// `vec4` per guide control point: position (scene units), w the fiber diameter.
    pub control_points: Arc<Buffer>,
    /// `vec4` quaternion per guide control point: its rotation from the rest pose.
    pub frames: Arc<Buffer>,
}

impl GuidePoints {
    /// What the control-point and frame buffers are bound as (storage buffers, and texel
    /// views: `HairBindings`); the set's other per-vertex buffers are made the same way.
    pub const USAGE: vk::BufferUsageFlags = vk::BufferUsageFlags::from_raw(
        vk::BufferUsageFlags::STORAGE_BUFFER.as_raw()
            | vk::BufferUsageFlags::UNIFORM_TEXEL_BUFFER.as_raw(),
    );

    /// `guides`' control points in the rest pose, with identity frames.
    pub fn rest(ctx: &Context, guides: &GuideSet) -> Result<GuidePoints> {
        let storage = GuidePoints::USAGE;
        let control_points = guides.control_points();
        let frames = vec![Vec4::W; control_points.len()];
        Ok(GuidePoints {
            control_points: Arc::new(Buffer::with_data(
                ctx,
                "guide control points",
                bytemuck::cast_slice(&control_points),
                storage,
            )?),
            frames: Arc::new(Buffer::with_data(
                ctx,
                "guide frames",
                bytemuck::cast_slice(&frames),
                storage,
            )?),
        })
    }
}

/// Guide buffers shared by every patch table: control points, per-guide normal and color, and
/// the growth-mesh triangles.
pub struct GuideBuffers {
    pub points: GuidePoints,
    pub guide_data: Buffer,
    pub triangles: Buffer,
    pub fans: Buffer,
    pub follow_offsets: Buffer,
    pub follow_colors: Buffer,
}

impl GuideBuffers {
    /// `follow`: the groom interpolation's strands (empty for the other modes); `points`: the
    /// simulation's control points (`None`: the rest pose, uploaded here).
    pub fn new(
        ctx: &Context,
        guides: &GuideSet,
        follow: &FollowStrands,
        params: &StrandSettings,
        points: Option<&GuidePoints>,
    ) -> Result<GuideBuffers> {
        // Bound as storage buffers and as texel views (HairBindings), as the points are.
        let storage = GuidePoints::USAGE;
        let points = match points {
            Some(p) => p.clone(),
            None => GuidePoints::rest(ctx, guides)?,
        };
        let data: Vec<Vec4> = (0..guides.guide_count())
            .flat_map(|g| {
                [
                    guides.normals[g].extend(cull_margin(guides, follow, params, g)),
                    guides.colors[g].extend(guides.radius(g, &params.follow)),
                ]
            })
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
        let follow_offsets = Buffer::with_data(
            ctx,
            "follow strand offsets",
            bytemuck::cast_slice(&follow.offsets),
            storage,
        )?;
        let follow_colors = Buffer::with_data(
            ctx,
            "follow strand colors",
            bytemuck::cast_slice(&follow.colors),
            storage,
        )?;
        Ok(GuideBuffers {
            points,
            guide_data,
            triangles,
            fans,
            follow_offsets,
            follow_colors,
        })
    }
}

/// A uniform buffer with the hair uniforms and the set binding it with a patch table.
pub struct HairBindings {
    pub set: DescriptorSet,
    /// Texel views of the buffers read per vertex (bindings 9-16 of `glsl/common/hair.glsl`):
    /// control points, patches, follow-strand offsets, guide frames, follow colors, guide
    /// data, growth-mesh triangles and fans. Dropped before the patch table.
    _views: [BufferView; 8],
    texel_reads: bool,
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
            GuidePoints::USAGE,
        )?;
        // Compute too: the generation pass of the compute-generated techniques reads them.
        let stages = vk::ShaderStageFlags::ALL_GRAPHICS | vk::ShaderStageFlags::COMPUTE;
        // Binding order of `glsl/common/hair.glsl`: the uniforms, then the storage buffers.
        let storage = [
            &*guides.points.control_points,
            &patches,
            &guides.guide_data,
            &guides.triangles,
            &guides.fans,
            &guides.follow_offsets,
            &guides.follow_colors,
            &*guides.points.frames,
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
        // Each view covers its whole buffer unless the device's maxTexelBufferElements is
        // smaller; then the pipelines read the storage buffers (`SPEC_HAIR_TEXELS`).
        let view = |buffer: &Buffer, format, texel_bytes| {
            BufferView::whole(ctx, buffer, format, texel_bytes)
        };
        let rgba32f = vk::Format::R32G32B32A32_SFLOAT;
        let views = [
            view(&guides.points.control_points, rgba32f, 16)?,
            view(&patches, vk::Format::R32G32B32A32_UINT, 16)?,
            view(&guides.follow_offsets, vk::Format::R32G32_UINT, 8)?,
            view(&guides.points.frames, rgba32f, 16)?,
            view(&guides.follow_colors, vk::Format::R32_UINT, 4)?,
            view(&guides.guide_data, rgba32f, 16)?,
            view(&guides.triangles, vk::Format::R32G32B32A32_UINT, 16)?,
            view(&guides.fans, vk::Format::R32G32B32A32_UINT, 16)?,
        ];
        let texel_reads = views.iter().all(BufferView::covers_buffer);
        bindings.extend(views.iter().zip(9..).map(|(v, binding)| Binding {
            binding,
            stages,
            resource: BindingResource::UniformTexelBuffer(v),
        }));
        let set = DescriptorSet::new(ctx, &bindings)?;
        Ok(HairBindings {
            set,
            _views: views,
            texel_reads,
            _uniforms: ubo,
            _patches: patches,
        })
    }
}

impl HairBindings {
    /// `SPEC_HAIR_TEXELS` of `glsl/common/hair.glsl` for the pipelines that bind this set:
    /// read the per-vertex buffers through the texel views when they cover them.
    pub fn texel_constant(&self) -> (u32, u32) {
        (14, self.texel_reads as u32)
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn hair_uniforms_match_glsl() {
        assert_eq!(std::mem::size_of::<super::HairUniforms>(), 80);
    }
}
