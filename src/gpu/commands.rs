//! Command recording with safe methods (submission and readback are in `submit.rs`).

use super::context::Device;
use super::descriptors::DescriptorSet;
use super::error::GpuError;
use super::memory::{aspect_of, Buffer, Image};
use super::pipeline::Pipeline;
use super::present::SwapchainImage;
use super::query::QueryPool;
use ash::vk;
use std::cell::{Cell, RefCell};

/// How an image is about to be used; a transition between two uses is one barrier.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ImageUse {
    /// Not used yet, or contents not needed: UNDEFINED layout, nothing to wait for.
    Undefined,
    /// Rendered to as a color attachment (blending reads it too).
    ColorAttachment,
    /// Depth-tested and written as the depth attachment.
    DepthAttachment,
    /// Sampled in fragment or compute shaders.
    ShaderRead,
    /// The source of a copy or blit.
    TransferSrc,
    /// The destination of a copy, blit or clear.
    TransferDst,
    /// Handed to the presentation engine (swapchain images only).
    Present,
    /// Read and written (atomics included) as a storage image by fragment shaders, GENERAL
    /// layout.
    Storage,
}

impl ImageUse {
    fn sync(self) -> (vk::ImageLayout, vk::PipelineStageFlags2, vk::AccessFlags2) {
        use vk::{AccessFlags2 as A, ImageLayout as L, PipelineStageFlags2 as S};
        match self {
            ImageUse::Undefined => (L::UNDEFINED, S::TOP_OF_PIPE, A::NONE),
            ImageUse::ColorAttachment => (
                L::COLOR_ATTACHMENT_OPTIMAL,
                S::COLOR_ATTACHMENT_OUTPUT,
                A::COLOR_ATTACHMENT_READ | A::COLOR_ATTACHMENT_WRITE,
            ),
            // DEPTH_STENCIL rather than DEPTH_ATTACHMENT_OPTIMAL: the same for a depth-only
            // format, and it needs neither Vulkan 1.2 nor separateDepthStencilLayouts.
            ImageUse::DepthAttachment => (
                L::DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
                S::EARLY_FRAGMENT_TESTS | S::LATE_FRAGMENT_TESTS,
                A::DEPTH_STENCIL_ATTACHMENT_READ | A::DEPTH_STENCIL_ATTACHMENT_WRITE,
            ),
            // SHADER_READ rather than the narrower SHADER_SAMPLED_READ: the same reads, and what
            // best-practices validation expects for this layout.
            ImageUse::ShaderRead => (
                L::SHADER_READ_ONLY_OPTIMAL,
                S::FRAGMENT_SHADER | S::COMPUTE_SHADER,
                A::SHADER_READ,
            ),
            ImageUse::TransferSrc => (L::TRANSFER_SRC_OPTIMAL, S::ALL_TRANSFER, A::TRANSFER_READ),
            ImageUse::TransferDst => (L::TRANSFER_DST_OPTIMAL, S::ALL_TRANSFER, A::TRANSFER_WRITE),
            ImageUse::Present => (L::PRESENT_SRC_KHR, S::BOTTOM_OF_PIPE, A::NONE),
            ImageUse::Storage => (
                L::GENERAL,
                S::FRAGMENT_SHADER,
                A::SHADER_STORAGE_READ | A::SHADER_STORAGE_WRITE,
            ),
        }
    }

    /// The image layout an image is in during this use.
    pub fn layout(self) -> vk::ImageLayout {
        self.sync().0
    }
}

/// A command buffer being recorded. Methods borrow the resources they record, so those must
/// outlive recording; owners keep them alive until the submission completes.
pub struct Cmd<'a> {
    pub(crate) dev: &'a Device,
    pub(crate) raw: vk::CommandBuffer,
    /// The first error while recording (a render pass or framebuffer that could not be
    /// made): the submitting code returns it. Recording methods stay infallible for the passes.
    pub(super) error: RefCell<Option<GpuError>>,
    /// Inside a rendering scope whose begin failed: its draws and end are not recorded, so the
    /// command buffer stays valid.
    pub(super) skipping: Cell<bool>,
}

