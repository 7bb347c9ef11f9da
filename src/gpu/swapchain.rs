//! The swapchain: creation for the surface's current extent, recreation on resize,
//! `OUT_OF_DATE` and `SUBOPTIMAL`, and destruction. The per-frame work is in `present.rs`.
//!
//! Destruction order (see `Drop for Swapchain`): wait for the device to go idle, then the
//! swapchain, its per-image semaphores, the per-frame fences and semaphores, the command pool;
//! then (field drop) the [`Surface`], then the window it keeps alive. The device and instance
//! go last because every object here holds an `Arc` of the device.

use super::context::{Context, Device};
use super::error::{GpuError, VkContext};
use super::surface::{choose_format, PresentMode, Surface};
use super::Result;
use ash::{khr, vk};
use std::sync::Arc;

/// Frames recorded ahead of the GPU. One, because the renderer owns a single uniform buffer
/// that each frame rewrites on the host: a second frame in flight would race with it.
pub(super) const FRAMES_IN_FLIGHT: usize = 1;

/// The synchronization of one frame in flight.
#[derive(Clone, Copy)]
pub(super) struct FrameSync {
    pub(super) cmd: vk::CommandBuffer,
    /// Signalled by the acquire, waited on by the submit.
    pub(super) image_available: vk::Semaphore,
    /// Signalled when the frame's submission completes.
    pub(super) in_flight: vk::Fence,
}

/// A swapchain presenting to one [`Surface`], with its own command pool and the sync objects
/// of `FRAMES_IN_FLIGHT` frames. [`Swapchain::frame`] (in `present.rs`) draws one frame.
pub struct Swapchain {
    pub(super) dev: Arc<Device>,
    pub(super) loader: khr::swapchain::Device,
    pub(super) queue: vk::Queue,
    pub(super) pool: vk::CommandPool,
    pub(super) raw: vk::SwapchainKHR,
    pub(super) images: Vec<vk::Image>,
    /// Signalled by the submit, waited on by the present. One per image, not per frame: the
    /// presentation engine may hold it until that image is acquired again.
    pub(super) render_finished: Vec<vk::Semaphore>,
    pub(super) frames: Vec<FrameSync>,
    pub(super) frame: usize,
    pub(super) format: vk::SurfaceFormatKHR,
    pub(super) mode: vk::PresentModeKHR,
    /// Current image size; zero while minimized (no swapchain images then).
    pub(super) extent: vk::Extent2D,
    /// The window's inner size in pixels, used where the surface leaves the extent to us.
    pub(super) window_size: vk::Extent2D,
    pub(super) transfer_src: bool,
    /// Recreate before the next acquire.
    pub(super) dirty: bool,
    /// Swapchains created so far (the first included), for resize tests.
    pub(super) created: u32,
    pub(super) surface: Surface,
}

