//! The logical device: the features and extensions vkhair enables on a probed physical device
//! ([`DeviceRequest`]), and which rendering and barrier paths that gives. `Context::new` makes
//! its device from the request; an application that makes its own device enables the same
//! (`Context::from_external`).

use super::context::ContextOptions;
use super::error::{GpuError, VkContext};
use super::physical::{DeviceInfo, Probe};
use super::rendering::Rendering;
use super::sync::Sync;
use super::version::{Via, VulkanCap, MIN_VERSION};
use super::{FeatureMask, Result};
use ash::{khr, vk};
use std::ffi::{c_char, CStr};

/// What vkhair enables on one physical device: Vulkan 1.0 features, device extensions and the
/// feature structures of Vulkan 1.2, 1.3 and the extensions, for the highest Vulkan version
/// the instance and the device share (at least 1.1). Make it with [`DeviceRequest::new`],
/// enable [`DeviceRequest::features`], [`DeviceRequest::extensions`] and
/// [`DeviceRequest::chain`]'s structures when creating the device, with a queue of
/// [`DeviceRequest::queue_family`]; [`DeviceRequest::info`] says what vkhair can then run.
pub struct DeviceRequest {
    pub(crate) probe: Probe,
}

/// The feature structures of a [`DeviceRequest`], to chain onto a `VkDeviceCreateInfo`.
pub struct FeatureChain {
    core13: bool,
    vulkan13: vk::PhysicalDeviceVulkan13Features<'static>,
    dynamic_rendering: Option<vk::PhysicalDeviceDynamicRenderingFeatures<'static>>,
    synchronization2: Option<vk::PhysicalDeviceSynchronization2Features<'static>>,
    maintenance4: Option<vk::PhysicalDeviceMaintenance4Features<'static>>,
    atomics64: Option<vk::PhysicalDeviceShaderAtomicInt64Features<'static>>,
    lines: Option<vk::PhysicalDeviceLineRasterizationFeaturesEXT<'static>>,
}

impl FeatureChain {
    /// `info` with these structures in its `pNext` chain. If the application chains
    /// structures of the same types itself, it must set their fields there instead: a type may
    /// appear in the chain once.
    pub fn extend<'a>(&'a mut self, info: vk::DeviceCreateInfo<'a>) -> vk::DeviceCreateInfo<'a> {
        let mut info = info;
        if self.core13 {
            info = info.push_next(&mut self.vulkan13);
        }
        if let Some(s) = &mut self.dynamic_rendering {
            info = info.push_next(s);
        }
        if let Some(s) = &mut self.synchronization2 {
            info = info.push_next(s);
        }
        if let Some(s) = &mut self.maintenance4 {
            info = info.push_next(s);
        }
        if let Some(s) = &mut self.atomics64 {
            info = info.push_next(s);
        }
        if let Some(s) = &mut self.lines {
            info = info.push_next(s);
        }
        info
    }
}

impl DeviceRequest {
    /// What vkhair asks of `physical`, a device of `instance`, which was made for Vulkan
    /// `instance_version` (`VkApplicationInfo::apiVersion`, at least 1.1).
    pub fn new(
        instance: &ash::Instance,
        physical: vk::PhysicalDevice,
        instance_version: u32,
    ) -> Result<DeviceRequest> {
        DeviceRequest::capped(instance, physical, instance_version, VulkanCap::default())
    }

    /// [`DeviceRequest::new`] with the device used as `cap` says (e.g. `VulkanCap::parse("1.1")`:
    /// a Vulkan 1.1 device without 1.3's features as extensions, as an older driver is).
    pub fn capped(
        instance: &ash::Instance,
        physical: vk::PhysicalDevice,
        instance_version: u32,
        cap: VulkanCap,
    ) -> Result<DeviceRequest> {
        let probe = Probe::new(
            instance,
            physical,
            instance_version,
            &cap,
            &FeatureMask::default(),
        )?;
        DeviceRequest::checked(probe)
    }

    /// The request of a probed device, or why vkhair cannot use it.
    pub(crate) fn checked(probe: Probe) -> Result<DeviceRequest> {
        if probe.version < MIN_VERSION {
            return Err(GpuError::Unusable {
                device: probe.info.name.clone(),
                why: "it is used as Vulkan 1.0 (vkhair needs 1.1)".into(),
            });
        }
        if let Some(why) = &probe.info.unusable {
            return Err(GpuError::Unusable {
                device: probe.info.name.clone(),
                why: why.clone(),
            });
        }
        Ok(DeviceRequest { probe })
    }

    /// What vkhair can run on a device made with this request.
    pub fn info(&self) -> &DeviceInfo {
        &self.probe.info
    }

    /// The Vulkan version the device is used as (`min(instance, device)`, as `vk::make_api_version`).
    pub fn api_version(&self) -> u32 {
        self.probe.version
    }

    /// A queue family with graphics and compute, which vkhair records and submits on.
    pub fn queue_family(&self) -> u32 {
        self.probe.queue_family.unwrap_or_default()
    }

