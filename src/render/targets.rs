//! The attachments one frame renders into: vkhair's own offscreen images, or an application's
//! (its color and depth, which the hair is drawn over and depth tested against).

use crate::gpu::{
    vk, Attachment, Binding, BindingResource, Cmd, Context, DescriptorSet, Image, ImageDesc,
    ImageUse, Load, Result, Sampler,
};
use crate::render::formats::{TargetFormats, Transparency, BACKGROUND, OIT_FORMATS};

/// The weighted blended OIT images of a frame and the set the composite pass reads them by.
pub struct OitTargets {
    /// Binding 0: `accum`, 1: `weight` (nearest), fragment stage (`glsl/transparency/oit_composite.frag`).
    /// First: dropped before the images and the sampler it refers to.
    pub set: DescriptorSet,
    /// rgb: the sum of color × alpha × weight; a: the revealage.
    pub accum: Image,
    /// The sum of alpha × weight.
    pub weight: Image,
    _sampler: Sampler,
}

impl OitTargets {
    /// The OIT images of a `width` × `height` frame.
    pub fn new(ctx: &Context, width: u32, height: u32) -> Result<OitTargets> {
        let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::SAMPLED;
        let image =
            |name, format| Image::new(ctx, name, ImageDesc::new(width, height, format, usage));
        let accum = image("oit accumulation", OIT_FORMATS[0])?;
        let weight = image("oit weight", OIT_FORMATS[1])?;
        let sampler = Sampler::new(ctx, false)?;
        let bind = |binding, image| Binding {
            binding,
            stages: vk::ShaderStageFlags::FRAGMENT,
            resource: BindingResource::SampledImage(image, &sampler),
        };
        let set = DescriptorSet::new(ctx, &[bind(0, &accum), bind(1, &weight)])?;
        Ok(OitTargets {
            set,
            accum,
            weight,
            _sampler: sampler,
        })
    }

    /// Bytes of the two images.
    pub fn bytes(&self) -> u64 {
        let e = self.accum.extent();
        (e.width as u64) * (e.height as u64) * (8 + 2)
    }
}

/// Color (+ its single-sample resolve when multisampled) and depth, and the OIT images when the
/// transparency mode draws through them.
pub struct RenderTargets {
    /// The formats the images were made with.
    pub formats: TargetFormats,
    /// The color attachment (multisampled when `resolve` is given).
    pub color: Image,
    /// The single-sample resolve of a multisampled `color`.
    pub resolve: Option<Image>,
    /// The depth attachment.
    pub depth: Image,
    /// WBOIT's accumulation images.
    pub oit: Option<OitTargets>,
    /// The application's frame ([`RenderTargets::from_images`]): the main pass draws over its
    /// color and depth instead of clearing them, and stores both.
    pub loads: bool,
}

