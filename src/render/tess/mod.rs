//! The tessellated techniques (thesis chapter 6): guides as patches whose isolines evaluate a
//! uniform cubic B-spline and generate the follow strands, drawn as camera-facing ribbons from
//! the geometry shader (`tess`) or as one-pixel lines (`tess-lines`).
//!
//! - `pass`: the pipelines and draws of one target;
//! - `layout`: how follow strands are laid out in patches and split into draws;
//! - `patch_shape`: how long each patch is;
//! - `budget`: whether a strand count fits the device and the host, before anything is built.

pub mod budget;
pub mod layout;
pub mod pass;
pub mod patch_shape;

use crate::gpu::{Cmd, Context, DeviceInfo};
use crate::render::compute_strands::strands::{Detail, GeneratedStrands};
use crate::render::error::Result;
use crate::render::frame::Frame;
use crate::render::hair_technique::{
    DrawHair, DrawnLightHair, HairInputs, HairTechnique, LightHair, LightTarget, MainHair,
    PassTarget,
};
use crate::render::raster::light_pass::RasterLightHair;
use crate::render::strands::{Interpolation, RibbonParams};
use crate::scene::Scene;
use pass::TessPass;
use std::sync::Arc;

/// The technique: `ribbons` from the geometry shader, else the isolines as lines.
pub struct Tess {
    pub ribbons: bool,
}

impl Tess {
    fn name(ribbons: bool) -> &'static str {
        match ribbons {
            true => "tess",
            false => "tess-lines",
        }
    }
}

impl HairTechnique for Tess {
    fn draws_follow_strands(&self) -> bool {
        true
    }

    fn missing_feature(&self, info: &DeviceInfo) -> Option<&'static str> {
        if !info.tessellation {
            Some("tessellationShader")
        } else if self.ribbons && !info.geometry_shader {
            Some("geometryShader")
        } else {
            None
        }
    }

    fn main_hair(
        &self,
        ctx: &Context,
        target: PassTarget,
        inputs: &HairInputs,
    ) -> Result<Box<dyn MainHair>> {
        let guides = inputs.guides(Tess::name(self.ribbons))?;
        let pass = TessPass::new(
            ctx,
            target,
            guides,
            inputs.strands,
            self.ribbons,
            inputs.points,
        )?;
        Ok(Box::new(pass))
    }
}

impl MainHair for TessPass {
    fn draw(&self, cmd: &Cmd, frame: &Frame) {
        DrawHair::draw(self, cmd, frame);
    }

    fn strands_drawn(&self) -> u64 {
        self.counts().0
    }

    /// The light's hair at the light's strand count and segments, reading the same control
    /// points. The groom interpolation without LOD: the same follow strands generated in
    /// compute and rasterized in compute, as `raster`'s light draws them (spread over every
    /// core, where tessellation runs on one on a CPU driver). Else tessellated, as lines where
    /// ribbons would be about a texel wide ([`light_draws_lines`]).
    fn light_hair(
        &self,
        ctx: &Context,
        light: &LightTarget,
        inputs: &HairInputs,
    ) -> Result<Box<dyn LightHair>> {
        let guides = inputs.guides(Tess::name(self.ribbons()))?;
        let points = Some(TessPass::points(self));
        if light.strands.interpolation == Interpolation::Groom
            && !light.strands.lod.enabled
            && guides.follow.strand_count() > 0
            && guides.points_per_guide >= 2
        {
            let strands =
                GeneratedStrands::with_points(ctx, guides, &light.strands, false, None, points)?;
            let hair = RasterLightHair::new(ctx, light, Arc::new(strands), Detail::FULL, true)?;
            return Ok(Box::new(hair));
        }
        let ribbons = self.ribbons()
            && (light.deep_opacity
                || !light_draws_lines(inputs.scene, &light.strands.ribbon, light.map_size));
        let hair = DrawnLightHair::new(Tess::name(ribbons), light, |target| {
            TessPass::new(ctx, target, guides, &light.strands, ribbons, points)
        })?;
        Ok(Box::new(hair))
    }
}

/// Whether the light's depth draws the ribbons as one-texel lines: where the widest ribbon the
/// hair draws (fiber diameter times the ribbon width scale) is within half a texel of a line at
/// the scene's center (the light's frustum holds the scene's bounding sphere, so a texel there
/// is about the sphere's diameter over the map size). The lines then leave nearly the same map
/// and skip the geometry shader. Deep opacity maps keep the ribbons, whose width is their
/// opacity.
pub(crate) fn light_draws_lines(scene: &Scene, ribbon: &RibbonParams, map_size: u32) -> bool {
    let (lo, hi) = scene.bounds();
    let texel = (hi - lo).length() / map_size.max(1) as f32;
    let widest = scene.groom.thickness.iter().fold(0.0f32, |a, &b| a.max(b));
    widest * ribbon.width_scale <= 1.5 * texel
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lights_tess_hair_is_lines_only_where_ribbons_are_about_a_texel_wide() {
        let mut scene = crate::scene::built_in_groom(200);
        let ribbon = RibbonParams::default();
        // The built-in groom's ribbons: about a texel wide in a 1024² map, several in a 4096² one.
        assert!(light_draws_lines(&scene, &ribbon, 1024));
        assert!(!light_draws_lines(&scene, &ribbon, 4096));
        scene.groom.thickness.iter_mut().for_each(|t| *t *= 3.0);
        assert!(!light_draws_lines(&scene, &ribbon, 1024));
    }
}
