//! Typed errors of the Vulkan layer: each says which call failed and, where it helps, what to
//! install.

use super::limits::Bytes;
use ash::vk;

/// Every error the Vulkan layer returns; the message names the failing call or the missing
/// piece, and where it helps, how to fix it.
#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    /// The Vulkan loader library could not be opened.
    #[error(
        "the Vulkan loader (libvulkan.so.1) could not be loaded: {0}; on Debian/Ubuntu run \
         `sudo apt-get install libvulkan1 mesa-vulkan-drivers`"
    )]
    NoLoader(#[from] ash::LoadingError),

    /// The loader enumerated no physical device at all.
    #[error(
        "no Vulkan device found; for the CPU driver (lavapipe) run \
         `sudo apt-get install mesa-vulkan-drivers`"
    )]
    NoDevice,

    /// A `--device`/`VKHAIR_DEVICE` selector matched none of the enumerated devices.
    #[error("no Vulkan device matches `{selector}`; available: {available}")]
    DeviceNotFound {
        /// The selector as given: an index or a name substring.
        selector: String,
        /// The devices there are, as `index: name` separated by commas.
        available: String,
    },

    /// The chosen device lacks a feature or extension that vkhair always needs.
    #[error(
        "Vulkan device `{device}` lacks {feature}, which vkhair requires (any GPU since ~2012 has \
         it; Mesa's lavapipe from `mesa-vulkan-drivers` does too)"
    )]
    MissingFeature {
        /// The device's name.
        device: String,
        /// The Vulkan feature or extension name, e.g. `VK_KHR_swapchain`.
        feature: &'static str,
    },

    /// The chosen device cannot run vkhair at all (too old a Vulkan version, a missing
    /// requirement found while probing).
    #[error("vkhair cannot use `{device}`: {why}")]
    Unusable {
        /// The device's name.
        device: String,
        /// Why, as a clause that completes the message.
        why: String,
    },

    /// Validation was required but the Khronos validation layer is not installed.
    #[error(
        "validation layers were requested but VK_LAYER_KHRONOS_validation is not installed; run \
         `sudo apt-get install vulkan-validationlayers`"
    )]
    NoValidationLayers,

    /// Synchronization validation was requested but the installed layer cannot enable it.
    #[error(
        "the installed validation layer lacks VK_EXT_validation_features, so synchronization \
         validation cannot be enabled; install vulkan-validationlayers 1.2.131 or newer"
    )]
    NoSyncValidation,

    /// An optional mode or pass needs a feature this device lacks; other modes still work.
    #[error("Vulkan device `{device}` lacks {feature}, which {what} needs; {alternative}")]
    Unsupported {
        /// The device's name.
        device: String,
        /// The Vulkan feature or extension name, e.g. `fragmentStoresAndAtomics`.
        feature: &'static str,
        /// What needs it, e.g. "the `kbuffer` transparency mode".
        what: String,
        /// What to use instead, as a clause that completes the message.
        alternative: String,
    },

    /// A Vulkan call returned an error other than running out of memory.
    #[error("{call} failed: {result}")]
    Vk {
        /// The failing call, usually a Vulkan function name such as `vkCreateDevice`.
        call: &'static str,
        /// The result code it returned.
        result: vk::Result,
    },

    /// `VK_ERROR_OUT_OF_DEVICE_MEMORY` or `VK_ERROR_OUT_OF_HOST_MEMORY` from any call.
    #[error(
        "{call} ran out of {} memory ({result}); use fewer --strands, a smaller image or \
         fewer MSAA samples",
        if *.result == vk::Result::ERROR_OUT_OF_HOST_MEMORY { "host" } else { "device" }
    )]
    OutOfMemory {
        /// The failing call, as for [`GpuError::Vk`].
        call: &'static str,
        /// Which of the two out-of-memory codes it returned.
        result: vk::Result,
    },

    /// The GPU memory allocator could not place a resource (or could not be created).
    #[error("allocating {} of GPU memory for `{name}` failed: {error}", Bytes(*.bytes))]
    Alloc {
        /// The debug name of the resource being allocated.
        name: String,
        /// Bytes requested.
        bytes: u64,
        /// The allocator's error.
        error: gpu_allocator::AllocationError,
    },

    /// A resource or a plan larger than a device or host limit, refused before allocating.
    #[error(
        "{what} needs {} ({bytes} bytes), more than the {limit_name} of {} ({limit} bytes){hint}",
        Bytes(*.bytes),
        Bytes(*.limit)
    )]
    TooLarge {
        /// What is too large, e.g. "buffer `positions`".
        what: String,
        /// Bytes it needs.
        bytes: u64,
        /// Bytes the limit allows.
        limit: u64,
        /// Which limit: a Vulkan limit's name, or e.g. "host memory available".
        limit_name: String,
        /// What to do instead, starting with "; " (or empty).
        hint: String,
    },

    /// A large host allocation (e.g. the follow strands of a huge `--strands`) that could not
    /// be reserved.
    #[error("reserving host memory for {what} failed: {error}; use fewer --strands")]
    HostAlloc {
        /// What the memory was for.
        what: &'static str,
        /// The error from `try_reserve`.
        error: std::collections::TryReserveError,
    },

    /// A refused request (a bad argument, setting or environment value, a size mismatch);
    /// the string is the whole message.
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
