//! A window surface and its swapchain: acquire, record, submit, present, and recreation on
//! resize, `OUT_OF_DATE` and `SUBOPTIMAL`.
//!
//! The context must be made with [`surface_instance_extensions`] in
//! `ContextOptions::instance_extensions` and `swapchain: true`.
//!
//! Destruction order (see `Drop for Swapchain`): wait for the device to go idle, then the
//! swapchain, its per-image semaphores, the per-frame fences and semaphores, the command pool;
//! then (field drop) the [`Surface`], then the window it keeps alive. The device and instance
//! go last because every object here holds an `Arc` of the device.

use super::context::{Context, Device};
use super::error::{GpuError, VkContext};
use super::memory::Buffer;
use super::{Cmd, Result};
use ash::{khr, vk};
use gpu_allocator::MemoryLocation;
use raw_window_handle::{HasDisplayHandle, HasWindowHandle};
use std::any::Any;
use std::ffi::CStr;
use std::fmt;
use std::str::FromStr;
use std::sync::Arc;

/// Frames recorded ahead of the GPU. One, because the renderer owns a single uniform buffer
/// that each frame rewrites on the host: a second frame in flight would race with it.
const FRAMES_IN_FLIGHT: usize = 1;

/// How presented images are queued. Unsupported modes fall back to `Fifo` (always available).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PresentMode {
    /// Vsync: every image is shown, the application waits for the display.
    Fifo,
    /// Vsync without waiting: the newest image replaces a queued one.
    Mailbox,
    /// No vsync: may tear.
    Immediate,
}

impl PresentMode {
    pub const ALL: [PresentMode; 3] = [PresentMode::Fifo, PresentMode::Mailbox, PresentMode::Immediate];

    pub fn name(self) -> &'static str {
        match self {
            PresentMode::Fifo => "fifo",
            PresentMode::Mailbox => "mailbox",
            PresentMode::Immediate => "immediate",
        }
    }

    fn vk(self) -> vk::PresentModeKHR {
        match self {
            PresentMode::Fifo => vk::PresentModeKHR::FIFO,
            PresentMode::Mailbox => vk::PresentModeKHR::MAILBOX,
            PresentMode::Immediate => vk::PresentModeKHR::IMMEDIATE,
        }
    }
}

impl fmt::Display for PresentMode {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for PresentMode {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        PresentMode::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| format!("unknown present mode `{s}` (expected fifo, mailbox or immediate)"))
    }
}

fn handle_error(e: raw_window_handle::HandleError) -> GpuError {
    GpuError::Invalid(format!("the window has no usable native handle: {e}"))
}

/// The instance extensions a surface for `display` needs (`VK_KHR_surface` and the platform's:
/// Xlib, Xcb or Wayland on Linux).
pub fn surface_instance_extensions(display: &impl HasDisplayHandle) -> Result<Vec<&'static CStr>> {
    let raw = display.display_handle().map_err(handle_error)?.as_raw();
    let names = ash_window::enumerate_required_extensions(raw).vk("enumerate surface extensions")?;
    // SAFETY: ash-window returns pointers to ash's `'static` NUL-terminated extension names.
    Ok(names.iter().map(|&p| unsafe { CStr::from_ptr(p) }).collect())
}

/// A `VkSurfaceKHR` for a window. It keeps the window alive, since the surface must not
/// outlive the native window and display connection it was made from.
pub struct Surface {
    /// Keeps the instance alive until the surface is destroyed.
    _dev: Arc<Device>,
    loader: khr::surface::Instance,
    raw: vk::SurfaceKHR,
    _window: Arc<dyn Any + Send + Sync>,
}

impl Surface {
    /// Creates the surface and checks that the context's queue can present to it.
    pub fn new<W>(ctx: &Context, window: Arc<W>) -> Result<Surface>
    where
        W: HasWindowHandle + HasDisplayHandle + Send + Sync + 'static,
    {
        let display = window.display_handle().map_err(handle_error)?.as_raw();
        let handle = window.window_handle().map_err(handle_error)?.as_raw();
        // SAFETY: the handles belong to a live window on that display; `_window` keeps both
        // alive until the surface is destroyed in `Drop`, before the instance (Arc<Device>).
        let raw = unsafe { ash_window::create_surface(ctx.entry(), ctx.instance(), display, handle, None) }
            .vk("vkCreate*SurfaceKHR")?;
        let loader = khr::surface::Instance::new(ctx.entry(), ctx.instance());
        let surface = Surface { _dev: ctx.dev.clone(), loader, raw, _window: window };
        // SAFETY: the queue family index and the surface belong to this physical device/instance.
        let can_present = unsafe { surface.loader.get_physical_device_surface_support(ctx.physical(), ctx.queue_family, raw) }
            .vk("vkGetPhysicalDeviceSurfaceSupportKHR")?;
        if !can_present {
            return Err(GpuError::Invalid(format!(
                "the graphics queue of `{}` cannot present to this window; pick another device with --device",
                ctx.info().name
            )));
        }
        Ok(surface)
    }
}

