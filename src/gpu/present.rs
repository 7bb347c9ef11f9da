//! One frame on the swapchain: wait for the previous frame, acquire an image, record, submit,
//! present, and optionally read the presented pixels back.

use super::error::{GpuError, VkContext};
use super::memory::Buffer;
use super::swapchain::{Swapchain, FRAMES_IN_FLIGHT};
use super::{Cmd, Context, Result};
use ash::vk;
use gpu_allocator::MemoryLocation;

/// The swapchain image a frame draws into. [`Swapchain::frame`] hands it to the recording
/// closure in `TransferDst` use and presents it afterwards.
pub struct SwapchainImage {
    pub(crate) raw: vk::Image,
    /// The image's index among the swapchain's images.
    pub index: u32,
    /// Its size in pixels: the swapchain's current extent.
    pub extent: vk::Extent2D,
    /// Its color format, the swapchain's.
    pub format: vk::Format,
}

/// What [`Swapchain::frame`] did.
pub enum FrameOutcome {
    /// The frame was submitted and queued for presentation; `captured` holds the presented
    /// pixels (RGBA8) when a capture was asked for and the swapchain supports it.
    Presented {
        /// The presented pixels (RGBA8), if captured.
        captured: Option<image::RgbaImage>,
    },
    /// Nothing was drawn: the window is minimized (zero extent) or the swapchain was out of
    /// date and is recreated on the next call.
    Skipped,
}

