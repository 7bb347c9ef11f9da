//! Reads back what the tessellation stages generate, for checking against the CPU reference:
//! the same vertex, control and evaluation stages as the tess technique, with an evaluation
//! shader that also stores every vertex in a buffer.

use crate::gpu::{
    shaders, vk, Attachment, Binding, BindingResource, Buffer, Context, DescriptorSet,
    GraphicsPipelineDesc, Image, ImageDesc, ImageUse, Load, MemoryLocation, Pipeline, ShaderStage,
};
use crate::hair::follow::GuideSet;
use crate::render::error::RenderError;
use crate::render::error::Result;
use crate::render::frame::FrameUniforms;
use crate::render::hair_data::{GuideBuffers, HairBindings, HairUniforms};
use crate::render::strands::{FollowKind, LodParams, StrandSettings};
use crate::render::tess::budget::max_tes_vertices;
use crate::render::tess::layout::{tess_tables, PatchOutput, MAX_LINES_PER_PATCH};
use glam::Vec3;

/// One generated follow-strand vertex.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CapturedVertex {
    /// Multi-strand patches have a triangle as owner, the others a guide.
    pub kind: FollowKind,
    pub owner: u32,
    /// The line id: within the owner (single, multi) or the global strand id (groom).
    pub line: u32,
    /// The patch's first guide segment.
    pub segment: u32,
    /// Vertex index along the patch, 0..=its isoline segments (`PatchShape::segments_at`).
    pub vertex: u32,
    pub position: Vec3,
    pub s: f32,
    pub keep: f32,
    pub thickness: f32,
}

/// Runs the tessellation of `guides` once, with the patches of a pass making `output`, and
/// returns every evaluated vertex.
pub fn capture_tess_vertices(
    ctx: &Context,
    guides: &GuideSet,
    params: &StrandSettings,
    output: PatchOutput,
) -> Result<Vec<CapturedVertex>> {
    if !ctx.info().vertex_stores {
        return Err(RenderError::Invalid(
            "capturing needs vertexPipelineStoresAndAtomics".into(),
        ));
    }
    crate::render::tess::budget::check(ctx, guides, params)?;
    let tables = tess_tables(guides, params, output, max_tes_vertices(ctx)).map_err(|error| {
        crate::gpu::GpuError::HostAlloc {
            what: "the follow strands",
            error,
        }
    })?;
    let buffers = GuideBuffers::new(ctx, guides, &tables.follow, params, None)?;
    let shape = tables.shape;
    let frame_ubo = Buffer::new(
        ctx,
        "capture frame",
        std::mem::size_of::<FrameUniforms>() as u64,
        vk::BufferUsageFlags::UNIFORM_BUFFER,
        MemoryLocation::CpuToGpu,
    )?;
    frame_ubo.write(0, bytemuck::bytes_of(&FrameUniforms::zeroed_identity()))?;
    let frame_set = DescriptorSet::new(
        ctx,
        &[Binding {
            binding: 0,
            stages: vk::ShaderStageFlags::ALL_GRAPHICS,
            resource: BindingResource::UniformBuffer(&frame_ubo),
        }],
    )?;
    let target = Image::new(
        ctx,
        "capture target",
        ImageDesc::new(
            4,
            4,
            vk::Format::R8G8B8A8_UNORM,
            vk::ImageUsageFlags::COLOR_ATTACHMENT,
        ),
    )?;
    let mut out = Vec::new();
    for (kind, table) in tables.each() {
        if table.patches.is_empty() {
            continue;
        }
        // Every vertex is wanted (and the capture's frame has no camera): no LOD, no culling.
        let uniforms = HairUniforms::new(guides, params, shape.span(), &LodParams::OFF, kind);
        let bindings = HairBindings::new(ctx, &buffers, &uniforms, &table.patches)?;
        // Slots as glsl/probes/tess_capture.tese numbers them: a full patch's vertices each.
        let per_line = shape.segments as u64 + 1;
        let slots = table.patches.len() as u64 * MAX_LINES_PER_PATCH as u64 * per_line;
        let capture = Buffer::new(
            ctx,
            "tess capture",
            slots * 32,
            vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::TRANSFER_DST,
            MemoryLocation::GpuToCpu,
        )?;
        let capture_set = DescriptorSet::new(
            ctx,
            &[Binding {
                binding: 0,
                stages: vk::ShaderStageFlags::TESSELLATION_EVALUATION,
                resource: BindingResource::StorageBuffer(&capture),
            }],
        )?;
        let stages = [
            (ShaderStage::Vertex, shaders::TESS_PATCH_VERT),
            (ShaderStage::TessControl, shaders::TESS_PATCH_TESC),
            (
                ShaderStage::TessEvaluation,
                shaders::PROBES_TESS_CAPTURE_TESE,
            ),
            (ShaderStage::Fragment, shaders::PROBES_CAPTURE_FRAG),
        ];
        let mut desc = GraphicsPipelineDesc::new("tess capture", &stages);
        desc.topology = vk::PrimitiveTopology::PATCH_LIST;
        desc.patch_control_points = 1;
        desc.color_formats = &[vk::Format::R8G8B8A8_UNORM];
        desc.depth_test = false;
        desc.depth_write = false;
        // As the tessellated pass reads its buffers (texel views where they cover them).
        let constants = [bindings.texel_constant()];
        desc.specialization = &constants;
        let sets = [&frame_set, &bindings.set, &capture_set];
        desc.sets = &sets;
        let pipeline = Pipeline::graphics(ctx, &desc)?;
        ctx.submit_and_wait(|cmd| {
            cmd.transition(&target, ImageUse::Undefined, ImageUse::ColorAttachment);
            cmd.begin_rendering(
                &[Attachment {
                    image: &target,
                    load: Load::DontCare,
                    store: false,
                    resolve: None,
                }],
                None,
            );
            cmd.bind_pipeline(&pipeline);
            for (i, set) in sets.iter().enumerate() {
                cmd.bind_descriptor_set(&pipeline, i as u32, set);
            }
            for &(first, count) in &table.draws {
                cmd.draw(count, 1, first, 0);
            }
            cmd.end_rendering();
            cmd.buffer_writes_barrier();
            Ok(())
        })?;
        let bytes = capture.read()?;
        let data: &[[f32; 4]] = bytemuck::cast_slice(&bytes[..(slots * 32) as usize]);
        for (pi, p) in table.patches.iter().enumerate() {
            for l in 0..p[3] {
                for k in 0..=shape.segments_at(p[1]) {
                    let slot = ((pi as u64 * MAX_LINES_PER_PATCH as u64 + l as u64) * per_line
                        + k as u64) as usize;
                    let (a, b) = (data[2 * slot], data[2 * slot + 1]);
                    out.push(CapturedVertex {
                        kind,
                        owner: p[0],
                        line: b[0].to_bits(),
                        segment: p[1],
                        vertex: k,
                        position: Vec3::new(a[0], a[1], a[2]),
                        s: a[3],
                        keep: b[1],
                        thickness: b[2],
                    });
                }
            }
        }
    }
    Ok(out)
}
