//! The context: instance, chosen physical device, logical device, queue and allocator, made by
//! vkhair ([`Context::new`]) or an application's own ([`Context::from_external`]). The logical
//! device's features and extensions are chosen in `logical.rs`.

use super::commands::Cmd;
use super::debug::ValidationReport;
use super::error::{GpuError, VkContext};
use super::features::FeatureMask;
use super::instance::Instance;
use super::logical::DeviceRequest;
use super::physical::{choose, DeviceInfo, DeviceSelector, Probe};
use super::render_pass::RenderPasses;
use super::rendering::Rendering;
use super::sync::Sync;
use super::version::VulkanCap;
use super::Result;
use ash::vk;
use gpu_allocator::vulkan::{Allocator, AllocatorCreateDesc};
use std::ffi::CStr;
use std::mem::ManuallyDrop;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

/// Whether to load the Khronos validation layer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Validation {
    /// No validation layer (the CLI default in release builds).
    Off,
    /// On when the layer is installed (the CLI default in debug builds).
    IfAvailable,
    /// Fail when the layer is missing (tests).
    Required,
}

/// How [`Context::new`] makes its context. The default takes the device from `VKHAIR_DEVICE`
/// and enables validation where available in debug builds only.
#[derive(Debug, Clone)]
pub struct ContextOptions {
    /// Whether to load the Khronos validation layer.
    pub validation: Validation,
    /// Which physical device to use.
    pub device: DeviceSelector,
    /// Extra instance extensions, e.g. the surface extensions a window needs.
    pub instance_extensions: Vec<&'static CStr>,
    /// Enable `VK_KHR_swapchain` on the device.
    pub swapchain: bool,
    /// Features to hide from the device (tests of degraded devices); `VKHAIR_MASK_FEATURES`
    /// adds to it.
    pub mask: FeatureMask,
    /// The Vulkan version cap (`--vulkan`); `None`: `VKHAIR_VULKAN`, else no cap.
    pub vulkan: Option<VulkanCap>,
}

impl Default for ContextOptions {
    fn default() -> Self {
        ContextOptions {
            validation: if cfg!(debug_assertions) {
                Validation::IfAvailable
            } else {
                Validation::Off
            },
            device: DeviceSelector::from_arg_or_env(None),
            instance_extensions: Vec::new(),
            swapchain: false,
            mask: FeatureMask::default(),
            vulkan: None,
        }
    }
}

/// The device and everything whose lifetime is the device's. Resources hold an `Arc` of it.
///
/// Drop order (see `Drop`): allocator (reports leaks), framebuffers and render passes, then,
/// when vkhair made them, the device, the debug messenger and the instance.
pub(crate) struct Device {
    pub(crate) raw: ash::Device,
    pub(crate) instance: ash::Instance,
    pub(crate) physical: vk::PhysicalDevice,
    /// vkhair's own, or the application's (shared).
    pub(crate) allocator: ManuallyDrop<Arc<Mutex<Allocator>>>,
    pub(crate) stats: MemoryStats,
    /// Dynamic rendering or render passes (see `rendering.rs`).
    pub(crate) rendering: Rendering,
    /// synchronization2 or Vulkan 1.0 barriers (see `sync.rs`).
    pub(crate) sync: Sync,
    /// Used only on the render-pass path.
    pub(crate) render_passes: RenderPasses,
    owner: Owner,
}

/// Who made the device and the instance, and so destroys them.
enum Owner {
    /// vkhair (with its validation messenger, if any).
    Vkhair(Box<Instance>),
    /// The application: it destroys them after the context.
    Application {
        entry: ash::Entry,
        report: Arc<ValidationReport>,
    },
}

/// Running totals of GPU memory and uploads, for the benchmark.
#[derive(Debug, Default)]
pub(crate) struct MemoryStats {
    pub(crate) buffer_bytes: AtomicU64,
    pub(crate) image_bytes: AtomicU64,
    pub(crate) uploaded_bytes: AtomicU64,
}