impl Swapchain {
    /// Waits for the previous frame, acquires an image, records `record` (the image is in
    /// `TransferDst` use, e.g. for [`Cmd::blit_to_swapchain`]), submits and presents. With
    /// `capture`, also copies the image to the host and waits for it.
    ///
    /// The GPU has finished the previous frame when `record` runs, so it may rewrite per-frame
    /// host data (uniforms) and drop or recreate resources that frame used.
    pub fn frame<E: From<GpuError>>(
        &mut self,
        ctx: &Context,
        capture: bool,
        record: impl FnOnce(&Cmd, &SwapchainImage) -> std::result::Result<(), E>,
    ) -> std::result::Result<FrameOutcome, E> {
        if self.dirty {
            self.recreate()?;
        }
        if self.extent.width == 0 || self.extent.height == 0 {
            return Ok(FrameOutcome::Skipped);
        }
        let dev = self.dev.clone();
        let raw = &dev.raw;
        let f = self.frames[self.frame];
        // SAFETY: the fence belongs to this device; waiting has no other precondition.
        unsafe { raw.wait_for_fences(&[f.in_flight], true, u64::MAX) }.vk("vkWaitForFences")?;
        // SAFETY: the semaphore is unsignalled: its last signal (previous acquire) was waited
        // on by that frame's submit, which the fence above says has completed.
        let acquired = unsafe {
            self.loader
                .acquire_next_image(self.raw, u64::MAX, f.image_available, vk::Fence::null())
        };
        let index = match acquired {
            Ok((index, suboptimal)) => {
                // Still presentable: draw this frame, recreate before the next one.
                self.dirty |= suboptimal;
                index
            }
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => {
                self.dirty = true;
                return Ok(FrameOutcome::Skipped);
            }
            Err(r) => {
                return Err(GpuError::Vk {
                    call: "vkAcquireNextImageKHR",
                    result: r,
                }
                .into())
            }
        };
        let image = SwapchainImage {
            raw: self.images[index as usize],
            index,
            extent: self.extent,
            format: self.format.format,
        };
        let readback = if capture && self.transfer_src {
            let size = self.extent.width as u64 * self.extent.height as u64 * 4;
            Some(Buffer::new(
                ctx,
                "screenshot",
                size,
                vk::BufferUsageFlags::TRANSFER_DST,
                MemoryLocation::GpuToCpu,
            )?)
        } else {
            None
        };
        // SAFETY: the fence is signalled and no longer used by a pending submit; the command
        // buffer's previous submission completed (same fence), so it may be reset.
        unsafe {
            raw.reset_fences(&[f.in_flight]).vk("vkResetFences")?;
            raw.reset_command_buffer(f.cmd, vk::CommandBufferResetFlags::empty())
                .vk("vkResetCommandBuffer")?;
            let bi = vk::CommandBufferBeginInfo::default()
                .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
            raw.begin_command_buffer(f.cmd, &bi)
                .vk("vkBeginCommandBuffer")?;
        }
        let cmd = Cmd::new(&dev, f.cmd);
        // UNDEFINED -> TRANSFER_DST after the acquire semaphore: the barrier's source stage is
        // the semaphore's wait stage (ALL_TRANSFER), which chains the two.
        image_barrier(
            &cmd,
            image.raw,
            vk::ImageLayout::UNDEFINED,
            vk::ImageLayout::TRANSFER_DST_OPTIMAL,
            vk::AccessFlags2::NONE,
            vk::AccessFlags2::TRANSFER_WRITE,
        );
        // A failing `record` still ends, submits and presents so the acquired image and the
        // semaphores stay consistent; its error is returned afterwards.
        let recorded = record(&cmd, &image);
        let recording_error = cmd.take_error();
        let mut layout = vk::ImageLayout::TRANSFER_DST_OPTIMAL;
        if let Some(buffer) = &readback {
            image_barrier(
                &cmd,
                image.raw,
                layout,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                vk::AccessFlags2::TRANSFER_WRITE,
                vk::AccessFlags2::TRANSFER_READ,
            );
            layout = vk::ImageLayout::TRANSFER_SRC_OPTIMAL;
            let region = [vk::BufferImageCopy::default()
                .image_subresource(color_layers())
                .image_extent(vk::Extent3D {
                    width: self.extent.width,
                    height: self.extent.height,
                    depth: 1,
                })];
            // SAFETY: recording; the image is in TRANSFER_SRC_OPTIMAL and the buffer holds a
            // tightly packed copy of it (4 bytes per pixel).
            unsafe { raw.cmd_copy_image_to_buffer(f.cmd, image.raw, layout, buffer.raw, &region) };
            cmd.host_read_barrier();
        }
        // After a capture the last access was a read: only an execution dependency is needed.
        let last_write = if readback.is_some() {
            vk::AccessFlags2::NONE
        } else {
            vk::AccessFlags2::TRANSFER_WRITE
        };
        image_barrier(
            &cmd,
            image.raw,
            layout,
            vk::ImageLayout::PRESENT_SRC_KHR,
            last_write,
            vk::AccessFlags2::NONE,
        );
        let render_finished = self.render_finished[index as usize];
        // vkQueueSubmit (Vulkan 1.0) on every device: the semaphore's signal covers all
        // commands (as ALL_COMMANDS in vkQueueSubmit2 would), its wait the transfer stage.
        let wait = [f.image_available];
        let wait_stages = [vk::PipelineStageFlags::TRANSFER];
        let signal = [render_finished];
        let cmds = [f.cmd];
        let submit = [vk::SubmitInfo::default()
            .wait_semaphores(&wait)
            .wait_dst_stage_mask(&wait_stages)
            .command_buffers(&cmds)
            .signal_semaphores(&signal)];
        // SAFETY: the command buffer is fully recorded; every resource it uses is kept alive
        // by the caller until the next `frame` (which waits for this fence) or until Drop
        // (which waits for the device). The fence was reset above.
        unsafe {
            raw.end_command_buffer(f.cmd).vk("vkEndCommandBuffer")?;
            raw.queue_submit(self.queue, &submit, f.in_flight)
                .vk("vkQueueSubmit")?;
        }
        let wait_present = [render_finished];
        let swapchains = [self.raw];
        let indices = [index];
        let present = vk::PresentInfoKHR::default()
            .wait_semaphores(&wait_present)
            .swapchains(&swapchains)
            .image_indices(&indices);
        // SAFETY: the image was acquired above and is presented once; the semaphore is
        // signalled by the submit just queued.
        match unsafe { self.loader.queue_present(self.queue, &present) } {
            Ok(false) => {}
            Ok(true) | Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => self.dirty = true,
            Err(r) => {
                return Err(GpuError::Vk {
                    call: "vkQueuePresentKHR",
                    result: r,
                }
                .into())
            }
        }
        // Next slot of the ring (written without `%`: with one frame in flight it is always 0).
        self.frame = if self.frame + 1 == FRAMES_IN_FLIGHT {
            0
        } else {
            self.frame + 1
        };
        recorded?;
        if let Some(e) = recording_error {
            return Err(e.into());
        }
        let captured = match readback {
            Some(buffer) => {
                // SAFETY: the fence belongs to this device.
                unsafe { raw.wait_for_fences(&[f.in_flight], true, u64::MAX) }
                    .vk("vkWaitForFences")?;
                Some(to_rgba(buffer.read()?, self.extent, self.format.format)?)
            }
            None => None,
        };
        Ok(FrameOutcome::Presented { captured })
    }
}

