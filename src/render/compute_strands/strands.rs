//! Follow strands generated once per frame in compute: the groom interpolation's
//! strands (`hair::follow_groom`) evaluated at every segment vertex into one storage buffer,
//! which the main pass and the light's passes then draw (the `lines` and `ribbons`
//! techniques). The per-strand work (which guide, the stored offsets) was done on the CPU when
//! the groom was attached; per frame only the curve is evaluated. Optionally the strands are
//! then shaded once per vertex, after the light's pass (`shade`), so the draws' fragments only
//! interpolate colors.

use crate::gpu::{
    shaders, vk, Binding, BindingResource, Buffer, BufferView, Cmd, Context, DescriptorSet,
    GpuError, MemoryLocation, Pipeline,
};
use crate::hair::follow::GuideSet;
use crate::render::error::RenderError;
use crate::render::error::Result;
use crate::render::hair_data::{GuideBuffers, GuidePoints, HairBindings, HairUniforms, PatchSpan};
use crate::render::strands::{FollowKind, Interpolation, StrandSettings};
use crate::render::tess::budget;
use bytemuck::{Pod, Zeroable};
use glam::Vec4;

/// Invocations per workgroup of `glsl/compute_strands/strands.comp` (one per strand) and
/// `glsl/compute_strands/shade.comp` (one per vertex).
const WORKGROUP: u64 = 64;
/// The guaranteed minimum of `maxComputeWorkGroupCount[0]`; wider dispatches wrap into y.
const MAX_GROUPS_X: u64 = 65_535;

/// Workgroups for `invocations` invocations of [`WORKGROUP`] (the 64 of `local_size_x` in
/// `compute_strands/strands.comp`, `compute_strands/shade.comp` and `raster/rasterize.glsl`), in rows of at
/// most [`MAX_GROUPS_X`]: the shaders take their index as `x + y * gl_NumWorkGroups.x * 64`.
pub(crate) fn dispatch_grid(invocations: u64) -> (u32, u32) {
    let groups = invocations.div_ceil(WORKGROUP).max(1);
    if groups <= MAX_GROUPS_X {
        (groups as u32, 1)
    } else {
        (MAX_GROUPS_X as u32, groups.div_ceil(MAX_GROUPS_X) as u32)
    }
}

/// Mirrors `StrandLayout` in `glsl/compute_strands/vertices.glsl` (push constants).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct StrandLayout {
    pub strand_count: u32,
    pub vertices_per_strand: u32,
    /// The draw's width multiplier (a pass drawing every n-th strand widens them n times).
    pub width_scale: f32,
    /// 1: the draw reads the colors `shade` lit per vertex.
    pub lit: u32,
}

/// Per-vertex shading's frame set and specialization constants.
pub type ShadeWith<'a> = (&'a DescriptorSet, &'a [(u32, u32)]);

/// The follow strands on the GPU and the compute pipeline that evaluates them.
pub struct GeneratedStrands {
    pipeline: Pipeline,
    /// Per-vertex shading (`None`: the draws shade per fragment).
    shade: Option<Pipeline>,
    /// Set 1 (`glsl/common/hair.glsl`): hair uniforms, guide control points, follow offsets
    /// and colors; read by the generation and the draws.
    pub(crate) hair: HairBindings,
    /// Set 2 (`glsl/compute_strands/vertices.glsl`): strand owners, the generated vertices, their
    /// lit colors and tangents, and texel views of the last three.
    pub(crate) set: DescriptorSet,
    /// Vertices, tangents, lit colors as texels (bindings 4-6); dropped before the buffers.
    _views: [BufferView; 3],
    texel_reads: bool,
    guides: GuideBuffers,
    _strand_guides: Buffer,
    vertices: Buffer,
    _lit: Buffer,
    _tangents: Buffer,
    pub strand_count: u32,
    /// Segments per strand + 1.
    pub vertices_per_strand: u32,
    /// The groom's strands, which a strand count of `None` stands for.
    groom_strands: usize,
}

