//! The `raster` technique's main pass: the strands rasterized into 64-bit words (`words`:
//! window depth and the nearest strand point per pixel), the covered pixels listed and each
//! point shaded once per pixel in compute (`glsl/raster/collect.comp`, `shade.comp`), and a draw
//! over a rectangle holding the covered pixels in the main pass (`glsl/raster/resolve.vert`,
//! `resolve.frag`) that writes them with their depth, depth tested against the head.

use crate::gpu::{
    shaders, vk, BlendMode, Cmd, Context, GraphicsPipelineDesc, Pipeline, Result, ShaderStage,
};
use crate::render::compute_strands::strands::{Detail, GeneratedStrands};
use crate::render::frame::Frame;
use crate::render::hair_technique::PassTarget;
use crate::render::raster::words::{
    RasterLayout, StrandRaster, Visibility, Words, COLLECT_GROUPS_OFFSET,
};
use std::sync::Arc;

/// The main pass: the strands' nearest point per pixel, shaded and resolved over the head.
pub struct RasterPass {
    core: StrandRaster,
    /// Lists the covered pixels (`glsl/raster/collect.comp`), over the workgroups that
    /// `collect_groups` counts (`glsl/raster/collect_groups.comp`).
    collect: Pipeline,
    collect_groups: Pipeline,
    /// Shades each listed pixel's point (`glsl/raster/shade.comp`).
    shade: Pipeline,
    resolve: Pipeline,
}

impl RasterPass {
    /// Rasterizes `strands` for frames of up to `width` x `height`, shading per pixel.
    pub fn new(
        ctx: &Context,
        target: PassTarget,
        strands: Arc<GeneratedStrands>,
        width: u32,
        height: u32,
    ) -> Result<RasterPass> {
        let pixels = width as u64 * height as u64;
        let core = StrandRaster::new(
            ctx,
            target.frame_set,
            strands,
            Detail::FULL,
            pixels,
            Words::DepthColor,
        )?;
        let s = &core.strands;
        let (formats, frame_set) = (target.formats, target.frame_set);
        let sets = [frame_set, &s.hair.set, &s.set, &core.visibility.set];
        // The collection, the shading and the resolve read the words as texels where the view
        // covers them (`TEXEL_READS`, constant 0).
        let texel_reads = [(0, core.visibility.texel_reads as u32)];
        let collect = Pipeline::compute_specialized(
            ctx,
            shaders::RASTER_COLLECT_COMP,
            &sets,
            0,
            &texel_reads,
        )?;
        let collect_groups = Pipeline::compute(ctx, shaders::RASTER_COLLECT_GROUPS_COMP, &sets, 0)?;
        // The shading's constants, the strands' texel reads and the words'.
        let [hair_texels, strand_texels] = s.texel_constants();
        let constants =
            formats.shading_constants_with(&[hair_texels, strand_texels, texel_reads[0]]);
        let shade = Pipeline::compute_specialized(
            ctx,
            shaders::RASTER_SHADE_COMP,
            &sets,
            std::mem::size_of::<RasterLayout>() as u32,
            &constants,
        )?;
        let stages = [
            (ShaderStage::Vertex, shaders::RASTER_RESOLVE_VERT),
            (ShaderStage::Fragment, shaders::RASTER_RESOLVE_FRAG),
        ];
        let mut desc = GraphicsPipelineDesc::new("raster resolve", &stages);
        formats.configure(&mut desc, BlendMode::Alpha);
        // Sets 0 and 3 (sets 1 and 2 fill the layout's slots; the resolve reads neither).
        desc.sets = &sets;
        desc.specialization = &texel_reads;
        let resolve = Pipeline::graphics(ctx, &desc)?;
        Ok(RasterPass {
            core,
            collect,
            collect_groups,
            shade,
            resolve,
        })
    }

    /// The generated strands this pass rasterizes (shared with the light's passes).
    pub fn strands(&self) -> &Arc<GeneratedStrands> {
        &self.core.strands
    }

    /// Makes the words cover frames of `width` x `height` (nothing when they already do). The
    /// GPU must be done with the previous frames.
    pub fn fit(&mut self, ctx: &Context, width: u32, height: u32) -> Result<()> {
        let pixels = width as u64 * height as u64;
        if pixels > self.core.visibility.pixels {
            self.core.visibility = Visibility::new(ctx, pixels, self.core.words)?;
        }
        Ok(())
    }

