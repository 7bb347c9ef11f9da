//! The hair pass of the chosen technique: one enum over the passes that draw hair, made for the
//! main pass or (sharing the main pass's groom buffers) for the light's passes.

use super::brute_pass::{BrutePass, StrandGeometry};
use super::generate_pass::{Detail, GeneratedStrands};
use super::generated_pass::{GeneratedPass, StrandPrimitive};
use super::guides_pass::GuidesPass;
use super::renderer::Frame;
use super::targets::TargetFormats;
use super::tess_pass::TessPass;
use super::{RenderSettings, Result, Technique};
use crate::gpu::{Cmd, Context, DescriptorSet};
use crate::hair::follow::GuideSet;
use crate::scene::Scene;
use std::sync::Arc;

/// The hair pass of the chosen technique.
// One per renderer, never in a collection: the size difference between variants is harmless.
#[allow(clippy::large_enum_variant)]
pub enum HairPass {
    Brute(BrutePass),
    Guides(GuidesPass),
    Tess(TessPass),
    Generated(GeneratedPass),
}

impl HairPass {
    /// The hair pass of `settings.technique` writing `formats`.
    pub fn new(
        ctx: &Context,
        formats: &TargetFormats,
        frame_set: &DescriptorSet,
        scene: &Scene,
        guides: Option<&GuideSet>,
        settings: &RenderSettings,
    ) -> Result<HairPass> {
        Self::sharing(ctx, formats, frame_set, None, scene, guides, settings)
    }

    /// Like [`HairPass::new`], reusing `main`'s groom buffers where the technique allows (the
    /// light's passes draw the same brute-force geometry as the main pass).
    pub fn sharing(
        ctx: &Context,
        formats: &TargetFormats,
        frame_set: &DescriptorSet,
        main: Option<&HairPass>,
        scene: &Scene,
        guides: Option<&GuideSet>,
        settings: &RenderSettings,
    ) -> Result<HairPass> {
        settings.technique.check_device(ctx.info())?;
        let need_guides = || {
            guides.ok_or_else(|| {
                super::RenderError::Invalid(format!(
                    "the {} technique needs guide strands",
                    settings.technique
                ))
            })
        };
        Ok(match settings.technique {
            Technique::Brute | Technique::BrutePerStrand => {
                let geometry = match main {
                    Some(HairPass::Brute(b)) => b.geometry(),
                    _ => Arc::new(StrandGeometry::new(ctx, &scene.groom, settings.technique)?),
                };
                HairPass::Brute(BrutePass::new(ctx, formats, frame_set, geometry)?)
            }
            Technique::Guides => HairPass::Guides(GuidesPass::new(
                ctx,
                formats,
                frame_set,
                need_guides()?,
                &settings.tess.ribbon,
            )?),
            Technique::Tess | Technique::TessLines => HairPass::Tess(TessPass::new(
                ctx,
                formats,
                frame_set,
                need_guides()?,
                &settings.tess,
                settings.technique == Technique::Tess,
            )?),
            Technique::Lines | Technique::Ribbons => {
                let guides = need_guides()?;
                // The light's passes draw the main pass's strands at their own detail.
                let (strands, detail) = match main {
                    Some(HairPass::Generated(p)) => {
                        let strands = p.strands().clone();
                        let input = guides.follow.strand_count();
                        let detail = Detail::of(&strands, input, &settings.tess);
                        (strands, detail)
                    }
                    _ => {
                        let shade = settings.shade_per_vertex.then_some(frame_set);
                        let strands =
                            GeneratedStrands::new(ctx, guides, &settings.tess, false, shade)?;
                        (Arc::new(strands), Detail::FULL)
                    }
                };
                let primitive = match settings.technique {
                    Technique::Lines => StrandPrimitive::Lines,
                    _ => StrandPrimitive::Ribbons,
                };
                HairPass::Generated(GeneratedPass::new(
                    ctx, formats, frame_set, strands, primitive, detail,
                )?)
            }
        })
    }

    /// Work before any pass draws the hair: the compute generation of follow strands.
    pub(super) fn generate(&self, cmd: &Cmd) {
        if let HairPass::Generated(p) = self {
            p.strands().record(cmd);
        }
    }

    /// Work between the light's passes and the main pass: per-vertex shading.
    pub(super) fn shade(&self, cmd: &Cmd, frame: &Frame) {
        if let HairPass::Generated(p) = self {
            p.strands().shade(cmd, frame.set);
        }
    }

    pub(super) fn record(&self, cmd: &Cmd, frame: &Frame) {
        match self {
            HairPass::Brute(p) => p.record(cmd, frame),
            HairPass::Guides(p) => p.record(cmd, frame),
            HairPass::Tess(p) => p.record(cmd, frame),
            HairPass::Generated(p) => p.record(cmd, frame),
        }
    }
}