impl Drop for Device {
    fn drop(&mut self) {
        // SAFETY: every resource holds an Arc<Device>, so none is alive now; the allocator is
        // dropped (freeing its memory blocks and logging leaks) before the device it lives on,
        // and the messenger before the instance.
        unsafe {
            ManuallyDrop::drop(&mut self.allocator);
            self.render_passes.destroy(&self.raw);
            if let Owner::Vkhair(instance) = &mut self.owner {
                self.raw.destroy_device(None);
                instance.destroy();
            }
        }
    }
}

/// A Vulkan device ready to render: one graphics+compute queue and a command pool.
pub struct Context {
    pub(crate) dev: Arc<Device>,
    pub(crate) queue: vk::Queue,
    pub(crate) queue_family: u32,
    pub(crate) pool: vk::CommandPool,
    info: DeviceInfo,
    /// What the context was made with (the window code checks its extensions).
    pub(crate) options: ContextOptions,
}

impl Drop for Context {
    fn drop(&mut self) {
        // SAFETY: waiting for idle guarantees no command buffer from the pool is executing.
        unsafe {
            let _ = self.dev.raw.device_wait_idle();
            self.dev.raw.destroy_command_pool(self.pool, None);
        }
    }
}

impl Context {
    /// A context on the device `options` picks, made by vkhair: instance, device, queue,
    /// allocator and command pool.
    pub fn new(options: &ContextOptions) -> Result<Context> {
        let cap = match options.vulkan {
            Some(c) => c,
            None => VulkanCap::from_arg_or_env(None)?,
        };
        let mask = options.mask.with_env()?;
        let mut instance = Instance::new(options.validation, &cap, &options.instance_extensions)?;
        // From here on, a failure must still destroy the instance: the Device that would own it
        // needs a logical device, so clean up by hand on error.
        match Self::create_device(&instance, options, &cap, &mask) {
            Ok((request, raw, rendering, sync)) => {
                let allocator = match new_allocator(&instance.raw, &raw, request.probe.physical) {
                    Ok(a) => a,
                    Err(e) => {
                        // SAFETY: nothing was made from the device; then nothing from the
                        // instance is left.
                        unsafe {
                            raw.destroy_device(None);
                            instance.destroy();
                        }
                        return Err(e);
                    }
                };
                let queue_family = request.queue_family();
                let dev = Arc::new(Device {
                    raw,
                    instance: instance.raw.clone(),
                    physical: request.probe.physical,
                    allocator: ManuallyDrop::new(allocator),
                    stats: MemoryStats::default(),
                    rendering,
                    sync,
                    render_passes: RenderPasses::default(),
                    owner: Owner::Vkhair(Box::new(instance)),
                });
                // SAFETY: queue family and index 0 were requested at device creation.
                let queue = unsafe { dev.raw.get_device_queue(queue_family, 0) };
                Context::on(
                    dev,
                    queue,
                    queue_family,
                    request.probe.info,
                    options.clone(),
                )
            }
            Err(e) => {
                // SAFETY: nothing else was created from this instance.
                unsafe { instance.destroy() };
                Err(e)
            }
        }
    }

