//! Every Vulkan device and what vkhair can use of it (`vkhair devices`), without making a
//! logical device.

use super::context::Validation;
use super::error::{GpuError, VkContext};
use super::features::FeatureMask;
use super::instance::Instance;
use super::physical::{DeviceInfo, Probe};
use super::version::VulkanCap;
use super::Result;

/// One device of [`list_devices`].
#[derive(Debug, Clone)]
pub struct DeviceReport {
    /// Its index for `--device`.
    pub index: usize,
    /// What it is and what vkhair can use of it.
    pub info: DeviceInfo,
}

/// Every device in enumeration order, as vkhair would use it under `cap` (the feature mask of
/// `VKHAIR_MASK_FEATURES` applies too, so a degraded device can be previewed).
pub fn list_devices(cap: &VulkanCap) -> Result<Vec<DeviceReport>> {
    let mask = FeatureMask::default().with_env()?;
    let mut instance = Instance::new(Validation::Off, cap, &[])?;
    let reports = (|| {
        // SAFETY: valid instance.
        let physicals = unsafe { instance.raw.enumerate_physical_devices() }
            .vk("vkEnumeratePhysicalDevices")?;
        if physicals.is_empty() {
            return Err(GpuError::NoDevice);
        }
        physicals
            .iter()
            .enumerate()
            .map(|(index, &p)| {
                let probe = Probe::new(&instance.raw, p, instance.version, cap, &mask)?;
                Ok(DeviceReport {
                    index,
                    info: probe.info,
                })
            })
            .collect()
    })();
    // SAFETY: only queries were made with the instance; nothing made from it is left.
    unsafe { instance.destroy() };
    reports
}
