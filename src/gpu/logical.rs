//! The logical device: the features and extensions vkhair enables on a probed physical device,
//! and which rendering and barrier paths that gives.

use super::context::ContextOptions;
use super::error::{GpuError, VkContext};
use super::physical::Probe;
use super::rendering::Rendering;
use super::sync::Sync;
use super::version::Via;
use super::Result;
use ash::{khr, vk};
use std::ffi::c_char;

pub(crate) fn create(
    instance: &ash::Instance,
    probe: &Probe,
    options: &ContextOptions,
) -> Result<(ash::Device, Rendering, Sync)> {
    let f = &probe.features;
    let name = &probe.info.name;
    let optional = &probe.optional;
    // Tessellation and geometry shaders are optional: techniques that need them say so when
    // chosen (`render::Renderer::new`), the others run without them.
    let enabled = vk::PhysicalDeviceFeatures::default()
        .tessellation_shader(optional.tessellation)
        .geometry_shader(optional.geometry)
        .fill_mode_non_solid(f.fill_mode_non_solid == vk::TRUE)
        .pipeline_statistics_query(optional.pipeline_statistics)
        .vertex_pipeline_stores_and_atomics(f.vertex_pipeline_stores_and_atomics == vk::TRUE)
        .fragment_stores_and_atomics(f.fragment_stores_and_atomics == vk::TRUE)
        .shader_int64(optional.int64_atomics);
    let mut atomics64 =
        vk::PhysicalDeviceShaderAtomicInt64Features::default().shader_buffer_int64_atomics(true);

    let mut lines = vk::PhysicalDeviceLineRasterizationFeaturesEXT::default().smooth_lines(true);

    let mut extensions: Vec<*const c_char> = Vec::new();
    if options.swapchain {
        if !probe.has_extension(khr::swapchain::NAME) {
            return Err(GpuError::MissingFeature {
                device: name.clone(),
                feature: "VK_KHR_swapchain",
            });
        }
        extensions.push(khr::swapchain::NAME.as_ptr());
    }
    // maintenance4 (optional) relaxes stage interface matching, so a shading mode that
    // ignores some geometry-shader outputs is not a validation warning.
    let (dr, s2, m4) = (
        probe.dynamic_rendering,
        probe.synchronization2,
        probe.maintenance4,
    );
    let mut enabled13 = vk::PhysicalDeviceVulkan13Features::default()
        .dynamic_rendering(dr == Via::Core)
        .synchronization2(s2 == Via::Core)
        .maintenance4(m4 == Via::Core);
    let mut dr_ext = vk::PhysicalDeviceDynamicRenderingFeatures::default().dynamic_rendering(true);
    let mut s2_ext = vk::PhysicalDeviceSynchronization2Features::default().synchronization2(true);
    let mut m4_ext = vk::PhysicalDeviceMaintenance4Features::default().maintenance4(true);
    let priorities = [1.0];
    let queue_ci = [vk::DeviceQueueCreateInfo::default()
        .queue_family_index(probe.queue_family.unwrap_or_default())
        .queue_priorities(&priorities)];
    // Only the structures and extensions a device of the version used has.
    let core13 = probe.version >= vk::API_VERSION_1_3;
    if dr == Via::Extension {
        extensions.push(khr::dynamic_rendering::NAME.as_ptr());
        if probe.version < vk::API_VERSION_1_2 {
            // Its dependencies, core in 1.2 (`Probe` checked that they are there).
            extensions.push(khr::depth_stencil_resolve::NAME.as_ptr());
            extensions.push(khr::create_renderpass2::NAME.as_ptr());
        }
    }
    if s2 == Via::Extension {
        extensions.push(khr::synchronization2::NAME.as_ptr());
    }
    if m4 == Via::Extension {
        extensions.push(khr::maintenance4::NAME.as_ptr());
    }
    if optional.smooth_lines {
        extensions.push(ash::ext::line_rasterization::NAME.as_ptr());
    }
    if optional.int64_atomics && probe.version < vk::API_VERSION_1_2 {
        extensions.push(khr::shader_atomic_int64::NAME.as_ptr());
    }
    let mut device_ci = vk::DeviceCreateInfo::default()
        .queue_create_infos(&queue_ci)
        .enabled_extension_names(&extensions)
        .enabled_features(&enabled);
    if core13 {
        device_ci = device_ci.push_next(&mut enabled13);
    }
    if dr == Via::Extension {
        device_ci = device_ci.push_next(&mut dr_ext);
    }
    if s2 == Via::Extension {
        device_ci = device_ci.push_next(&mut s2_ext);
    }
    if m4 == Via::Extension {
        device_ci = device_ci.push_next(&mut m4_ext);
    }
    if optional.int64_atomics {
        device_ci = device_ci.push_next(&mut atomics64);
    }
    if optional.smooth_lines {
        device_ci = device_ci.push_next(&mut lines);
    }
    // SAFETY: the features and extensions were probed on this device; the create info and what
    // it points to outlive the call.
    let device =
        unsafe { instance.create_device(probe.physical, &device_ci, None) }.vk("vkCreateDevice")?;
    let rendering = match dr {
        Via::Core => Rendering::Core,
        Via::Extension => Rendering::Khr(khr::dynamic_rendering::Device::new(instance, &device)),
        Via::Fallback => Rendering::RenderPass,
    };
    let sync = match s2 {
        Via::Core => Sync::Core,
        Via::Extension => Sync::Khr(khr::synchronization2::Device::new(instance, &device)),
        Via::Fallback => Sync::Legacy,
    };
    debug_assert_eq!(rendering.via(), probe.info.rendering);
    debug_assert_eq!(sync.via(), probe.info.synchronization);
    Ok((device, rendering, sync))
}
