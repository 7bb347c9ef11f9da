//! RAII buffers, images and samplers backed by gpu-allocator.
//!
//! Every allocation is freed explicitly in `Drop` (gpu-allocator logs any it still holds at
//! shutdown, so a forgotten free shows up as a leak report).

use super::context::{Context, Device};
use super::error::{GpuError, VkContext};
use super::Result;
use ash::vk;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme};
use gpu_allocator::MemoryLocation;
use std::sync::atomic::Ordering;
use std::sync::Arc;

fn allocate(
    dev: &Device,
    name: &str,
    requirements: vk::MemoryRequirements,
    location: MemoryLocation,
    linear: bool,
) -> Result<Allocation> {
    dev.allocator
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .allocate(&AllocationCreateDesc {
            name,
            requirements,
            location,
            linear,
            allocation_scheme: AllocationScheme::GpuAllocatorManaged,
        })
        .map_err(|error| GpuError::Alloc {
            name: name.to_string(),
            bytes: requirements.size,
            error,
        })
}

fn free(dev: &Device, allocation: Option<Allocation>) {
    if let Some(a) = allocation {
        if let Err(e) = dev
            .allocator
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .free(a)
        {
            log::error!("freeing GPU memory failed: {e}");
        }
    }
}

/// A buffer and its memory.
pub struct Buffer {
    dev: Arc<Device>,
    pub(crate) raw: vk::Buffer,
    allocation: Option<Allocation>,
    size: u64,
}

impl Buffer {
    /// An uninitialised buffer of `size` bytes (at least 16: one texel of any format a
    /// [`super::BufferView`] reads, so even an empty buffer can be viewed).
    pub fn new(
        ctx: &Context,
        name: &str,
        size: u64,
        usage: vk::BufferUsageFlags,
        location: MemoryLocation,
    ) -> Result<Buffer> {
        let dev = &ctx.dev;
        let size = size.max(16);
        // Before vkCreateBuffer: a clear error rather than an invalid descriptor or a failed
        // allocation.
        ctx.info().memory.check_buffer(name, size, usage)?;
        let ci = vk::BufferCreateInfo::default()
            .size(size)
            .usage(usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE);
        // SAFETY: valid device and create info.
        let raw = unsafe { dev.raw.create_buffer(&ci, None) }.vk("vkCreateBuffer")?;
        // SAFETY: `raw` was just created on this device.
        let requirements = unsafe { dev.raw.get_buffer_memory_requirements(raw) };
        let allocation = match allocate(dev, name, requirements, location, true) {
            Ok(a) => a,
            Err(e) => {
                // SAFETY: the buffer is unused and unbound.
                unsafe { dev.raw.destroy_buffer(raw, None) };
                return Err(e);
            }
        };
        // SAFETY: memory and offset come from an allocation sized by the buffer's requirements.
        unsafe {
            dev.raw
                .bind_buffer_memory(raw, allocation.memory(), allocation.offset())
        }
        .vk("vkBindBufferMemory")?;
        dev.stats
            .buffer_bytes
            .fetch_add(allocation.size(), Ordering::Relaxed);
        Ok(Buffer {
            dev: dev.clone(),
            raw,
            allocation: Some(allocation),
            size,
        })
    }

    /// A device-local buffer filled with `data` through a staging copy (the path a discrete GPU
    /// needs; lavapipe has one memory type, so it would hide a missing copy).
    pub fn with_data(
        ctx: &Context,
        name: &str,
        data: &[u8],
        usage: vk::BufferUsageFlags,
    ) -> Result<Buffer> {
        if data.is_empty() {
            // Nothing to copy (a zero-size copy is invalid); the buffer keeps its minimum size.
            return Buffer::new(ctx, name, 0, usage, MemoryLocation::GpuOnly);
        }
        let buffer = Buffer::new(
            ctx,
            name,
            data.len() as u64,
            usage | vk::BufferUsageFlags::TRANSFER_DST,
            MemoryLocation::GpuOnly,
        )?;
        let staging = Buffer::new(
            ctx,
            &format!("{name} (staging)"),
            data.len() as u64,
            vk::BufferUsageFlags::TRANSFER_SRC,
            MemoryLocation::CpuToGpu,
        )?;
        staging.write(0, data)?;
        ctx.submit_and_wait(|cmd| {
            cmd.copy_buffer(&staging, &buffer, data.len() as u64);
            Ok(())
        })?;
        Ok(buffer)
    }

