//! Guide strands as camera-facing ribbons (thesis chapter 5): the guide polylines as line strips
//! (primitive restart between guides, so no segment joins two strands) into the ribbon geometry
//! shader.

use crate::gpu::{
    shaders, vk, Buffer, Cmd, Context, DescriptorSet, Pipeline, Result, ShaderStage, VertexLayout,
};
use crate::hair::follow::GuideSet;
use crate::hair::follow_groom::FollowStrands;
use crate::render::hair_data::{GuideBuffers, HairBindings, HairUniforms, RibbonParams};
use crate::render::renderer::Frame;
use crate::render::targets::TargetFormats;
use crate::render::tess::pass::{
    ribbon_pipeline, ribbons_geometry, FollowKind, LodParams, PatchShape, TessParams,
};
use bytemuck::{Pod, Zeroable};

/// One guide point (24 bytes), as `glsl/guides/guides.vert` reads it.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct GuideVertex {
    pub position: [f32; 3],
    /// Fiber diameter, scene units.
    pub thickness: f32,
    /// 0 at the root, 1 at the tip.
    pub s: f32,
    pub color: [u8; 4],
}

pub struct GuidesPass {
    pipeline: Pipeline,
    vertices: Buffer,
    indices: Buffer,
    index_count: u32,
    bindings: HairBindings,
    _guides: GuideBuffers,
}

impl GuidesPass {
    pub fn new(
        ctx: &Context,
        formats: &TargetFormats,
        frame_set: &DescriptorSet,
        guides: &GuideSet,
        ribbon: &RibbonParams,
    ) -> Result<GuidesPass> {
        let n = guides.points_per_guide;
        let unorm = |x: f32| (x.clamp(0.0, 1.0) * 255.0).round() as u8;
        let mut vertices = Vec::with_capacity(guides.points.len());
        let mut indices = Vec::with_capacity(guides.points.len() + guides.guide_count());
        for g in 0..guides.guide_count() {
            let c = guides.colors[g];
            for k in 0..n {
                indices.push(vertices.len() as u32);
                vertices.push(GuideVertex {
                    position: guides.points[g * n + k].to_array(),
                    thickness: guides.thickness[g * n + k],
                    s: k as f32 / (n - 1).max(1) as f32,
                    color: [unorm(c.x), unorm(c.y), unorm(c.z), 255],
                });
            }
            indices.push(u32::MAX);
        }
        let vbuf = Buffer::with_data(
            ctx,
            "guide vertices",
            bytemuck::cast_slice(&vertices),
            vk::BufferUsageFlags::VERTEX_BUFFER,
        )?;
        let ibuf = Buffer::with_data(
            ctx,
            "guide indices",
            bytemuck::cast_slice(&indices),
            vk::BufferUsageFlags::INDEX_BUFFER,
        )?;
        // The ribbon shader reads the ribbon settings from the hair uniforms; guides are drawn as
        // they are, so the follow-strand settings do not apply.
        let params = TessParams {
            ribbon: *ribbon,
            ..TessParams::default()
        };
        let buffers = GuideBuffers::new(ctx, guides, &FollowStrands::default(), &params, None)?;
        let shape = PatchShape::per_guide_segment(guides.points_per_guide, 1);
        let uniforms =
            HairUniforms::new(guides, &params, &shape, &LodParams::OFF, FollowKind::Single);
        let bindings = HairBindings::new(ctx, &buffers, &uniforms, &[])?;
        let stages = [
            (ShaderStage::Vertex, shaders::GUIDES_GUIDES_VERT),
            (ShaderStage::Geometry, ribbons_geometry(formats)),
            (ShaderStage::Fragment, shaders::CAMERA_RIBBONS_SHADE_FRAG),
        ];
        let pipeline = ribbon_pipeline(
            ctx,
            formats,
            "guide ribbons",
            &stages,
            [
                shaders::CAMERA_RIBBONS_SHADE_WBOIT_FRAG,
                shaders::CAMERA_RIBBONS_SHADE_KBUFFER_FRAG,
                shaders::CAMERA_RIBBONS_OPACITY_FRAG,
            ],
            &[frame_set, &bindings.set],
            // The guides' vertices come as attributes: no per-vertex reads of the hair set.
            &[],
            |d| {
                d.vertex = VertexLayout {
                    bindings: vec![std::mem::size_of::<GuideVertex>() as u32],
                    attributes: vec![
                        (0, 0, vk::Format::R32G32B32_SFLOAT, 0),
                        (1, 0, vk::Format::R32_SFLOAT, 12),
                        (2, 0, vk::Format::R32_SFLOAT, 16),
                        (3, 0, vk::Format::R8G8B8A8_UNORM, 20),
                    ],
                };
                d.topology = vk::PrimitiveTopology::LINE_STRIP;
                d.primitive_restart = true;
            },
        )?;
        Ok(GuidesPass {
            pipeline,
            vertices: vbuf,
            indices: ibuf,
            index_count: indices.len() as u32,
            bindings,
            _guides: buffers,
        })
    }

    pub fn record(&self, cmd: &Cmd, frame: &Frame) {
        cmd.bind_pipeline(&self.pipeline);
        cmd.bind_descriptor_set(&self.pipeline, 0, frame.set);
        cmd.bind_descriptor_set(&self.pipeline, 1, &self.bindings.set);
        cmd.bind_vertex_buffers(0, &[&self.vertices]);
        cmd.bind_index_buffer(&self.indices);
        cmd.draw_indexed(self.index_count, 0, 0);
    }
}