    /// A context on an application's own device, which was made with what `request` asks for
    /// (its features, extensions and feature structures, and a queue of its queue family): vkhair
    /// records into the application's command buffers ([`Context::record`]) and submits its own
    /// uploads on `device.queue`. Without `device.allocator` it makes an allocator of its own on
    /// the device.
    ///
    /// # Safety
    ///
    /// The handles must be valid and belong together (the device made from `physical_device`
    /// of `instance`, the queue from `queue_family_index`), the device made with `request`'s
    /// features and extensions enabled, and the instance, device and queue must outlive the
    /// context and everything made with it (drop them first, then destroy the device). The
    /// queue is externally synchronized: the application must not submit to it from another
    /// thread while vkhair does (vkhair submits only inside its own calls: uploads when passes
    /// are built, and [`Context::submit_and_wait`]).
    pub unsafe fn from_external(
        device: ExternalDevice,
        request: &DeviceRequest,
    ) -> Result<Context> {
        let allocator = match device.allocator {
            Some(a) => a,
            None => new_allocator(&device.instance, &device.device, device.physical_device)?,
        };
        let (rendering, sync) = request.paths(&device.instance, &device.device);
        let dev = Arc::new(Device {
            raw: device.device,
            instance: device.instance,
            physical: device.physical_device,
            allocator: ManuallyDrop::new(allocator),
            stats: MemoryStats::default(),
            rendering,
            sync,
            render_passes: RenderPasses::default(),
            owner: Owner::Application {
                entry: device.entry,
                report: Arc::new(ValidationReport::default()),
            },
        });
        let options = ContextOptions {
            validation: Validation::Off,
            ..ContextOptions::default()
        };
        let info = request.probe.info.clone();
        Context::on(dev, device.queue, device.queue_family_index, info, options)
    }

    /// The context on `dev`: its command pool on `queue_family`.
    fn on(
        dev: Arc<Device>,
        queue: vk::Queue,
        queue_family: u32,
        info: DeviceInfo,
        options: ContextOptions,
    ) -> Result<Context> {
        let pool_ci = vk::CommandPoolCreateInfo::default()
            .queue_family_index(queue_family)
            .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER);
        // SAFETY: valid device and create info.
        let pool =
            unsafe { dev.raw.create_command_pool(&pool_ci, None) }.vk("vkCreateCommandPool")?;
        log::info!(
            "vulkan device: {} ({}), {}, used as Vulkan {} (rendering: {:?}, barriers: {:?})",
            info.name,
            info.device_type,
            info.driver_info,
            info.vulkan,
            info.rendering,
            info.synchronization
        );
        Ok(Context {
            dev,
            queue,
            queue_family,
            pool,
            info,
            options,
        })
    }

    fn create_device(
        instance: &Instance,
        options: &ContextOptions,
        cap: &VulkanCap,
        mask: &FeatureMask,
    ) -> Result<(DeviceRequest, ash::Device, Rendering, Sync)> {
        // SAFETY: valid instance.
        let physicals = unsafe { instance.raw.enumerate_physical_devices() }
            .vk("vkEnumeratePhysicalDevices")?;
        if physicals.is_empty() {
            return Err(GpuError::NoDevice);
        }
        let mut probes = physicals
            .iter()
            .map(|&p| Probe::new(&instance.raw, p, instance.version, cap, mask))
            .collect::<Result<Vec<_>>>()?;
        let index = choose(&probes, &options.device)?;
        let probe = probes.swap_remove(index);
        let name = &probe.info.name;
        if mask.any() {
            log::info!("hiding device features: {mask:?}");
        }
        if cap.version.is_some() {
            log::info!(
                "Vulkan capped at {cap}: {name} is used as Vulkan {}",
                probe.info.vulkan
            );
        }
        if let Some(missing) = probe.optional.missing_summary() {
            log::warn!("{name}: {missing}");
        }
        if !probe.optional.smooth_lines {
            log::info!(
                "{name}: no VK_EXT_line_rasterization smoothLines (only --smooth-lines needs it)"
            );
        }
        let request = DeviceRequest::checked(probe)?;
        let (raw, rendering, sync) = super::logical::create(&instance.raw, &request, options)?;
        Ok((request, raw, rendering, sync))
    }

    /// Records into `command_buffer`, an application's command buffer of this device in the
    /// recording state, on a queue of [`DeviceRequest::queue_family`]'s family. Errors met
    /// while recording come back from [`Cmd::finish`].
    pub fn record(&self, command_buffer: vk::CommandBuffer) -> Cmd<'_> {
        Cmd::new(&self.dev, command_buffer)
    }

    /// What the device is and what vkhair can use of it.
    pub fn info(&self) -> &DeviceInfo {
        &self.info
    }

    /// Validation messages (warnings and errors) seen so far; empty when validation is off or
    /// the application made the instance (its own messenger sees them).
    pub fn validation(&self) -> &ValidationReport {
        match &self.dev.owner {
            Owner::Vkhair(instance) => &instance.report,
            Owner::Application { report, .. } => report,
        }
    }

    /// Whether vkhair's validation messenger is on.
    pub fn validation_enabled(&self) -> bool {
        matches!(&self.dev.owner, Owner::Vkhair(i) if i.debug.is_some())
    }

    /// Bytes currently allocated for buffers and for images, and bytes uploaded from the host
    /// since the context was created.
    pub fn memory_stats(&self) -> (u64, u64, u64) {
        let s = &self.dev.stats;
        (
            s.buffer_bytes.load(Ordering::Relaxed),
            s.image_bytes.load(Ordering::Relaxed),
            s.uploaded_bytes.load(Ordering::Relaxed),
        )
    }

    /// gpu-allocator's view of this device's memory now: (live allocations, their bytes,
    /// bytes of memory blocks held). Zero allocations once every resource is dropped.
    pub fn allocator_report(&self) -> (usize, u64, u64) {
        let allocator = self.dev.allocator.lock().unwrap_or_else(|e| e.into_inner());
        let r = allocator.generate_report();
        (
            r.allocations.len(),
            r.total_allocated_bytes,
            r.total_capacity_bytes,
        )
    }

    /// Blocks until all work submitted to the device has completed (`vkDeviceWaitIdle`).
    pub fn wait_idle(&self) -> Result<()> {
        // SAFETY: valid device; no other thread submits to it.
        unsafe { self.dev.raw.device_wait_idle() }.vk("vkDeviceWaitIdle")
    }

    pub(crate) fn instance(&self) -> &ash::Instance {
        &self.dev.instance
    }

    pub(crate) fn physical(&self) -> vk::PhysicalDevice {
        self.dev.physical
    }

    /// The loader entry, for window-system calls (surface creation).
    pub(crate) fn entry(&self) -> &ash::Entry {
        match &self.dev.owner {
            Owner::Vkhair(instance) => &instance.entry,
            Owner::Application { entry, .. } => entry,
        }
    }
}