impl GeneratedStrands {
    /// The follow strands of `params` (`Interpolation::Groom` only). `readable` puts the
    /// vertices in host-visible memory for [`GeneratedStrands::read_vertices`] (tests).
    /// `shade_with`: the frame's set (set 0) and the shading's specialization constants
    /// (`TargetFormats::shading`; empty: read from the frame uniforms) when strands are shaded
    /// per vertex.
    pub fn new(
        ctx: &Context,
        guides: &GuideSet,
        params: &StrandSettings,
        readable: bool,
        shade_with: Option<ShadeWith>,
    ) -> Result<GeneratedStrands> {
        Self::with_points(ctx, guides, params, readable, shade_with, None)
    }

    /// [`GeneratedStrands::new`] over `points` (the simulation's control points; `None`: the
    /// rest pose).
    pub fn with_points(
        ctx: &Context,
        guides: &GuideSet,
        params: &StrandSettings,
        readable: bool,
        shade_with: Option<ShadeWith>,
        points: Option<&GuidePoints>,
    ) -> Result<GeneratedStrands> {
        if params.interpolation != Interpolation::Groom {
            return Err(RenderError::Invalid(format!(
                "the compute-generated techniques draw the groom interpolation, not `{}` \
                 (`--technique tess` draws every interpolation)",
                params.interpolation
            )));
        }
        if guides.follow.strand_count() == 0 || guides.points_per_guide < 2 {
            return Err(RenderError::Invalid(
                "the compute-generated techniques need the groom's strands attached to guides"
                    .into(),
            ));
        }
        // Before making any strand: a count too large for the device or the host is an error
        // naming the limit (the generated vertices' own buffer is checked when it is made).
        budget::check(ctx, guides, params)?;
        let input = guides.follow.strand_count();
        let follow = guides
            .follow
            .resized(guides, params.strand_count(input) as usize)
            .map_err(|error| GpuError::HostAlloc {
                what: "the follow strands",
                error,
            })?;
        let spp = params.segments_per_guide_segment(guides.points_per_guide);
        let vertices_per_strand = spp * (guides.points_per_guide as u32 - 1) + 1;
        let strand_count = follow.strand_count() as u32;
        let total = strand_count as u64 * vertices_per_strand as u64;
        // The ribbons index edges as 2 * vertex + side in 32 bits (u32::MAX restarts).
        if total * 2 >= u32::MAX as u64 {
            return Err(RenderError::Invalid(format!(
                "{strand_count} follow strands x {vertices_per_strand} vertices do not fit 32-bit \
                 indices; use fewer --strands or --segments"
            )));
        }
        let buffers = GuideBuffers::new(ctx, guides, &follow, params, points)?;
        let span = PatchSpan::per_guide_segment(spp);
        let uniforms = HairUniforms::new(guides, params, span, &params.lod, FollowKind::Groom);
        // The set's patch table is unused by these techniques; a single zero entry binds it.
        let hair = HairBindings::new(ctx, &buffers, &uniforms, &[[0; 4]])?;
        let owners: Vec<u32> = (0..follow.strand_count())
            .map(|i| follow.owner(i) as u32)
            .collect();
        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
        let strand_guides =
            Buffer::with_data(ctx, "strand guides", bytemuck::cast_slice(&owners), storage)?;
        let location = if readable {
            MemoryLocation::GpuToCpu
        } else {
            MemoryLocation::GpuOnly
        };
        // Written as storage buffers, read as storage buffers or texel views (set 2's).
        let viewed = storage | vk::BufferUsageFlags::UNIFORM_TEXEL_BUFFER;
        let vertices = Buffer::new(
            ctx,
            "generated strand vertices",
            total * std::mem::size_of::<Vec4>() as u64,
            viewed,
            location,
        )?;
        // packSnorm4x8 unit tangents, one per vertex.
        let tangents = Buffer::new(
            ctx,
            "generated strand tangents",
            total * 4,
            viewed,
            MemoryLocation::GpuOnly,
        )?;
        // Half-float RGB + 1 per vertex; a placeholder when the draws shade per fragment.
        let lit_bytes = if shade_with.is_some() { total * 8 } else { 0 };
        let lit = Buffer::new(
            ctx,
            "lit strand colors",
            lit_bytes,
            viewed,
            MemoryLocation::GpuOnly,
        )?;
        let stages = vk::ShaderStageFlags::COMPUTE | vk::ShaderStageFlags::VERTEX;
        // Binding order of `glsl/compute_strands/vertices.glsl`.
        let mut bindings: Vec<Binding> = [&strand_guides, &vertices, &lit, &tangents]
            .into_iter()
            .zip(0..)
            .map(|(buffer, binding)| Binding {
                binding,
                stages,
                resource: BindingResource::StorageBuffer(buffer),
            })
            .collect();
        // Each view covers its whole buffer unless the device's maxTexelBufferElements is
        // smaller; then the readers use the storage buffers (`SPEC_STRAND_TEXELS`).
        let views = [
            BufferView::whole(ctx, &vertices, vk::Format::R32G32B32A32_SFLOAT, 16)?,
            BufferView::whole(ctx, &tangents, vk::Format::R32_UINT, 4)?,
            BufferView::whole(ctx, &lit, vk::Format::R32G32_UINT, 8)?,
        ];
        let texel_reads = views.iter().all(BufferView::covers_buffer);
        bindings.extend(views.iter().zip(4..).map(|(v, binding)| Binding {
            binding,
            stages,
            resource: BindingResource::UniformTexelBuffer(v),
        }));
        let set = DescriptorSet::new(ctx, &bindings)?;
        let strand_texels = (15, texel_reads as u32);
        // The shader uses sets 1 and 2; slot 0 of its layout (the frame's set elsewhere) is
        // never bound, so any layout fills it.
        let pipeline = Pipeline::compute_specialized(
            ctx,
            shaders::COMPUTE_STRANDS_STRANDS_COMP,
            &[&hair.set, &hair.set, &set],
            std::mem::size_of::<StrandLayout>() as u32,
            &[hair.texel_constant()],
        )?;
        let push = std::mem::size_of::<StrandLayout>() as u32;
        let shade = shade_with
            .map(|(frame, constants)| {
                let constants: Vec<_> = constants
                    .iter()
                    .copied()
                    .chain([hair.texel_constant(), strand_texels])
                    .collect();
                Pipeline::compute_specialized(
                    ctx,
                    shaders::COMPUTE_STRANDS_SHADE_COMP,
                    &[frame, &hair.set, &set],
                    push,
                    &constants,
                )
            })
            .transpose()?;
        Ok(GeneratedStrands {
            pipeline,
            shade,
            hair,
            set,
            _views: views,
            texel_reads,
            guides: buffers,
            _strand_guides: strand_guides,
            vertices,
            _lit: lit,
            _tangents: tangents,
            strand_count,
            vertices_per_strand,
            groom_strands: input,
        })
    }

