//! The compute-generated techniques, `lines` and `ribbons`: the groom's follow strands
//! evaluated once per frame in compute (`strands`), then drawn as hardware line strips or as
//! camera-facing ribbons expanded in the vertex shader (`draw`), without tessellation or a
//! geometry shader. The light's passes draw the same generated vertices, sparser.

pub mod draw;
pub mod strands;

use crate::gpu::{Cmd, Context};
use crate::render::error::Result;
use crate::render::frame::Frame;
use crate::render::hair_technique::{
    DrawHair, DrawnLightHair, HairInputs, HairTechnique, LightHair, LightTarget, MainHair,
    PassTarget,
};
use draw::{GeneratedPass, StrandPrimitive};
use std::sync::Arc;
use strands::{Detail, GeneratedStrands};

/// The technique: the generated strands drawn as `primitive`.
pub struct ComputeStrands {
    pub primitive: StrandPrimitive,
}

impl ComputeStrands {
    pub const LINES: ComputeStrands = ComputeStrands {
        primitive: StrandPrimitive::Lines,
    };
    pub const RIBBONS: ComputeStrands = ComputeStrands {
        primitive: StrandPrimitive::Ribbons,
    };

    fn name(&self) -> &'static str {
        match self.primitive {
            StrandPrimitive::Lines => "lines",
            StrandPrimitive::Ribbons => "ribbons",
        }
    }
}

impl HairTechnique for ComputeStrands {
    fn draws_follow_strands(&self) -> bool {
        true
    }

    fn smooths_lines(&self) -> bool {
        self.primitive == StrandPrimitive::Lines
    }

    fn main_hair(
        &self,
        ctx: &Context,
        target: PassTarget,
        inputs: &HairInputs,
    ) -> Result<Box<dyn MainHair>> {
        let guides = inputs.guides(self.name())?;
        let shade = inputs
            .shade_per_vertex
            .then_some((target.frame_set, target.formats.shading_constants()));
        let strands = GeneratedStrands::with_points(
            ctx,
            guides,
            inputs.strands,
            false,
            shade,
            inputs.points,
        )?;
        let draw =
            GeneratedPass::new(ctx, target, Arc::new(strands), self.primitive, Detail::FULL)?;
        Ok(Box::new(GeneratedHair {
            name: self.name(),
            primitive: self.primitive,
            draw,
        }))
    }
}

/// The main pass's generated strands and their draw.
struct GeneratedHair {
    name: &'static str,
    primitive: StrandPrimitive,
    draw: GeneratedPass,
}

impl MainHair for GeneratedHair {
    fn generate(&self, cmd: &Cmd) {
        self.draw.strands().record(cmd);
    }

    fn shade(&self, cmd: &Cmd, frame: &Frame) {
        self.draw.strands().shade(cmd, frame.set);
    }

    fn shades_per_vertex(&self) -> bool {
        self.draw.strands().lit()
    }

    fn draw(&self, cmd: &Cmd, frame: &Frame) {
        self.draw.draw(cmd, frame);
    }

    fn strands_drawn(&self) -> u64 {
        self.draw.strands().strand_count as u64
    }

    /// The same generated strands at the light's detail (every n-th strand, widened n times,
    /// every m-th vertex).
    fn light_hair(
        &self,
        ctx: &Context,
        light: &LightTarget,
        _inputs: &HairInputs,
    ) -> Result<Box<dyn LightHair>> {
        let strands = self.draw.strands();
        let detail = strands.detail(&light.strands);
        let hair = DrawnLightHair::new(self.name, light, |target| {
            Ok(GeneratedPass::new(
                ctx,
                target,
                strands.clone(),
                self.primitive,
                detail,
            )?)
        })?;
        Ok(Box::new(hair))
    }
}
