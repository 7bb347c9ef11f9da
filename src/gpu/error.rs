//! Typed errors of the Vulkan layer: each says which call failed and, where it helps, what to
//! install.

use super::limits::Bytes;
use ash::vk;

#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    #[error(
        "the Vulkan loader (libvulkan.so.1) could not be loaded: {0}; on Debian/Ubuntu run \
         `sudo apt-get install libvulkan1 mesa-vulkan-drivers`"
    )]
    NoLoader(#[from] ash::LoadingError),

    #[error(
        "no Vulkan device found; for the CPU driver (lavapipe) run \
         `sudo apt-get install mesa-vulkan-drivers`"
    )]
    NoDevice,

    #[error("no Vulkan device matches `{selector}`; available: {available}")]
    DeviceNotFound { selector: String, available: String },

    #[error(
        "Vulkan device `{device}` lacks {feature}, which vkhair requires (any GPU since ~2012 has \
         it; Mesa's lavapipe from `mesa-vulkan-drivers` does too)"
    )]
    MissingFeature {
        device: String,
        feature: &'static str,
    },

    #[error("vkhair cannot use `{device}`: {why}")]
    Unusable { device: String, why: String },

    #[error(
        "validation layers were requested but VK_LAYER_KHRONOS_validation is not installed; run \
         `sudo apt-get install vulkan-validationlayers`"
    )]
    NoValidationLayers,

    #[error(
        "the installed validation layer lacks VK_EXT_validation_features, so synchronization \
         validation cannot be enabled; install vulkan-validationlayers 1.2.131 or newer"
    )]
    NoSyncValidation,

    #[error("Vulkan device `{device}` lacks {feature}, which {what} needs; {alternative}")]
    Unsupported {
        device: String,
        feature: &'static str,
        what: String,
        alternative: String,
    },

    #[error("{call} failed: {result}")]
    Vk {
        call: &'static str,
        result: vk::Result,
    },

    /// `VK_ERROR_OUT_OF_DEVICE_MEMORY` or `VK_ERROR_OUT_OF_HOST_MEMORY` from any call.
    #[error(
        "{call} ran out of {} memory ({result}); use fewer --strands, a smaller image or \
         fewer MSAA samples",
        if *.result == vk::Result::ERROR_OUT_OF_HOST_MEMORY { "host" } else { "device" }
    )]
    OutOfMemory {
        call: &'static str,
        result: vk::Result,
    },

    #[error("allocating {} of GPU memory for `{name}` failed: {source}", Bytes(*.bytes))]
    Alloc {
        name: String,
        /// Bytes requested.
        bytes: u64,
        source: gpu_allocator::AllocationError,
    },

    /// A resource or a plan larger than a device or host limit, refused before allocating.
    #[error(
        "{what} needs {} ({bytes} bytes), more than the {limit_name} of {} ({limit} bytes){hint}",
        Bytes(*.bytes),
        Bytes(*.limit)
    )]
    TooLarge {
        what: String,
        bytes: u64,
        limit: u64,
        /// Which limit: a Vulkan limit's name, or e.g. "host memory available".
        limit_name: String,
        /// What to do instead, starting with "; " (or empty).
        hint: String,
    },

    /// A large host allocation (e.g. the follow strands of a huge `--strands`) that could not
    /// be reserved.
    #[error("reserving host memory for {what} failed: {source}; use fewer --strands")]
    HostAlloc {
        what: &'static str,
        source: std::collections::TryReserveError,
    },

    #[error("{0}")]
    Invalid(String),
}

/// Adds the failing call's name to a raw `vk::Result`.
pub(crate) trait VkContext<T> {
    fn vk(self, call: &'static str) -> Result<T, GpuError>;
}

impl<T> VkContext<T> for Result<T, vk::Result> {
    fn vk(self, call: &'static str) -> Result<T, GpuError> {
        self.map_err(|result| match result {
            vk::Result::ERROR_OUT_OF_DEVICE_MEMORY | vk::Result::ERROR_OUT_OF_HOST_MEMORY => {
                GpuError::OutOfMemory { call, result }
            }
            _ => GpuError::Vk { call, result },
        })
    }
}