impl Drop for Surface {
    fn drop(&mut self) {
        // SAFETY: the swapchain made from this surface is destroyed first (it owns the surface
        // and destroys its swapchain in its own Drop before its fields drop).
        unsafe { self.loader.destroy_surface(self.raw, None) };
    }
}

/// The swapchain image a frame draws into. [`Swapchain::frame`] hands it to the recording
/// closure in `TransferDst` use and presents it afterwards.
pub struct SwapchainImage {
    pub(crate) raw: vk::Image,
    pub index: u32,
    pub extent: vk::Extent2D,
    pub format: vk::Format,
}

/// What [`Swapchain::frame`] did.
pub enum FrameOutcome {
    /// The frame was submitted and queued for presentation; `captured` holds the presented
    /// pixels (RGBA8) when a capture was asked for and the swapchain supports it.
    Presented { captured: Option<image::RgbaImage> },
    /// Nothing was drawn: the window is minimized (zero extent) or the swapchain was out of
    /// date and is recreated on the next call.
    Skipped,
}

#[derive(Clone, Copy)]
struct FrameSync {
    cmd: vk::CommandBuffer,
    /// Signalled by the acquire, waited on by the submit.
    image_available: vk::Semaphore,
    /// Signalled when the frame's submission completes.
    in_flight: vk::Fence,
}

pub struct Swapchain {
    dev: Arc<Device>,
    loader: khr::swapchain::Device,
    queue: vk::Queue,
    pool: vk::CommandPool,
    raw: vk::SwapchainKHR,
    images: Vec<vk::Image>,
    /// Signalled by the submit, waited on by the present. One per image, not per frame: the
    /// presentation engine may hold it until that image is acquired again.
    render_finished: Vec<vk::Semaphore>,
    frames: Vec<FrameSync>,
    frame: usize,
    format: vk::SurfaceFormatKHR,
    mode: vk::PresentModeKHR,
    /// Current image size; zero while minimized (no swapchain images then).
    extent: vk::Extent2D,
    /// The window's inner size in pixels, used where the surface leaves the extent to us.
    window_size: vk::Extent2D,
    transfer_src: bool,
    /// Recreate before the next acquire.
    dirty: bool,
    surface: Surface,
}

impl Swapchain {
    /// A swapchain of `width` x `height` (the window's inner size) presenting with `mode`, or
    /// FIFO when the surface does not support `mode`.
    pub fn new(ctx: &Context, surface: Surface, width: u32, height: u32, mode: PresentMode) -> Result<Swapchain> {
        let dev = ctx.dev.clone();
        let physical = ctx.physical();
        // SAFETY: surface and physical device come from the same instance.
        let (formats, modes) = unsafe {
            (
                surface.loader.get_physical_device_surface_formats(physical, surface.raw).vk("vkGetPhysicalDeviceSurfaceFormatsKHR")?,
                surface.loader.get_physical_device_surface_present_modes(physical, surface.raw).vk("vkGetPhysicalDeviceSurfacePresentModesKHR")?,
            )
        };
        let blit_dst = |f: vk::Format| {
            // SAFETY: plain query on a valid physical device.
            let props = unsafe { ctx.instance().get_physical_device_format_properties(physical, f) };
            props.optimal_tiling_features.contains(vk::FormatFeatureFlags::BLIT_DST)
        };
        let format = choose_format(&formats, blit_dst)
            .ok_or_else(|| GpuError::Invalid("the surface offers no color format vkhair can blit to".into()))?;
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
        let pool = unsafe { dev.raw.create_command_pool(&pool_ci, None) }.vk("vkCreateCommandPool")?;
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
        let ai = vk::CommandBufferAllocateInfo::default().command_pool(self.pool).level(vk::CommandBufferLevel::PRIMARY).command_buffer_count(1);
        // SAFETY: valid device, pool and create infos. The fence starts signalled so the first
        // frame's wait returns at once.
        unsafe {
            let cmd = raw.allocate_command_buffers(&ai).vk("vkAllocateCommandBuffers")?[0];
            let image_available = raw.create_semaphore(&vk::SemaphoreCreateInfo::default(), None).vk("vkCreateSemaphore")?;
            let fence_ci = vk::FenceCreateInfo::default().flags(vk::FenceCreateFlags::SIGNALED);
            let in_flight = match raw.create_fence(&fence_ci, None) {
                Ok(f) => f,
                Err(e) => {
                    raw.destroy_semaphore(image_available, None);
                    return Err(GpuError::Vk { call: "vkCreateFence", result: e });
                }
            };
            Ok(FrameSync { cmd, image_available, in_flight })
        }
    }

