//! The `raster` technique (issue 13): the follow strands generated and shaded per vertex this
//! frame (`generate_pass`) rasterized in compute as one-pixel lines. Each segment's pixels take
//! an atomic minimum of a 64-bit word per pixel (window depth in the high half, the color in
//! the low half; `glsl/hair/raster.comp`), so the nearest strand's color survives; a
//! fullscreen draw in the main pass (`glsl/hair/raster_resolve.frag`) writes those pixels with
//! their depth, depth tested against the head. The light's passes draw the same strands as
//! hardware lines (`generated_pass`).
//!
//! Why: on a CPU driver, fixed-function lines go through one thread's draw module, while a
//! compute dispatch spreads over every core. Needs `shaderBufferInt64Atomics`.

use super::generate_pass::GeneratedStrands;
use super::renderer::Frame;
use super::targets::TargetFormats;
use crate::gpu::{
    shaders, vk, Binding, BindingResource, BlendMode, Buffer, Cmd, Context, DescriptorSet,
    GraphicsPipelineDesc, MemoryLocation, Pipeline, Result, ShaderStage,
};
use std::sync::Arc;

/// Invocations per workgroup of `glsl/hair/raster.comp` (one per strand).
const WORKGROUP: u64 = 64;
/// The guaranteed minimum of `maxComputeWorkGroupCount[0]`; wider dispatches wrap into y.
const MAX_GROUPS_X: u64 = 65_535;
/// Bytes of a pixel's word.
const WORD_BYTES: u64 = 8;

/// The per-pixel words and the sets that bind them.
struct Visibility {
    buffer: Buffer,
    /// Set 3 of the rasterizer.
    raster_set: DescriptorSet,
    /// Set 1 of the resolve.
    resolve_set: DescriptorSet,
    pixels: u64,
}

impl Visibility {
    fn new(ctx: &Context, pixels: u64) -> Result<Visibility> {
        let buffer = Buffer::new(
            ctx,
            "raster visibility",
            pixels.max(1) * WORD_BYTES,
            vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::TRANSFER_DST,
            MemoryLocation::GpuOnly,
        )?;
        let set = |stages| {
            DescriptorSet::new(
                ctx,
                &[Binding {
                    binding: 0,
                    stages,
                    resource: BindingResource::StorageBuffer(&buffer),
                }],
            )
        };
        let raster_set = set(vk::ShaderStageFlags::COMPUTE)?;
        let resolve_set = set(vk::ShaderStageFlags::FRAGMENT)?;
        Ok(Visibility {
            buffer,
            raster_set,
            resolve_set,
            pixels,
        })
    }
}

pub struct RasterPass {
    raster: Pipeline,
    resolve: Pipeline,
    visibility: Visibility,
    strands: Arc<GeneratedStrands>,
}

impl RasterPass {
    /// Rasterizes `strands` (shaded per vertex) for frames of up to `width` x `height`.
    pub fn new(
        ctx: &Context,
        formats: &TargetFormats,
        frame_set: &DescriptorSet,
        strands: Arc<GeneratedStrands>,
        width: u32,
        height: u32,
    ) -> Result<RasterPass> {
        let visibility = Visibility::new(ctx, width as u64 * height as u64)?;
        let sets = [
            frame_set,
            &strands.hair.set,
            &strands.set,
            &visibility.raster_set,
        ];
        let layout_size = std::mem::size_of::<super::generate_pass::StrandLayout>() as u32;
        let raster = Pipeline::compute(ctx, shaders::HAIR_RASTER_COMP, &sets, layout_size)?;
        let stages = [
            (ShaderStage::Vertex, shaders::SHADOW_FULLSCREEN_VERT),
            (ShaderStage::Fragment, shaders::HAIR_RASTER_RESOLVE_FRAG),
        ];
        let mut desc = GraphicsPipelineDesc::new("raster resolve", &stages);
        formats.configure(&mut desc, BlendMode::Alpha);
        let resolve_sets = [frame_set, &visibility.resolve_set];
        desc.sets = &resolve_sets;
        let resolve = Pipeline::graphics(ctx, &desc)?;
        Ok(RasterPass {
            raster,
            resolve,
            visibility,
            strands,
        })
    }

    /// The generated strands this pass rasterizes (shared with the light's passes).
    pub fn strands(&self) -> &Arc<GeneratedStrands> {
        &self.strands
    }

    /// Makes the words cover frames of `width` x `height` (nothing when they already do). The
    /// GPU must be done with the previous frames.
    pub fn fit(&mut self, ctx: &Context, width: u32, height: u32) -> Result<()> {
        let pixels = width as u64 * height as u64;
        if pixels > self.visibility.pixels {
            self.visibility = Visibility::new(ctx, pixels)?;
        }
        Ok(())
    }

    /// Outside rendering, after the per-vertex shading: empties the words (after the previous
    /// frame's resolve read them) and rasterizes every segment into them, visible to this
    /// frame's resolve.
    pub fn rasterize(&self, cmd: &Cmd, frame: &Frame) {
        use vk::{AccessFlags2 as A, PipelineStageFlags2 as S};
        let storage = A::SHADER_STORAGE_READ | A::SHADER_STORAGE_WRITE;
        cmd.memory_barrier(
            (S::FRAGMENT_SHADER, A::SHADER_STORAGE_READ),
            (S::ALL_TRANSFER, A::TRANSFER_WRITE),
        );
        let words = &self.visibility.buffer;
        cmd.fill_buffer(words, 0, words.size(), u32::MAX);
        cmd.memory_barrier(
            (S::ALL_TRANSFER, A::TRANSFER_WRITE),
            (S::COMPUTE_SHADER, storage),
        );
        let s = &self.strands;
        let groups = (s.strand_count as u64).div_ceil(WORKGROUP).max(1);
        let (x, y) = if groups <= MAX_GROUPS_X {
            (groups, 1)
        } else {
            (MAX_GROUPS_X, groups.div_ceil(MAX_GROUPS_X))
        };
        cmd.bind_pipeline(&self.raster);
        cmd.bind_descriptor_set(&self.raster, 0, frame.set);
        cmd.bind_descriptor_set(&self.raster, 1, &s.hair.set);
        cmd.bind_descriptor_set(&self.raster, 2, &s.set);
        cmd.bind_descriptor_set(&self.raster, 3, &self.visibility.raster_set);
        cmd.push_constants(&self.raster, bytemuck::bytes_of(&s.layout(1.0, s.lit())));
        cmd.dispatch(x as u32, y as u32, 1);
        cmd.memory_barrier(
            (S::COMPUTE_SHADER, storage),
            (S::FRAGMENT_SHADER, A::SHADER_STORAGE_READ),
        );
    }

    /// In the main pass, after the head: the rasterized hair, depth tested.
    pub fn record(&self, cmd: &Cmd, frame: &Frame) {
        cmd.bind_pipeline(&self.resolve);
        cmd.bind_descriptor_set(&self.resolve, 0, frame.set);
        cmd.bind_descriptor_set(&self.resolve, 1, &self.visibility.resolve_set);
        cmd.draw(3, 1, 0, 0);
    }
}