impl Swapchain {
    /// A swapchain of `width` x `height` (the window's inner size) presenting with `mode`, or
    /// FIFO when the surface does not support `mode`.
    pub fn new(
        ctx: &Context,
        surface: Surface,
        width: u32,
        height: u32,
        mode: PresentMode,
    ) -> Result<Swapchain> {
        if !ctx.options.swapchain {
            return Err(GpuError::Invalid(
                "the Vulkan context was created without `swapchain: true`".into(),
            ));
        }
        let dev = ctx.dev.clone();
        let physical = ctx.physical();
        // SAFETY: surface and physical device come from the same instance.
        let (formats, modes) = unsafe {
            (
                surface
                    .loader
                    .get_physical_device_surface_formats(physical, surface.raw)
                    .vk("vkGetPhysicalDeviceSurfaceFormatsKHR")?,
                surface
                    .loader
                    .get_physical_device_surface_present_modes(physical, surface.raw)
                    .vk("vkGetPhysicalDeviceSurfacePresentModesKHR")?,
            )
        };
        let blit_dst = |f: vk::Format| {
            // SAFETY: plain query on a valid physical device.
            let props = unsafe {
                ctx.instance()
                    .get_physical_device_format_properties(physical, f)
            };
            props
                .optimal_tiling_features
                .contains(vk::FormatFeatureFlags::BLIT_DST)
        };
        let format = choose_format(&formats, blit_dst).ok_or_else(|| {
            GpuError::Invalid("the surface offers no color format vkhair can blit to".into())
        })?;
        let present_mode = if modes.contains(&mode.vk()) {
            mode.vk()
        } else {
            log::warn!("present mode {mode} is not supported by this surface; using fifo");
            vk::PresentModeKHR::FIFO
        };
        let pool_ci = vk::CommandPoolCreateInfo::default()
            .queue_family_index(ctx.queue_family)
            .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER);
        // SAFETY: valid device and create info.
        let pool =
            unsafe { dev.raw.create_command_pool(&pool_ci, None) }.vk("vkCreateCommandPool")?;
        let loader = khr::swapchain::Device::new(ctx.instance(), &dev.raw);
        let mut sc = Swapchain {
            dev,
            loader,
            queue: ctx.queue,
            pool,
            raw: vk::SwapchainKHR::null(),
            images: Vec::new(),
            render_finished: Vec::new(),
            frames: Vec::new(),
            frame: 0,
            format,
            mode: present_mode,
            extent: vk::Extent2D::default(),
            window_size: vk::Extent2D { width, height },
            transfer_src: false,
            dirty: true,
            created: 0,
            surface,
        };
        // From here on `sc`'s Drop cleans up whatever was made if a step fails.
        for _ in 0..FRAMES_IN_FLIGHT {
            sc.frames.push(sc.frame_sync()?);
        }
        sc.recreate()?;
        Ok(sc)
    }

    fn frame_sync(&self) -> Result<FrameSync> {
        let raw = &self.dev.raw;
        let ai = vk::CommandBufferAllocateInfo::default()
            .command_pool(self.pool)
            .level(vk::CommandBufferLevel::PRIMARY)
            .command_buffer_count(1);
        // SAFETY: valid device, pool and create infos. The fence starts signalled so the first
        // frame's wait returns at once.
        unsafe {
            let cmd = raw
                .allocate_command_buffers(&ai)
                .vk("vkAllocateCommandBuffers")?[0];
            let image_available = raw
                .create_semaphore(&vk::SemaphoreCreateInfo::default(), None)
                .vk("vkCreateSemaphore")?;
            let fence_ci = vk::FenceCreateInfo::default().flags(vk::FenceCreateFlags::SIGNALED);
            let in_flight = match raw.create_fence(&fence_ci, None) {
                Ok(f) => f,
                Err(e) => {
                    raw.destroy_semaphore(image_available, None);
                    return Err(GpuError::Vk {
                        call: "vkCreateFence",
                        result: e,
                    });
                }
            };
            Ok(FrameSync {
                cmd,
                image_available,
                in_flight,
            })
        }
    }

    /// How many swapchains were created so far, the first included.
    pub fn created(&self) -> u32 {
        self.created
    }

    /// The size of the current images in pixels; zero while the window is minimized.
    pub fn extent(&self) -> vk::Extent2D {
        self.extent
    }

    /// The color format of the images (an sRGB format where the surface offers one).
    pub fn format(&self) -> vk::Format {
        self.format.format
    }

    /// The present mode in use (after any fallback).
    pub fn present_mode(&self) -> PresentMode {
        PresentMode::ALL
            .into_iter()
            .find(|m| m.vk() == self.mode)
            .unwrap_or(PresentMode::Fifo)
    }

    /// The window's inner size changed (zero while minimized): recreate before the next frame.
    pub fn resize(&mut self, width: u32, height: u32) {
        self.window_size = vk::Extent2D { width, height };
        self.dirty = true;
    }

    /// (Re)creates the swapchain for the surface's current extent. A zero extent (minimized)
    /// leaves no swapchain and keeps `dirty` set so a later frame tries again.
    pub(super) fn recreate(&mut self) -> Result<()> {
        let dev = self.dev.clone();
        let raw = &dev.raw;
        // SAFETY: waiting for idle guarantees no submitted frame still uses the old images or
        // semaphores (presents queued before were waited on by their queue operations).
        unsafe { raw.device_wait_idle() }.vk("vkDeviceWaitIdle")?;
        let physical = self.dev.physical;
        // SAFETY: surface and physical device come from the same instance.
        let caps = unsafe {
            self.surface
                .loader
                .get_physical_device_surface_capabilities(physical, self.surface.raw)
        }
        .vk("vkGetPhysicalDeviceSurfaceCapabilitiesKHR")?;
        let extent = if caps.current_extent.width == u32::MAX {
            // The surface (Wayland) lets the swapchain decide: use the window's size.
            vk::Extent2D {
                width: self
                    .window_size
                    .width
                    .clamp(caps.min_image_extent.width, caps.max_image_extent.width),
                height: self
                    .window_size
                    .height
                    .clamp(caps.min_image_extent.height, caps.max_image_extent.height),
            }
        } else {
            caps.current_extent
        };
        if extent.width == 0
            || extent.height == 0
            || self.window_size.width == 0
            || self.window_size.height == 0
        {
            self.extent = vk::Extent2D::default();
            self.dirty = true;
            return Ok(());
        }
        if !caps
            .supported_usage_flags
            .contains(vk::ImageUsageFlags::TRANSFER_DST)
        {
            return Err(GpuError::Invalid(
                "swapchain images of this surface cannot be blit targets".into(),
            ));
        }
        self.transfer_src = caps
            .supported_usage_flags
            .contains(vk::ImageUsageFlags::TRANSFER_SRC);
        let mut usage = vk::ImageUsageFlags::TRANSFER_DST;
        if self.transfer_src {
            usage |= vk::ImageUsageFlags::TRANSFER_SRC;
        }
        let mut count = caps.min_image_count + 1;
        if caps.max_image_count > 0 {
            count = count.min(caps.max_image_count);
        }
        let alpha = [
            vk::CompositeAlphaFlagsKHR::OPAQUE,
            vk::CompositeAlphaFlagsKHR::INHERIT,
            vk::CompositeAlphaFlagsKHR::PRE_MULTIPLIED,
            vk::CompositeAlphaFlagsKHR::POST_MULTIPLIED,
        ]
        .into_iter()
        .find(|&a| caps.supported_composite_alpha.contains(a))
        .unwrap_or(vk::CompositeAlphaFlagsKHR::OPAQUE);
        let old = self.raw;
        let ci = vk::SwapchainCreateInfoKHR::default()
            .surface(self.surface.raw)
            .min_image_count(count)
            .image_format(self.format.format)
            .image_color_space(self.format.color_space)
            .image_extent(extent)
            .image_array_layers(1)
            .image_usage(usage)
            .image_sharing_mode(vk::SharingMode::EXCLUSIVE)
            .pre_transform(caps.current_transform)
            .composite_alpha(alpha)
            .present_mode(self.mode)
            .clipped(true)
            .old_swapchain(old);
        // SAFETY: the create info describes a supported configuration (queried above); the
        // old swapchain is idle and retired by this call.
        let new = unsafe { self.loader.create_swapchain(&ci, None) }.vk("vkCreateSwapchainKHR");
        // SAFETY: the device is idle, so the old swapchain's images and the per-image
        // semaphores are unused; a retired swapchain may be destroyed even if creation failed.
        unsafe {
            self.loader.destroy_swapchain(old, None);
            for s in self.render_finished.drain(..) {
                raw.destroy_semaphore(s, None);
            }
        }
        self.raw = vk::SwapchainKHR::null();
        self.images.clear();
        self.raw = new?;
        // SAFETY: valid swapchain of this device.
        self.images =
            unsafe { self.loader.get_swapchain_images(self.raw) }.vk("vkGetSwapchainImagesKHR")?;
        for _ in 0..self.images.len() {
            // SAFETY: valid device and create info.
            let s = unsafe { raw.create_semaphore(&vk::SemaphoreCreateInfo::default(), None) }
                .vk("vkCreateSemaphore")?;
            self.render_finished.push(s);
        }
        self.extent = extent;
        self.created += 1;
        self.dirty = false;
        log::info!(
            "swapchain {}x{} {:?} {:?}, {} images",
            extent.width,
            extent.height,
            self.format.format,
            self.mode,
            self.images.len()
        );
        Ok(())
    }
}

impl Drop for Swapchain {
    fn drop(&mut self) {
        let raw = &self.dev.raw;
        // SAFETY: after the device is idle no submission uses the command buffers, fences,
        // semaphores or images; the swapchain goes before the surface (a field, dropped after
        // this body), and the pool frees its command buffers.
        unsafe {
            let _ = raw.device_wait_idle();
            self.loader.destroy_swapchain(self.raw, None);
            for &s in &self.render_finished {
                raw.destroy_semaphore(s, None);
            }
            for f in &self.frames {
                raw.destroy_semaphore(f.image_available, None);
                raw.destroy_fence(f.in_flight, None);
            }
            raw.destroy_command_pool(self.pool, None);
        }
    }
}
