//! A minimal ash application with its own instance, device, images and geometry (a box), which
//! asks vkhair to draw hair into the same color and depth images. Shared by the example's
//! `main.rs` and by `tests/embed.rs`, which compares its frame with `vkhair render`'s.
//!
//! What vkhair needs from the application: the features and extensions a `DeviceRequest` lists
//! enabled on its device, a context made on that device (`Context::from_external`), its color
//! and depth images wrapped (`Image::from_raw`) into `RenderTargets::from_images`, and a
//! command buffer to record into (`Context::record`). The images go in and come back in
//! `COLOR_ATTACHMENT_OPTIMAL` and `DEPTH_STENCIL_ATTACHMENT_OPTIMAL`.

mod box_pass;
mod vulkan;

use anyhow::{anyhow, Context as _, Result};
use ash::vk;
use box_pass::{inner_rect, BoxPass};
use glam::Vec3;
use std::sync::{Arc, Mutex};
use vkhair::gpu::{Allocator, Context, DeviceRequest, ExternalDevice, Image, ImageDesc, VulkanCap};
use vkhair::render::{default_frame_state, FrameState, RenderSettings, RenderTargets, Renderer};
use vkhair::scene::Scene;
use vulkan::{buffer, copy_to_buffer, image, make_instance, shared_allocator, AppObjects};

/// What the application draws.
pub struct Options {
    pub width: u32,
    pub height: u32,
    /// The application's box in front of the lower half of the hair.
    pub with_box: bool,
    /// vkhair's hair (without it, the application's frame alone).
    pub hair: bool,
    /// The Vulkan version the application makes its instance and device for (`None`: the
    /// loader's, up to 1.3).
    pub vulkan: Option<VulkanCap>,
    /// The Khronos validation layer with synchronization validation, its messages returned.
    pub validation: bool,
    /// The application's own gpu-allocator, which vkhair then allocates from too (without it
    /// vkhair makes one of its own on the device).
    pub shared_allocator: bool,
    /// How vkhair draws the hair (the size and samples are the application's images').
    pub settings: RenderSettings,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            width: 640,
            height: 480,
            with_box: true,
            hair: true,
            vulkan: None,
            validation: false,
            shared_allocator: false,
            settings: RenderSettings::default(),
        }
    }
}

/// The finished frame (the test reads every field, the example's `main` some).
#[allow(dead_code)]
pub struct Output {
    pub image: image::RgbaImage,
    /// The validation layer's warnings and errors.
    pub messages: Vec<String>,
    /// The scene the hair came from (the built-in groom, without vkhair's head).
    pub scene: Scene,
    /// The settings and frame vkhair drew.
    pub settings: RenderSettings,
    pub state: FrameState,
    /// A pixel rectangle `(x0, y0, x1, y1)` inside the box's front face (when drawn).
    pub box_pixels: Option<(u32, u32, u32, u32)>,
    pub device: String,
    /// How vkhair records its rendering scopes on the application's device.
    pub rendering: vkhair::gpu::Via,
    /// With the shared allocator: its live allocations while vkhair's renderer exists, and
    /// after vkhair's objects are dropped.
    pub shared_allocations: Option<(usize, usize)>,
}

const COLOR_FORMAT: vk::Format = vk::Format::R8G8B8A8_SRGB;
const DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT;

