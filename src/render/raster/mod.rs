//! The compute-rasterized technique, `raster`: the follow strands generated in compute (as for
//! `lines`), rasterized in compute as one-pixel lines, each covered pixel taking an atomic
//! minimum of its depth and nearest strand point (`words`, `glsl/raster/rasterize.glsl`), then
//! shaded once per covered pixel and written over the head (`main_pass`). The light's hair
//! depth is rasterized the same way (`light_pass`).
//!
//! Why: on a CPU driver fixed-function lines go through one thread's draw module, while a
//! compute dispatch spreads over every core. Opaque only (the nearest strand per pixel); the
//! main pass needs `shaderBufferInt64Atomics`.

pub mod light_pass;
pub mod main_pass;
pub mod words;

use crate::gpu::{Cmd, Context, DeviceInfo};
use crate::render::compute_strands::strands::GeneratedStrands;
use crate::render::error::RenderError;
use crate::render::error::Result;
use crate::render::formats::Transparency;
use crate::render::frame::Frame;
use crate::render::hair_technique::{
    HairInputs, HairTechnique, LightHair, LightTarget, MainHair, PassTarget,
};
use crate::scene::Scene;
use light_pass::RasterLightHair;
use main_pass::RasterPass;
use std::sync::Arc;

/// The technique.
pub struct Raster;

impl HairTechnique for Raster {
    /// It rasterizes in compute and shades once per covered pixel already.
    fn writes_fibers(&self) -> bool {
        false
    }

    fn draws_follow_strands(&self) -> bool {
        true
    }

    fn missing_feature(&self, info: &DeviceInfo) -> Option<&'static str> {
        (!info.int64_atomics).then_some("shaderBufferInt64Atomics")
    }

    fn main_hair(
        &self,
        ctx: &Context,
        target: PassTarget,
        inputs: &HairInputs,
    ) -> Result<Box<dyn MainHair>> {
        let guides = inputs.guides("raster")?;
        if inputs.transparency != Transparency::Opaque {
            return Err(RenderError::Invalid(format!(
                "the raster technique keeps the nearest strand per pixel: it draws `opaque` \
                 transparency, not `{}`",
                inputs.transparency
            )));
        }
        // Shaded per pixel after rasterization, never per vertex.
        let strands =
            GeneratedStrands::with_points(ctx, guides, inputs.strands, false, None, inputs.points)?;
        let pass = RasterPass::new(ctx, target, Arc::new(strands), inputs.width, inputs.height)?;
        Ok(Box::new(RasterHair {
            pass,
            before_head: opaque(inputs.scene, inputs.strands.ribbon.opacity),
        }))
    }
}

/// Whether every strand is opaque: the groom's transparency 0 and the ribbons' opacity 1.
fn opaque(scene: &Scene, ribbon_opacity: f32) -> bool {
    ribbon_opacity >= 1.0 && scene.groom.transparency.iter().all(|&t| t <= 0.0)
}

/// The main pass's hair.
struct RasterHair {
    pass: RasterPass,
    /// Opaque strands: the resolve writes one opaque fragment per pixel with its depth, so the
    /// hair is drawn before the head ([`MainHair::before_head`]).
    before_head: bool,
}

impl MainHair for RasterHair {
    fn generate(&self, cmd: &Cmd) {
        self.pass.strands().record(cmd);
    }

    fn shade(&self, cmd: &Cmd, frame: &Frame) {
        self.pass.rasterize(cmd, frame);
    }

    fn draw(&self, cmd: &Cmd, frame: &Frame) {
        self.pass.record(cmd, frame);
    }

    fn before_head(&self) -> bool {
        self.before_head
    }

    fn fit(&mut self, ctx: &Context, width: u32, height: u32) -> Result<()> {
        Ok(self.pass.fit(ctx, width, height)?)
    }

    fn strands_drawn(&self) -> u64 {
        self.pass.strands().strand_count as u64
    }

    /// The same strands at the light's detail, rasterized in compute into the depth map; deep
    /// opacity layers drawn from them as lines.
    fn light_hair(
        &self,
        ctx: &Context,
        light: &LightTarget,
        _inputs: &HairInputs,
    ) -> Result<Box<dyn LightHair>> {
        let strands = self.pass.strands();
        let detail = strands.detail(&light.strands);
        let hair = RasterLightHair::new(ctx, light, strands.clone(), detail, false)?;
        Ok(Box::new(hair))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_opaque_hair_is_drawn_before_the_head() {
        let mut scene = crate::scene::built_in_groom(50);
        assert!(opaque(&scene, 1.0));
        assert!(!opaque(&scene, 0.5), "translucent ribbons");
        scene.groom.transparency[7] = 0.25;
        assert!(!opaque(&scene, 1.0), "a translucent strand");
    }
}