    pub fn extent(&self) -> vk::Extent2D {
        self.extent
    }

    pub fn format(&self) -> vk::Format {
        self.format.format
    }

    /// The present mode in use (after any fallback).
    pub fn present_mode(&self) -> PresentMode {
        PresentMode::ALL.into_iter().find(|m| m.vk() == self.mode).unwrap_or(PresentMode::Fifo)
    }

    /// The window's inner size changed (zero while minimized): recreate before the next frame.
    pub fn resize(&mut self, width: u32, height: u32) {
        self.window_size = vk::Extent2D { width, height };
        self.dirty = true;
    }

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
        let acquired = unsafe { self.loader.acquire_next_image(self.raw, u64::MAX, f.image_available, vk::Fence::null()) };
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
            Err(r) => return Err(GpuError::Vk { call: "vkAcquireNextImageKHR", result: r }.into()),
        };
        let image = SwapchainImage { raw: self.images[index as usize], index, extent: self.extent, format: self.format.format };
        let readback = if capture && self.transfer_src {
            let size = self.extent.width as u64 * self.extent.height as u64 * 4;
            Some(Buffer::new(ctx, "screenshot", size, vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuToCpu)?)
        } else {
            None
        };
        // SAFETY: the fence is signalled and no longer used by a pending submit; the command
        // buffer's previous submission completed (same fence), so it may be reset.
        unsafe {
            raw.reset_fences(&[f.in_flight]).vk("vkResetFences")?;
            raw.reset_command_buffer(f.cmd, vk::CommandBufferResetFlags::empty()).vk("vkResetCommandBuffer")?;
            let bi = vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
            raw.begin_command_buffer(f.cmd, &bi).vk("vkBeginCommandBuffer")?;
        }
        let cmd = Cmd { dev: &dev, raw: f.cmd };
        // UNDEFINED -> TRANSFER_DST after the acquire semaphore: the barrier's source stage is
        // the semaphore's wait stage (ALL_TRANSFER), which chains the two.
        image_barrier(&cmd, image.raw, vk::ImageLayout::UNDEFINED, vk::ImageLayout::TRANSFER_DST_OPTIMAL, vk::AccessFlags2::NONE, vk::AccessFlags2::TRANSFER_WRITE);
        // A failing `record` still ends, submits and presents so the acquired image and the
        // semaphores stay consistent; its error is returned afterwards.
        let recorded = record(&cmd, &image);
        let mut layout = vk::ImageLayout::TRANSFER_DST_OPTIMAL;
        if let Some(buffer) = &readback {
            image_barrier(&cmd, image.raw, layout, vk::ImageLayout::TRANSFER_SRC_OPTIMAL, vk::AccessFlags2::TRANSFER_WRITE, vk::AccessFlags2::TRANSFER_READ);
            layout = vk::ImageLayout::TRANSFER_SRC_OPTIMAL;
            let region = [vk::BufferImageCopy::default()
                .image_subresource(color_layers())
                .image_extent(vk::Extent3D { width: self.extent.width, height: self.extent.height, depth: 1 })];
            // SAFETY: recording; the image is in TRANSFER_SRC_OPTIMAL and the buffer holds a
            // tightly packed copy of it (4 bytes per pixel).
            unsafe { raw.cmd_copy_image_to_buffer(f.cmd, image.raw, layout, buffer.raw, &region) };
        }
        // After a capture the last access was a read: only an execution dependency is needed.
        let last_write = if readback.is_some() { vk::AccessFlags2::NONE } else { vk::AccessFlags2::TRANSFER_WRITE };
        image_barrier(&cmd, image.raw, layout, vk::ImageLayout::PRESENT_SRC_KHR, last_write, vk::AccessFlags2::NONE);
        let render_finished = self.render_finished[index as usize];
        let wait = [vk::SemaphoreSubmitInfo::default().semaphore(f.image_available).stage_mask(vk::PipelineStageFlags2::ALL_TRANSFER)];
        let signal = [vk::SemaphoreSubmitInfo::default().semaphore(render_finished).stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)];
        let cmds = [vk::CommandBufferSubmitInfo::default().command_buffer(f.cmd)];
        let submit = [vk::SubmitInfo2::default().wait_semaphore_infos(&wait).command_buffer_infos(&cmds).signal_semaphore_infos(&signal)];
        // SAFETY: the command buffer is fully recorded; every resource it uses is kept alive
        // by the caller until the next `frame` (which waits for this fence) or until Drop
        // (which waits for the device). The fence was reset above.
        unsafe {
            raw.end_command_buffer(f.cmd).vk("vkEndCommandBuffer")?;
            raw.queue_submit2(self.queue, &submit, f.in_flight).vk("vkQueueSubmit2")?;
        }
        let wait_present = [render_finished];
        let swapchains = [self.raw];
        let indices = [index];
        let present = vk::PresentInfoKHR::default().wait_semaphores(&wait_present).swapchains(&swapchains).image_indices(&indices);
        // SAFETY: the image was acquired above and is presented once; the semaphore is
        // signalled by the submit just queued.
        match unsafe { self.loader.queue_present(self.queue, &present) } {
            Ok(false) => {}
            Ok(true) | Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => self.dirty = true,
            Err(r) => return Err(GpuError::Vk { call: "vkQueuePresentKHR", result: r }.into()),
        }
        self.frame = (self.frame + 1) % FRAMES_IN_FLIGHT;
        recorded?;
        let captured = match readback {
            Some(buffer) => {
                // SAFETY: the fence belongs to this device.
                unsafe { raw.wait_for_fences(&[f.in_flight], true, u64::MAX) }.vk("vkWaitForFences")?;
                Some(to_rgba(buffer.read()?, self.extent, self.format.format)?)
            }
            None => None,
        };
        Ok(FrameOutcome::Presented { captured })
    }

    /// (Re)creates the swapchain for the surface's current extent. A zero extent (minimized)
    /// leaves no swapchain and keeps `dirty` set so a later frame tries again.
    fn recreate(&mut self) -> Result<()> {
        let dev = self.dev.clone();
        let raw = &dev.raw;
        // SAFETY: waiting for idle guarantees no submitted frame still uses the old images or
        // semaphores (presents queued before were waited on by their queue operations).
        unsafe { raw.device_wait_idle() }.vk("vkDeviceWaitIdle")?;
        let physical = self.dev.physical;
        // SAFETY: surface and physical device come from the same instance.
        let caps = unsafe { self.surface.loader.get_physical_device_surface_capabilities(physical, self.surface.raw) }
            .vk("vkGetPhysicalDeviceSurfaceCapabilitiesKHR")?;
        let extent = if caps.current_extent.width == u32::MAX {
            // The surface (Wayland) lets the swapchain decide: use the window's size.
            vk::Extent2D {
                width: self.window_size.width.clamp(caps.min_image_extent.width, caps.max_image_extent.width),
                height: self.window_size.height.clamp(caps.min_image_extent.height, caps.max_image_extent.height),
            }
        } else {
            caps.current_extent
        };
        if extent.width == 0 || extent.height == 0 || self.window_size.width == 0 || self.window_size.height == 0 {
            self.extent = vk::Extent2D::default();
            self.dirty = true;
            return Ok(());
        }
        if !caps.supported_usage_flags.contains(vk::ImageUsageFlags::TRANSFER_DST) {
            return Err(GpuError::Invalid("swapchain images of this surface cannot be blit targets".into()));
        }
        self.transfer_src = caps.supported_usage_flags.contains(vk::ImageUsageFlags::TRANSFER_SRC);
        let mut usage = vk::ImageUsageFlags::TRANSFER_DST;
        if self.transfer_src {
            usage |= vk::ImageUsageFlags::TRANSFER_SRC;
        }
        let mut count = caps.min_image_count + 1;
        if caps.max_image_count > 0 {
            count = count.min(caps.max_image_count);
        }
        let alpha = [vk::CompositeAlphaFlagsKHR::OPAQUE, vk::CompositeAlphaFlagsKHR::INHERIT, vk::CompositeAlphaFlagsKHR::PRE_MULTIPLIED, vk::CompositeAlphaFlagsKHR::POST_MULTIPLIED]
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
        self.raw = new?;
        // SAFETY: valid swapchain of this device.
        self.images = unsafe { self.loader.get_swapchain_images(self.raw) }.vk("vkGetSwapchainImagesKHR")?;
        for _ in 0..self.images.len() {
            // SAFETY: valid device and create info.
            let s = unsafe { raw.create_semaphore(&vk::SemaphoreCreateInfo::default(), None) }.vk("vkCreateSemaphore")?;
            self.render_finished.push(s);
        }
        self.extent = extent;
        self.dirty = false;
        log::info!("swapchain {}x{} {:?} {:?}, {} images", extent.width, extent.height, self.format.format, self.mode, self.images.len());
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

fn color_layers() -> vk::ImageSubresourceLayers {
    vk::ImageSubresourceLayers { aspect_mask: vk::ImageAspectFlags::COLOR, mip_level: 0, base_array_layer: 0, layer_count: 1 }
}

/// A layout transition of a swapchain image between transfer uses. Stages are ALL_TRANSFER on
/// both sides: the acquire semaphore is waited on at ALL_TRANSFER and the present semaphore is
/// signalled after ALL_COMMANDS, so no other stage touches these images.
fn image_barrier(cmd: &Cmd, image: vk::Image, old: vk::ImageLayout, new: vk::ImageLayout, src: vk::AccessFlags2, dst: vk::AccessFlags2) {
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
    let dep = vk::DependencyInfo::default().image_memory_barriers(&barrier);
    // SAFETY: recording state; the image is a live swapchain image of this device.
    unsafe { cmd.dev.raw.cmd_pipeline_barrier2(cmd.raw, &dep) };
}

/// sRGB 8-bit BGRA or RGBA in the sRGB color space, so the sRGB render target blits to it
/// unchanged; otherwise the first format that can be blitted to (colors will be off).
fn choose_format(formats: &[vk::SurfaceFormatKHR], blit_dst: impl Fn(vk::Format) -> bool) -> Option<vk::SurfaceFormatKHR> {
    let usable: Vec<_> = formats.iter().copied().filter(|f| blit_dst(f.format)).collect();
    for wanted in [vk::Format::B8G8R8A8_SRGB, vk::Format::R8G8B8A8_SRGB] {
        if let Some(f) = usable.iter().find(|f| f.format == wanted && f.color_space == vk::ColorSpaceKHR::SRGB_NONLINEAR) {
            return Some(*f);
        }
    }
    let first = usable.first().copied();
    if let Some(f) = first {
        log::warn!("no sRGB swapchain format; using {:?}, colors will differ from `vkhair render`", f.format);
    }
    first
}

/// Tightly packed pixels of `format` as RGBA8 (swizzles BGRA).
fn to_rgba(mut bytes: Vec<u8>, extent: vk::Extent2D, format: vk::Format) -> Result<image::RgbaImage> {
    bytes.truncate(extent.width as usize * extent.height as usize * 4);
    if matches!(format, vk::Format::B8G8R8A8_SRGB | vk::Format::B8G8R8A8_UNORM) {
        for px in bytes.chunks_exact_mut(4) {
            px.swap(0, 2);
        }
    }
    image::RgbaImage::from_raw(extent.width, extent.height, bytes).ok_or_else(|| GpuError::Invalid("screenshot size mismatch".into()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sf(format: vk::Format) -> vk::SurfaceFormatKHR {
        vk::SurfaceFormatKHR { format, color_space: vk::ColorSpaceKHR::SRGB_NONLINEAR }
    }

    #[test]
    fn prefers_srgb_bgra_then_rgba() {
        let all = [sf(vk::Format::B8G8R8A8_UNORM), sf(vk::Format::R8G8B8A8_SRGB), sf(vk::Format::B8G8R8A8_SRGB)];
        assert_eq!(choose_format(&all, |_| true).unwrap().format, vk::Format::B8G8R8A8_SRGB);
        assert_eq!(choose_format(&all[..2], |_| true).unwrap().format, vk::Format::R8G8B8A8_SRGB);
        assert_eq!(choose_format(&all[..1], |_| true).unwrap().format, vk::Format::B8G8R8A8_UNORM);
        assert!(choose_format(&all, |_| false).is_none());
    }

    #[test]
    fn present_modes_parse_and_print() {
        for m in PresentMode::ALL {
            assert_eq!(m.name().parse::<PresentMode>(), Ok(m));
        }
        assert!("vsync".parse::<PresentMode>().is_err());
    }

    #[test]
    fn bgra_readback_is_swizzled() {
        let img = to_rgba(vec![1, 2, 3, 4, 9, 9], vk::Extent2D { width: 1, height: 1 }, vk::Format::B8G8R8A8_SRGB).unwrap();
        assert_eq!(img.get_pixel(0, 0).0, [3, 2, 1, 4]);
    }
}
