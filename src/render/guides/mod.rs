//! Guide strands as camera-facing ribbons (thesis chapter 5): the guide polylines as line strips
//! (primitive restart between guides, so no segment joins two strands) into the ribbon geometry
//! shader (`camera_ribbons`).

use crate::gpu::{
    shaders, vk, Buffer, Cmd, Context, DeviceInfo, Pipeline, ShaderStage, VertexLayout,
};
use crate::hair::follow::GuideSet;
use crate::hair::follow_groom::FollowStrands;
use crate::render::camera_ribbons;
use crate::render::error::Result;
use crate::render::frame::Frame;
use crate::render::hair_data::{GuideBuffers, HairBindings, HairUniforms, PatchSpan};
use crate::render::hair_technique::hair_pipeline;
use crate::render::hair_technique::{
    DrawHair, DrawnLightHair, HairInputs, HairTechnique, LightHair, LightTarget, MainHair,
    PassTarget,
};
use crate::render::strands::{FollowKind, LodParams, RibbonParams, StrandSettings};
use bytemuck::{Pod, Zeroable};

/// The technique: the guides alone, drawn as they are.
pub struct Guides;

impl HairTechnique for Guides {
    fn missing_feature(&self, info: &DeviceInfo) -> Option<&'static str> {
        (!info.geometry_shader).then_some("geometryShader")
    }

    fn main_hair(
        &self,
        ctx: &Context,
        target: PassTarget,
        inputs: &HairInputs,
    ) -> Result<Box<dyn MainHair>> {
        let guides = inputs.guides("guides")?;
        let ribbon = &inputs.strands.ribbon;
        Ok(Box::new(GuidesPass::new(ctx, target, guides, ribbon)?))
    }
}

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

/// The guides' ribbons into one target.
pub struct GuidesPass {
    pipeline: Pipeline,
    vertices: Buffer,
    indices: Buffer,
    index_count: u32,
    bindings: HairBindings,
    _guides: GuideBuffers,
    guide_count: u64,
    ribbon: RibbonParams,
}

impl GuidesPass {
    pub fn new(
        ctx: &Context,
        target: PassTarget,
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
        let params = StrandSettings {
            ribbon: *ribbon,
            ..StrandSettings::default()
        };
        let buffers = GuideBuffers::new(ctx, guides, &FollowStrands::default(), &params, None)?;
        let span = PatchSpan::per_guide_segment(1);
        let uniforms =
            HairUniforms::new(guides, &params, span, &LodParams::OFF, FollowKind::Single);
        let bindings = HairBindings::new(ctx, &buffers, &uniforms, &[])?;
        let stages = [
            (ShaderStage::Vertex, shaders::GUIDES_GUIDES_VERT),
            (
                ShaderStage::Geometry,
                camera_ribbons::expand(target.formats),
            ),
        ];
        let pipeline = hair_pipeline(
            ctx,
            target.formats,
            "guide ribbons",
            &stages,
            &camera_ribbons::FRAGMENTS,
            &[target.frame_set, &bindings.set],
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
            guide_count: guides.guide_count() as u64,
            ribbon: *ribbon,
        })
    }
}

impl DrawHair for GuidesPass {
    fn draw(&self, cmd: &Cmd, frame: &Frame) {
        cmd.bind_pipeline(&self.pipeline);
        cmd.bind_descriptor_set(&self.pipeline, 0, frame.set);
        cmd.bind_descriptor_set(&self.pipeline, 1, &self.bindings.set);
        cmd.bind_vertex_buffers(0, &[&self.vertices]);
        cmd.bind_index_buffer(&self.indices);
        cmd.draw_indexed(self.index_count, 0, 0);
    }
}

impl MainHair for GuidesPass {
    fn draw(&self, cmd: &Cmd, frame: &Frame) {
        DrawHair::draw(self, cmd, frame);
    }

    fn strands_drawn(&self) -> u64 {
        self.guide_count
    }

    fn light_hair(
        &self,
        ctx: &Context,
        light: &LightTarget,
        inputs: &HairInputs,
    ) -> Result<Box<dyn LightHair>> {
        let guides = inputs.guides("guides")?;
        let hair = DrawnLightHair::new("guides", light, |target| {
            GuidesPass::new(ctx, target, guides, &self.ribbon)
        })?;
        Ok(Box::new(hair))
    }
}