impl<'a> Cmd<'a> {
    pub(crate) fn new(dev: &'a Device, raw: vk::CommandBuffer) -> Cmd<'a> {
        Cmd {
            dev,
            raw,
            error: RefCell::new(None),
            skipping: Cell::new(false),
        }
    }

    /// The first recording error, if any.
    pub(crate) fn take_error(&self) -> Option<GpuError> {
        self.error.borrow_mut().take()
    }

    /// Ends vkhair's recording into an application's command buffer ([`Context::record`]):
    /// the first error met while recording (a render pass or framebuffer of the render-pass
    /// path that could not be made), after which the command buffer must not be submitted.
    ///
    /// [`Context::record`]: super::Context::record
    pub fn finish(self) -> super::Result<()> {
        match self.take_error() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }
}

impl Cmd<'_> {
    /// Moves `image` from its `from` use to `to`, keeping its contents. The barrier waits for
    /// the accesses of `from` (also those of earlier submissions on the queue), so `from` must
    /// be the image's real previous use: `Undefined` only for an image never used yet.
    pub fn transition(&self, image: &Image, from: ImageUse, to: ImageUse) {
        self.image_barrier(image, from.layout(), &[from], to);
    }

    /// Like [`Cmd::transition`] but the contents are discarded (old layout UNDEFINED), for an
    /// image about to be cleared or overwritten. It still waits for `previous` use's accesses:
    /// discarding is a layout transition, a write, and without that wait it would race the
    /// previous reads (SYNC-HAZARD-WRITE-AFTER-READ on a GPU that overlaps the passes).
    pub fn discard(&self, image: &Image, previous: ImageUse, to: ImageUse) {
        self.discard_after(image, &[previous], to);
    }

    /// [`Cmd::discard`] for an image whose previous use is one of `previous` (e.g. a render
    /// target that the caller either drew over or copied from): waits for all of them.
    pub fn discard_after(&self, image: &Image, previous: &[ImageUse], to: ImageUse) {
        self.image_barrier(image, vk::ImageLayout::UNDEFINED, previous, to);
    }

    fn image_barrier(
        &self,
        image: &Image,
        old_layout: vk::ImageLayout,
        from: &[ImageUse],
        to: ImageUse,
    ) {
        let (src_stage, src_access) = from.iter().fold(
            (vk::PipelineStageFlags2::NONE, vk::AccessFlags2::NONE),
            |(stage, access), u| {
                let (_, s, a) = u.sync();
                (stage | s, access | a)
            },
        );
        let (new_layout, dst_stage, dst_access) = to.sync();
        let barrier = [vk::ImageMemoryBarrier2::default()
            .image(image.raw)
            .old_layout(old_layout)
            .new_layout(new_layout)
            .src_stage_mask(src_stage)
            .src_access_mask(src_access)
            .dst_stage_mask(dst_stage)
            .dst_access_mask(dst_access)
            .subresource_range(vk::ImageSubresourceRange {
                aspect_mask: aspect_of(image.desc.format),
                base_mip_level: 0,
                level_count: 1,
                base_array_layer: 0,
                layer_count: image.desc.layers.max(1),
            })];
        // The image is alive and the barrier describes it.
        self.dev.barrier(self.raw, &[], &barrier);
    }