    /// The detail `params` asks of these strands (a sparser draw's): its strand count and
    /// segments per strand.
    pub fn detail(&self, params: &StrandSettings) -> Detail {
        let wanted = params.strand_count(self.groom_strands).max(1) as f64;
        let segments = self.vertices_per_strand.saturating_sub(1).max(1) as f64;
        Detail {
            strand_step: (self.strand_count as f64 / wanted).round().max(1.0) as u32,
            vertex_step: (segments / params.segments.max(1) as f64).round().max(1.0) as u32,
        }
    }

    /// The specialization constants of a pipeline that reads these strands (`SPEC_HAIR_TEXELS`
    /// and `SPEC_STRAND_TEXELS`): through the texel views where they cover the buffers.
    pub fn texel_constants(&self) -> [(u32, u32); 2] {
        [self.hair.texel_constant(), (15, self.texel_reads as u32)]
    }

    /// Push constants of a draw (or a dispatch) at `width_scale`, reading lit colors or not.
    pub fn layout(&self, width_scale: f32, lit: bool) -> StrandLayout {
        StrandLayout {
            strand_count: self.strand_count,
            vertices_per_strand: self.vertices_per_strand,
            width_scale,
            lit: lit as u32,
        }
    }

    /// The guide control points the generation reads.
    pub fn points(&self) -> &GuidePoints {
        &self.guides.points
    }

    /// Whether the strands are shaded per vertex.
    pub fn lit(&self) -> bool {
        self.shade.is_some()
    }

    /// Vertices generated per frame.
    pub fn vertex_count(&self) -> u64 {
        self.strand_count as u64 * self.vertices_per_strand as u64
    }

