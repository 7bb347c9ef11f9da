//! Physical devices: choosing one, and what it offers vkhair under a version cap.

use super::error::{GpuError, VkContext};
use super::features::{FeatureMask, Optional};
use super::limits::MemoryLimits;
use super::version::{version_string, Via, VulkanCap, MIN_VERSION};
use super::Result;
use ash::{khr, vk};
use std::ffi::{CStr, CString};

/// Which physical device to use: by index in enumeration order or by a name substring.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum DeviceSelector {
    /// Automatic: the most capable usable device (a discrete GPU before an integrated one,
    /// before the CPU driver), the highest Vulkan version breaking ties.
    Auto,
    /// The device at this index in the loader's enumeration order.
    Index(usize),
    /// The first device whose name contains this, compared case-insensitively.
    Name(String),
}

impl DeviceSelector {
    /// Parses `--device`/`VKHAIR_DEVICE`: a number is an index, anything else a name substring.
    pub fn parse(s: &str) -> Self {
        match s.trim().parse() {
            Ok(i) => DeviceSelector::Index(i),
            Err(_) if s.trim().is_empty() => DeviceSelector::Auto,
            Err(_) => DeviceSelector::Name(s.trim().to_string()),
        }
    }

    /// The explicit choice if given, else `VKHAIR_DEVICE`, else automatic.
    pub fn from_arg_or_env(arg: Option<&str>) -> Self {
        match arg {
            Some(a) => Self::parse(a),
            None => std::env::var("VKHAIR_DEVICE")
                .map(|v| Self::parse(&v))
                .unwrap_or(DeviceSelector::Auto),
        }
    }
}

/// What a device is and can do, as vkhair uses it (after the version cap and feature mask).
#[derive(Debug, Clone)]
pub struct DeviceInfo {
    /// The device's name as the driver reports it, e.g. `llvmpipe (LLVM 15.0.7, 256 bits)`.
    pub name: String,
    /// The device's kind, as `vk::PhysicalDeviceType` prints it, e.g. `DISCRETE_GPU`.
    pub device_type: String,
    /// The version the device reports, e.g. `1.3.230`.
    pub api_version: String,
    /// The version vkhair uses it as (its own, capped by `--vulkan` and at 1.3), e.g. `1.1`.
    pub vulkan: String,
    /// The driver's name (`VkPhysicalDeviceDriverProperties`), or `unknown` below Vulkan 1.2
    /// without `VK_KHR_driver_properties`.
    pub driver_name: String,
    /// The driver's version string, or `unknown` as for [`DeviceInfo::driver_name`].
    pub driver_info: String,
    /// How rendering scopes are recorded: dynamic rendering or (fallback) render passes.
    pub rendering: Via,
    /// How barriers are recorded: synchronization2 or (fallback) `vkCmdPipelineBarrier`.
    pub synchronization: Via,
    /// Nanoseconds per timestamp tick.
    pub timestamp_period_ns: f32,
    /// Timestamps on the graphics queue (`vkhair bench` needs them).
    pub timestamps: bool,
    /// `maxTessellationGenerationLevel`: the largest tessellation factor the device accepts.
    pub max_tessellation_level: u32,
    /// `tessellationShader` (the `tess` technique), after the mask.
    pub tessellation: bool,
    /// `geometryShader` (the `guides` and `tess` techniques), after the mask.
    pub geometry_shader: bool,
    /// `VK_EXT_line_rasterization` with `smoothLines` (after the mask): `--smooth-lines`.
    pub smooth_lines: bool,
    /// `shaderInt64` and `shaderBufferInt64Atomics` (after the mask): the `raster` technique.
    pub int64_atomics: bool,
    /// `pipelineStatisticsQuery` (the invocation counters of [`QueryPool`]), after the mask.
    ///
    /// [`QueryPool`]: super::QueryPool
    pub pipeline_statistics: bool,
    /// `fillModeNonSolid`: line polygon mode, for wireframe views.
    pub fill_mode_non_solid: bool,
    /// `vertexPipelineStoresAndAtomics`: storage writes from vertex, tessellation and geometry
    /// stages (capturing tessellated strands needs it).
    pub vertex_stores: bool,
    /// `fragmentStoresAndAtomics` (the k-buffer transparency mode's per-pixel lists).
    pub fragment_stores: bool,
    /// 4x MSAA for both color and depth framebuffer attachments.
    pub msaa4: bool,
    /// R32G32_SFLOAT images can be filtered linearly (VSM shadows need it).
    pub rg32f_linear: bool,
    /// Why vkhair cannot run on the device at all (too old, a missing format), if it cannot.
    pub unusable: Option<String>,
    /// Buffer, allocation and heap sizes.
    pub memory: MemoryLimits,
}

