//! The hair pass of the chosen technique: brute force, guides, tessellated or
//! compute-generated follow strands, built sharing the main pass's buffers where it can.

use super::{RenderSettings, Result, Technique};
use crate::gpu::{Cmd, Context, DescriptorSet};
use crate::hair::follow::GuideSet;
use crate::render::brute::{BrutePass, StrandGeometry};
use crate::render::generated::draw::{GeneratedPass, StrandPrimitive};
use crate::render::generated::strands::{Detail, GeneratedStrands};
use crate::render::guides::GuidesPass;
use crate::render::hair_data::GuidePoints;
use crate::render::raster::main_pass::RasterPass;
use crate::render::renderer::Frame;
use crate::render::targets::TargetFormats;
use crate::render::tess::pass::TessPass;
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
    Raster(RasterPass),
}

impl HairPass {
    /// The hair pass of `settings.technique` writing `formats`; `points`: the simulated guide
    /// control points (`None`: the rest pose).
    pub fn new(
        ctx: &Context,
        formats: &TargetFormats,
        frame_set: &DescriptorSet,
        scene: &Scene,
        guides: Option<&GuideSet>,
        settings: &RenderSettings,
        points: Option<&GuidePoints>,
    ) -> Result<HairPass> {
        Self::build(
            ctx, formats, frame_set, None, scene, guides, settings, points,
        )
    }

    /// Like [`HairPass::new`], reusing `main`'s groom buffers where the technique allows (the
    /// light's passes draw the same brute-force geometry as the main pass) and its guide
    /// control points (simulated or not).
    pub fn sharing(
        ctx: &Context,
        formats: &TargetFormats,
        frame_set: &DescriptorSet,
        main: Option<&HairPass>,
        scene: &Scene,
        guides: Option<&GuideSet>,
        settings: &RenderSettings,
    ) -> Result<HairPass> {
        let points = main.and_then(HairPass::points).cloned();
        let points = points.as_ref();
        Self::build(
            ctx, formats, frame_set, main, scene, guides, settings, points,
        )
    }

    /// The guide control points the pass reads (the tessellated and compute-generated
    /// techniques).
    pub fn points(&self) -> Option<&GuidePoints> {
        match self {
            HairPass::Tess(p) => Some(p.points()),
            HairPass::Generated(p) => Some(p.strands().points()),
            HairPass::Raster(p) => Some(p.strands().points()),
            HairPass::Brute(_) | HairPass::Guides(_) => None,
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn build(
        ctx: &Context,
        formats: &TargetFormats,
        frame_set: &DescriptorSet,
        main: Option<&HairPass>,
        scene: &Scene,
        guides: Option<&GuideSet>,
        settings: &RenderSettings,
        points: Option<&GuidePoints>,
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
                points,
            )?),
            Technique::Raster if main.is_none() => {
                let guides = need_guides()?;
                if settings.transparency != super::Transparency::Opaque {
                    return Err(super::RenderError::Invalid(format!(
                        "the raster technique keeps the nearest strand per pixel: it draws \
                         `opaque` transparency, not `{}`",
                        settings.transparency
                    )));
                }
                // Shaded per pixel by the resolve, whatever `shade_per_vertex` says.
                let strands = GeneratedStrands::with_points(
                    ctx,
                    guides,
                    &settings.tess,
                    false,
                    None,
                    points,
                )?;
                HairPass::Raster(RasterPass::new(
                    ctx,
                    formats,
                    frame_set,
                    Arc::new(strands),
                    settings.width,
                    settings.height,
                )?)
            }
            Technique::Lines | Technique::Ribbons | Technique::Raster => {
                let guides = need_guides()?;
                // The light's passes draw the main pass's strands at their own detail (the
                // raster technique's as lines).
                let (strands, detail) = match main.and_then(HairPass::generated) {
                    Some(strands) => {
                        let strands = strands.clone();
                        let input = guides.follow.strand_count();
                        let detail = Detail::of(&strands, input, &settings.tess);
                        (strands, detail)
                    }
                    None => {
                        let shade = settings
                            .shade_per_vertex
                            .then_some((frame_set, formats.shading_constants()));
                        let strands = GeneratedStrands::with_points(
                            ctx,
                            guides,
                            &settings.tess,
                            false,
                            shade,
                            points,
                        )?;
                        (Arc::new(strands), Detail::FULL)
                    }
                };
                let primitive = match settings.technique {
                    Technique::Lines | Technique::Raster => StrandPrimitive::Lines,
                    _ => StrandPrimitive::Ribbons,
                };
                HairPass::Generated(GeneratedPass::new(
                    ctx, formats, frame_set, strands, primitive, detail,
                )?)
            }
        })
    }

    /// Work before any pass draws the hair: the compute generation of follow strands.
    pub(crate) fn generate(&self, cmd: &Cmd) {
        if let Some(s) = self.generated() {
            s.record(cmd);
        }
    }

    /// Work between the light's passes and the main pass: per-vertex shading, then the
    /// raster technique's rasterization.
    pub(crate) fn shade(&self, cmd: &Cmd, frame: &Frame) {
        if let Some(s) = self.generated() {
            s.shade(cmd, frame.set);
        }
        if let HairPass::Raster(p) = self {
            p.rasterize(cmd, frame);
        }
    }

    /// The compute-generated strands the pass draws, if any.
    fn generated(&self) -> Option<&Arc<GeneratedStrands>> {
        match self {
            HairPass::Generated(p) => Some(p.strands()),
            HairPass::Raster(p) => Some(p.strands()),
            _ => None,
        }
    }

    pub(crate) fn record(&self, cmd: &Cmd, frame: &Frame) {
        match self {
            HairPass::Brute(p) => p.record(cmd, frame),
            HairPass::Guides(p) => p.record(cmd, frame),
            HairPass::Tess(p) => p.record(cmd, frame),
            HairPass::Generated(p) => p.record(cmd, frame),
            HairPass::Raster(p) => p.record(cmd, frame),
        }
    }
}

/// Whether the main pass draws the hair before the head: for the raster technique, whose
/// resolve writes one fragment per pixel with its depth, when every strand is opaque (the
/// groom's transparency 0, the ribbons' opacity 1). The head then loses its fragments under
/// the hair to the early depth test, and the picture is the same: an opaque fragment replaces
/// what is behind it in either order. Thesis scene at 1280x720: the main pass 11.6-17.0 ->
/// 8.6-12.9 ms, alternated four times.
pub(crate) fn hair_before_head(scene: &Scene, settings: &RenderSettings) -> bool {
    settings.technique == Technique::Raster
        && settings.tess.ribbon.opacity >= 1.0
        && scene.groom.transparency.iter().all(|&t| t <= 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_opaque_raster_hair_is_drawn_before_the_head() {
        let mut scene = crate::scene::built_in_groom(50);
        let mut settings = RenderSettings {
            technique: Technique::Raster,
            ..RenderSettings::default()
        };
        assert!(hair_before_head(&scene, &settings));
        settings.technique = Technique::Lines;
        assert!(
            !hair_before_head(&scene, &settings),
            "lines blend in draw order"
        );
        settings.technique = Technique::Raster;
        settings.tess.ribbon.opacity = 0.5;
        assert!(!hair_before_head(&scene, &settings), "translucent ribbons");
        settings.tess.ribbon.opacity = 1.0;
        scene.groom.transparency[7] = 0.25;
        assert!(!hair_before_head(&scene, &settings), "a translucent strand");
    }
}