/// Renders one frame: the application's box, then vkhair's hair over it.
pub fn run(options: &Options) -> Result<Output> {
    let messages = Arc::new(Mutex::new(Vec::new()));
    // SAFETY: the application's Vulkan code; every object is destroyed below in reverse order,
    // after the GPU is idle and after vkhair's context and resources are dropped.
    unsafe {
        let entry = ash::Entry::load()?;
        let loader = entry
            .try_enumerate_instance_version()?
            .unwrap_or(vk::API_VERSION_1_0);
        let api_version = match options.vulkan.and_then(|c| c.version) {
            Some(v) => v.min(loader),
            None => loader.min(vk::API_VERSION_1_3),
        };
        let (instance, messenger) = make_instance(&entry, api_version, options, &messages)?;
        let physical = instance
            .enumerate_physical_devices()?
            .into_iter()
            .next()
            .ok_or_else(|| anyhow!("no Vulkan device"))?;

        // The device, with what vkhair asks for enabled.
        let cap = options.vulkan.unwrap_or_default();
        let request = DeviceRequest::capped(&instance, physical, api_version, cap)?;
        let family = request.queue_family();
        let priorities = [1.0];
        let queues = [vk::DeviceQueueCreateInfo::default()
            .queue_family_index(family)
            .queue_priorities(&priorities)];
        let features = request.features();
        let extensions: Vec<_> = request.extensions().iter().map(|e| e.as_ptr()).collect();
        let mut chain = request.chain();
        let device_info = chain.extend(
            vk::DeviceCreateInfo::default()
                .queue_create_infos(&queues)
                .enabled_extension_names(&extensions)
                .enabled_features(&features),
        );
        let device = instance.create_device(physical, &device_info, None)?;
        let queue = device.get_device_queue(family, 0);

        let result = draw(
            &entry, &instance, physical, &device, family, queue, &request, options,
        );
        device.device_wait_idle()?;
        device.destroy_device(None);
        if let Some((utils, m)) = messenger {
            utils.destroy_debug_utils_messenger(m, None);
        }
        instance.destroy_instance(None);
        let mut out = result?;
        out.messages = messages.lock().unwrap().clone();
        Ok(out)
    }
}