fn color_layers() -> vk::ImageSubresourceLayers {
    vk::ImageSubresourceLayers {
        aspect_mask: vk::ImageAspectFlags::COLOR,
        mip_level: 0,
        base_array_layer: 0,
        layer_count: 1,
    }
}

/// A layout transition of a swapchain image between transfer uses. Stages are ALL_TRANSFER on
/// both sides: the acquire semaphore is waited on at ALL_TRANSFER and the present semaphore is
/// signalled after ALL_COMMANDS, so no other stage touches these images.
fn image_barrier(
    cmd: &Cmd,
    image: vk::Image,
    old: vk::ImageLayout,
    new: vk::ImageLayout,
    src: vk::AccessFlags2,
    dst: vk::AccessFlags2,
) {
    let barrier = [vk::ImageMemoryBarrier2::default()
        .image(image)
        .old_layout(old)
        .new_layout(new)
        .src_stage_mask(vk::PipelineStageFlags2::ALL_TRANSFER)
        .src_access_mask(src)
        .dst_stage_mask(vk::PipelineStageFlags2::ALL_TRANSFER)
        .dst_access_mask(dst)
        .subresource_range(vk::ImageSubresourceRange {
            aspect_mask: vk::ImageAspectFlags::COLOR,
            base_mip_level: 0,
            level_count: 1,
            base_array_layer: 0,
            layer_count: 1,
        })];
    // The image is a live swapchain image of this device.
    cmd.dev.barrier(cmd.raw, &[], &barrier);
}

/// Tightly packed pixels of `format` as RGBA8 (swizzles BGRA).
fn to_rgba(
    mut bytes: Vec<u8>,
    extent: vk::Extent2D,
    format: vk::Format,
) -> Result<image::RgbaImage> {
    bytes.truncate(extent.width as usize * extent.height as usize * 4);
    if matches!(
        format,
        vk::Format::B8G8R8A8_SRGB | vk::Format::B8G8R8A8_UNORM
    ) {
        for px in bytes.chunks_exact_mut(4) {
            px.swap(0, 2);
        }
    }
    image::RgbaImage::from_raw(extent.width, extent.height, bytes)
        .ok_or_else(|| GpuError::Invalid("screenshot size mismatch".into()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use ash::vk;

    #[test]
    fn bgra_readback_is_swizzled() {
        let img = to_rgba(
            vec![1, 2, 3, 4, 9, 9],
            vk::Extent2D {
                width: 1,
                height: 1,
            },
            vk::Format::B8G8R8A8_SRGB,
        )
        .unwrap();
        assert_eq!(img.get_pixel(0, 0).0, [3, 2, 1, 4]);
    }
}