impl RenderTargets {
    /// vkhair's own offscreen targets of `width` × `height` for `formats`.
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
        let oit = match formats.transparency {
            Transparency::Wboit => Some(OitTargets::new(ctx, width, height)?),
            // The k-buffer's lists belong to the renderer (its frame set binds them).
            Transparency::Opaque | Transparency::KBuffer => None,
        };
        Ok(RenderTargets {
            formats,
            color,
            resolve,
            depth,
            oit,
            loads: false,
        })
    }

    /// An application's frame as the targets: the hair is drawn over `color`'s contents and
    /// depth tested against `depth`'s (so the application's geometry hides the hair behind
    /// it), with the `transparency` mode's images made here. `color` and `depth` share their
    /// extent and samples; a multisampled `color` is resolved into `resolve`. The images go in
    /// and come back in the layouts the frame documents (`Renderer::render_frame`):
    /// `COLOR_ATTACHMENT_OPTIMAL` for color and resolve, `DEPTH_STENCIL_ATTACHMENT_OPTIMAL`
    /// for depth.
    pub fn from_images(
        ctx: &Context,
        color: Image,
        resolve: Option<Image>,
        depth: Image,
        transparency: Transparency,
    ) -> Result<RenderTargets> {
        let (c, d) = (color.desc(), depth.desc());
        let mismatch = (c.width, c.height, c.samples) != (d.width, d.height, d.samples)
            || resolve.as_ref().is_some_and(|r| {
                let r = r.desc();
                (r.width, r.height, r.format) != (c.width, c.height, c.format)
            })
            || (c.samples != vk::SampleCountFlags::TYPE_1) != resolve.is_some();
        if mismatch {
            return Err(crate::gpu::GpuError::Invalid(format!(
                "the frame's images do not go together: color {}x{} {:?}, depth {}x{} {:?},                  resolve {}: a multisampled color needs a single-sample resolve of its size                  and format, and depth the color's size and samples",
                c.width,
                c.height,
                c.samples,
                d.width,
                d.height,
                d.samples,
                if resolve.is_some() { "given" } else { "none" }
            )));
        }
        let formats = TargetFormats {
            color: c.format,
            depth: d.format,
            samples: c.samples,
            transparency,
            ..TargetFormats::new(1)
        };
        let oit = match transparency {
            Transparency::Wboit => Some(OitTargets::new(ctx, c.width, c.height)?),
            Transparency::Opaque | Transparency::KBuffer => None,
        };
        Ok(RenderTargets {
            formats,
            color,
            resolve,
            depth,
            oit,
            loads: true,
        })
    }

    /// Begins the main pass's rendering into these targets, cleared to [`BACKGROUND`] and the
    /// far plane (or, for an application's frame, loaded); `store_depth` keeps the depth for
    /// a later scope.
    pub(crate) fn begin_main_pass(&self, cmd: &Cmd, store_depth: bool) {
        if self.loads {
            return self.begin_over_application_frame(cmd);
        }
        // The targets are cleared, but the previous frame's accesses must finish first (a GPU
        // may still be drawing or copying them): the output was drawn into (overlay) or copied
        // from (readback, blit to the swapchain), the MSAA color and the depth only drawn into.
        // A fresh target's first discard waits for nothing, which is harmless.
        let output_uses = [ImageUse::ColorAttachment, ImageUse::TransferSrc];
        match &self.resolve {
            Some(resolve) => {
                cmd.discard(
                    &self.color,
                    ImageUse::ColorAttachment,
                    ImageUse::ColorAttachment,
                );
                cmd.discard_after(resolve, &output_uses, ImageUse::ColorAttachment);
            }
            None => cmd.discard_after(&self.color, &output_uses, ImageUse::ColorAttachment),
        }
        cmd.discard(
            &self.depth,
            ImageUse::DepthAttachment,
            ImageUse::DepthAttachment,
        );
        let clear_color = vk::ClearValue {
            color: vk::ClearColorValue {
                float32: BACKGROUND,
            },
        };
        let clear_depth = vk::ClearValue {
            depth_stencil: vk::ClearDepthStencilValue {
                depth: 1.0,
                stencil: 0,
            },
        };
        cmd.begin_rendering(
            &[Attachment {
                image: &self.color,
                load: Load::Clear(clear_color),
                store: self.resolve.is_none(),
                resolve: self.resolve.as_ref(),
            }],
            Some(&Attachment {
                image: &self.depth,
                load: Load::Clear(clear_depth),
                store: store_depth,
                resolve: None,
            }),
        );
    }

    /// [`RenderTargets::begin_main_pass`] over an application's color and depth: they stay as
    /// they are, after the application's writes to them (in the layouts `from_images` says).
    fn begin_over_application_frame(&self, cmd: &Cmd) {
        cmd.transition(
            &self.color,
            ImageUse::ColorAttachment,
            ImageUse::ColorAttachment,
        );
        if let Some(resolve) = &self.resolve {
            cmd.discard(
                resolve,
                ImageUse::ColorAttachment,
                ImageUse::ColorAttachment,
            );
        }
        cmd.transition(
            &self.depth,
            ImageUse::DepthAttachment,
            ImageUse::DepthAttachment,
        );
        cmd.begin_rendering(
            &[Attachment {
                image: &self.color,
                load: Load::Keep,
                store: true,
                resolve: self.resolve.as_ref(),
            }],
            Some(&Attachment {
                image: &self.depth,
                load: Load::Keep,
                store: true,
                resolve: None,
            }),
        );
    }

    /// Begins a rendering scope over the color target alone, after the main pass's earlier
    /// scopes drew into it, keeping its contents (for a fullscreen pass over them; one sample).
    pub(crate) fn begin_color_pass(&self, cmd: &Cmd) {
        cmd.transition(
            &self.color,
            ImageUse::ColorAttachment,
            ImageUse::ColorAttachment,
        );
        cmd.begin_rendering(
            &[Attachment {
                image: &self.color,
                load: Load::Keep,
                store: true,
                resolve: None,
            }],
            None,
        );
    }

    /// The single-sample image holding the finished frame.
    pub fn output(&self) -> &Image {
        self.resolve.as_ref().unwrap_or(&self.color)
    }
}
