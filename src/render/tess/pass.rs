//! Tessellated hair (thesis chapter 6): guide control points as 4-point (single-strand) or
//! 12-point (multi-strand) patches, isolines that evaluate a uniform cubic B-spline and generate
//! follow strands, and camera-facing ribbons from the geometry shader (`tess`) or the isolines
//! rasterized as lines (`tess-lines`).

use crate::gpu::{
    shaders, vk, BlendMode, Cmd, Context, DescriptorSet, GpuError, GraphicsPipelineDesc, Pipeline,
    Result, ShaderStage,
};
use crate::hair::follow::{FollowParams, GuideSet};
use crate::render::hair_data::{
    GuideBuffers, GuidePoints, HairBindings, HairUniforms, RibbonParams,
};
use crate::render::renderer::Frame;
use crate::render::targets::TargetFormats;
pub use crate::render::tess::layout::{
    tess_tables, FollowKind, PatchOutput, PatchShape, TessTables,
};
use crate::render::tess::layout::{PatchTable, LAVAPIPE_MAX_TES_VERTICES, MAX_LINES_PER_PATCH};
use std::fmt;
use std::str::FromStr;

/// How follow strands are interpolated from guides.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interpolation {
    /// The groom's own strands, stored relative to their nearest guide (the default: the rest
    /// pose is the input; see `hair::follow_groom`).
    Groom,
    /// Around one guide, offset in a disc at its root.
    Single,
    /// Barycentric blend of a growth-mesh triangle's three guides (Tariq & Bavoil 2008).
    Multi,
    /// A fraction multi-strand, the rest single-strand (`TessParams::mix_fraction`).
    Mix,
}

impl Interpolation {
    pub const ALL: [Interpolation; 4] = [
        Interpolation::Groom,
        Interpolation::Single,
        Interpolation::Multi,
        Interpolation::Mix,
    ];
    pub fn name(self) -> &'static str {
        match self {
            Interpolation::Groom => "groom",
            Interpolation::Single => "single",
            Interpolation::Multi => "multi",
            Interpolation::Mix => "mix",
        }
    }
}

impl fmt::Display for Interpolation {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Interpolation {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Interpolation::ALL
            .into_iter()
            .find(|i| i.name() == s)
            .ok_or_else(|| {
                format!("unknown interpolation `{s}` (expected groom, single, multi or mix)")
            })
    }
}

/// Dynamic level of detail and culling of tessellated hair (thesis chapter 9, future work).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LodParams {
    /// Thin strands and segments with distance: an owner whose root is `d` away keeps
    /// `clamp(full_detail_distance / d, min_fraction, 1)` of them (widening the rest).
    pub enabled: bool,
    /// Scene units; 0 = the distance of the automatically framed camera.
    pub full_detail_distance: f32,
    pub min_fraction: f32,
    /// Drop patches outside the view frustum (never changes what is visible).
    pub cull: bool,
}

impl Default for LodParams {
    fn default() -> Self {
        LodParams {
            enabled: false,
            full_detail_distance: 0.0,
            min_fraction: 0.1,
            cull: true,
        }
    }
}

impl LodParams {
    /// Neither LOD nor culling (the capture of every vertex).
    pub const OFF: LodParams = LodParams {
        enabled: false,
        full_detail_distance: 0.0,
        min_fraction: 1.0,
        cull: false,
    };

    /// `Hair::lod` in `glsl/common/hair.glsl`.
    pub fn uniform(&self) -> glam::Vec4 {
        let flag = |b: bool| if b { 1.0 } else { 0.0 };
        glam::Vec4::new(
            flag(self.enabled),
            self.full_detail_distance,
            self.min_fraction,
            flag(self.cull),
        )
    }
}

/// CPU mirror of the control shader's LOD: `(lines, segments)` of a patch whose owner root is
/// `distance` away (same f32 arithmetic as `glsl/tess/control.glsl`).
pub fn lod_levels(
    lines: u32,
    segments_per_patch: u32,
    distance: f32,
    lod: &LodParams,
) -> (u32, u32) {
    if !lod.enabled {
        return (lines, segments_per_patch);
    }
    let f = (lod.full_detail_distance / distance.max(1e-6)).clamp(lod.min_fraction, 1.0);
    let lines = (lines as f32 * f).ceil().max(1.0) as u32;
    let segments = (segments_per_patch as f32 * f).round().max(1.0) as u32;
    (lines, segments)
}

