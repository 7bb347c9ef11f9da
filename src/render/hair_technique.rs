//! What a technique is. Each technique's folder under `render/` implements [`HairTechnique`]:
//! what it needs, and how it builds its hair for the main pass ([`MainHair`]), which in turn
//! builds the hair of the light's passes ([`LightHair`]). The renderer records a frame through
//! these traits alone; `technique.rs` lists the techniques.

use crate::gpu::{
    BlendMode, Cmd, Context, DescriptorSet, DeviceInfo, GraphicsPipelineDesc, Image, Pipeline,
    ShaderStage,
};
use crate::hair::follow::GuideSet;
use crate::render::error::RenderError;
use crate::render::error::Result;
use crate::render::formats::Transparency;
use crate::render::formats::{HairFragments, TargetFormats};
use crate::render::frame::Frame;
use crate::render::hair_data::GuidePoints;
use crate::render::map_scope;
use crate::render::strands::StrandSettings;
use crate::scene::Scene;

/// A way of drawing hair.
pub(crate) trait HairTechnique: Sync {
    /// Whether it draws guide strands (and so needs [`HairInputs::guides`]).
    fn needs_guides(&self) -> bool {
        true
    }

    /// Whether it draws follow strands generated from the guides: it honours
    /// [`StrandSettings`] (count, segments, interpolation) and draws the simulated guides.
    fn draws_follow_strands(&self) -> bool {
        false
    }

    /// Whether its main pass can draw into per-pixel shading's fibers (`OutputKind::Fiber`):
    /// the hardware-rasterized techniques.
    fn writes_fibers(&self) -> bool {
        true
    }

    /// Whether `--smooth-lines` smooths its lines (it draws line strips).
    fn smooths_lines(&self) -> bool {
        false
    }

    /// The optional device feature it cannot run without, when `info` lacks it.
    fn missing_feature(&self, _info: &DeviceInfo) -> Option<&'static str> {
        None
    }

    /// Builds its hair for the main pass.
    fn main_hair(
        &self,
        ctx: &Context,
        target: PassTarget,
        inputs: &HairInputs,
    ) -> Result<Box<dyn MainHair>>;
}

/// A technique's hair in the main pass, in the order a frame records it.
pub(crate) trait MainHair {
    /// Compute work before any pass draws the hair (the generation of follow strands).
    fn generate(&self, _cmd: &Cmd) {}

    /// Work between the light's passes and the main pass, outside rendering (shading once
    /// per strand vertex or per covered pixel).
    fn shade(&self, _cmd: &Cmd, _frame: &Frame) {}

    /// Whether [`MainHair::shade`] shades each strand vertex (the draw then interpolates).
    fn shades_per_vertex(&self) -> bool {
        false
    }

    /// Draws the hair inside the main pass's rendering scope.
    fn draw(&self, cmd: &Cmd, frame: &Frame);

    /// Whether the main pass draws the hair before the head: only where the hair writes one
    /// opaque fragment per pixel with its depth, so that the order leaves the picture as it is
    /// and the head's fragments under the hair fail the early depth test.
    fn before_head(&self) -> bool {
        false
    }

    /// Grows per-pixel storage to frames of `width` x `height` (nothing when it has none or
    /// when it already covers them). The GPU must be done with the previous frames.
    fn fit(&mut self, _ctx: &Context, _width: u32, _height: u32) -> Result<()> {
        Ok(())
    }

    /// Strands drawn per frame.
    fn strands_drawn(&self) -> u64;

    /// Its hair for the light's passes, sharing this pass's buffers where it can.
    fn light_hair(
        &self,
        ctx: &Context,
        light: &LightTarget,
        inputs: &HairInputs,
    ) -> Result<Box<dyn LightHair>>;
}

/// A technique's hair in the light's passes.
pub(crate) trait LightHair {
    /// What draws it, as the technique's name (the light may draw a cheaper variant).
    fn name(&self) -> &'static str;

    /// Records the hair's nearest depth into the light's hair depth map `map`, outside
    /// rendering; the map is in `ShaderRead` use before and after.
    fn record_depth(&self, cmd: &Cmd, frame: &Frame, map: &Image);

    /// Draws the hair's opacity inside the deep opacity layers' rendering scope (only asked of
    /// hair built for [`LightTarget::deep_opacity`]).
    fn draw_opacity(&self, cmd: &Cmd, frame: &Frame);
}

/// Hair drawn by the graphics pipeline into whatever rendering scope is open.
pub(crate) trait DrawHair {
    fn draw(&self, cmd: &Cmd, frame: &Frame);
}