    /// Makes transfer or shader writes to buffers visible to later vertex, shader and host reads.
    pub fn buffer_writes_barrier(&self) {
        let barrier = [vk::MemoryBarrier2::default()
            .src_stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)
            .src_access_mask(vk::AccessFlags2::MEMORY_WRITE)
            .dst_stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)
            .dst_access_mask(vk::AccessFlags2::MEMORY_READ | vk::AccessFlags2::MEMORY_WRITE)];
        self.dev.barrier(self.raw, &barrier, &[]);
    }

    /// A global memory barrier: the accesses `src_access` of stages `src_stage` before it
    /// finish and are visible to the accesses `dst_access` of stages `dst_stage` after it
    /// (buffers, and images whose layout stays; e.g. storage buffers written by one pass's
    /// fragment shaders and read by the next's).
    pub fn memory_barrier(
        &self,
        (src_stage, src_access): (vk::PipelineStageFlags2, vk::AccessFlags2),
        (dst_stage, dst_access): (vk::PipelineStageFlags2, vk::AccessFlags2),
    ) {
        let barrier = [vk::MemoryBarrier2::default()
            .src_stage_mask(src_stage)
            .src_access_mask(src_access)
            .dst_stage_mask(dst_stage)
            .dst_access_mask(dst_access)];
        self.dev.barrier(self.raw, &barrier, &[]);
    }

    /// Sets every texel of a single-layer, single-level unsigned-integer color image in
    /// `TransferDst` use to `value` (all four channels).
    pub fn clear_color_u32(&self, image: &Image, value: u32) {
        let color = vk::ClearColorValue { uint32: [value; 4] };
        let range = [vk::ImageSubresourceRange {
            aspect_mask: vk::ImageAspectFlags::COLOR,
            base_mip_level: 0,
            level_count: 1,
            base_array_layer: 0,
            layer_count: 1,
        }];
        // SAFETY: recording outside rendering; the image is alive, a color image made with
        // TRANSFER_DST usage (the caller's `TransferDst` use) and in TRANSFER_DST_OPTIMAL.
        unsafe {
            self.dev.raw.cmd_clear_color_image(
                self.raw,
                image.raw,
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &color,
                &range,
            )
        };
    }

    /// Fills `size` bytes of `buffer` from `offset` (both multiples of 4) with the word
    /// `value`; a transfer write.
    pub fn fill_buffer(&self, buffer: &Buffer, offset: u64, size: u64, value: u32) {
        assert!(
            offset % 4 == 0 && size % 4 == 0 && offset + size <= buffer.size(),
            "fill_buffer range {offset}+{size} of a {}-byte buffer",
            buffer.size()
        );
        // SAFETY: recording outside rendering; the range is inside the buffer and 4-aligned
        // (checked above), the buffer has TRANSFER_DST usage (the caller's contract).
        unsafe {
            self.dev
                .raw
                .cmd_fill_buffer(self.raw, buffer.raw, offset, size, value)
        };
    }

    /// Makes transfer writes (readback copies) visible to the host: a fence wait alone does not
    /// (the spec's availability rules; hidden on coherent memory of a CPU driver).
    pub fn host_read_barrier(&self) {
        let barrier = [vk::MemoryBarrier2::default()
            .src_stage_mask(vk::PipelineStageFlags2::ALL_TRANSFER)
            .src_access_mask(vk::AccessFlags2::TRANSFER_WRITE)
            .dst_stage_mask(vk::PipelineStageFlags2::HOST)
            .dst_access_mask(vk::AccessFlags2::HOST_READ)];
        self.dev.barrier(self.raw, &barrier, &[]);
    }

    /// Sets the viewport (depth range 0 to 1) and the scissor to the whole of `extent`, in
    /// pixels. Every pipeline declares both dynamic, so this must precede the first draw.
    pub fn set_viewport(&self, extent: vk::Extent2D) {
        let viewport = [vk::Viewport {
            x: 0.0,
            y: 0.0,
            width: extent.width as f32,
            height: extent.height as f32,
            min_depth: 0.0,
            max_depth: 1.0,
        }];
        let scissor = [vk::Rect2D {
            offset: vk::Offset2D::default(),
            extent,
        }];
        // SAFETY: recording state; pipelines declare viewport and scissor dynamic.
        unsafe {
            self.dev.raw.cmd_set_viewport(self.raw, 0, &viewport);
            self.dev.raw.cmd_set_scissor(self.raw, 0, &scissor);
        }
    }

    /// Binds a graphics or compute pipeline at its bind point.
    pub fn bind_pipeline(&self, pipeline: &Pipeline) {
        // SAFETY: recording state; the pipeline is alive.
        unsafe {
            self.dev
                .raw
                .cmd_bind_pipeline(self.raw, pipeline.bind_point, pipeline.raw)
        };
    }

    /// Binds `set` as set `index` of `pipeline`'s layout; `pipeline` must have been made with
    /// `set`'s layout at that index.
    pub fn bind_descriptor_set(&self, pipeline: &Pipeline, index: u32, set: &DescriptorSet) {
        // SAFETY: the set's layout is the pipeline layout's set `index` (checked when the
        // pipeline was made from the same DescriptorSet layouts).
        unsafe {
            self.dev.raw.cmd_bind_descriptor_sets(
                self.raw,
                pipeline.bind_point,
                pipeline.layout,
                index,
                &[set.raw],
                &[],
            )
        };
    }

    /// Pushes `data` at offset 0 for all stages of the pipeline's push-constant range.
    pub fn push_constants(&self, pipeline: &Pipeline, data: &[u8]) {
        assert!(
            data.len() as u32 <= pipeline.push_constant_size,
            "push constants larger than the pipeline's range"
        );
        // SAFETY: the range was declared in the pipeline layout with these stages.
        unsafe {
            self.dev.raw.cmd_push_constants(
                self.raw,
                pipeline.layout,
                pipeline.push_stages,
                0,
                data,
            )
        };
    }

    /// Binds whole buffers (offset 0, VERTEX_BUFFER usage) to consecutive vertex input bindings
    /// from `first_binding`.
    pub fn bind_vertex_buffers(&self, first_binding: u32, buffers: &[&Buffer]) {
        let raws: Vec<_> = buffers.iter().map(|b| b.raw).collect();
        let offsets = vec![0u64; raws.len()];
        // SAFETY: recording state; the buffers are alive and were made with VERTEX_BUFFER usage.
        unsafe {
            self.dev
                .raw
                .cmd_bind_vertex_buffers(self.raw, first_binding, &raws, &offsets)
        };
    }

    /// Binds a whole buffer of `u32` indices (INDEX_BUFFER usage).
    pub fn bind_index_buffer(&self, buffer: &Buffer) {
        // SAFETY: recording state; u32 indices.
        unsafe {
            self.dev
                .raw
                .cmd_bind_index_buffer(self.raw, buffer.raw, 0, vk::IndexType::UINT32)
        };
    }

    /// Draws `vertex_count` vertices of `instance_count` instances with the bound graphics
    /// pipeline, inside a rendering scope (not recorded when the scope's begin failed).
    pub fn draw(
        &self,
        vertex_count: u32,
        instance_count: u32,
        first_vertex: u32,
        first_instance: u32,
    ) {
        if self.skipping.get() {
            return;
        }
        // SAFETY: recording inside a rendering scope with a bound graphics pipeline.
        unsafe {
            self.dev.raw.cmd_draw(
                self.raw,
                vertex_count,
                instance_count,
                first_vertex,
                first_instance,
            )
        };
    }

    /// Draws one instance of `index_count` indices of the bound index buffer from `first_index`,
    /// `vertex_offset` added to each; like [`Cmd::draw`] otherwise.
    pub fn draw_indexed(&self, index_count: u32, first_index: u32, vertex_offset: i32) {
        if self.skipping.get() {
            return;
        }
        // SAFETY: recording inside a rendering scope with bound pipeline and index buffer.
        unsafe {
            self.dev
                .raw
                .cmd_draw_indexed(self.raw, index_count, 1, first_index, vertex_offset, 0)
        };
    }

    /// Dispatches `x * y * z` workgroups of the bound compute pipeline, outside any rendering
    /// scope; each count within `maxComputeWorkGroupCount`.
    pub fn dispatch(&self, x: u32, y: u32, z: u32) {
        // SAFETY: recording outside rendering with a bound compute pipeline.
        unsafe { self.dev.raw.cmd_dispatch(self.raw, x, y, z) };
    }

    /// A dispatch whose workgroup counts a shader wrote: the `VkDispatchIndirectCommand` at
    /// `offset` of `buffer` (INDIRECT_BUFFER usage, the writes made visible to
    /// `DRAW_INDIRECT` / `INDIRECT_COMMAND_READ`; each count within the device's limits).
    pub fn dispatch_indirect(&self, buffer: &Buffer, offset: u64) {
        assert!(
            offset % 4 == 0 && offset + 12 <= buffer.size(),
            "dispatch_indirect at {offset} of a {}-byte buffer",
            buffer.size()
        );
        // SAFETY: recording outside rendering with a bound compute pipeline; the command lies
        // inside the buffer at a 4-aligned offset (checked above); its usage and counts are
        // the caller's contract.
        unsafe {
            self.dev
                .raw
                .cmd_dispatch_indirect(self.raw, buffer.raw, offset)
        };
    }

    /// Copies the first `size` bytes of `src` to the start of `dst`, a transfer; `src` needs
    /// TRANSFER_SRC and `dst` TRANSFER_DST usage, and both at least `size` bytes.
    pub fn copy_buffer(&self, src: &Buffer, dst: &Buffer, size: u64) {
        let region = [vk::BufferCopy {
            src_offset: 0,
            dst_offset: 0,
            size,
        }];
        // SAFETY: both buffers are alive, big enough, and have TRANSFER usage.
        unsafe {
            self.dev
                .raw
                .cmd_copy_buffer(self.raw, src.raw, dst.raw, &region)
        };
    }

    /// Blits layer 0 of a color image onto the whole swapchain image (which
    /// `Swapchain::frame` has put in `TransferDst` use); `src` goes from `src_use` to
    /// `TransferSrc`. Equal sizes copy pixel for pixel (nearest filter; sRGB to sRGB and
    /// RGBA to BGRA are exact), other sizes are scaled with linear filtering.
    pub fn blit_to_swapchain(&self, src: &Image, src_use: ImageUse, dst: &SwapchainImage) {
        if src_use != ImageUse::TransferSrc {
            self.transition(src, src_use, ImageUse::TransferSrc);
        }
        // `dst` is in TRANSFER_DST_OPTIMAL and its format supports BLIT_DST (checked when the
        // swapchain chose it), as `blit_whole` needs.
        self.blit_whole(src, dst.raw, dst.extent);
    }

    /// Scales layer 0 of `src` onto the whole of `dst` (both color images made with the
    /// TRANSFER usages), e.g. a frame drawn at a lower resolution onto the window-sized one.
    /// `src` goes from `src_use` to `TransferSrc`; `dst`'s contents are replaced after its
    /// `dst_previous` uses finish, and it is left in `dst_use`.
    pub fn blit(
        &self,
        src: &Image,
        src_use: ImageUse,
        dst: &Image,
        dst_previous: &[ImageUse],
        dst_use: ImageUse,
    ) {
        if src_use != ImageUse::TransferSrc {
            self.transition(src, src_use, ImageUse::TransferSrc);
        }
        self.discard_after(dst, dst_previous, ImageUse::TransferDst);
        self.blit_whole(src, dst.raw, dst.extent());
        self.transition(dst, ImageUse::TransferDst, dst_use);
    }

    /// The whole of `src` (in TRANSFER_SRC_OPTIMAL) onto the whole of `dst` (a live color
    /// image with BLIT_DST support in TRANSFER_DST_OPTIMAL): nearest filtering when the sizes
    /// are equal, linear otherwise.
    fn blit_whole(&self, src: &Image, dst: vk::Image, dst_extent: vk::Extent2D) {
        let layers = vk::ImageSubresourceLayers {
            aspect_mask: vk::ImageAspectFlags::COLOR,
            mip_level: 0,
            base_array_layer: 0,
            layer_count: 1,
        };
        let corner = |e: vk::Extent2D| vk::Offset3D {
            x: e.width as i32,
            y: e.height as i32,
            z: 1,
        };
        let region = [vk::ImageBlit {
            src_subresource: layers,
            src_offsets: [vk::Offset3D::default(), corner(src.extent())],
            dst_subresource: layers,
            dst_offsets: [vk::Offset3D::default(), corner(dst_extent)],
        }];
        let filter = if src.extent() == dst_extent {
            vk::Filter::NEAREST
        } else {
            vk::Filter::LINEAR
        };
        // SAFETY: recording outside rendering; `src` was made with TRANSFER_SRC usage and is
        // in TRANSFER_SRC_OPTIMAL, `dst` is as this function's contract says (both callers
        // transition or receive it so), and the sRGB color formats vkhair renders support
        // linear blits (a required format feature for R8G8B8A8_SRGB).
        unsafe {
            self.dev.raw.cmd_blit_image(
                self.raw,
                src.raw,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                dst,
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &region,
                filter,
            )
        };
    }

    /// Copies a tightly packed buffer into layer 0 of an image in `TransferDst` use (for a
    /// depth format, its depth aspect: D32_SFLOAT takes 32-bit floats).
    pub fn copy_buffer_to_image(&self, buffer: &Buffer, image: &Image) {
        let region = [layer0_copy(image)];
        assert!(
            buffer.size() >= image.desc.width as u64 * image.desc.height as u64 * 4,
            "a {}-byte buffer for a {}x{} image",
            buffer.size(),
            image.desc.width,
            image.desc.height
        );
        // SAFETY: the image is in TRANSFER_DST_OPTIMAL (the caller's `TransferDst` use) with
        // TRANSFER_DST usage, and the buffer holds a tightly packed copy of 4-byte texels
        // (checked above; vkhair copies only 4-byte formats this way).
        unsafe {
            self.dev.raw.cmd_copy_buffer_to_image(
                self.raw,
                buffer.raw,
                image.raw,
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &region,
            )
        };
    }

    /// Copies layer 0 of an image in `TransferSrc` use into a tightly packed buffer.
    pub fn copy_image_to_buffer(&self, image: &Image, buffer: &Buffer) {
        let region = [layer0_copy(image)];
        // SAFETY: the image is in TRANSFER_SRC_OPTIMAL (caller transitions) and the buffer is
        // large enough for a tightly packed copy.
        unsafe {
            self.dev.raw.cmd_copy_image_to_buffer(
                self.raw,
                image.raw,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                buffer.raw,
                &region,
            )
        };
    }

    /// Resets every query of `pool`, outside a rendering scope; a query must be reset before each
    /// write.
    pub fn reset_queries(&self, pool: &QueryPool) {
        // SAFETY: recording outside a rendering scope; the range is the whole pool.
        unsafe {
            self.dev
                .raw
                .cmd_reset_query_pool(self.raw, pool.raw, 0, pool.count)
        };
    }

    /// Writes a timestamp after all previous commands complete.
    pub fn timestamp(&self, pool: &QueryPool, index: u32) {
        assert!(index < pool.count);
        // The pool is a timestamp pool (checked by QueryPool).
        self.dev.write_timestamp(self.raw, pool.raw, index);
    }

    /// Starts counting into query `index` of a pipeline-statistics pool; the query must have been
    /// reset since its last use and not be active.
    pub fn begin_query(&self, pool: &QueryPool, index: u32) {
        assert!(index < pool.count);
        // SAFETY: index in range, the query was reset, and is not active.
        unsafe {
            self.dev
                .raw
                .cmd_begin_query(self.raw, pool.raw, index, vk::QueryControlFlags::empty())
        };
    }

    /// Stops the query `index` that [`Cmd::begin_query`] started in this command buffer.
    pub fn end_query(&self, pool: &QueryPool, index: u32) {
        // SAFETY: paired with begin_query.
        unsafe { self.dev.raw.cmd_end_query(self.raw, pool.raw, index) };
    }
}

/// A tightly packed copy of the whole of `image`'s layer 0 (its depth aspect for a depth
/// format) to or from offset 0 of a buffer.
fn layer0_copy(image: &Image) -> vk::BufferImageCopy {
    vk::BufferImageCopy::default()
        .image_subresource(vk::ImageSubresourceLayers {
            aspect_mask: aspect_of(image.desc.format),
            mip_level: 0,
            base_array_layer: 0,
            layer_count: 1,
        })
        .image_extent(vk::Extent3D {
            width: image.desc.width,
            height: image.desc.height,
            depth: 1,
        })
}
