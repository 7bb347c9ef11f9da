//! The application's plain Vulkan: its instance with a validation messenger, memory for its
//! images and buffers, the objects it destroys together, and the readback copy.

use anyhow::{anyhow, Result};
use ash::{ext, vk};
use gpu_allocator::vulkan::{Allocator, AllocatorCreateDesc};
use std::ffi::{c_void, CStr};
use std::sync::{Arc, Mutex};

use super::Options;

/// The instance's validation messenger, when validation is on.
pub type Messenger = Option<(ext::debug_utils::Instance, vk::DebugUtilsMessengerEXT)>;

pub unsafe fn make_instance(
    entry: &ash::Entry,
    api_version: u32,
    options: &Options,
    messages: &Arc<Mutex<Vec<String>>>,
) -> Result<(ash::Instance, Messenger)> {
    let app_info = vk::ApplicationInfo::default()
        .application_name(c"embed_ash")
        .api_version(api_version);
    let layer = c"VK_LAYER_KHRONOS_validation";
    let have_layer = entry
        .enumerate_instance_layer_properties()?
        .iter()
        .any(|l| l.layer_name_as_c_str() == Ok(layer));
    let validate = options.validation && have_layer;
    if options.validation && !have_layer {
        return Err(anyhow!("the Khronos validation layer is not installed"));
    }
    let layers = [layer.as_ptr()];
    let extensions = [ext::debug_utils::NAME.as_ptr()];
    let enables = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
    let mut features = vk::ValidationFeaturesEXT::default().enabled_validation_features(&enables);
    let mut info = vk::InstanceCreateInfo::default().application_info(&app_info);
    if validate {
        info = info
            .enabled_layer_names(&layers)
            .enabled_extension_names(&extensions)
            .push_next(&mut features);
    }
    let instance = entry.create_instance(&info, None)?;
    if !validate {
        return Ok((instance, None));
    }
    let utils = ext::debug_utils::Instance::new(entry, &instance);
    let messenger = utils.create_debug_utils_messenger(
        &vk::DebugUtilsMessengerCreateInfoEXT::default()
            .message_severity(
                vk::DebugUtilsMessageSeverityFlagsEXT::WARNING
                    | vk::DebugUtilsMessageSeverityFlagsEXT::ERROR,
            )
            .message_type(
                vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
                    | vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION,
            )
            .pfn_user_callback(Some(on_message))
            .user_data(Arc::as_ptr(messages) as *mut c_void),
        None,
    )?;
    Ok((instance, Some((utils, messenger))))
}

unsafe extern "system" fn on_message(
    _severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    _kind: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user: *mut c_void,
) -> vk::Bool32 {
    let messages = &*(user as *const Mutex<Vec<String>>);
    let text = CStr::from_ptr((*data).p_message)
        .to_string_lossy()
        .into_owned();
    eprintln!("validation: {text}");
    messages.lock().unwrap().push(text);
    vk::FALSE
}

/// The application's own objects, destroyed together.
#[derive(Default)]
pub struct AppObjects {
    pub images: Vec<(vk::Image, vk::DeviceMemory)>,
    pub buffers: Vec<(vk::Buffer, vk::DeviceMemory)>,
    pub views: Vec<vk::ImageView>,
    pub render_pass: vk::RenderPass,
    pub over_pass: vk::RenderPass,
    pub framebuffer: vk::Framebuffer,
    pub layout: vk::PipelineLayout,
    pub pipeline: vk::Pipeline,
    pub modules: Vec<vk::ShaderModule>,
    pub pool: vk::CommandPool,
}

impl AppObjects {
    pub unsafe fn destroy(self, device: &ash::Device) {
        device.destroy_command_pool(self.pool, None);
        device.destroy_pipeline(self.pipeline, None);
        device.destroy_pipeline_layout(self.layout, None);
        for m in self.modules {
            device.destroy_shader_module(m, None);
        }
        device.destroy_framebuffer(self.framebuffer, None);
        device.destroy_render_pass(self.render_pass, None);
        device.destroy_render_pass(self.over_pass, None);
        for v in self.views {
            device.destroy_image_view(v, None);
        }
        for (b, m) in self.buffers {
            device.destroy_buffer(b, None);
            device.free_memory(m, None);
        }
        for (i, m) in self.images {
            device.destroy_image(i, None);
            device.free_memory(m, None);
        }
    }
}

fn memory_type(
    memory: &vk::PhysicalDeviceMemoryProperties,
    bits: u32,
    flags: vk::MemoryPropertyFlags,
) -> Result<u32> {
    (0..memory.memory_type_count)
        .find(|&i| {
            bits & (1 << i) != 0
                && memory.memory_types[i as usize]
                    .property_flags
                    .contains(flags)
        })
        .ok_or_else(|| anyhow!("no memory type {flags:?}"))
}

