//! Brute-force hair (thesis chapter 3): every strand point uploaded and drawn as line strips,
//! one draw per strand (`brute-per-strand`, the thesis's loop) or all strands in one indexed
//! draw with primitive restart (`brute`). The light's passes draw the same vertices.

mod geometry;

pub use geometry::{StrandGeometry, StrandVertex};

use crate::gpu::{
    shaders, vk, BlendMode, Cmd, Context, GraphicsPipelineDesc, Pipeline, ShaderStage, VertexLayout,
};
use crate::render::error::Result;
use crate::render::formats::HairFragments;
use crate::render::frame::Frame;
use crate::render::hair_technique::{
    DrawHair, DrawnLightHair, HairInputs, HairTechnique, LightHair, LightTarget, MainHair,
    PassTarget,
};
use std::sync::Arc;

/// The line strips' fragment shaders: shaded, into the OIT targets, per-pixel shading's fibers
/// and the deep opacity layers.
const FRAGMENTS: HairFragments = HairFragments {
    shaded: shaders::BRUTE_LINES_FRAG,
    wboit: shaders::BRUTE_LINES_WBOIT_FRAG,
    kbuffer: shaders::BRUTE_LINES_KBUFFER_FRAG,
    fiber: shaders::BRUTE_LINES_FIBER_FRAG,
    opacity: shaders::BRUTE_LINES_OPACITY_FRAG,
};

/// The technique: the groom's own strands, no guides.
pub struct Brute {
    /// One draw call per strand instead of one for all.
    pub per_strand: bool,
}

impl HairTechnique for Brute {
    fn needs_guides(&self) -> bool {
        false
    }

    fn smooths_lines(&self) -> bool {
        true
    }

    fn main_hair(
        &self,
        ctx: &Context,
        target: PassTarget,
        inputs: &HairInputs,
    ) -> Result<Box<dyn MainHair>> {
        let geometry = StrandGeometry::new(ctx, &inputs.scene.groom, self.per_strand)?;
        Ok(Box::new(BrutePass::new(ctx, target, Arc::new(geometry))?))
    }
}

/// The strands' line strips into one target.
pub struct BrutePass {
    pipeline: Pipeline,
    geometry: Arc<StrandGeometry>,
}

impl BrutePass {
    /// The pipeline for `target` over `geometry` (made once, shared between passes).
    pub fn new(ctx: &Context, target: PassTarget, geometry: Arc<StrandGeometry>) -> Result<Self> {
        let formats = target.formats;
        let mut stages = vec![(ShaderStage::Vertex, shaders::BRUTE_LINES_VERT)];
        stages.extend(
            formats
                .fragment(&FRAGMENTS)
                .map(|f| (ShaderStage::Fragment, f)),
        );
        let mut desc = GraphicsPipelineDesc::new("brute hair", &stages);
        desc.vertex = VertexLayout {
            bindings: vec![std::mem::size_of::<StrandVertex>() as u32],
            attributes: vec![
                (0, 0, vk::Format::R32G32B32_SFLOAT, 0),
                (1, 0, vk::Format::R8G8B8A8_UNORM, 12),
                (2, 0, vk::Format::R8G8B8A8_SNORM, 16),
            ],
        };
        desc.topology = vk::PrimitiveTopology::LINE_STRIP;
        desc.primitive_restart = geometry.restarts();
        formats.configure(&mut desc, BlendMode::Alpha);
        desc.line_mode = formats.line_mode();
        desc.sets = std::slice::from_ref(&target.frame_set);
        let pipeline = Pipeline::graphics(ctx, &desc)?;
        Ok(BrutePass { pipeline, geometry })
    }
}

impl DrawHair for BrutePass {
    fn draw(&self, cmd: &Cmd, frame: &Frame) {
        cmd.bind_pipeline(&self.pipeline);
        cmd.bind_descriptor_set(&self.pipeline, 0, frame.set);
        self.geometry.draw(cmd);
    }
}

impl MainHair for BrutePass {
    fn draw(&self, cmd: &Cmd, frame: &Frame) {
        DrawHair::draw(self, cmd, frame);
    }

    fn strands_drawn(&self) -> u64 {
        self.geometry.strand_count()
    }

    fn light_hair(
        &self,
        ctx: &Context,
        light: &LightTarget,
        _inputs: &HairInputs,
    ) -> Result<Box<dyn LightHair>> {
        let name = match self.geometry.restarts() {
            true => "brute",
            false => "brute-per-strand",
        };
        let hair = DrawnLightHair::new(name, light, |target| {
            BrutePass::new(ctx, target, self.geometry.clone())
        })?;
        Ok(Box::new(hair))
    }
}
