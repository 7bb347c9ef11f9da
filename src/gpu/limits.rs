//! What the device can hold: buffer ranges, allocation and heap sizes, so a plan too large for
//! it (a huge `--strands`) is refused with a clear message before anything is allocated.

use super::error::GpuError;
use ash::{ext, vk};
use std::fmt;

/// Size limits of the chosen device, bytes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MemoryLimits {
    /// `maxStorageBufferRange`: the largest storage buffer a descriptor can bind (vkhair binds
    /// every storage buffer whole).
    pub max_storage_buffer_range: u64,
    /// `maxUniformBufferRange`.
    pub max_uniform_buffer_range: u64,
    /// `maxTexelBufferElements`: the most texels one buffer view covers (at least
    /// [`MemoryLimits::MIN_TEXEL_BUFFER_ELEMENTS`]).
    pub max_texel_buffer_elements: u64,
    /// `maxMemoryAllocationSize` (Vulkan 1.1): the largest single `vkAllocateMemory`.
    pub max_allocation: u64,
    /// The largest device-local heap, or its `VK_EXT_memory_budget` budget when the device
    /// has the extension (what this process may use now, less than the heap on a shared GPU).
    pub device_local: u64,
    /// Whether `device_local` is a budget rather than a heap size.
    pub budget: bool,
    /// The device renders on the CPU (lavapipe): its "device" memory is host memory, and the
    /// driver's own per-draw memory is host memory too.
    pub host_is_device: bool,
}

impl MemoryLimits {
    /// The smallest `maxTexelBufferElements` Vulkan allows.
    pub const MIN_TEXEL_BUFFER_ELEMENTS: u64 = 1 << 16;

    /// Queries the limits of `physical` (`extensions`: its device extensions).
    pub(crate) fn query(
        instance: &ash::Instance,
        physical: vk::PhysicalDevice,
        extensions: &[vk::ExtensionProperties],
    ) -> MemoryLimits {
        let has_budget = extensions
            .iter()
            .any(|e| e.extension_name_as_c_str() == Ok(ext::memory_budget::NAME));
        let mut maintenance3 = vk::PhysicalDeviceMaintenance3Properties::default();
        let mut p2 = vk::PhysicalDeviceProperties2::default().push_next(&mut maintenance3);
        // SAFETY: valid physical device of a Vulkan 1.3 instance; the chain lives on the stack.
        unsafe { instance.get_physical_device_properties2(physical, &mut p2) };
        let props = p2.properties;
        let mut budget = vk::PhysicalDeviceMemoryBudgetPropertiesEXT::default();
        let mut m2 = vk::PhysicalDeviceMemoryProperties2::default();
        if has_budget {
            m2 = m2.push_next(&mut budget);
        }
        // SAFETY: as above; the budget struct is chained only when the device supports
        // VK_EXT_memory_budget (physical-device queries need no enabled extension).
        unsafe { instance.get_physical_device_memory_properties2(physical, &mut m2) };
        let memory = m2.memory_properties;
        let heaps = &memory.memory_heaps[..memory.memory_heap_count as usize];
        let device_local = heaps
            .iter()
            .enumerate()
            .filter(|(_, h)| h.flags.contains(vk::MemoryHeapFlags::DEVICE_LOCAL))
            .map(|(i, h)| {
                if has_budget && budget.heap_budget[i] > 0 {
                    budget.heap_budget[i].min(h.size)
                } else {
                    h.size
                }
            })
            .max()
            .unwrap_or(0);
        MemoryLimits {
            max_storage_buffer_range: props.limits.max_storage_buffer_range as u64,
            max_uniform_buffer_range: props.limits.max_uniform_buffer_range as u64,
            max_texel_buffer_elements: props.limits.max_texel_buffer_elements as u64,
            max_allocation: maintenance3.max_memory_allocation_size,
            device_local,
            budget: has_budget,
            host_is_device: props.device_type == vk::PhysicalDeviceType::CPU,
        }
    }

    /// Refuses a buffer of `bytes` bound as a storage or uniform buffer (`usage`) that is larger
    /// than the device can bind or allocate at once, naming the tightest of those limits.
    pub fn check_buffer(
        &self,
        name: &str,
        bytes: u64,
        usage: vk::BufferUsageFlags,
    ) -> Result<(), GpuError> {
        let mut checks = vec![(self.max_allocation, "maxMemoryAllocationSize")];
        if usage.contains(vk::BufferUsageFlags::STORAGE_BUFFER) {
            checks.push((self.max_storage_buffer_range, "maxStorageBufferRange"));
        }
        if usage.contains(vk::BufferUsageFlags::UNIFORM_BUFFER) {
            checks.push((self.max_uniform_buffer_range, "maxUniformBufferRange"));
        }
        // The tightest limit is the one to name (and to size a smaller request by).
        match checks.into_iter().min().filter(|&(limit, _)| bytes > limit) {
            Some((limit, limit_name)) => Err(GpuError::TooLarge {
                what: format!("buffer `{name}`"),
                bytes,
                limit,
                limit_name: limit_name.to_string(),
                hint: String::new(),
            }),
            None => Ok(()),
        }
    }
}

/// Bytes in binary units with one decimal (`1.5 GiB`), for messages.
pub struct Bytes(pub u64);

impl fmt::Display for Bytes {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        let units = ["B", "KiB", "MiB", "GiB", "TiB"];
        let mut v = self.0 as f64;
        let mut unit = 0;
        while v >= 1024.0 && unit + 1 < units.len() {
            v /= 1024.0;
            unit += 1;
        }
        if unit == 0 {
            write!(f, "{} B", self.0)
        } else {
            write!(f, "{v:.1} {}", units[unit])
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bytes_print_in_binary_units() {
        assert_eq!(Bytes(512).to_string(), "512 B");
        assert_eq!(Bytes(3 << 29).to_string(), "1.5 GiB");
        assert_eq!(Bytes(128 << 20).to_string(), "128.0 MiB");
    }

    #[test]
    fn oversized_storage_buffers_are_refused_with_the_limit() {
        let l = MemoryLimits {
            max_storage_buffer_range: 1 << 27,
            max_uniform_buffer_range: 1 << 16,
            max_texel_buffer_elements: 1 << 16,
            max_allocation: 1 << 31,
            device_local: 1 << 31,
            budget: false,
            host_is_device: true,
        };
        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
        assert!(l.check_buffer("a", 1 << 27, storage).is_ok());
        let e = l.check_buffer("a", (1 << 27) + 1, storage).unwrap_err();
        assert!(e.to_string().contains("maxStorageBufferRange"), "{e}");
        let uniform = vk::BufferUsageFlags::UNIFORM_BUFFER;
        assert!(l.check_buffer("u", 1 << 17, uniform).is_err());
        assert!(l
            .check_buffer("v", 1 << 30, vk::BufferUsageFlags::VERTEX_BUFFER)
            .is_ok());
    }
}
