//! The `raster` technique's light's passes: the strands at the light's detail rasterized into
//! 32-bit depth words (`words`) and copied into the hair depth map; deep opacity layers are
//! drawn from the same generated strands as `lines` draws them.

use crate::gpu::{vk, Cmd, Context, DescriptorSet, Image, ImageUse, Result};
use crate::render::compute_strands::draw::GeneratedPass;
use crate::render::compute_strands::strands::{Detail, GeneratedStrands};
use crate::render::frame::Frame;
use crate::render::hair_technique::{DrawHair, LightHair};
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
}

impl LightHair for RasterLightHair {
    fn name(&self) -> &'static str {
        "raster"
    }

    fn record_depth(&self, cmd: &Cmd, frame: &Frame, map: &Image) {
        self.depth.record(cmd, frame, map);
    }

    fn draw_opacity(&self, cmd: &Cmd, frame: &Frame) {
        if let Some(opacity) = &self.opacity {
            opacity.draw(cmd, frame);
        }
    }
}