/// An application's own Vulkan objects for [`Context::from_external`].
pub struct ExternalDevice {
    /// The loader entry the instance was made with.
    pub entry: ash::Entry,
    /// The instance `physical_device` was enumerated from.
    pub instance: ash::Instance,
    /// The physical device `device` was made on.
    pub physical_device: vk::PhysicalDevice,
    /// The logical device, made with what the [`DeviceRequest`] asks for.
    pub device: ash::Device,
    /// The family of `queue`: [`DeviceRequest::queue_family`]'s, or another with graphics and
    /// compute.
    pub queue_family_index: u32,
    /// A queue of `queue_family_index`, to which vkhair submits its uploads and
    /// [`Context::submit_and_wait`]'s work.
    pub queue: vk::Queue,
    /// The application's allocator, shared; `None`: vkhair makes its own on the device.
    pub allocator: Option<Arc<Mutex<Allocator>>>,
}

/// gpu-allocator on `device`, reporting leaks when it is dropped.
fn new_allocator(
    instance: &ash::Instance,
    device: &ash::Device,
    physical: vk::PhysicalDevice,
) -> Result<Arc<Mutex<Allocator>>> {
    let allocator = Allocator::new(&AllocatorCreateDesc {
        instance: instance.clone(),
        device: device.clone(),
        physical_device: physical,
        debug_settings: {
            let mut d = gpu_allocator::AllocatorDebugSettings::default();
            d.log_leaks_on_shutdown = true;
            d
        },
        buffer_device_address: false,
        allocation_sizes: Default::default(),
    })
    .map_err(|error| GpuError::Alloc {
        name: "allocator".into(),
        bytes: 0,
        error,
    })?;
    Ok(Arc::new(Mutex::new(allocator)))
}
