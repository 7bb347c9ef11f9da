//! Draws the follow strands generated this frame (`strands`): hardware line strips (the
//! `lines` technique) or camera-facing ribbons expanded in the vertex shader (`ribbons`), no
//! tessellation or geometry shader. One indexed draw with primitive restart; the light's
//! passes draw the same buffer through their own, sparser index buffer.

use crate::gpu::{
    shaders, vk, BlendMode, Buffer, Cmd, Context, GraphicsPipelineDesc, Pipeline, Result,
    ShaderStage,
};
use crate::render::camera_ribbons;
use crate::render::compute_strands::strands::{
    strip_indices, Detail, GeneratedStrands, StrandLayout,
};
use crate::render::formats::{HairFragments, OutputKind};
use crate::render::frame::Frame;
use crate::render::hair_technique::{DrawHair, PassTarget};
use std::sync::Arc;

/// The fragment shaders of strands shaded per vertex (`glsl/compute_strands/shade.comp`): the
/// interpolated color, into the shaded or OIT outputs; the other outputs are the ribbons'.
const LIT_FRAGMENTS: HairFragments = HairFragments {
    shaded: shaders::COMPUTE_STRANDS_LIT_FRAG,
    wboit: shaders::COMPUTE_STRANDS_LIT_WBOIT_FRAG,
    kbuffer: shaders::COMPUTE_STRANDS_LIT_KBUFFER_FRAG,
    ..camera_ribbons::FULL_INTERFACE_FRAGMENTS
};

/// How a generated strand is rasterized.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StrandPrimitive {
    /// One-pixel line strips.
    Lines,
    /// Triangle strips two vertices wide, the fiber's width (at least a pixel).
    Ribbons,
}

pub struct GeneratedPass {
    pipeline: Pipeline,
    indices: Buffer,
    index_count: u32,
    /// Multiplies the ribbon width: the strands a sparser draw leaves out.
    width_scale: f32,
    /// Colors from the per-vertex shading.
    lit: bool,
    strands: Arc<GeneratedStrands>,
}

impl GeneratedPass {
    pub(crate) fn new(
        ctx: &Context,
        target: PassTarget,
        strands: Arc<GeneratedStrands>,
        primitive: StrandPrimitive,
        detail: Detail,
    ) -> Result<GeneratedPass> {
        let formats = target.formats;
        let (vertex, topology, edges) = match primitive {
            StrandPrimitive::Lines => (
                shaders::COMPUTE_STRANDS_LINES_VERT,
                vk::PrimitiveTopology::LINE_STRIP,
                1,
            ),
            StrandPrimitive::Ribbons => (
                shaders::COMPUTE_STRANDS_RIBBONS_VERT,
                vk::PrimitiveTopology::TRIANGLE_STRIP,
                2,
            ),
        };
        // Both vertex shaders write the ribbons' outputs (camera_ribbons/expand.geom's). The
        // light's passes (depth, opacity) take no color.
        let lit = strands.lit()
            && matches!(
                formats.kind,
                OutputKind::Shaded | OutputKind::Wboit | OutputKind::KBuffer
            );
        let fragments = if lit {
            &LIT_FRAGMENTS
        } else {
            &camera_ribbons::FULL_INTERFACE_FRAGMENTS
        };
        let mut stages = vec![(ShaderStage::Vertex, vertex)];
        stages.extend(
            formats
                .fragment(fragments)
                .map(|f| (ShaderStage::Fragment, f)),
        );
        let sets = [target.frame_set, &strands.hair.set, &strands.set];
        // The shading's constants and the strands' texel reads.
        let constants = formats.shading_constants_with(&strands.texel_constants());
        let mut desc = GraphicsPipelineDesc::new("generated hair", &stages);
        desc.topology = topology;
        desc.primitive_restart = true;
        formats.configure(&mut desc, BlendMode::Alpha);
        desc.specialization = &constants;
        if primitive == StrandPrimitive::Lines {
            desc.line_mode = formats.line_mode();
        }
        desc.sets = &sets;
        desc.push_constant_size = std::mem::size_of::<StrandLayout>() as u32;
        let pipeline = Pipeline::graphics(ctx, &desc)?;
        let idx = strip_indices(
            strands.strand_count,
            strands.vertices_per_strand,
            detail,
            edges,
        );
        let indices = Buffer::with_data(
            ctx,
            "generated strand indices",
            bytemuck::cast_slice(&idx),
            vk::BufferUsageFlags::INDEX_BUFFER,
        )?;
        Ok(GeneratedPass {
            pipeline,
            indices,
            index_count: idx.len() as u32,
            width_scale: detail.strand_step as f32,
            lit,
            strands,
        })
    }

    /// The generated strands this pass draws (shared with the light's passes).
    pub fn strands(&self) -> &Arc<GeneratedStrands> {
        &self.strands
    }
}

impl DrawHair for GeneratedPass {
    fn draw(&self, cmd: &Cmd, frame: &Frame) {
        cmd.bind_pipeline(&self.pipeline);
        cmd.bind_descriptor_set(&self.pipeline, 0, frame.set);
        cmd.bind_descriptor_set(&self.pipeline, 1, &self.strands.hair.set);
        cmd.bind_descriptor_set(&self.pipeline, 2, &self.strands.set);
        let layout = self.strands.layout(self.width_scale, self.lit);
        cmd.push_constants(&self.pipeline, bytemuck::bytes_of(&layout));
        cmd.bind_index_buffer(&self.indices);
        cmd.draw_indexed(self.index_count, 0, 0);
    }
}
