//! The renderer: owns the passes and records one frame.

use super::brute_pass::BrutePass;
use super::frame::{FrameState, FrameUniforms};
use super::guides_pass::GuidesPass;
use super::head_pass::HeadPass;
use super::targets::{RenderTargets, TargetFormats};
use super::tess_pass::TessPass;
use super::{RenderSettings, Result, Technique};
use crate::hair::follow::GuideSet;
use crate::gpu::{vk, Attachment, Binding, BindingResource, Buffer, Cmd, Context, DescriptorSet, ImageUse, Load, MemoryLocation, QueryPool};
use crate::scene::Scene;

/// Per-frame bindings every pass reads.
pub struct Frame<'a> {
    pub set: &'a DescriptorSet,
    pub state: &'a FrameState,
}

/// GPU timestamps of one frame, in order; the time between two marks is the pass that ends at
/// the second (e.g. `Head - Shadow` is the head pass).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mark {
    Start,
    Shadow,
    Head,
    Hair,
    /// After rendering ends, including the MSAA resolve.
    End,
}

impl Mark {
    pub const COUNT: u32 = 5;
    /// Pass names between consecutive marks.
    pub const PASSES: [&'static str; 4] = ["shadow", "head", "hair", "resolve"];
}

/// Background: a dark blue-grey, linear RGB.
const CLEAR: [f32; 4] = [0.045, 0.05, 0.06, 1.0];

/// The hair pass of the chosen technique.
// One per renderer, never in a collection: the size difference between variants is harmless.
#[allow(clippy::large_enum_variant)]
pub enum HairPass {
    Brute(BrutePass),
    Guides(GuidesPass),
    Tess(TessPass),
}

impl HairPass {
    fn record(&self, cmd: &Cmd, frame: &Frame) {
        match self {
            HairPass::Brute(p) => p.record(cmd, frame),
            HairPass::Guides(p) => p.record(cmd, frame),
            HairPass::Tess(p) => p.record(cmd, frame),
        }
    }
}

pub struct Renderer {
    formats: TargetFormats,
    // Passes first: they are dropped before the uniform buffer their pipelines' set refers to.
    head: Option<HeadPass>,
    hair: HairPass,
    frame_set: DescriptorSet,
    frame_uniforms: Buffer,
}

impl Renderer {
    /// `guides` is required by the guides and tess techniques (see `Scene::guides`).
    pub fn new(ctx: &Context, formats: TargetFormats, scene: &Scene, guides: Option<&GuideSet>, settings: &RenderSettings) -> Result<Renderer> {
        let frame_uniforms = Buffer::new(
            ctx,
            "frame uniforms",
            std::mem::size_of::<FrameUniforms>() as u64,
            vk::BufferUsageFlags::UNIFORM_BUFFER,
            MemoryLocation::CpuToGpu,
        )?;
        let frame_set = DescriptorSet::new(
            ctx,
            &[Binding {
                binding: 0,
                stages: vk::ShaderStageFlags::ALL_GRAPHICS | vk::ShaderStageFlags::COMPUTE,
                resource: BindingResource::UniformBuffer(&frame_uniforms),
            }],
        )?;
        let head = scene.head.as_ref().map(|m| HeadPass::new(ctx, &formats, &frame_set, m)).transpose()?;
        let need_guides = || {
            guides.ok_or_else(|| super::RenderError::Invalid(format!("the {} technique needs guide strands", settings.technique)))
        };
        let hair = match settings.technique {
            Technique::Brute | Technique::BrutePerStrand => HairPass::Brute(BrutePass::new(ctx, &formats, &frame_set, &scene.groom, settings.technique)?),
            Technique::Guides => HairPass::Guides(GuidesPass::new(ctx, &formats, &frame_set, need_guides()?, &settings.tess.ribbon)?),
            Technique::Tess => HairPass::Tess(TessPass::new(ctx, &formats, &frame_set, need_guides()?, &settings.tess)?),
        };
        Ok(Renderer { formats, head, hair, frame_set, frame_uniforms })
    }

    pub fn hair_pass(&self) -> &HairPass {
        &self.hair
    }

    pub fn formats(&self) -> &TargetFormats {
        &self.formats
    }

    /// Uploads this frame's uniforms. The GPU must not be reading the previous frame's copy
    /// (callers wait for the frame's fence first).
    pub fn update(&self, state: &FrameState) -> Result<()> {
        self.frame_uniforms.write(0, bytemuck::bytes_of(&state.uniforms()))?;
        Ok(())
    }

    /// Records one frame into `targets`, leaving the output image in `ColorAttachment` use.
    pub fn render_frame(&self, cmd: &Cmd, targets: &RenderTargets, state: &FrameState) {
        self.render_frame_timed(cmd, targets, state, None);
    }

    /// [`Renderer::render_frame`], writing a GPU timestamp at each [`Mark`] when `timer` is given.
    pub fn render_frame_timed(&self, cmd: &Cmd, targets: &RenderTargets, state: &FrameState, timer: Option<&QueryPool>) {
        let mark = |m: Mark| {
            if let Some(t) = timer {
                cmd.timestamp(t, m as u32);
            }
        };
        let frame = Frame { set: &self.frame_set, state };
        mark(Mark::Start);
        // (The shadow passes of the shadow issue go here.)
        mark(Mark::Shadow);
        self.begin_main_pass(cmd, targets);
        if let Some(head) = &self.head {
            head.record(cmd, &frame);
        }
        mark(Mark::Head);
        self.hair.record(cmd, &frame);
        mark(Mark::Hair);
        cmd.end_rendering(); // the MSAA resolve happens here
        mark(Mark::End);
    }

    fn begin_main_pass(&self, cmd: &Cmd, targets: &RenderTargets) {
        cmd.transition(&targets.color, ImageUse::Undefined, ImageUse::ColorAttachment);
        if let Some(resolve) = &targets.resolve {
            cmd.transition(resolve, ImageUse::Undefined, ImageUse::ColorAttachment);
        }
        cmd.transition(&targets.depth, ImageUse::Undefined, ImageUse::DepthAttachment);
        let clear_color = vk::ClearValue { color: vk::ClearColorValue { float32: CLEAR } };
        let clear_depth = vk::ClearValue { depth_stencil: vk::ClearDepthStencilValue { depth: 1.0, stencil: 0 } };
        cmd.begin_rendering(
            &[Attachment {
                image: &targets.color,
                load: Load::Clear(clear_color),
                store: targets.resolve.is_none(),
                resolve: targets.resolve.as_ref(),
            }],
            Some(&Attachment { image: &targets.depth, load: Load::Clear(clear_depth), store: false, resolve: None }),
        );
    }
}