/// Everything that shapes the generated hair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TessParams {
    /// Follow strands in total; `None`: as many as the groom has.
    pub strands: Option<u32>,
    /// Segments per follow strand: exactly, for tess and tess-lines (see [`PatchShape`]);
    /// rounded to a whole number per guide segment for the compute-generated
    /// strands ([`TessParams::segments_per_guide_segment`]).
    pub segments: u32,
    pub interpolation: Interpolation,
    /// Fraction of strands that are multi-strand in `Mix`.
    pub mix_fraction: f32,
    pub follow: FollowParams,
    pub ribbon: RibbonParams,
    pub lod: LodParams,
}

impl Default for TessParams {
    fn default() -> Self {
        // The groom's own strands, 30 segments each (the thesis's segment count).
        TessParams {
            strands: None,
            segments: 30,
            interpolation: Interpolation::Groom,
            mix_fraction: 0.5,
            follow: FollowParams::default(),
            ribbon: RibbonParams::default(),
            lod: LodParams::default(),
        }
    }
}

impl TessParams {
    /// Segments per guide segment of the compute-generated strands, for guides of `points`
    /// points.
    pub fn segments_per_guide_segment(&self, points: usize) -> u32 {
        let patches = points.saturating_sub(1).max(1) as f32;
        ((self.segments as f32 / patches).round() as u32).clamp(1, MAX_LINES_PER_PATCH)
    }

    /// Follow strands drawn for a groom of `input` strands.
    pub fn strand_count(&self, input: usize) -> u64 {
        self.strands.map_or(input as u64, u64::from)
    }

    /// Strands drawn single-strand and multi-strand (the groom interpolation draws neither).
    pub fn split(&self, has_triangles: bool, input: usize) -> (u64, u64) {
        let total = self.strand_count(input);
        let multi = match (self.interpolation, has_triangles) {
            (Interpolation::Groom, _) => return (0, 0),
            (_, false) | (Interpolation::Single, _) => 0,
            (Interpolation::Multi, true) => total,
            (Interpolation::Mix, true) => {
                (total as f64 * self.mix_fraction.clamp(0.0, 1.0) as f64).round() as u64
            }
        };
        (total - multi, multi)
    }
}

/// The largest tessellated draw the device renders correctly.
pub fn max_tes_vertices(ctx: &Context) -> u64 {
    let info = ctx.info();
    let lavapipe = [&info.name, &info.driver_name]
        .iter()
        .any(|s| s.to_lowercase().contains("llvmpipe"));
    if lavapipe {
        LAVAPIPE_MAX_TES_VERTICES
    } else {
        u64::MAX
    }
}

struct TessDraws {
    pipeline: Pipeline,
    bindings: HairBindings,
    table: PatchTable,
}

pub struct TessPass {
    draws: Vec<TessDraws>,
    guides: GuideBuffers,
}

/// The ribbon pipeline shared by the guide and tessellated techniques (their depth-only
/// variants of the last vertex stage: [`TargetFormats::is_depth_only`]). `opacity`: the
/// deep-opacity fragment shader matching the last vertex stage's outputs; `constants`: specialization constants besides the shading's
/// (e.g. [`HairBindings::texel_constant`]).
#[allow(clippy::too_many_arguments)]
pub(crate) fn ribbon_pipeline(
    ctx: &Context,
    formats: &TargetFormats,
    name: &str,
    stages: &[(ShaderStage, &[u32])],
    [wboit, kbuffer, opacity]: [&[u32]; 3],
    sets: &[&DescriptorSet],
    constants: &[(u32, u32)],
    configure: impl FnOnce(&mut GraphicsPipelineDesc),
) -> Result<Pipeline> {
    // The stages end with the shaded fragment shader; the output kind may swap (for `wboit`
    // or `kbuffer`, its OIT variants, or `opacity`) or drop it.
    let (fragment, geometry) = stages.split_last().expect("ribbon stages");
    let mut all: Vec<(ShaderStage, &[u32])> = geometry.to_vec();
    all.extend(
        formats
            .fragment(fragment.1, [wboit, kbuffer], opacity)
            .map(|f| (ShaderStage::Fragment, f)),
    );
    let specialization = formats.shading_constants_with(constants);
    let mut desc = GraphicsPipelineDesc::new(name, &all);
    formats.configure(&mut desc, BlendMode::Alpha);
    desc.specialization = &specialization;
    desc.sets = sets;
    configure(&mut desc);
    Pipeline::graphics(ctx, &desc)
}