/// Light's hair drawn by the graphics pipeline: a pass built for the depth map and, for deep
/// opacity maps, one built for the opacity layers.
pub(crate) struct DrawnLightHair<P> {
    name: &'static str,
    depth: P,
    opacity: Option<P>,
}

impl<P: DrawHair> DrawnLightHair<P> {
    /// `build` makes the pass for one of the light's targets.
    pub(crate) fn new(
        name: &'static str,
        light: &LightTarget,
        mut build: impl FnMut(PassTarget) -> Result<P>,
    ) -> Result<Self> {
        let depth = build(PassTarget {
            formats: &TargetFormats::depth_only(),
            frame_set: light.frame_set,
        })?;
        let opacity = light
            .deep_opacity
            .then(|| {
                build(PassTarget {
                    formats: &TargetFormats::opacity(),
                    frame_set: light.frame_set,
                })
            })
            .transpose()?;
        Ok(DrawnLightHair {
            name,
            depth,
            opacity,
        })
    }
}

impl<P: DrawHair> LightHair for DrawnLightHair<P> {
    fn name(&self) -> &'static str {
        self.name
    }

    fn record_depth(&self, cmd: &Cmd, frame: &Frame, map: &Image) {
        map_scope::depth(cmd, map, || self.depth.draw(cmd, frame));
    }

    fn draw_opacity(&self, cmd: &Cmd, frame: &Frame) {
        if let Some(opacity) = &self.opacity {
            opacity.draw(cmd, frame);
        }
    }
}

/// Where a pass draws: its attachments' formats and the frame set (set 0) its pipelines bind.
#[derive(Clone, Copy)]
pub(crate) struct PassTarget<'a> {
    pub formats: &'a TargetFormats,
    pub frame_set: &'a DescriptorSet,
}

/// What the light's passes ask of the hair.
pub(crate) struct LightTarget<'a> {
    /// The light's frame set (its uniforms and the maps).
    pub frame_set: &'a DescriptorSet,
    /// The main pass's strand settings with the light's own count and segments.
    pub strands: StrandSettings,
    /// The maps' size, texels a side.
    pub map_size: u32,
    /// Whether the hair also draws deep opacity layers.
    pub deep_opacity: bool,
}

/// What every technique's hair is built from.
#[derive(Clone, Copy)]
pub(crate) struct HairInputs<'a> {
    pub scene: &'a Scene,
    /// The guide strands with the groom attached, for the techniques that draw them.
    pub guides: Option<&'a GuideSet>,
    pub strands: &'a StrandSettings,
    /// The guide control points every pass reads: the simulation's, or `None` for the rest
    /// pose (each technique then uploads its own).
    pub points: Option<&'a GuidePoints>,
    pub transparency: Transparency,
    /// Lines and ribbons: shade once per strand vertex rather than per fragment or pixel.
    pub shade_per_vertex: bool,
    /// The frames drawn, pixels (techniques with per-pixel storage size it to them).
    pub width: u32,
    pub height: u32,
}

impl<'a> HairInputs<'a> {
    /// The guide strands, or an error naming `technique`, which needs them.
    pub(crate) fn guides(&self, technique: &str) -> Result<&'a GuideSet> {
        self.guides.ok_or_else(|| {
            RenderError::Invalid(format!("the {technique} technique needs guide strands"))
        })
    }
}

/// A hair pass's pipeline for the output of `formats`: the vertex stages `stages`, then the
/// fragment shader of `fragments` for the output (none when depth-only). `constants`:
/// specialization constants besides the shading's (e.g. the texel-read switches of
/// `hair_data::HairBindings::texel_constant`).
#[allow(clippy::too_many_arguments)]
pub(crate) fn hair_pipeline(
    ctx: &Context,
    formats: &TargetFormats,
    name: &str,
    stages: &[(ShaderStage, &[u32])],
    fragments: &HairFragments,
    sets: &[&DescriptorSet],
    constants: &[(u32, u32)],
    configure: impl FnOnce(&mut GraphicsPipelineDesc),
) -> Result<Pipeline> {
    let mut all: Vec<(ShaderStage, &[u32])> = stages.to_vec();
    all.extend(
        formats
            .fragment(fragments)
            .map(|f| (ShaderStage::Fragment, f)),
    );
    let specialization = formats.shading_constants_with(constants);
    let mut desc = GraphicsPipelineDesc::new(name, &all);
    formats.configure(&mut desc, BlendMode::Alpha);
    desc.specialization = &specialization;
    desc.sets = sets;
    configure(&mut desc);
    Ok(Pipeline::graphics(ctx, &desc)?)
}