/// The application's frame on its device, and vkhair's hair in it.
#[allow(clippy::too_many_arguments)]
unsafe fn draw(
    entry: &ash::Entry,
    instance: &ash::Instance,
    physical: vk::PhysicalDevice,
    device: &ash::Device,
    family: u32,
    queue: vk::Queue,
    request: &DeviceRequest,
    options: &Options,
) -> Result<Output> {
    let (w, h) = (options.width, options.height);
    let memory = instance.get_physical_device_memory_properties(physical);
    let mut app = AppObjects::default();
    let result = (|| -> Result<Output> {
        // The application's images: an sRGB color it reads back and a depth.
        let (color, color_memory) = image(
            device,
            &memory,
            COLOR_FORMAT,
            vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC,
            (w, h),
        )?;
        app.images.push((color, color_memory));
        let (depth, depth_memory) = image(
            device,
            &memory,
            DEPTH_FORMAT,
            vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT,
            (w, h),
        )?;
        app.images.push((depth, depth_memory));

        // vkhair on the application's device, drawing into its images.
        let allocator = options
            .shared_allocator
            .then(|| shared_allocator(instance, device, physical))
            .transpose()?;
        let ctx = Context::from_external(
            ExternalDevice {
                entry: entry.clone(),
                instance: instance.clone(),
                physical_device: physical,
                device: device.clone(),
                queue_family_index: family,
                queue,
                allocator: allocator.clone(),
            },
            request,
        )?;
        let usage = |u| ImageDesc::new(w, h, COLOR_FORMAT, u);
        let color_target = Image::from_raw(
            &ctx,
            color,
            usage(vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC),
        )?;
        let depth_target = Image::from_raw(
            &ctx,
            depth,
            ImageDesc::new(
                w,
                h,
                DEPTH_FORMAT,
                vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT,
            ),
        )?;
        let settings = RenderSettings {
            width: w,
            height: h,
            samples: 1,
            ..options.settings.clone()
        };
        let targets = RenderTargets::from_images(
            &ctx,
            color_target,
            None,
            depth_target,
            settings.transparency,
        )?;
        let mut scene = vkhair::scene::load_scene(None, None)?;
        scene.head = None; // the application draws its own geometry
        let guides = settings.guides_for(&scene)?;
        let renderer = Renderer::new(&ctx, targets.formats, &scene, guides.as_ref(), &settings)?;

        // The application's camera: its own matrices, here those vkhair would frame the scene
        // with, and the light vkhair orbits.
        let framed = default_frame_state(&scene, &settings);
        let m = framed.view_matrices();
        let state = FrameState::from_matrices(m.view, m.proj, framed.light, settings.time, (w, h));
        renderer.update(&state)?;

        // The box: in front of the lower half of the hair, a fifth of the scene deep.
        let (lo, hi) = scene.bounds();
        let size = hi - lo;
        let box_lo = Vec3::new(lo.x + 0.3 * size.x, lo.y + 0.15 * size.y, hi.z);
        let box_hi = Vec3::new(
            hi.x - 0.3 * size.x,
            lo.y + 0.55 * size.y,
            hi.z + 0.2 * size.z,
        );
        let box_pixels = options
            .with_box
            .then(|| inner_rect(m.proj * m.view, box_lo, box_hi, (w, h)));
        let geometry = BoxPass::new(device, &memory, (color, depth), (w, h), &mut app)?;

        let pool = device.create_command_pool(
            &vk::CommandPoolCreateInfo::default().queue_family_index(family),
            None,
        )?;
        app.pool = pool;
        let cb = device.allocate_command_buffers(
            &vk::CommandBufferAllocateInfo::default()
                .command_pool(pool)
                .command_buffer_count(1),
        )?[0];
        device.begin_command_buffer(cb, &vk::CommandBufferBeginInfo::default())?;
        // 1. The application's pass: clear, the box; its images end in the attachment layouts.
        geometry.record(
            device,
            cb,
            m.proj * m.view,
            options.with_box.then_some((box_lo, box_hi)),
        );
        // 2. vkhair's passes into the same command buffer and images.
        if options.hair {
            let cmd = ctx.record(cb);
            renderer.render_frame(&cmd, &targets, &state);
            cmd.finish()?;
        }
        // 3. A pass of the application's over the finished frame (an overlay would go here):
        //    it takes both images in the attachment layouts vkhair leaves them in.
        geometry.record_over(device, cb);
        // 4. The application reads its color back.
        let (readback, readback_memory) = buffer(
            device,
            &memory,
            w as u64 * h as u64 * 4,
            vk::BufferUsageFlags::TRANSFER_DST,
        )?;
        app.buffers.push((readback, readback_memory));
        copy_to_buffer(device, cb, color, readback, (w, h));
        device.end_command_buffer(cb)?;
        let fence = device.create_fence(&vk::FenceCreateInfo::default(), None)?;
        let submitted = device.queue_submit(
            queue,
            &[vk::SubmitInfo::default().command_buffers(&[cb])],
            fence,
        );
        let waited = submitted.and_then(|_| device.wait_for_fences(&[fence], true, u64::MAX));
        device.destroy_fence(fence, None);
        waited?;
        let bytes = w as usize * h as usize * 4;
        let mapped = device.map_memory(
            readback_memory,
            0,
            bytes as u64,
            vk::MemoryMapFlags::empty(),
        )?;
        let pixels = std::slice::from_raw_parts(mapped as *const u8, bytes).to_vec();
        device.unmap_memory(readback_memory);
        let image = image::RgbaImage::from_raw(w, h, pixels).context("readback size")?;
        let device_name = ctx.info().name.clone();
        let rendering = ctx.info().rendering;
        let live =
            |a: &Arc<Mutex<Allocator>>| a.lock().unwrap().generate_report().allocations.len();
        let during = allocator.as_ref().map(live);
        // vkhair's objects go before the application destroys its device.
        drop((renderer, targets, ctx));
        let shared_allocations = allocator.as_ref().map(|a| (during.unwrap(), live(a)));
        drop(allocator);
        Ok(Output {
            image,
            messages: Vec::new(),
            scene,
            settings,
            state,
            box_pixels,
            device: device_name,
            rendering,
            shared_allocations,
        })
    })();
    device.device_wait_idle()?;
    app.destroy(device);
    result
}