    /// The size in bytes, after the 16-byte minimum of [`Buffer::new`].
    pub fn size(&self) -> u64 {
        self.size
    }

    /// Copies `data` into a host-visible buffer at `offset`; counts as uploaded bytes.
    pub fn write(&self, offset: u64, data: &[u8]) -> Result<()> {
        let mapped = self.mapped()?;
        let start = offset as usize;
        let end = start
            .checked_add(data.len())
            .filter(|&e| e as u64 <= self.size)
            .ok_or_else(|| {
                GpuError::Invalid(format!(
                    "write of {} bytes at {offset} past a {}-byte buffer",
                    data.len(),
                    self.size
                ))
            })?;
        // SAFETY: `mapped` points to at least `size` host-visible bytes that stay mapped while
        // the allocation lives; the range was bounds-checked; the GPU is not using the range
        // (callers write only between submissions or into per-frame copies).
        unsafe { std::ptr::copy_nonoverlapping(data.as_ptr(), mapped.add(start), end - start) };
        self.dev
            .stats
            .uploaded_bytes
            .fetch_add(data.len() as u64, Ordering::Relaxed);
        Ok(())
    }

    /// Reads a host-visible buffer (e.g. `GpuToCpu`) after the GPU has finished writing it.
    pub fn read(&self) -> Result<Vec<u8>> {
        let mapped = self.mapped()?;
        let mut out = vec![0u8; self.size as usize];
        // SAFETY: `mapped` covers `size` bytes; host-coherent memory is current once the
        // submission that wrote it has been waited for.
        unsafe { std::ptr::copy_nonoverlapping(mapped, out.as_mut_ptr(), out.len()) };
        Ok(out)
    }

    fn mapped(&self) -> Result<*mut u8> {
        self.allocation
            .as_ref()
            .and_then(|a| a.mapped_ptr())
            .map(|p| p.as_ptr() as *mut u8)
            .ok_or_else(|| GpuError::Invalid("buffer is not host-visible".into()))
    }
}

impl Drop for Buffer {
    fn drop(&mut self) {
        if let Some(a) = &self.allocation {
            self.dev
                .stats
                .buffer_bytes
                .fetch_sub(a.size(), Ordering::Relaxed);
        }
        // SAFETY: owners drop buffers only when no pending GPU work uses them (they wait for
        // the queue or the frame's fence first).
        unsafe { self.dev.raw.destroy_buffer(self.raw, None) };
        free(&self.dev, self.allocation.take());
    }
}

/// How an image is made.
#[derive(Debug, Clone, Copy)]
pub struct ImageDesc {
    /// Width in texels (an image of width 0 is made 1 wide).
    pub width: u32,
    /// Height in texels (an image of height 0 is made 1 high).
    pub height: u32,
    /// The texel format, also the view's.
    pub format: vk::Format,
    /// Every way the image is used, including as a transfer source or destination.
    pub usage: vk::ImageUsageFlags,
    /// Samples per texel (`TYPE_1` unless multisampled).
    pub samples: vk::SampleCountFlags,
    /// Array layers (a 2D-array view when > 1).
    pub layers: u32,
}

impl ImageDesc {
    /// A single-sampled, single-layer image description.
    pub fn new(width: u32, height: u32, format: vk::Format, usage: vk::ImageUsageFlags) -> Self {
        ImageDesc {
            width,
            height,
            format,
            usage,
            samples: vk::SampleCountFlags::TYPE_1,
            layers: 1,
        }
    }
}

/// A 2D image, its memory and a view of all its layers.
pub struct Image {
    dev: Arc<Device>,
    pub(crate) raw: vk::Image,
    pub(crate) view: vk::ImageView,
    /// `None` for an application's image ([`Image::from_raw`]): vkhair destroys only its view.
    allocation: Option<Allocation>,
    pub(crate) desc: ImageDesc,
}

pub(crate) fn aspect_of(format: vk::Format) -> vk::ImageAspectFlags {
    match format {
        vk::Format::D16_UNORM | vk::Format::D32_SFLOAT | vk::Format::X8_D24_UNORM_PACK32 => {
            vk::ImageAspectFlags::DEPTH
        }
        vk::Format::D24_UNORM_S8_UINT | vk::Format::D32_SFLOAT_S8_UINT => {
            vk::ImageAspectFlags::DEPTH | vk::ImageAspectFlags::STENCIL
        }
        _ => vk::ImageAspectFlags::COLOR,
    }
}