    /// The Vulkan 1.0 features to enable.
    pub fn features(&self) -> vk::PhysicalDeviceFeatures {
        let f = &self.probe.features;
        let optional = &self.probe.optional;
        // Tessellation and geometry shaders are optional: techniques that need them say so when
        // chosen (`render::Renderer::new`), the others run without them.
        vk::PhysicalDeviceFeatures::default()
            .tessellation_shader(optional.tessellation)
            .geometry_shader(optional.geometry)
            .fill_mode_non_solid(f.fill_mode_non_solid == vk::TRUE)
            .pipeline_statistics_query(optional.pipeline_statistics)
            .vertex_pipeline_stores_and_atomics(f.vertex_pipeline_stores_and_atomics == vk::TRUE)
            .fragment_stores_and_atomics(f.fragment_stores_and_atomics == vk::TRUE)
            .shader_int64(optional.int64_atomics)
    }

    /// The device extensions to enable (the swapchain's is the application's to add).
    pub fn extensions(&self) -> Vec<&'static CStr> {
        let p = &self.probe;
        let mut out = Vec::new();
        if p.dynamic_rendering == Via::Extension {
            out.push(khr::dynamic_rendering::NAME);
            if p.version < vk::API_VERSION_1_2 {
                // Its dependencies, core in 1.2 (`Probe` checked that they are there).
                out.push(khr::depth_stencil_resolve::NAME);
                out.push(khr::create_renderpass2::NAME);
            }
        }
        if p.synchronization2 == Via::Extension {
            out.push(khr::synchronization2::NAME);
        }
        // maintenance4 relaxes stage interface matching, so a shading mode that ignores some
        // geometry-shader outputs is not a validation warning.
        if p.maintenance4 == Via::Extension {
            out.push(khr::maintenance4::NAME);
        }
        if p.optional.smooth_lines {
            out.push(ash::ext::line_rasterization::NAME);
        }
        if p.optional.int64_atomics && p.version < vk::API_VERSION_1_2 {
            out.push(khr::shader_atomic_int64::NAME);
        }
        out
    }

    /// The feature structures to chain (only those of the version used, or of the extensions
    /// enabled).
    pub fn chain(&self) -> FeatureChain {
        let p = &self.probe;
        let ext = |via: Via| via == Via::Extension;
        FeatureChain {
            core13: p.version >= vk::API_VERSION_1_3,
            vulkan13: vk::PhysicalDeviceVulkan13Features::default()
                .dynamic_rendering(p.dynamic_rendering == Via::Core)
                .synchronization2(p.synchronization2 == Via::Core)
                .maintenance4(p.maintenance4 == Via::Core),
            dynamic_rendering: ext(p.dynamic_rendering).then(|| {
                vk::PhysicalDeviceDynamicRenderingFeatures::default().dynamic_rendering(true)
            }),
            synchronization2: ext(p.synchronization2).then(|| {
                vk::PhysicalDeviceSynchronization2Features::default().synchronization2(true)
            }),
            maintenance4: ext(p.maintenance4)
                .then(|| vk::PhysicalDeviceMaintenance4Features::default().maintenance4(true)),
            atomics64: p.optional.int64_atomics.then(|| {
                vk::PhysicalDeviceShaderAtomicInt64Features::default()
                    .shader_buffer_int64_atomics(true)
            }),
            lines: p.optional.smooth_lines.then(|| {
                vk::PhysicalDeviceLineRasterizationFeaturesEXT::default().smooth_lines(true)
            }),
        }
    }

    /// The rendering and barrier paths of a device made with this request.
    pub(crate) fn paths(
        &self,
        instance: &ash::Instance,
        device: &ash::Device,
    ) -> (Rendering, Sync) {
        let rendering = match self.probe.dynamic_rendering {
            Via::Core => Rendering::Core,
            Via::Extension => Rendering::Khr(khr::dynamic_rendering::Device::new(instance, device)),
            Via::Fallback => Rendering::RenderPass,
        };
        let sync = match self.probe.synchronization2 {
            Via::Core => Sync::Core,
            Via::Extension => Sync::Khr(khr::synchronization2::Device::new(instance, device)),
            Via::Fallback => Sync::Legacy,
        };
        debug_assert_eq!(rendering.via(), self.probe.info.rendering);
        debug_assert_eq!(sync.via(), self.probe.info.synchronization);
        (rendering, sync)
    }
}

/// The device `Context::new` makes: the request, one queue of its family, and the swapchain
/// extension when `options` asks for it.
pub(crate) fn create(
    instance: &ash::Instance,
    request: &DeviceRequest,
    options: &ContextOptions,
) -> Result<(ash::Device, Rendering, Sync)> {
    let probe = &request.probe;
    let mut extensions: Vec<*const c_char> =
        request.extensions().iter().map(|e| e.as_ptr()).collect();
    if options.swapchain {
        if !probe.has_extension(khr::swapchain::NAME) {
            return Err(GpuError::MissingFeature {
                device: probe.info.name.clone(),
                feature: "VK_KHR_swapchain",
            });
        }
        extensions.push(khr::swapchain::NAME.as_ptr());
    }
    let priorities = [1.0];
    let queue_ci = [vk::DeviceQueueCreateInfo::default()
        .queue_family_index(request.queue_family())
        .queue_priorities(&priorities)];
    let features = request.features();
    let mut chain = request.chain();
    let device_ci = chain.extend(
        vk::DeviceCreateInfo::default()
            .queue_create_infos(&queue_ci)
            .enabled_extension_names(&extensions)
            .enabled_features(&features),
    );
    // SAFETY: the features and extensions were probed on this device; the create info and what
    // it points to outlive the call.
    let device =
        unsafe { instance.create_device(probe.physical, &device_ci, None) }.vk("vkCreateDevice")?;
    let (rendering, sync) = request.paths(instance, &device);
    Ok((device, rendering, sync))
}
