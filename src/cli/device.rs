//! Which Vulkan device, at which version, with or without the validation layer.

use crate::gpu::{ContextOptions, DeviceSelector, Validation, VulkanCap};
use clap::Args;

/// Parses `--vulkan` (see [`VulkanCap::parse`]).
pub fn parse_vulkan(s: &str) -> Result<VulkanCap, String> {
    VulkanCap::parse(s).map_err(|e| e.to_string())
}

/// The device options.
#[derive(Debug, Clone, Default, Args)]
#[command(next_help_heading = "Device")]
pub struct DeviceArgs {
    /// Vulkan device: index or name substring (also VKHAIR_DEVICE).
    #[arg(long)]
    pub device: Option<String>,
    /// Use the device as Vulkan 1.1, 1.2 or 1.3 at most (+khr: with the 1.3 features as
    /// extensions), as a device of that version would be (also VKHAIR_VULKAN).
    #[arg(long, value_parser = parse_vulkan)]
    pub vulkan: Option<VulkanCap>,
    /// Load the Khronos validation layer (default: on in debug builds when installed); any
    /// validation message makes the exit status 1.
    #[arg(long)]
    pub validation: bool,
}

impl DeviceArgs {
    /// The device `--device` (or `VKHAIR_DEVICE`) picks.
    pub fn selector(&self) -> DeviceSelector {
        DeviceSelector::from_arg_or_env(self.device.as_deref())
    }

    /// The validation layer: required with `--validation`, else the build's default.
    pub fn validation(&self) -> Validation {
        match self.validation {
            true => Validation::Required,
            false => ContextOptions::default().validation,
        }
    }

    /// A context's options for these choices.
    pub fn context_options(&self) -> ContextOptions {
        ContextOptions {
            device: self.selector(),
            vulkan: self.vulkan,
            validation: self.validation(),
            ..ContextOptions::default()
        }
    }
}
