//! The `raster` technique's words and rasterizer, shared by its main pass (`main_pass`) and its
//! light's pass (`light_pass`): the follow strands generated this frame
//! (`compute_strands::strands`) rasterized in compute as one-pixel lines (`glsl/raster/rasterize.glsl`),
//! each covered pixel taking an atomic minimum of its word.
//! - Main pass: 64-bit words, the window depth in the high half and in the low half the
//!   nearest strand point ([`param_bits`]), plus the covered-pixel list the shading reads.
//! - Light's pass: 32-bit words of depth only, at the light's detail.
//!
//! Why: on a CPU driver, fixed-function lines go through one thread's draw module, while a
//! compute dispatch spreads over every core. The main pass needs `shaderBufferInt64Atomics`.

use crate::gpu::{
    shaders, vk, Binding, BindingResource, Buffer, BufferView, Cmd, Context, DescriptorSet,
    GpuError, MemoryLocation, Pipeline, Result,
};
use crate::render::compute_strands::strands::{dispatch_grid, Detail, GeneratedStrands};
use bytemuck::{Pod, Zeroable};
use std::sync::Arc;

/// Mirrors `RasterLayout` in `glsl/raster/layout.glsl` (push constants).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct RasterLayout {
    pub strand_count: u32,
    pub vertices_per_strand: u32,
    /// Every `strand_step`-th strand and `vertex_step`-th vertex (and the tip) are drawn.
    pub strand_step: u32,
    pub vertex_step: u32,
    /// Main pass: bits of a word's low half holding the position along the segment, below the
    /// segment's first vertex index ([`param_bits`]).
    pub param_bits: u32,
}

/// The bits left for the position along a segment in a main-pass word's low 32 bits, once the
/// index of any segment's first vertex (at most `vertex_count - 2`) fits above them, at most
/// 16 (1/65536 of a segment): 13 bits (1/8192) for the thesis scene's 387,500 vertices. None
/// when fewer than 4 would be left (over 2^28 vertices, 4 GiB of generated positions).
pub fn param_bits(vertex_count: u64) -> Option<u32> {
    let last_first = vertex_count.saturating_sub(2);
    let index_bits = 64 - last_first.leading_zeros();
    let bits = 32u32.checked_sub(index_bits)?.min(16);
    (bits >= 4).then_some(bits)
}

/// Bytes of the main pass's covered count (`CoveredCount` in `glsl/raster/points.glsl`),
/// 12 u32: the count, the shading's dispatch, a rectangle holding every covered pixel (its min
/// and max corners, `uvec2` each), which the rasterizer gathers and the collection and the
/// resolve cover, and the collection's dispatch over it (at [`COLLECT_GROUPS_OFFSET`]).
pub(crate) const COVERED_COUNT_BYTES: u64 = 48;
pub(crate) const COLLECT_GROUPS_OFFSET: u64 = 32;

/// What the words hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Words {
    /// 64 bits: depth and the nearest strand point, which the shading replaces with its color
    /// (main pass).
    DepthColor,
    /// 32 bits: depth (the light's hair depth map).
    Depth,
}

impl Words {
    fn bytes(self) -> u64 {
        match self {
            Words::DepthColor => 8,
            Words::Depth => 4,
        }
    }

    /// The fill of an empty word (as 32-bit words): all ones, or the far plane's 1.0.
    fn empty(self) -> u32 {
        match self {
            Words::DepthColor => u32::MAX,
            Words::Depth => 1.0f32.to_bits(),
        }
    }
}

/// The covered pixels' list and count of the main pass (`glsl/raster/points.glsl`).
pub(crate) struct CoveredPixels {
    pub(crate) list: Buffer,
    /// The count, the shading's `VkDispatchIndirectCommand` and a rectangle holding the
    /// covered pixels ([`COVERED_COUNT_BYTES`]).
    pub(crate) count: Buffer,
}