    /// `invocations` invocations, in rows of at most [`MAX_GROUPS_X`] workgroups. Outside
    /// rendering; the barriers order it after the previous users of what it writes and before
    /// the next readers.
    fn dispatch(
        &self,
        cmd: &Cmd,
        pipeline: &Pipeline,
        frame: Option<&DescriptorSet>,
        invocations: u64,
    ) {
        let (x, y) = dispatch_grid(invocations);
        cmd.buffer_writes_barrier();
        cmd.bind_pipeline(pipeline);
        if let Some(frame) = frame {
            cmd.bind_descriptor_set(pipeline, 0, frame);
        }
        cmd.bind_descriptor_set(pipeline, 1, &self.hair.set);
        cmd.bind_descriptor_set(pipeline, 2, &self.set);
        cmd.push_constants(pipeline, bytemuck::bytes_of(&self.layout(1.0, false)));
        cmd.dispatch(x, y, 1);
        cmd.buffer_writes_barrier();
    }

    /// Evaluates every follow-strand vertex (before any pass draws them), one invocation per
    /// strand.
    pub fn record(&self, cmd: &Cmd) {
        // Set 0 is unused by the generation; the hair set filled its layout slot.
        self.dispatch(cmd, &self.pipeline, None, self.strand_count as u64);
    }

    /// Shades every vertex under this frame's light and shadows (after the light's pass,
    /// before the main pass); nothing when the draws shade per fragment.
    pub fn shade(&self, cmd: &Cmd, frame: &DescriptorSet) {
        if let Some(shade) = &self.shade {
            self.dispatch(cmd, shade, Some(frame), self.vertex_count());
        }
    }

    /// The generated vertices (xyz position, w fiber diameter), strand-major. Needs `readable`
    /// and a finished [`GeneratedStrands::record`].
    pub fn read_vertices(&self) -> Result<Vec<Vec4>> {
        let bytes = self.vertices.read()?;
        let n = self.vertex_count() as usize;
        Ok(bytemuck::pod_collect_to_vec::<u8, Vec4>(&bytes)[..n].to_vec())
    }
}

/// Which strands and vertices a draw of the generated buffer takes: every `strand_step`-th
/// strand and every `vertex_step`-th vertex (the tip always), the light's lower detail.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Detail {
    pub strand_step: u32,
    pub vertex_step: u32,
}

impl Detail {
    pub const FULL: Detail = Detail {
        strand_step: 1,
        vertex_step: 1,
    };
}

/// The restart index between strips.
pub const RESTART: u32 = u32::MAX;

/// Strip indices over `strands` strands of `per_strand` vertices at `detail`, each strand one
/// strip of `edges` indices a vertex (1: a line strip; 2: a ribbon's left and right edges as a
/// triangle strip), strips separated by [`RESTART`].
pub fn strip_indices(strands: u32, per_strand: u32, detail: Detail, edges: u32) -> Vec<u32> {
    let mut ks: Vec<u32> = (0..per_strand)
        .step_by(detail.vertex_step as usize)
        .collect();
    if ks.last() != Some(&(per_strand - 1)) {
        ks.push(per_strand - 1);
    }
    let drawn = strands.div_ceil(detail.strand_step) as usize;
    let mut out = Vec::with_capacity(drawn * (ks.len() * edges as usize + 1));
    for s in (0..strands).step_by(detail.strand_step as usize) {
        for &k in &ks {
            let v = s * per_strand + k;
            out.extend((0..edges).map(|e| v * edges + e));
        }
        out.push(RESTART);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strand_layout_matches_glsl() {
        assert_eq!(std::mem::size_of::<StrandLayout>(), 16);
    }

    #[test]
    fn strips_cover_each_strand_root_to_tip() {
        assert_eq!(
            strip_indices(2, 3, Detail::FULL, 1),
            vec![0, 1, 2, RESTART, 3, 4, 5, RESTART]
        );
        assert_eq!(
            strip_indices(1, 3, Detail::FULL, 2),
            vec![0, 1, 2, 3, 4, 5, RESTART]
        );
        // Every other strand, every third vertex, the tip kept.
        let d = Detail {
            strand_step: 2,
            vertex_step: 3,
        };
        assert_eq!(
            strip_indices(3, 5, d, 1),
            vec![0, 3, 4, RESTART, 10, 13, 14, RESTART]
        );
    }
}
