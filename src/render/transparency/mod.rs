//! The hair's order-independent transparency passes, both modes recorded as three rendering
//! scopes: the head into color and depth (depth stored), the hair depth tested against it
//! (depth loaded read-only), and a fullscreen pass over the color.
//!
//! - Weighted blended OIT (McGuire & Bavoil 2013): the hair draws into the [`OitTargets`]
//!   (accumulation and weight, `glsl/common/hair_output.glsl`) and the fullscreen pass
//!   composites the weighted mean color with opacity 1 - revealage
//!   (`glsl/transparency/oit_composite.frag`).
//! - k-buffer (TressFX): the hair draws into no attachment but pushes its fragments onto
//!   per-pixel lists ([`KBuffer`], cleared between the head's scope and the hair's), and the
//!   fullscreen pass resolves them (`glsl/transparency/kbuffer_resolve.frag`).

pub mod kbuffer;

use crate::gpu::{
    shaders, vk, Attachment, BlendMode, Cmd, Context, DescriptorSet, GraphicsPipelineDesc,
    ImageUse, Load, Pipeline, ShaderStage,
};
use crate::hair::Groom;
use crate::render::error::Result;
use crate::render::formats::TargetFormats;
use crate::render::formats::Transparency;
use crate::render::strands::RibbonParams;
use crate::render::targets::{OitTargets, RenderTargets};
use crate::render::transparency::kbuffer::KBuffer;

/// What the hair of one transparency mode draws into.
#[derive(Clone, Copy)]
pub enum OitInputs<'a> {
    /// The frame's WBOIT targets.
    Wboit(&'a OitTargets),
    /// The renderer's lists and the frame set that binds them (set 0 of the resolve).
    KBuffer(&'a KBuffer, &'a DescriptorSet),
}

/// The composite or resolve of the transparency modes.
pub struct OitPass {
    pipeline: Pipeline,
    // Last: the pipeline's layout was made from its set (any OitTargets' set is compatible).
    _layout_template: Option<OitTargets>,
}

impl OitPass {
    /// The composite (WBOIT) or resolve (k-buffer, reading the lists through `frame_set`)
    /// pipeline writing `formats.color` (single sample).
    pub fn new(
        ctx: &Context,
        formats: &TargetFormats,
        frame_set: &DescriptorSet,
    ) -> Result<OitPass> {
        let template = match formats.transparency {
            Transparency::Wboit => Some(OitTargets::new(ctx, 1, 1)?),
            _ => None,
        };
        let (fragment, set) = match &template {
            Some(t) => (shaders::TRANSPARENCY_OIT_COMPOSITE_FRAG, &t.set),
            None => (shaders::TRANSPARENCY_KBUFFER_RESOLVE_FRAG, frame_set),
        };
        let stages = [
            (ShaderStage::Vertex, shaders::SHADOWS_FULLSCREEN_VERT),
            (ShaderStage::Fragment, fragment),
        ];
        let mut desc = GraphicsPipelineDesc::new("oit composite", &stages);
        desc.depth_test = false;
        desc.depth_write = false;
        desc.blend = BlendMode::Alpha;
        let color = [formats.color];
        desc.color_formats = &color;
        desc.samples = formats.samples;
        let sets = [set];
        desc.sets = &sets;
        let pipeline = Pipeline::graphics(ctx, &desc)?;
        Ok(OitPass {
            pipeline,
            _layout_template: template,
        })
    }

    /// Ends the head's rendering scope and begins the hair's, into the OIT targets (no
    /// attachment for the k-buffer, whose lists it empties first) with the head's depth
    /// (which the head's scope must store).
    pub fn begin_hair(&self, cmd: &Cmd, targets: &RenderTargets, inputs: OitInputs) {
        cmd.end_rendering();
        let clear = |rgba: [f32; 4]| {
            Load::Clear(vk::ClearValue {
                color: vk::ClearColorValue { float32: rgba },
            })
        };
        let colors = match inputs {
            OitInputs::Wboit(oit) => {
                // The previous frame's composite sampled them.
                cmd.discard(&oit.accum, ImageUse::ShaderRead, ImageUse::ColorAttachment);
                cmd.discard(&oit.weight, ImageUse::ShaderRead, ImageUse::ColorAttachment);
                vec![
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
                ]
            }
            OitInputs::KBuffer(kbuffer, _) => {
                kbuffer.clear(cmd);
                Vec::new()
            }
        };
        // The head's depth writes before the hair's depth tests.
        cmd.transition(
            &targets.depth,
            ImageUse::DepthAttachment,
            ImageUse::DepthAttachment,
        );
        cmd.begin_rendering(
            &colors,
            Some(&Attachment {
                image: &targets.depth,
                load: Load::Keep,
                // An application's depth is still its own after the frame.
                store: targets.loads,
                resolve: None,
            }),
        );
    }

    /// Ends the hair's scope and composites or resolves it over the color target, leaving the
    /// rendering scope of the composite open (the frame ends it).
    pub fn composite(&self, cmd: &Cmd, targets: &RenderTargets, inputs: OitInputs) {
        cmd.end_rendering();
        let set = match inputs {
            OitInputs::Wboit(oit) => {
                cmd.transition(&oit.accum, ImageUse::ColorAttachment, ImageUse::ShaderRead);
                cmd.transition(&oit.weight, ImageUse::ColorAttachment, ImageUse::ShaderRead);
                &oit.set
            }
            OitInputs::KBuffer(kbuffer, frame_set) => {
                kbuffer.written(cmd);
                frame_set
            }
        };
        targets.begin_color_pass(cmd);
        cmd.bind_pipeline(&self.pipeline);
        cmd.bind_descriptor_set(&self.pipeline, 0, set);
        cmd.draw(3, 1, 0, 0);
    }
}
/// The mean free path of a ray through the groom's hair, in scene units: 1 / (strand length per
/// volume x strand width), for the drawn strands (`follow_strands` when the technique draws
/// that many follow strands, else the groom's) at their mean drawn width (fiber diameter x
/// width scale x the mean taper), spread over the scene's bounding sphere (so an upper bound:
/// the hair fills less than it). WBOIT weighs each fragment by what a ray keeps after it.
pub(crate) fn free_path(
    groom: &Groom,
    follow_strands: Option<u32>,
    ribbon: &RibbonParams,
    radius: f32,
) -> f32 {
    let n = groom.strand_count().max(1);
    let length: f32 = (0..n)
        .map(|i| {
            groom
                .strand(i)
                .windows(2)
                .map(|w| w[0].distance(w[1]))
                .sum::<f32>()
        })
        .sum();
    let thickness = groom.thickness.iter().sum::<f32>() / groom.thickness.len().max(1) as f32;
    let drawn = follow_strands.map_or(1.0, |k| k as f32 / n as f32);
    let width = thickness * ribbon.width_scale * (1.0 - 0.5 * ribbon.taper.clamp(0.0, 1.0));
    let volume = 4.0 / 3.0 * std::f32::consts::PI * radius.powi(3);
    (volume / (length * drawn * width).max(1e-12)).min(1e6 * radius)
}