pub unsafe fn image(
    device: &ash::Device,
    memory: &vk::PhysicalDeviceMemoryProperties,
    format: vk::Format,
    usage: vk::ImageUsageFlags,
    (w, h): (u32, u32),
) -> Result<(vk::Image, vk::DeviceMemory)> {
    let image = device.create_image(
        &vk::ImageCreateInfo::default()
            .image_type(vk::ImageType::TYPE_2D)
            .format(format)
            .extent(vk::Extent3D {
                width: w,
                height: h,
                depth: 1,
            })
            .mip_levels(1)
            .array_layers(1)
            .samples(vk::SampleCountFlags::TYPE_1)
            .usage(usage),
        None,
    )?;
    let req = device.get_image_memory_requirements(image);
    let kind = memory_type(
        memory,
        req.memory_type_bits,
        vk::MemoryPropertyFlags::DEVICE_LOCAL,
    )?;
    let mem = device.allocate_memory(
        &vk::MemoryAllocateInfo::default()
            .allocation_size(req.size)
            .memory_type_index(kind),
        None,
    )?;
    device.bind_image_memory(image, mem, 0)?;
    Ok((image, mem))
}

pub unsafe fn buffer(
    device: &ash::Device,
    memory: &vk::PhysicalDeviceMemoryProperties,
    size: u64,
    usage: vk::BufferUsageFlags,
) -> Result<(vk::Buffer, vk::DeviceMemory)> {
    let buffer = device.create_buffer(
        &vk::BufferCreateInfo::default().size(size).usage(usage),
        None,
    )?;
    let req = device.get_buffer_memory_requirements(buffer);
    let kind = memory_type(
        memory,
        req.memory_type_bits,
        vk::MemoryPropertyFlags::HOST_VISIBLE | vk::MemoryPropertyFlags::HOST_COHERENT,
    )?;
    let mem = device.allocate_memory(
        &vk::MemoryAllocateInfo::default()
            .allocation_size(req.size)
            .memory_type_index(kind),
        None,
    )?;
    device.bind_buffer_memory(buffer, mem, 0)?;
    Ok((buffer, mem))
}

/// Copies the color image (in `COLOR_ATTACHMENT_OPTIMAL`, after vkhair's passes) to `buffer`.
pub unsafe fn copy_to_buffer(
    device: &ash::Device,
    cb: vk::CommandBuffer,
    image: vk::Image,
    buffer: vk::Buffer,
    (w, h): (u32, u32),
) {
    let range = vk::ImageSubresourceRange {
        aspect_mask: vk::ImageAspectFlags::COLOR,
        base_mip_level: 0,
        level_count: 1,
        base_array_layer: 0,
        layer_count: 1,
    };
    let to_transfer = vk::ImageMemoryBarrier::default()
        .src_access_mask(vk::AccessFlags::COLOR_ATTACHMENT_WRITE)
        .dst_access_mask(vk::AccessFlags::TRANSFER_READ)
        .old_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
        .new_layout(vk::ImageLayout::TRANSFER_SRC_OPTIMAL)
        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .image(image)
        .subresource_range(range);
    device.cmd_pipeline_barrier(
        cb,
        vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT,
        vk::PipelineStageFlags::TRANSFER,
        vk::DependencyFlags::empty(),
        &[],
        &[],
        &[to_transfer],
    );
    let region = vk::BufferImageCopy::default()
        .image_subresource(vk::ImageSubresourceLayers {
            aspect_mask: vk::ImageAspectFlags::COLOR,
            mip_level: 0,
            base_array_layer: 0,
            layer_count: 1,
        })
        .image_extent(vk::Extent3D {
            width: w,
            height: h,
            depth: 1,
        });
    device.cmd_copy_image_to_buffer(
        cb,
        image,
        vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
        buffer,
        &[region],
    );
    let to_host = vk::BufferMemoryBarrier::default()
        .src_access_mask(vk::AccessFlags::TRANSFER_WRITE)
        .dst_access_mask(vk::AccessFlags::HOST_READ)
        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .buffer(buffer)
        .size(vk::WHOLE_SIZE);
    device.cmd_pipeline_barrier(
        cb,
        vk::PipelineStageFlags::TRANSFER,
        vk::PipelineStageFlags::HOST,
        vk::DependencyFlags::empty(),
        &[],
        &[to_host],
        &[],
    );
}

/// The application's gpu-allocator on its device, to share with vkhair.
pub fn shared_allocator(
    instance: &ash::Instance,
    device: &ash::Device,
    physical: vk::PhysicalDevice,
) -> Result<Arc<Mutex<Allocator>>> {
    let allocator = Allocator::new(&AllocatorCreateDesc {
        instance: instance.clone(),
        device: device.clone(),
        physical_device: physical,
        debug_settings: Default::default(),
        buffer_device_address: false,
        allocation_sizes: Default::default(),
    })?;
    Ok(Arc::new(Mutex::new(allocator)))
}