/// Bytes per texel of the formats vkhair makes images of (`None`: not checked).
fn texel_bytes(format: vk::Format) -> Option<u64> {
    use vk::Format as F;
    match format {
        F::R8G8B8A8_UNORM | F::R8G8B8A8_SRGB | F::B8G8R8A8_UNORM | F::B8G8R8A8_SRGB => Some(4),
        F::D32_SFLOAT | F::R32_SFLOAT | F::R16G16_SFLOAT => Some(4),
        F::R32G32_SFLOAT | F::R16G16B16A16_SFLOAT => Some(8),
        F::R32G32B32A32_SFLOAT => Some(16),
        _ => None,
    }
}

/// A clear error for an image larger than the device allows for one resource (e.g. a huge
/// `--width`/`--height` with MSAA), instead of a validation warning and an allocation failure.
fn check_resource_size(ctx: &Context, name: &str, desc: &ImageDesc) -> Result<()> {
    let Some(texel) = texel_bytes(desc.format) else {
        return Ok(());
    };
    // SAFETY: valid physical device; a plain query.
    let props = unsafe {
        ctx.instance().get_physical_device_image_format_properties(
            ctx.physical(),
            desc.format,
            vk::ImageType::TYPE_2D,
            vk::ImageTiling::OPTIMAL,
            desc.usage,
            vk::ImageCreateFlags::empty(),
        )
    };
    // An unsupported combination is for vkCreateImage to report.
    let Ok(props) = props else { return Ok(()) };
    let bytes = desc.width.max(1) as u64
        * desc.height.max(1) as u64
        * desc.layers.max(1) as u64
        * desc.samples.as_raw().max(1) as u64
        * texel;
    if bytes > props.max_resource_size {
        return Err(GpuError::Invalid(format!(
            "image `{name}` ({}x{}, {} sample(s)) needs {bytes} bytes, more than the {} this \
             device allows for one image; use a smaller size or fewer MSAA samples",
            desc.width,
            desc.height,
            desc.samples.as_raw(),
            props.max_resource_size
        )));
    }
    Ok(())
}

impl Image {
    /// A device-local image made as `desc` says, with undefined contents (in `Undefined` use),
    /// and a view of all its layers; `name` labels its memory in errors and leak reports. An
    /// image larger than the device's `maxResourceSize` is refused before allocating.
    pub fn new(ctx: &Context, name: &str, desc: ImageDesc) -> Result<Image> {
        let dev = &ctx.dev;
        check_resource_size(ctx, name, &desc)?;
        let ci = vk::ImageCreateInfo::default()
            .image_type(vk::ImageType::TYPE_2D)
            .format(desc.format)
            .extent(vk::Extent3D {
                width: desc.width.max(1),
                height: desc.height.max(1),
                depth: 1,
            })
            .mip_levels(1)
            .array_layers(desc.layers.max(1))
            .samples(desc.samples)
            .tiling(vk::ImageTiling::OPTIMAL)
            .usage(desc.usage)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        // SAFETY: valid device and create info.
        let raw = unsafe { dev.raw.create_image(&ci, None) }.vk("vkCreateImage")?;
        // SAFETY: `raw` was just created on this device.
        let requirements = unsafe { dev.raw.get_image_memory_requirements(raw) };
        let allocation = match allocate(dev, name, requirements, MemoryLocation::GpuOnly, false) {
            Ok(a) => a,
            Err(e) => {
                // SAFETY: unused, unbound image.
                unsafe { dev.raw.destroy_image(raw, None) };
                return Err(e);
            }
        };
        // SAFETY: allocation sized by the image's requirements.
        unsafe {
            dev.raw
                .bind_image_memory(raw, allocation.memory(), allocation.offset())
        }
        .vk("vkBindImageMemory")?;
        let view = match create_view(dev, raw, &desc) {
            Ok(v) => v,
            Err(e) => {
                // SAFETY: the image is not in use; its memory goes with it.
                unsafe { dev.raw.destroy_image(raw, None) };
                free(dev, Some(allocation));
                return Err(e);
            }
        };
        dev.stats
            .image_bytes
            .fetch_add(allocation.size(), Ordering::Relaxed);
        Ok(Image {
            dev: dev.clone(),
            raw,
            view,
            allocation: Some(allocation),
            desc,
        })
    }

