//! Rendering scopes: dynamic rendering (core 1.3 or `VK_KHR_dynamic_rendering`) or, on devices
//! without it, a classic render pass with the same attachments ([`super::render_pass`]). The
//! passes call [`Cmd::begin_rendering`] and [`Cmd::end_rendering`] and never see which runs.

use super::commands::{Cmd, ImageUse};
use super::context::Device;
use super::memory::{aspect_of, Image};
use super::version::Via;
use ash::{khr, vk};

/// How the device renders.
pub(crate) enum Rendering {
    Core,
    Khr(khr::dynamic_rendering::Device),
    /// `VkRenderPass` + `VkFramebuffer` from [`super::render_pass::RenderPasses`].
    RenderPass,
}

impl Rendering {
    pub(crate) fn via(&self) -> Via {
        match self {
            Rendering::Core => Via::Core,
            Rendering::Khr(_) => Via::Extension,
            Rendering::RenderPass => Via::Fallback,
        }
    }
}

/// The layout attachments are in while rendering (the `ColorAttachment` and `DepthAttachment`
/// uses).
pub(crate) fn attachment_layout(depth: bool) -> vk::ImageLayout {
    if depth {
        ImageUse::DepthAttachment.layout()
    } else {
        ImageUse::ColorAttachment.layout()
    }
}

/// What to do with an attachment at the start of rendering.
#[derive(Clone, Copy)]
pub enum Load {
    /// Clear to this value (color or depth, as the attachment is).
    Clear(vk::ClearValue),
    /// Keep the contents from before.
    Keep,
    /// The contents are undefined: for an attachment that is about to be fully overwritten.
    DontCare,
}

/// The load op of `load`, and its clear value (zero when not clearing).
pub(crate) fn load_op(load: Load) -> (vk::AttachmentLoadOp, vk::ClearValue) {
    match load {
        Load::Clear(v) => (vk::AttachmentLoadOp::CLEAR, v),
        Load::Keep => (vk::AttachmentLoadOp::LOAD, vk::ClearValue::default()),
        Load::DontCare => (vk::AttachmentLoadOp::DONT_CARE, vk::ClearValue::default()),
    }
}

/// One attachment of a rendering scope; `resolve` receives the MSAA resolve.
pub struct Attachment<'a> {
    /// The image, in `ColorAttachment` or `DepthAttachment` use as its format is.
    pub image: &'a Image,
    /// What happens to its contents at the start.
    pub load: Load,
    /// Whether its contents are kept at the end (else they are undefined afterwards).
    pub store: bool,
    /// A single-sampled image of the same format and use that receives the resolve at the
    /// end: the average of the samples for color, sample 0 for depth.
    pub resolve: Option<&'a Image>,
}

impl Cmd<'_> {
    /// Begins rendering over the extent the attachments share (the smallest width and height
    /// among them: an attachment may be larger, e.g. per-pixel storage grown for a larger
    /// frame): dynamic rendering where the device has it, else a render pass with the same
    /// attachments, load and store ops and resolves. Viewport and scissor are set to that extent.
    pub fn begin_rendering(&self, colors: &[Attachment], depth: Option<&Attachment>) {
        let extent = colors
            .iter()
            .chain(depth)
            .map(|a| a.image.extent())
            .reduce(|a, b| vk::Extent2D {
                width: a.width.min(b.width),
                height: a.height.min(b.height),
            })
            .unwrap_or_default();
        let begin = match &self.dev.rendering {
            Rendering::Core => {
                self.begin_dynamic(colors, depth, extent, |ri| {
                    // SAFETY: recording state; the attachments are alive and in the layouts
                    // named (callers transition them first).
                    unsafe { self.dev.raw.cmd_begin_rendering(self.raw, ri) }
                });
                Ok(())
            }
            Rendering::Khr(loader) => {
                self.begin_dynamic(colors, depth, extent, |ri| {
                    // SAFETY: as above; VK_KHR_dynamic_rendering is enabled.
                    unsafe { loader.cmd_begin_rendering(self.raw, ri) }
                });
                Ok(())
            }
            Rendering::RenderPass => {
                self.dev
                    .render_passes
                    .begin(&self.dev.raw, self.raw, colors, depth, extent)
            }
        };
        if let Err(e) = begin {
            log::error!("beginning a render pass failed: {e}");
            self.skipping.set(true);
            self.error.borrow_mut().get_or_insert(e);
        }
        self.set_viewport(extent);
    }

    fn begin_dynamic(
        &self,
        colors: &[Attachment],
        depth: Option<&Attachment>,
        extent: vk::Extent2D,
        begin: impl FnOnce(&vk::RenderingInfo),
    ) {
        let info = |a: &Attachment| {
            let (load_op, clear) = load_op(a.load);
            let depth = aspect_of(a.image.desc.format).contains(vk::ImageAspectFlags::DEPTH);
            let layout = attachment_layout(depth);
            let mut ai = vk::RenderingAttachmentInfo::default()
                .image_view(a.image.view)
                .image_layout(layout)
                .load_op(load_op)
                .store_op(if a.store {
                    vk::AttachmentStoreOp::STORE
                } else {
                    vk::AttachmentStoreOp::DONT_CARE
                })
                .clear_value(clear);
            if let Some(r) = a.resolve {
                ai = ai
                    .resolve_mode(if depth {
                        vk::ResolveModeFlags::SAMPLE_ZERO
                    } else {
                        vk::ResolveModeFlags::AVERAGE
                    })
                    .resolve_image_view(r.view)
                    .resolve_image_layout(layout);
            }
            ai
        };
        let color_infos: Vec<_> = colors.iter().map(info).collect();
        let depth_info = depth.map(info);
        let mut ri = vk::RenderingInfo::default()
            .render_area(vk::Rect2D {
                offset: vk::Offset2D::default(),
                extent,
            })
            .layer_count(1)
            .color_attachments(&color_infos);
        if let Some(d) = depth_info.as_ref() {
            ri = ri.depth_attachment(d);
        }
        begin(&ri);
    }

    /// Ends the rendering scope [`Cmd::begin_rendering`] began.
    pub fn end_rendering(&self) {
        if self.skipping.replace(false) {
            return;
        }
        self.dev.end_rendering(self.raw);
    }
}

impl Device {
    /// Ends what `Cmd::begin_rendering` began.
    pub(crate) fn end_rendering(&self, cmd: vk::CommandBuffer) {
        match &self.rendering {
            // SAFETY (all three): paired with the matching begin in `Cmd::begin_rendering`.
            Rendering::Core => unsafe { self.raw.cmd_end_rendering(cmd) },
            Rendering::Khr(loader) => unsafe { loader.cmd_end_rendering(cmd) },
            Rendering::RenderPass => unsafe { self.raw.cmd_end_render_pass(cmd) },
        }
    }
}
