//! The offscreen attachments one frame renders into.

use crate::gpu::{vk, BlendMode, Context, GraphicsPipelineDesc, Image, ImageDesc, Result};

/// What a pass writes: shaded color, depth only (shadow maps) or deep-opacity layers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputKind {
    Shaded,
    DepthOnly,
    /// Hair only: additive opacity into `color`, no depth test.
    Opacity,
}

/// Formats and sample count shared by a pass's pipelines and their attachments.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TargetFormats {
    pub color: vk::Format,
    pub depth: vk::Format,
    pub samples: vk::SampleCountFlags,
    pub kind: OutputKind,
    /// Triangles as lines (main pass only; needs `fillModeNonSolid`).
    pub wireframe: bool,
}

impl TargetFormats {
    /// sRGB color so blending happens in linear space and PNGs get sRGB bytes; 32-bit depth.
    pub fn new(samples: u32) -> TargetFormats {
        TargetFormats {
            color: vk::Format::R8G8B8A8_SRGB,
            depth: vk::Format::D32_SFLOAT,
            samples: if samples >= 4 {
                vk::SampleCountFlags::TYPE_4
            } else {
                vk::SampleCountFlags::TYPE_1
            },
            kind: OutputKind::Shaded,
            wireframe: false,
        }
    }

    /// Shadow-map depth: no color, single sample.
    pub fn depth_only() -> TargetFormats {
        TargetFormats {
            color: vk::Format::UNDEFINED,
            depth: vk::Format::D32_SFLOAT,
            samples: vk::SampleCountFlags::TYPE_1,
            kind: OutputKind::DepthOnly,
            wireframe: false,
        }
    }

    /// Deep opacity layers: four half-float channels, single sample.
    pub fn opacity() -> TargetFormats {
        TargetFormats {
            color: vk::Format::R16G16B16A16_SFLOAT,
            depth: vk::Format::D32_SFLOAT,
            samples: vk::SampleCountFlags::TYPE_1,
            kind: OutputKind::Opacity,
            wireframe: false,
        }
    }

    /// Color formats of the pipelines (none for depth-only passes).
    pub fn color_formats(&self) -> &[vk::Format] {
        match self.kind {
            OutputKind::DepthOnly => &[],
            _ => std::slice::from_ref(&self.color),
        }
    }

    /// The fragment shader a pass uses for this output: its own when shaded, none for depth,
    /// the opacity accumulator for deep opacity maps (`opacity`: the variant that reads the
    /// pass's vertex-stage outputs, `SHADOW_OPACITY_LINES_FRAG` or `_RIBBONS_FRAG`).
    pub(super) fn fragment<'a>(&self, shaded: &'a [u32], opacity: &'a [u32]) -> Option<&'a [u32]> {
        match self.kind {
            OutputKind::Shaded => Some(shaded),
            OutputKind::DepthOnly => None,
            OutputKind::Opacity => Some(opacity),
        }
    }

    /// Sets attachments, samples, blending and depth state of `desc` for this output.
    /// `shaded_blend` is the pass's own blending when it writes color.
    pub(super) fn configure<'a>(
        &'a self,
        desc: &mut GraphicsPipelineDesc<'a>,
        shaded_blend: BlendMode,
    ) {
        desc.color_formats = self.color_formats();
        desc.depth_format = self.depth_format();
        desc.samples = self.samples;
        if self.wireframe {
            desc.polygon_mode = vk::PolygonMode::LINE;
        }
        match self.kind {
            OutputKind::Shaded => desc.blend = shaded_blend,
            // Slope-scaled bias against shadow acne on surfaces facing away from the light.
            OutputKind::DepthOnly => desc.depth_bias = Some((1.25, 1.75)),
            OutputKind::Opacity => {
                desc.blend = BlendMode::Additive;
                desc.depth_test = false;
                desc.depth_write = false;
            }
        }
    }

    /// The depth format, if the pass has a depth attachment.
    pub fn depth_format(&self) -> Option<vk::Format> {
        match self.kind {
            OutputKind::Opacity => None,
            _ => Some(self.depth),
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
    pub fn new(
        ctx: &Context,
        width: u32,
        height: u32,
        formats: TargetFormats,
    ) -> Result<RenderTargets> {
        // TRANSFER_DST: the viewer scales a cheaper frame onto the window-sized output.
        let usage_out = vk::ImageUsageFlags::COLOR_ATTACHMENT
            | vk::ImageUsageFlags::TRANSFER_SRC
            | vk::ImageUsageFlags::TRANSFER_DST;
        let (color, resolve) = if formats.multisampled() {
            let mut msaa = ImageDesc::new(
                width,
                height,
                formats.color,
                vk::ImageUsageFlags::COLOR_ATTACHMENT,
            );
            msaa.samples = formats.samples;
            let color = Image::new(ctx, "color (msaa)", msaa)?;
            let resolve = Image::new(
                ctx,
                "color",
                ImageDesc::new(width, height, formats.color, usage_out),
            )?;
            (color, Some(resolve))
        } else {
            (
                Image::new(
                    ctx,
                    "color",
                    ImageDesc::new(width, height, formats.color, usage_out),
                )?,
                None,
            )
        };
        let mut depth_desc = ImageDesc::new(
            width,
            height,
            formats.depth,
            vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT,
        );
        depth_desc.samples = formats.samples;
        let depth = Image::new(ctx, "depth", depth_desc)?;
        Ok(RenderTargets {
            formats,
            color,
            resolve,
            depth,
        })
    }

    /// The single-sample image holding the finished frame.
    pub fn output(&self) -> &Image {
        self.resolve.as_ref().unwrap_or(&self.color)
    }
}