/// The ribbon geometry shader for this output: without fragment data when depth-only.
pub(crate) fn ribbons_geometry(formats: &TargetFormats) -> &'static [u32] {
    match formats.is_depth_only() {
        true => shaders::CAMERA_RIBBONS_EXPAND_DEPTH_GEOM,
        false => shaders::CAMERA_RIBBONS_EXPAND_GEOM,
    }
}

impl TessPass {
    pub fn new(
        ctx: &Context,
        formats: &TargetFormats,
        frame_set: &DescriptorSet,
        guides: &GuideSet,
        params: &TessParams,
        ribbons: bool,
        points: Option<&GuidePoints>,
    ) -> Result<TessPass> {
        if params.interpolation == Interpolation::Groom && guides.follow.strand_count() == 0 {
            return Err(GpuError::Invalid(
                "the groom interpolation needs the groom's strands attached to the guides".into(),
            ));
        }
        // Before making any strand: a count too large for the device or the host is an error
        // naming the limit, not an abort or a driver failure.
        crate::render::tess::budget::check(ctx, guides, params)?;
        let output = if ribbons && !formats.is_depth_only() {
            PatchOutput::Ribbons
        } else {
            PatchOutput::Lines
        };
        let tables =
            tess_tables(guides, params, output, max_tes_vertices(ctx)).map_err(|source| {
                GpuError::HostAlloc {
                    what: "the follow strands",
                    source,
                }
            })?;
        let buffers = GuideBuffers::new(ctx, guides, &tables.follow, params, points)?;
        let mut draws = Vec::new();
        for (kind, table) in tables.each() {
            if table.patches.is_empty() {
                continue;
            }
            let uniforms = HairUniforms::new(guides, params, &tables.shape, &params.lod, kind);
            let bindings = HairBindings::new(ctx, &buffers, &uniforms, &table.patches)?;
            // Ribbons from the geometry shader (the thesis), or the isolines as lines; the OIT
            // and deep-opacity variants of their fragment shaders.
            let variants = if ribbons {
                [
                    shaders::CAMERA_RIBBONS_SHADE_WBOIT_FRAG,
                    shaders::CAMERA_RIBBONS_SHADE_KBUFFER_FRAG,
                    shaders::CAMERA_RIBBONS_OPACITY_FRAG,
                ]
            } else {
                [
                    shaders::TESS_LINES_WBOIT_FRAG,
                    shaders::TESS_LINES_KBUFFER_FRAG,
                    shaders::TESS_LINES_OPACITY_FRAG,
                ]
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
                    (ShaderStage::Geometry, ribbons_geometry(formats)),
                    (ShaderStage::Fragment, shaders::CAMERA_RIBBONS_SHADE_FRAG),
                ]
            } else {
                &[
                    (ShaderStage::Vertex, shaders::TESS_PATCH_VERT),
                    (ShaderStage::TessControl, shaders::TESS_PATCH_TESC),
                    (ShaderStage::TessEvaluation, lines_evaluation),
                    (ShaderStage::Fragment, shaders::TESS_LINES_FRAG),
                ]
            };
            let pipeline = ribbon_pipeline(
                ctx,
                formats,
                "tessellated hair",
                stages,
                variants,
                &[frame_set, &bindings.set],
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

    pub fn record(&self, cmd: &Cmd, frame: &Frame) {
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