/// The per-pixel words and the sets that bind them.
pub(crate) struct Visibility {
    /// Main pass only.
    pub(crate) covered: Option<CoveredPixels>,
    /// The words read as texels (the rasterizer's test before each atomic, the collection,
    /// the shading, the resolve); dropped before the buffer.
    _view: BufferView,
    /// Whether the view covers every word (`TEXEL_READS` in `glsl/raster/words.glsl`;
    /// else the readers read the storage buffer).
    pub(crate) texel_reads: bool,
    pub(crate) buffer: Buffer,
    /// Set 3 of every raster pipeline: the words, their texel view and (main pass) the
    /// covered-pixel list and count.
    pub(crate) set: DescriptorSet,
    pub(crate) pixels: u64,
}

impl Visibility {
    pub(crate) fn new(ctx: &Context, pixels: u64, words: Words) -> Result<Visibility> {
        let buffer = Buffer::new(
            ctx,
            "raster words",
            pixels.max(1) * words.bytes(),
            vk::BufferUsageFlags::STORAGE_BUFFER
                | vk::BufferUsageFlags::TRANSFER_DST
                | vk::BufferUsageFlags::TRANSFER_SRC
                | vk::BufferUsageFlags::UNIFORM_TEXEL_BUFFER,
            MemoryLocation::GpuOnly,
        )?;
        let format = match words {
            Words::DepthColor => vk::Format::R32G32_UINT,
            Words::Depth => vk::Format::R32_UINT,
        };
        let view = BufferView::whole(ctx, &buffer, format, words.bytes())?;
        let texel_reads = view.covers_buffer();
        let covered = match words {
            Words::DepthColor => Some(CoveredPixels {
                list: Buffer::new(
                    ctx,
                    "raster covered pixels",
                    pixels.max(1) * 4,
                    vk::BufferUsageFlags::STORAGE_BUFFER,
                    MemoryLocation::GpuOnly,
                )?,
                count: Buffer::new(
                    ctx,
                    "raster covered count",
                    COVERED_COUNT_BYTES,
                    vk::BufferUsageFlags::STORAGE_BUFFER
                        | vk::BufferUsageFlags::INDIRECT_BUFFER
                        | vk::BufferUsageFlags::TRANSFER_DST,
                    MemoryLocation::GpuOnly,
                )?,
            }),
            Words::Depth => None,
        };
        // Compute: the rasterizer, the collection and the shading; vertex and fragment: the
        // resolve (its vertices read the covered rectangle).
        let stages = vk::ShaderStageFlags::COMPUTE
            | vk::ShaderStageFlags::VERTEX
            | vk::ShaderStageFlags::FRAGMENT;
        let mut bindings = vec![
            Binding {
                binding: 0,
                stages,
                resource: BindingResource::StorageBuffer(&buffer),
            },
            Binding {
                binding: 1,
                stages,
                resource: BindingResource::UniformTexelBuffer(&view),
            },
        ];
        if let Some(c) = &covered {
            bindings.extend([(2, &c.list), (3, &c.count)].map(|(binding, b)| Binding {
                binding,
                stages,
                resource: BindingResource::StorageBuffer(b),
            }));
        }
        let set = DescriptorSet::new(ctx, &bindings)?;
        Ok(Visibility {
            covered,
            _view: view,
            texel_reads,
            buffer,
            set,
            pixels,
        })
    }
}

/// What both passes share: the rasterizer, its words and the strands at a detail.
pub(crate) struct StrandRaster {
    pub(crate) raster: Pipeline,
    /// [`RasterLayout::param_bits`] (0 for depth words).
    pub(crate) param_bits: u32,
    pub(crate) words: Words,
    pub(crate) visibility: Visibility,
    pub(crate) detail: Detail,
    pub(crate) strands: Arc<GeneratedStrands>,
}

