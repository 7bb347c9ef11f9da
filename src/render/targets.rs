//! The offscreen attachments one frame renders into.

use crate::gpu::{vk, Context, Image, ImageDesc, Result};

/// Formats and sample count shared by the main-pass pipelines and their attachments.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TargetFormats {
    pub color: vk::Format,
    pub depth: vk::Format,
    pub samples: vk::SampleCountFlags,
}

impl TargetFormats {
    /// sRGB color so blending happens in linear space and PNGs get sRGB bytes; 32-bit depth.
    pub fn new(samples: u32) -> TargetFormats {
        TargetFormats {
            color: vk::Format::R8G8B8A8_SRGB,
            depth: vk::Format::D32_SFLOAT,
            samples: if samples >= 4 { vk::SampleCountFlags::TYPE_4 } else { vk::SampleCountFlags::TYPE_1 },
        }
    }

    pub fn multisampled(&self) -> bool {
        self.samples != vk::SampleCountFlags::TYPE_1
    }
}

/// Color (+ its single-sample resolve when multisampled) and depth.
pub struct RenderTargets {
    pub formats: TargetFormats,
    pub color: Image,
    pub resolve: Option<Image>,
    pub depth: Image,
}

impl RenderTargets {
    pub fn new(ctx: &Context, width: u32, height: u32, formats: TargetFormats) -> Result<RenderTargets> {
        let usage_out = vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC;
        let (color, resolve) = if formats.multisampled() {
            let mut msaa = ImageDesc::new(width, height, formats.color, vk::ImageUsageFlags::COLOR_ATTACHMENT);
            msaa.samples = formats.samples;
            let color = Image::new(ctx, "color (msaa)", msaa)?;
            let resolve = Image::new(ctx, "color", ImageDesc::new(width, height, formats.color, usage_out))?;
            (color, Some(resolve))
        } else {
            (Image::new(ctx, "color", ImageDesc::new(width, height, formats.color, usage_out))?, None)
        };
        let mut depth_desc = ImageDesc::new(width, height, formats.depth, vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT);
        depth_desc.samples = formats.samples;
        let depth = Image::new(ctx, "depth", depth_desc)?;
        Ok(RenderTargets { formats, color, resolve, depth })
    }

    /// The single-sample image holding the finished frame.
    pub fn output(&self) -> &Image {
        self.resolve.as_ref().unwrap_or(&self.color)
    }
}