    /// An application's image, which vkhair draws into through a view of its own: for
    /// `RenderTargets::from_images`.
    ///
    /// # Safety
    ///
    /// `image` must be a valid image of `ctx`'s device made with `desc`'s extent, format,
    /// samples and usage (one mip level, `desc.layers` layers), and it must outlive the returned
    /// [`Image`] and every command recorded with it.
    pub unsafe fn from_raw(ctx: &Context, image: vk::Image, desc: ImageDesc) -> Result<Image> {
        let view = create_view(&ctx.dev, image, &desc)?;
        Ok(Image {
            dev: ctx.dev.clone(),
            raw: image,
            view,
            allocation: None,
            desc,
        })
    }

    /// How the image was made.
    pub fn desc(&self) -> &ImageDesc {
        &self.desc
    }

    /// The size in texels from [`ImageDesc`]'s width and height.
    pub fn extent(&self) -> vk::Extent2D {
        vk::Extent2D {
            width: self.desc.width,
            height: self.desc.height,
        }
    }
}

impl Drop for Image {
    fn drop(&mut self) {
        if let Some(a) = &self.allocation {
            self.dev
                .stats
                .image_bytes
                .fetch_sub(a.size(), Ordering::Relaxed);
        }
        // Framebuffers of the render-pass path that use the view go first.
        self.dev.render_passes.forget_view(&self.dev.raw, self.view);
        // SAFETY: owners drop images only when no pending GPU work uses them; an
        // application's image is the application's to destroy.
        unsafe {
            self.dev.raw.destroy_image_view(self.view, None);
            if self.allocation.is_some() {
                self.dev.raw.destroy_image(self.raw, None);
            }
        }
        free(&self.dev, self.allocation.take());
    }
}

/// A view of the whole of `image`, of `desc`'s format and layers.
fn create_view(dev: &Device, image: vk::Image, desc: &ImageDesc) -> Result<vk::ImageView> {
    let view_ci = vk::ImageViewCreateInfo::default()
        .image(image)
        .view_type(if desc.layers > 1 {
            vk::ImageViewType::TYPE_2D_ARRAY
        } else {
            vk::ImageViewType::TYPE_2D
        })
        .format(desc.format)
        .subresource_range(vk::ImageSubresourceRange {
            aspect_mask: aspect_of(desc.format),
            base_mip_level: 0,
            level_count: 1,
            base_array_layer: 0,
            layer_count: desc.layers.max(1),
        });
    // SAFETY: the image is bound to memory; the view matches its format and layers.
    unsafe { dev.raw.create_image_view(&view_ci, None) }.vk("vkCreateImageView")
}

/// A sampler: clamp to edge, nearest or linear filtering.
pub struct Sampler {
    dev: Arc<Device>,
    pub(crate) raw: vk::Sampler,
}

impl Sampler {
    /// A sampler with linear filtering when `linear`, else nearest, reading mip level 0 only.
    pub fn new(ctx: &Context, linear: bool) -> Result<Sampler> {
        let filter = if linear {
            vk::Filter::LINEAR
        } else {
            vk::Filter::NEAREST
        };
        let ci = vk::SamplerCreateInfo::default()
            .mag_filter(filter)
            .min_filter(filter)
            .mipmap_mode(vk::SamplerMipmapMode::NEAREST)
            .address_mode_u(vk::SamplerAddressMode::CLAMP_TO_EDGE)
            .address_mode_v(vk::SamplerAddressMode::CLAMP_TO_EDGE)
            .address_mode_w(vk::SamplerAddressMode::CLAMP_TO_EDGE)
            .max_lod(0.0);
        // SAFETY: valid device and create info.
        let raw = unsafe { ctx.dev.raw.create_sampler(&ci, None) }.vk("vkCreateSampler")?;
        Ok(Sampler {
            dev: ctx.dev.clone(),
            raw,
        })
    }
}

impl Drop for Sampler {
    fn drop(&mut self) {
        // SAFETY: no pending GPU work uses the sampler when its owner drops it.
        unsafe { self.dev.raw.destroy_sampler(self.raw, None) };
    }
}