/// Everything known about one physical device before a logical device is made.
pub(crate) struct Probe {
    pub(crate) physical: vk::PhysicalDevice,
    pub(crate) props: vk::PhysicalDeviceProperties,
    /// `min(instance apiVersion, device apiVersion)`: what the device is used as.
    pub(crate) version: u32,
    pub(crate) features: vk::PhysicalDeviceFeatures,
    /// Device extensions, without those the cap hides.
    extensions: Vec<CString>,
    pub(crate) dynamic_rendering: Via,
    pub(crate) synchronization2: Via,
    pub(crate) maintenance4: Via,
    pub(crate) optional: Optional,
    pub(crate) queue_family: Option<u32>,
    pub(crate) info: DeviceInfo,
}

impl Probe {
    pub(crate) fn new(
        instance: &ash::Instance,
        physical: vk::PhysicalDevice,
        instance_version: u32,
        cap: &VulkanCap,
        mask: &FeatureMask,
    ) -> Result<Probe> {
        // SAFETY: `physical` comes from this instance's enumeration; plain queries.
        let props = unsafe { instance.get_physical_device_properties(physical) };
        let version = props.api_version.min(instance_version);
        // SAFETY: as above.
        let all_extensions = unsafe { instance.enumerate_device_extension_properties(physical) }
            .vk("vkEnumerateDeviceExtensionProperties")?;
        let extensions: Vec<CString> = all_extensions
            .iter()
            .filter_map(|e| e.extension_name_as_c_str().ok())
            .filter(|n| cap.shows_extension(n, version))
            .map(CStr::to_owned)
            .collect();
        let has = |n: &CStr| extensions.iter().any(|e| e.as_c_str() == n);

        let mut f13 = vk::PhysicalDeviceVulkan13Features::default();
        let mut dr = vk::PhysicalDeviceDynamicRenderingFeatures::default();
        let mut s2 = vk::PhysicalDeviceSynchronization2Features::default();
        let mut m4 = vk::PhysicalDeviceMaintenance4Features::default();
        let mut atomics64 = vk::PhysicalDeviceShaderAtomicInt64Features::default();
        let mut lines = vk::PhysicalDeviceLineRasterizationFeaturesEXT::default();
        let has_lines = has(ash::ext::line_rasterization::NAME);
        // Core in 1.2, else the extension (the same structure either way).
        let has_atomics64 = version >= vk::API_VERSION_1_2 || has(khr::shader_atomic_int64::NAME);
        let core13 = version >= vk::API_VERSION_1_3;
        let features = if version < MIN_VERSION {
            // SAFETY: as above (the 1.0 query; the device is reported unusable below).
            unsafe { instance.get_physical_device_features(physical) }
        } else {
            // Only structures of the version used or of visible extensions, as on a device
            // that has no more.
            let mut f2 = vk::PhysicalDeviceFeatures2::default();
            if core13 {
                f2 = f2.push_next(&mut f13);
            } else {
                if has(khr::dynamic_rendering::NAME) {
                    f2 = f2.push_next(&mut dr);
                }
                if has(khr::synchronization2::NAME) {
                    f2 = f2.push_next(&mut s2);
                }
                if has(khr::maintenance4::NAME) {
                    f2 = f2.push_next(&mut m4);
                }
            }
            if has_atomics64 {
                f2 = f2.push_next(&mut atomics64);
            }
            if has_lines {
                f2 = f2.push_next(&mut lines);
            }
            // SAFETY: as above; the chain lives on the stack for the call.
            unsafe { instance.get_physical_device_features2(physical, &mut f2) };
            f2.features
        };
        let via = |core: vk::Bool32, ext: vk::Bool32| match (core13, core, ext) {
            (true, vk::TRUE, _) => Via::Core,
            (false, _, vk::TRUE) => Via::Extension,
            _ => Via::Fallback,
        };
        // On 1.1, VK_KHR_dynamic_rendering needs VK_KHR_depth_stencil_resolve (and that
        // VK_KHR_create_renderpass2), core in 1.2.
        let dr_deps = version >= vk::API_VERSION_1_2
            || (has(khr::depth_stencil_resolve::NAME) && has(khr::create_renderpass2::NAME));
        let dynamic_rendering = match via(f13.dynamic_rendering, dr.dynamic_rendering) {
            Via::Extension if !dr_deps => Via::Fallback,
            v => v,
        };
        let synchronization2 = via(f13.synchronization2, s2.synchronization2);
        let maintenance4 = via(f13.maintenance4, m4.maintenance4);

        let int64_atomics = has_atomics64 && atomics64.shader_buffer_int64_atomics == vk::TRUE;
        let smooth_lines = has_lines && lines.smooth_lines == vk::TRUE;
        let optional = Optional::new(&features, int64_atomics, smooth_lines, mask);
        // SAFETY: as above.
        let families = unsafe { instance.get_physical_device_queue_family_properties(physical) };
        let queue_family = families
            .iter()
            .position(|q| {
                q.queue_flags
                    .contains(vk::QueueFlags::GRAPHICS | vk::QueueFlags::COMPUTE)
            })
            .map(|i| i as u32);
        let limits = props.limits;
        let timestamps = limits.timestamp_compute_and_graphics == vk::TRUE
            || queue_family.is_some_and(|q| families[q as usize].timestamp_valid_bits > 0);
        let (driver_name, driver_info) = driver(
            instance,
            physical,
            version,
            has(khr::driver_properties::NAME),
        );
        let format = |f: vk::Format| {
            // SAFETY: as above.
            unsafe { instance.get_physical_device_format_properties(physical, f) }
                .optimal_tiling_features
        };
        let name = props
            .device_name_as_c_str()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let unusable = unusable(&props, version, queue_family, &format);
        let info = DeviceInfo {
            name,
            device_type: format!("{:?}", props.device_type),
            api_version: version_string(props.api_version, true),
            vulkan: version_string(version, false),
            driver_name,
            driver_info,
            rendering: dynamic_rendering,
            synchronization: synchronization2,
            timestamp_period_ns: limits.timestamp_period,
            timestamps,
            max_tessellation_level: limits.max_tessellation_generation_level,
            tessellation: optional.tessellation,
            geometry_shader: optional.geometry,
            smooth_lines: optional.smooth_lines,
            pipeline_statistics: optional.pipeline_statistics,
            int64_atomics: optional.int64_atomics,
            fill_mode_non_solid: features.fill_mode_non_solid == vk::TRUE,
            vertex_stores: features.vertex_pipeline_stores_and_atomics == vk::TRUE,
            fragment_stores: features.fragment_stores_and_atomics == vk::TRUE,
            msaa4: limits
                .framebuffer_color_sample_counts
                .contains(vk::SampleCountFlags::TYPE_4)
                && limits
                    .framebuffer_depth_sample_counts
                    .contains(vk::SampleCountFlags::TYPE_4),
            rg32f_linear: format(vk::Format::R32G32_SFLOAT)
                .contains(vk::FormatFeatureFlags::SAMPLED_IMAGE_FILTER_LINEAR),
            unusable,
            memory: {
                let mut m = MemoryLimits::query(instance, physical, &all_extensions);
                if mask.large_texel_buffers {
                    m.max_texel_buffer_elements = m
                        .max_texel_buffer_elements
                        .min(MemoryLimits::MIN_TEXEL_BUFFER_ELEMENTS);
                }
                m
            },
        };
        Ok(Probe {
            physical,
            props,
            version,
            features,
            extensions,
            dynamic_rendering,
            synchronization2,
            maintenance4,
            optional,
            queue_family,
            info,
        })
    }

