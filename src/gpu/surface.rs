//! A window surface (Xlib, Xcb or Wayland on Linux, through ash-window), the present modes and
//! the swapchain format choice.
//!
//! The context must be made with [`surface_instance_extensions`] in
//! `ContextOptions::instance_extensions` and `swapchain: true`.

use super::context::{Context, Device};
use super::error::{GpuError, VkContext};
use super::Result;
use ash::{khr, vk};
use raw_window_handle::{HasDisplayHandle, HasWindowHandle};
use std::any::Any;
use std::ffi::CStr;
use std::sync::Arc;

/// How presented images are queued. Unsupported modes fall back to `Fifo` (always available).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, clap::ValueEnum)]
pub enum PresentMode {
    /// Vsync: every image is shown, the application waits for the display.
    Fifo,
    /// Vsync without waiting: the newest image replaces a queued one.
    Mailbox,
    /// No vsync: may tear.
    Immediate,
}

impl PresentMode {
    /// Every mode, in declaration order.
    pub const ALL: [PresentMode; 3] = [
        PresentMode::Fifo,
        PresentMode::Mailbox,
        PresentMode::Immediate,
    ];

    pub(super) fn vk(self) -> vk::PresentModeKHR {
        match self {
            PresentMode::Fifo => vk::PresentModeKHR::FIFO,
            PresentMode::Mailbox => vk::PresentModeKHR::MAILBOX,
            PresentMode::Immediate => vk::PresentModeKHR::IMMEDIATE,
        }
    }
}

display_as_value_name!(PresentMode);

fn handle_error(e: raw_window_handle::HandleError) -> GpuError {
    GpuError::Invalid(format!("the window has no usable native handle: {e}"))
}

/// The instance extensions a surface for `display` needs (`VK_KHR_surface` and the platform's:
/// Xlib, Xcb or Wayland on Linux).
pub fn surface_instance_extensions(display: &impl HasDisplayHandle) -> Result<Vec<&'static CStr>> {
    let raw = display.display_handle().map_err(handle_error)?.as_raw();
    let names =
        ash_window::enumerate_required_extensions(raw).vk("enumerate surface extensions")?;
    // SAFETY: ash-window returns pointers to ash's `'static` NUL-terminated extension names.
    Ok(names
        .iter()
        .map(|&p| unsafe { CStr::from_ptr(p) })
        .collect())
}

/// A `VkSurfaceKHR` for a window. It keeps the window alive, since the surface must not
/// outlive the native window and display connection it was made from.
pub struct Surface {
    /// Keeps the instance alive until the surface is destroyed.
    _dev: Arc<Device>,
    pub(super) loader: khr::surface::Instance,
    pub(super) raw: vk::SurfaceKHR,
    _window: Arc<dyn Any + Send + Sync>,
}

impl Surface {
    /// Creates the surface and checks that the context's queue can present to it.
    pub fn new<W>(ctx: &Context, window: Arc<W>) -> Result<Surface>
    where
        W: HasWindowHandle + HasDisplayHandle + Send + Sync + 'static,
    {
        // Surface functions of extensions the instance was made without must not be called.
        let enabled = &ctx.options.instance_extensions;
        if let Some(missing) = surface_instance_extensions(&*window)?
            .into_iter()
            .find(|e| !enabled.contains(e))
        {
            return Err(GpuError::Invalid(format!(
                "the Vulkan context lacks {missing:?}: create it with surface_instance_extensions(window)"
            )));
        }
        let display = window.display_handle().map_err(handle_error)?.as_raw();
        let handle = window.window_handle().map_err(handle_error)?.as_raw();
        // SAFETY: the instance has the platform's surface extensions (checked above); the
        // handles belong to a live window on that display; `_window` keeps both alive until
        // the surface is destroyed in `Drop`, before the instance (Arc<Device>).
        let raw = unsafe {
            ash_window::create_surface(ctx.entry(), ctx.instance(), display, handle, None)
        }
        .vk("vkCreate*SurfaceKHR")?;
        let loader = khr::surface::Instance::new(ctx.entry(), ctx.instance());
        let surface = Surface {
            _dev: ctx.dev.clone(),
            loader,
            raw,
            _window: window,
        };
        // SAFETY: the queue family index and the surface belong to this physical device/instance.
        let can_present = unsafe {
            surface.loader.get_physical_device_surface_support(
                ctx.physical(),
                ctx.queue_family,
                raw,
            )
        }
        .vk("vkGetPhysicalDeviceSurfaceSupportKHR")?;
        if !can_present {
            return Err(GpuError::Invalid(format!(
                "the graphics queue of `{}` cannot present to this window; pick another device with --device",
                ctx.info().name
            )));
        }
        Ok(surface)
    }
}

impl Drop for Surface {
    fn drop(&mut self) {
        // SAFETY: the swapchain made from this surface is destroyed first (it owns the surface
        // and destroys its swapchain in its own Drop before its fields drop).
        unsafe { self.loader.destroy_surface(self.raw, None) };
    }
}

/// sRGB 8-bit BGRA or RGBA in the sRGB color space, so the sRGB render target blits to it
/// unchanged; otherwise the first format that can be blitted to (colors will be off).
pub(super) fn choose_format(
    formats: &[vk::SurfaceFormatKHR],
    blit_dst: impl Fn(vk::Format) -> bool,
) -> Option<vk::SurfaceFormatKHR> {
    let usable: Vec<_> = formats
        .iter()
        .copied()
        .filter(|f| blit_dst(f.format))
        .collect();
    for wanted in [vk::Format::B8G8R8A8_SRGB, vk::Format::R8G8B8A8_SRGB] {
        if let Some(f) = usable
            .iter()
            .find(|f| f.format == wanted && f.color_space == vk::ColorSpaceKHR::SRGB_NONLINEAR)
        {
            return Some(*f);
        }
    }
    let first = usable.first().copied();
    if let Some(f) = first {
        log::warn!(
            "no sRGB swapchain format; using {:?}, colors will differ from `vkhair render`",
            f.format
        );
    }
    first
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sf(format: vk::Format) -> vk::SurfaceFormatKHR {
        vk::SurfaceFormatKHR {
            format,
            color_space: vk::ColorSpaceKHR::SRGB_NONLINEAR,
        }
    }

    #[test]
    fn prefers_srgb_bgra_then_rgba() {
        let all = [
            sf(vk::Format::B8G8R8A8_UNORM),
            sf(vk::Format::R8G8B8A8_SRGB),
            sf(vk::Format::B8G8R8A8_SRGB),
        ];
        assert_eq!(
            choose_format(&all, |_| true).unwrap().format,
            vk::Format::B8G8R8A8_SRGB
        );
        assert_eq!(
            choose_format(&all[..2], |_| true).unwrap().format,
            vk::Format::R8G8B8A8_SRGB
        );
        assert_eq!(
            choose_format(&all[..1], |_| true).unwrap().format,
            vk::Format::B8G8R8A8_UNORM
        );
        assert!(choose_format(&all, |_| false).is_none());
    }

    #[test]
    fn present_modes_parse_and_print() {
        use clap::ValueEnum;
        assert_eq!(PresentMode::ALL.as_slice(), PresentMode::value_variants());
        for m in PresentMode::ALL {
            assert_eq!(PresentMode::from_str(&m.to_string(), false), Ok(m));
        }
        assert!(PresentMode::from_str("vsync", false).is_err());
    }
}
