//! The `raster` technique's light's passes: the strands at the light's detail rasterized into
//! 32-bit depth words (`words`) and copied into the hair depth map; deep opacity layers are
//! drawn from the same generated strands as `lines` draws them. The tessellated techniques'
//! light's hair is drawn this way too where they draw the groom interpolation: compute spreads
//! over every core where their evaluation shaders run on one.

use crate::gpu::{vk, Cmd, Context, DescriptorSet, Image, ImageUse, Result};
use crate::render::compute_strands::draw::{GeneratedPass, StrandPrimitive};
use crate::render::compute_strands::strands::{Detail, GeneratedStrands};
use crate::render::formats::TargetFormats;
use crate::render::frame::Frame;
use crate::render::hair_technique::{DrawHair, LightHair, LightTarget, PassTarget};
use crate::render::raster::words::{StrandRaster, Words};
use std::sync::Arc;

/// The light's depth: the strands' nearest depth per texel of the hair depth map.
pub struct RasterDepthPass {
    core: StrandRaster,
}

impl RasterDepthPass {
    /// `strands` at `detail` into square maps of `size` texels, with the light's frame set.
    pub fn new(
        ctx: &Context,
        light_set: &DescriptorSet,
        strands: Arc<GeneratedStrands>,
        detail: Detail,
        size: u32,
    ) -> Result<RasterDepthPass> {
        let pixels = size as u64 * size as u64;
        let core = StrandRaster::new(ctx, light_set, strands, detail, pixels, Words::Depth)?;
        Ok(RasterDepthPass { core })
    }

    /// Outside rendering, `frame` the light's: rasterizes the depth and copies it into `map`,
    /// which goes from and back to `ShaderRead` use.
    pub fn record(&self, cmd: &Cmd, frame: &Frame, map: &Image) {
        use vk::{AccessFlags2 as A, PipelineStageFlags2 as S};
        let readers = (S::ALL_TRANSFER, A::TRANSFER_READ);
        self.core.dispatch(cmd, frame.set, readers);
        cmd.discard(map, ImageUse::ShaderRead, ImageUse::TransferDst);
        cmd.copy_buffer_to_image(&self.core.visibility.buffer, map);
        cmd.transition(map, ImageUse::TransferDst, ImageUse::ShaderRead);
    }
}

/// The raster technique's hair in the light's passes.
pub struct RasterLightHair {
    pub depth: RasterDepthPass,
    /// Deep opacity maps: the generated strands drawn as lines.
    pub opacity: Option<GeneratedPass>,
    /// Strands of its own, generated before its depth each frame (`None`: the main pass's
    /// generation made them).
    generates: Option<Arc<GeneratedStrands>>,
}

impl RasterLightHair {
    /// `strands` at `detail` for `light`: rasterized into its depth map, and drawn as lines
    /// into its deep opacity layers. `own`: the strands are the light's alone, which it
    /// generates itself each frame.
    pub fn new(
        ctx: &Context,
        light: &LightTarget,
        strands: Arc<GeneratedStrands>,
        detail: Detail,
        own: bool,
    ) -> crate::render::error::Result<RasterLightHair> {
        let depth = RasterDepthPass::new(
            ctx,
            light.frame_set,
            strands.clone(),
            detail,
            light.map_size,
        )?;
        let opacity = light
            .deep_opacity
            .then(|| {
                let target = PassTarget {
                    formats: &TargetFormats::opacity(),
                    frame_set: light.frame_set,
                };
                GeneratedPass::new(ctx, target, strands.clone(), StrandPrimitive::Lines, detail)
            })
            .transpose()?;
        Ok(RasterLightHair {
            depth,
            opacity,
            generates: own.then_some(strands),
        })
    }
}

impl LightHair for RasterLightHair {
    fn name(&self) -> &'static str {
        "raster"
    }

    fn record_depth(&self, cmd: &Cmd, frame: &Frame, map: &Image) {
        if let Some(strands) = &self.generates {
            strands.record(cmd);
        }
        self.depth.record(cmd, frame, map);
    }

    fn draw_opacity(&self, cmd: &Cmd, frame: &Frame) {
        if let Some(opacity) = &self.opacity {
            opacity.draw(cmd, frame);
        }
    }
}
