//! Weighted blended order-independent transparency for hair (McGuire & Bavoil 2013): the hair
//! pass draws into the [`OitTargets`] (accumulation and weight, `glsl/common/hair_output.glsl`)
//! depth tested against the head, then a fullscreen pass composites the weighted mean color over
//! the frame with opacity 1 - revealage (`glsl/hair/oit_composite.frag`).
//!
//! The frame records it as three rendering scopes: the head into color and depth (depth
//! stored), the hair into the OIT targets with the depth loaded read-only, and the composite
//! into the color.

use super::targets::{OitTargets, RenderTargets, TargetFormats};
use super::Result;
use crate::gpu::{
    shaders, vk, Attachment, BlendMode, Cmd, Context, GraphicsPipelineDesc, ImageUse, Load,
    Pipeline, ShaderStage,
};

pub struct OitPass {
    pipeline: Pipeline,
    // Last: the pipeline's layout was made from its set (any OitTargets' set is compatible).
    _layout_template: OitTargets,
}

impl OitPass {
    /// The composite pipeline writing `formats.color` (single sample).
    pub fn new(ctx: &Context, formats: &TargetFormats) -> Result<OitPass> {
        let template = OitTargets::new(ctx, 1, 1)?;
        let stages = [
            (ShaderStage::Vertex, shaders::SHADOW_FULLSCREEN_VERT),
            (ShaderStage::Fragment, shaders::HAIR_OIT_COMPOSITE_FRAG),
        ];
        let mut desc = GraphicsPipelineDesc::new("oit composite", &stages);
        desc.depth_test = false;
        desc.depth_write = false;
        desc.blend = BlendMode::Alpha;
        let color = [formats.color];
        desc.color_formats = &color;
        desc.samples = formats.samples;
        let sets = [&template.set];
        desc.sets = &sets;
        let pipeline = Pipeline::graphics(ctx, &desc)?;
        Ok(OitPass {
            pipeline,
            _layout_template: template,
        })
    }

    /// Ends the head's rendering scope and begins the hair's, into the OIT targets with the
    /// head's depth (which the head's scope must store).
    pub fn begin_hair(&self, cmd: &Cmd, targets: &RenderTargets) {
        let oit = targets
            .oit
            .as_ref()
            .expect("OIT targets for an OIT renderer");
        cmd.end_rendering();
        // The previous frame's composite sampled them.
        cmd.discard(&oit.accum, ImageUse::ShaderRead, ImageUse::ColorAttachment);
        cmd.discard(&oit.weight, ImageUse::ShaderRead, ImageUse::ColorAttachment);
        // The head's depth writes before the hair's depth tests.
        cmd.transition(
            &targets.depth,
            ImageUse::DepthAttachment,
            ImageUse::DepthAttachment,
        );
        let clear = |rgba: [f32; 4]| {
            Load::Clear(vk::ClearValue {
                color: vk::ClearColorValue { float32: rgba },
            })
        };
        cmd.begin_rendering(
            &[
                Attachment {
                    image: &oit.accum,
                    load: clear([0.0, 0.0, 0.0, 1.0]),
                    store: true,
                    resolve: None,
                },
                Attachment {
                    image: &oit.weight,
                    load: clear([0.0; 4]),
                    store: true,
                    resolve: None,
                },
            ],
            Some(&Attachment {
                image: &targets.depth,
                load: Load::Keep,
                store: false,
                resolve: None,
            }),
        );
    }

    /// Ends the hair's scope and composites it over the color target, leaving the rendering
    /// scope of the composite open (the frame ends it).
    pub fn composite(&self, cmd: &Cmd, targets: &RenderTargets) {
        let oit = targets
            .oit
            .as_ref()
            .expect("OIT targets for an OIT renderer");
        cmd.end_rendering();
        cmd.transition(&oit.accum, ImageUse::ColorAttachment, ImageUse::ShaderRead);
        cmd.transition(&oit.weight, ImageUse::ColorAttachment, ImageUse::ShaderRead);
        cmd.transition(
            &targets.color,
            ImageUse::ColorAttachment,
            ImageUse::ColorAttachment,
        );
        cmd.begin_rendering(
            &[Attachment {
                image: &targets.color,
                load: Load::Keep,
                store: true,
                resolve: None,
            }],
            None,
        );
        cmd.bind_pipeline(&self.pipeline);
        cmd.bind_descriptor_set(&self.pipeline, 0, &oit.set);
        cmd.draw(3, 1, 0, 0);
    }
}