    /// Whether the device has `name` (and the cap does not hide it).
    pub(crate) fn has_extension(&self, name: &CStr) -> bool {
        self.extensions.iter().any(|e| e.as_c_str() == name)
    }
}

/// The driver's name and version string (Vulkan 1.2 or `VK_KHR_driver_properties`).
fn driver(
    instance: &ash::Instance,
    physical: vk::PhysicalDevice,
    version: u32,
    extension: bool,
) -> (String, String) {
    if version < vk::API_VERSION_1_2 && !extension {
        return ("unknown".into(), "unknown".into());
    }
    let mut driver = vk::PhysicalDeviceDriverProperties::default();
    let mut p2 = vk::PhysicalDeviceProperties2::default().push_next(&mut driver);
    // SAFETY: valid physical device, chain on the stack; the structure is core in the version
    // used or its extension is present.
    unsafe { instance.get_physical_device_properties2(physical, &mut p2) };
    let s = |s: std::result::Result<&CStr, _>| {
        s.map(|s: &CStr| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    };
    (
        s(driver.driver_name_as_c_str()),
        s(driver.driver_info_as_c_str()),
    )
}

/// Why vkhair cannot use the device at all, if so: below Vulkan 1.1, no graphics+compute queue,
/// or a format every pass needs missing.
fn unusable(
    props: &vk::PhysicalDeviceProperties,
    version: u32,
    queue_family: Option<u32>,
    format: &dyn Fn(vk::Format) -> vk::FormatFeatureFlags,
) -> Option<String> {
    use vk::FormatFeatureFlags as F;
    if version < MIN_VERSION {
        return Some(format!(
            "Vulkan {} (vkhair needs 1.1)",
            version_string(props.api_version, true)
        ));
    }
    if queue_family.is_none() {
        return Some("no graphics+compute queue".into());
    }
    let needs = [
        (
            vk::Format::R8G8B8A8_SRGB,
            F::COLOR_ATTACHMENT | F::COLOR_ATTACHMENT_BLEND | F::TRANSFER_SRC,
            "R8G8B8A8_SRGB color attachments with blending",
        ),
        (
            vk::Format::D32_SFLOAT,
            F::DEPTH_STENCIL_ATTACHMENT | F::SAMPLED_IMAGE,
            "sampled D32_SFLOAT depth attachments (depth and shadow maps)",
        ),
        (
            vk::Format::R16G16B16A16_SFLOAT,
            F::COLOR_ATTACHMENT | F::COLOR_ATTACHMENT_BLEND | F::SAMPLED_IMAGE,
            "R16G16B16A16_SFLOAT color attachments with blending (deep opacity maps)",
        ),
        (
            vk::Format::R32G32_SFLOAT,
            F::COLOR_ATTACHMENT | F::SAMPLED_IMAGE,
            "R32G32_SFLOAT color attachments (VSM moments)",
        ),
    ];
    needs
        .iter()
        .find(|(f, want, _)| !format(*f).contains(*want))
        .map(|(_, _, what)| format!("no {what}"))
}

/// The index `selector` picks among `probes` (all devices, in enumeration order).
pub(crate) fn choose(probes: &[Probe], selector: &DeviceSelector) -> Result<usize> {
    let available = || {
        probes
            .iter()
            .enumerate()
            .map(|(i, p)| format!("{i}: {}", p.info.name))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let index = match selector {
        DeviceSelector::Index(i) if *i < probes.len() => *i,
        DeviceSelector::Name(n) => probes
            .iter()
            .position(|p| p.info.name.to_lowercase().contains(&n.to_lowercase()))
            .ok_or_else(|| GpuError::DeviceNotFound {
                selector: n.clone(),
                available: available(),
            })?,
        DeviceSelector::Index(i) => {
            return Err(GpuError::DeviceNotFound {
                selector: i.to_string(),
                available: available(),
            })
        }
        // The most capable kind among the usable devices (a GPU before the CPU driver).
        DeviceSelector::Auto => (0..probes.len())
            .filter(|&i| probes[i].info.unusable.is_none())
            .max_by_key(|&i| (type_rank(probes[i].props.device_type), probes[i].version))
            .unwrap_or(0),
    };
    let info = &probes[index].info;
    match &info.unusable {
        Some(why) => Err(GpuError::Unusable {
            device: info.name.clone(),
            why: why.clone(),
        }),
        None => Ok(index),
    }
}

fn type_rank(t: vk::PhysicalDeviceType) -> u32 {
    match t {
        vk::PhysicalDeviceType::DISCRETE_GPU => 4,
        vk::PhysicalDeviceType::INTEGRATED_GPU => 3,
        vk::PhysicalDeviceType::VIRTUAL_GPU => 2,
        vk::PhysicalDeviceType::CPU => 1,
        _ => 0,
    }
}