impl StrandRaster {
    pub(crate) fn new(
        ctx: &Context,
        frame_set: &DescriptorSet,
        strands: Arc<GeneratedStrands>,
        detail: Detail,
        pixels: u64,
        words: Words,
    ) -> Result<StrandRaster> {
        let visibility = Visibility::new(ctx, pixels, words)?;
        let param_bits = match words {
            Words::DepthColor => param_bits(strands.vertex_count()).ok_or_else(|| {
                GpuError::Invalid(format!(
                    "{} strand vertices are more than the raster technique's words can name",
                    strands.vertex_count()
                ))
            })?,
            Words::Depth => 0,
        };
        let sets = [frame_set, &strands.hair.set, &strands.set, &visibility.set];
        let code = match words {
            Words::DepthColor => shaders::RASTER_RASTERIZE_COMP,
            Words::Depth => shaders::RASTER_RASTERIZE_DEPTH_COMP,
        };
        let size = std::mem::size_of::<RasterLayout>() as u32;
        let [hair_texels, strand_texels] = strands.texel_constants();
        let constants = [
            (0, visibility.texel_reads as u32),
            hair_texels,
            strand_texels,
        ];
        let raster = Pipeline::compute_specialized(ctx, code, &sets, size, &constants)?;
        Ok(StrandRaster {
            raster,
            param_bits,
            words,
            visibility,
            detail,
            strands,
        })
    }

    /// The push constants of the rasterizer and the resolve.
    pub(crate) fn layout(&self) -> RasterLayout {
        RasterLayout {
            strand_count: self.strands.strand_count,
            vertices_per_strand: self.strands.vertices_per_strand,
            strand_step: self.detail.strand_step.max(1),
            vertex_step: self.detail.vertex_step.max(1),
            param_bits: self.param_bits,
        }
    }

    /// Outside rendering: empties the words (after the previous frame's reads of them) and
    /// rasterizes every drawn segment into them, visible to the compute shader's `readers`.
    pub(crate) fn dispatch(&self, cmd: &Cmd, frame_set: &DescriptorSet, readers: (Stage, Access)) {
        use vk::{AccessFlags2 as A, PipelineStageFlags2 as S};
        let storage = A::SHADER_STORAGE_READ | A::SHADER_STORAGE_WRITE;
        cmd.memory_barrier(
            (
                S::FRAGMENT_SHADER | S::ALL_TRANSFER,
                A::SHADER_STORAGE_READ | A::SHADER_SAMPLED_READ | A::TRANSFER_READ,
            ),
            (S::ALL_TRANSFER, A::TRANSFER_WRITE),
        );
        let words = &self.visibility.buffer;
        cmd.fill_buffer(words, 0, words.size(), self.words.empty());
        // The rasterizer reads the words through the storage buffer and the texel view (and,
        // in the main pass, the covered rectangle filled before).
        cmd.memory_barrier(
            (S::ALL_TRANSFER, A::TRANSFER_WRITE),
            (S::COMPUTE_SHADER, storage | A::SHADER_SAMPLED_READ),
        );
        let s = &self.strands;
        let layout = self.layout();
        // One invocation per drawn strand.
        let drawn = (s.strand_count as u64).div_ceil(layout.strand_step as u64);
        let (x, y) = dispatch_grid(drawn);
        cmd.bind_pipeline(&self.raster);
        cmd.bind_descriptor_set(&self.raster, 0, frame_set);
        cmd.bind_descriptor_set(&self.raster, 1, &s.hair.set);
        cmd.bind_descriptor_set(&self.raster, 2, &s.set);
        cmd.bind_descriptor_set(&self.raster, 3, &self.visibility.set);
        cmd.push_constants(&self.raster, bytemuck::bytes_of(&layout));
        cmd.dispatch(x, y, 1);
        cmd.memory_barrier((S::COMPUTE_SHADER, storage), readers);
    }
}

pub(crate) type Stage = vk::PipelineStageFlags2;
pub(crate) type Access = vk::AccessFlags2;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn raster_layout_matches_glsl() {
        assert_eq!(std::mem::size_of::<RasterLayout>(), 20);
    }

    #[test]
    fn param_bits_leave_room_for_every_segment() {
        // 12,500 strands x 31 vertices: the last segment starts at 387,498 < 2^19.
        assert_eq!(param_bits(387_500), Some(13));
        assert_eq!(param_bits(2), Some(16));
        assert_eq!(param_bits(1 << 20), Some(12));
        assert_eq!(param_bits((1 << 20) + 2), Some(11));
        assert_eq!(param_bits(1 << 29), None);
        for n in [3u64, 17, 1000, 387_500, 1_700_000] {
            let bits = param_bits(n).unwrap();
            assert!((n - 2) << bits < 1 << 32, "{n}: {bits}");
        }
    }
}
