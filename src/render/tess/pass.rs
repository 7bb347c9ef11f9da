//! The tessellated hair of one target: per interpolation's patch table, a pipeline of one
//! vertex per patch (its global id), a control shader that reads the guide control points and
//! sets the isolines, and an evaluation shader that evaluates the uniform cubic B-spline of each
//! generated follow strand; camera-facing ribbons from the geometry shader (`tess`) or the
//! isolines rasterized as lines (`tess-lines`).

use crate::gpu::{shaders, vk, Cmd, Context, GpuError, Pipeline, ShaderStage};
use crate::hair::follow::GuideSet;
use crate::render::camera_ribbons;
use crate::render::error::Result;
use crate::render::formats::HairFragments;
use crate::render::frame::Frame;
use crate::render::hair_data::{GuideBuffers, GuidePoints, HairBindings, HairUniforms};
use crate::render::hair_technique::hair_pipeline;
use crate::render::hair_technique::{DrawHair, PassTarget};
use crate::render::strands::{Interpolation, StrandSettings};
use crate::render::tess::budget::{self, max_tes_vertices};
use crate::render::tess::layout::{tess_tables, PatchOutput, PatchTable};

/// The isolines' fragment shaders when drawn as lines (`tess-lines`): shaded, into the OIT
/// targets, per-pixel shading's fibers and the deep opacity layers.
const LINES_FRAGMENTS: HairFragments = HairFragments {
    shaded: shaders::TESS_LINES_FRAG,
    wboit: shaders::TESS_LINES_WBOIT_FRAG,
    kbuffer: shaders::TESS_LINES_KBUFFER_FRAG,
    fiber: shaders::TESS_LINES_FIBER_FRAG,
    opacity: shaders::TESS_LINES_OPACITY_FRAG,
};

struct TessDraws {
    pipeline: Pipeline,
    bindings: HairBindings,
    table: PatchTable,
}

/// The tessellated hair into one target.
pub struct TessPass {
    draws: Vec<TessDraws>,
    guides: GuideBuffers,
    /// Ribbons from the geometry shader, else one-pixel lines.
    ribbons: bool,
}

impl TessPass {
    /// The follow strands of `params` around `guides` into `target`, as ribbons or lines;
    /// `points`: the simulation's control points (`None`: the rest pose, uploaded here).
    pub(crate) fn new(
        ctx: &Context,
        target: PassTarget,
        guides: &GuideSet,
        params: &StrandSettings,
        ribbons: bool,
        points: Option<&GuidePoints>,
    ) -> Result<TessPass> {
        if params.interpolation == Interpolation::Groom && guides.follow.strand_count() == 0 {
            return Err(GpuError::Invalid(
                "the groom interpolation needs the groom's strands attached to the guides".into(),
            )
            .into());
        }
        // Before making any strand: a count too large for the device or the host is an error
        // naming the limit, not an abort or a driver failure.
        budget::check(ctx, guides, params)?;
        let formats = target.formats;
        let output = if ribbons && !formats.is_depth_only() {
            PatchOutput::Ribbons
        } else {
            PatchOutput::Lines
        };
        let tables =
            tess_tables(guides, params, output, max_tes_vertices(ctx)).map_err(|error| {
                GpuError::HostAlloc {
                    what: "the follow strands",
                    error,
                }
            })?;
        let buffers = GuideBuffers::new(ctx, guides, &tables.follow, params, points)?;
        let mut draws = Vec::new();
        for (kind, table) in tables.each() {
            if table.patches.is_empty() {
                continue;
            }
            let uniforms =
                HairUniforms::new(guides, params, tables.shape.span(), &params.lod, kind);
            let bindings = HairBindings::new(ctx, &buffers, &uniforms, &table.patches)?;
            // Ribbons from the geometry shader (the thesis), or the isolines as lines.
            let fragments = if ribbons {
                &camera_ribbons::FRAGMENTS
            } else {
                &LINES_FRAGMENTS
            };
            let lines_evaluation = match formats.is_depth_only() {
                true => shaders::TESS_LINES_DEPTH_TESE,
                false => shaders::TESS_LINES_TESE,
            };
            let stages: &[(ShaderStage, &[u32])] = if ribbons {
                &[
                    (ShaderStage::Vertex, shaders::TESS_PATCH_VERT),
                    (ShaderStage::TessControl, shaders::TESS_PATCH_TESC),
                    (ShaderStage::TessEvaluation, shaders::TESS_RIBBONS_TESE),
                    (ShaderStage::Geometry, camera_ribbons::expand(formats)),
                ]
            } else {
                &[
                    (ShaderStage::Vertex, shaders::TESS_PATCH_VERT),
                    (ShaderStage::TessControl, shaders::TESS_PATCH_TESC),
                    (ShaderStage::TessEvaluation, lines_evaluation),
                ]
            };
            let pipeline = hair_pipeline(
                ctx,
                formats,
                "tessellated hair",
                stages,
                fragments,
                &[target.frame_set, &bindings.set],
                &[bindings.texel_constant()],
                |d| {
                    // One vertex per patch, its global id: the stages read the control
                    // points from the hair set.
                    d.topology = vk::PrimitiveTopology::PATCH_LIST;
                    d.patch_control_points = 1;
                },
            )?;
            draws.push(TessDraws {
                pipeline,
                bindings,
                table: table.clone(),
            });
        }
        Ok(TessPass {
            draws,
            guides: buffers,
            ribbons,
        })
    }

    /// The guide control points the patches read.
    pub fn points(&self) -> &GuidePoints {
        &self.guides.points
    }

    /// Follow strands generated, and draw calls per frame.
    pub fn counts(&self) -> (u64, usize) {
        (
            self.draws.iter().map(|d| d.table.strands).sum(),
            self.draws.iter().map(|d| d.table.draws.len()).sum(),
        )
    }

    /// Whether it draws ribbons (else lines).
    pub fn ribbons(&self) -> bool {
        self.ribbons
    }
}

impl DrawHair for TessPass {
    fn draw(&self, cmd: &Cmd, frame: &Frame) {
        for d in &self.draws {
            cmd.bind_pipeline(&d.pipeline);
            cmd.bind_descriptor_set(&d.pipeline, 0, frame.set);
            cmd.bind_descriptor_set(&d.pipeline, 1, &d.bindings.set);
            for &(first, count) in &d.table.draws {
                cmd.draw(count, 1, first, 0);
            }
        }
    }
}