    /// The half outside rendering, after the light's passes: the words for this frame's
    /// resolve.
    pub fn rasterize(&self, cmd: &Cmd, frame: &Frame) {
        use vk::{AccessFlags2 as A, PipelineStageFlags2 as S};
        let storage = A::SHADER_STORAGE_READ | A::SHADER_STORAGE_WRITE;
        let v = &self.core.visibility;
        let covered = v
            .covered
            .as_ref()
            .expect("the main pass lists covered pixels");
        // The count restarts at 0 with a (0, 1, 1) dispatch and an empty rectangle (~0, ~0,
        // 0, 0), after the previous frame's shading and resolve read them; the barrier before
        // the rasterizer orders the fill before it and the collection.
        cmd.memory_barrier(
            (
                S::COMPUTE_SHADER | S::DRAW_INDIRECT | S::VERTEX_SHADER,
                storage | A::INDIRECT_COMMAND_READ,
            ),
            (S::ALL_TRANSFER, A::TRANSFER_WRITE),
        );
        cmd.fill_buffer(&covered.count, 0, 8, 0);
        cmd.fill_buffer(&covered.count, 8, 8, 1);
        cmd.fill_buffer(&covered.count, 16, 8, u32::MAX);
        cmd.fill_buffer(&covered.count, 24, 8, 0);
        self.core.dispatch(
            cmd,
            frame.set,
            (S::COMPUTE_SHADER, storage | A::SHADER_SAMPLED_READ),
        );

        // The collection covers the rectangle the rasterizer gathered: its workgroups first.
        self.bind(cmd, &self.collect_groups, frame);
        cmd.dispatch(1, 1, 1);
        cmd.memory_barrier(
            (S::COMPUTE_SHADER, A::SHADER_STORAGE_WRITE),
            (
                S::COMPUTE_SHADER | S::DRAW_INDIRECT,
                A::SHADER_STORAGE_READ | A::INDIRECT_COMMAND_READ,
            ),
        );
        self.bind(cmd, &self.collect, frame);
        cmd.dispatch_indirect(&covered.count, COLLECT_GROUPS_OFFSET);
        cmd.memory_barrier(
            (S::COMPUTE_SHADER, A::SHADER_STORAGE_WRITE),
            (
                S::COMPUTE_SHADER | S::DRAW_INDIRECT,
                storage | A::INDIRECT_COMMAND_READ,
            ),
        );
        self.bind(cmd, &self.shade, frame);
        cmd.push_constants(&self.shade, bytemuck::bytes_of(&self.core.layout()));
        cmd.dispatch_indirect(&covered.count, 4);
        // The resolve's vertices read the rectangle, its fragments the words.
        cmd.memory_barrier(
            (S::COMPUTE_SHADER, A::SHADER_STORAGE_WRITE),
            (
                S::VERTEX_SHADER | S::FRAGMENT_SHADER,
                A::SHADER_STORAGE_READ | A::SHADER_SAMPLED_READ,
            ),
        );
    }

    /// Binds `pipeline` (one of the compute passes over the words) with its four sets.
    fn bind(&self, cmd: &Cmd, pipeline: &Pipeline, frame: &Frame) {
        let s = &self.core.strands;
        cmd.bind_pipeline(pipeline);
        cmd.bind_descriptor_set(pipeline, 0, frame.set);
        cmd.bind_descriptor_set(pipeline, 1, &s.hair.set);
        cmd.bind_descriptor_set(pipeline, 2, &s.set);
        cmd.bind_descriptor_set(pipeline, 3, &self.core.visibility.set);
    }

    /// In the main pass, after the head: the rasterized hair, depth tested.
    pub fn record(&self, cmd: &Cmd, frame: &Frame) {
        cmd.bind_pipeline(&self.resolve);
        cmd.bind_descriptor_set(&self.resolve, 0, frame.set);
        cmd.bind_descriptor_set(&self.resolve, 3, &self.core.visibility.set);
        // Two triangles over the covered rectangle (`glsl/raster/resolve.vert`).
        cmd.draw(6, 1, 0, 0);
    }
}
