//! A uniform texel buffer view: a buffer read as an array of texels of one format
//! (`samplerBuffer` / `usamplerBuffer` and `texelFetch` in GLSL).
//!
//! Why a shader reads through one rather than through a storage buffer: on a SIMD CPU driver
//! (lavapipe) a storage-buffer load with a different address per lane is a scalar load per lane
//! and per component, while a texel fetch is one load per lane or a gather (the guide
//! simulation, `render::simulation::pass`, and the raster technique, `render::raster::words`,
//! read through them).

use super::context::{Context, Device};
use super::error::{GpuError, VkContext};
use super::memory::Buffer;
use super::Result;
use ash::vk;
use std::sync::Arc;

/// A view of the first texels of a buffer made with `UNIFORM_TEXEL_BUFFER` usage. The view
/// does not keep the buffer alive: whoever binds it keeps the buffer alive while the view is
/// used, as for a descriptor set's buffers.
pub struct BufferView {
    dev: Arc<Device>,
    pub(crate) raw: vk::BufferView,
    texels: u64,
    /// The view covers every whole texel of the buffer.
    whole: bool,
}

impl BufferView {
    /// A view of `buffer`'s first `texels` texels of `format`, `texel_bytes` each, clamped to
    /// the buffer and to the device's `maxTexelBufferElements` so that the view is always
    /// valid ([`BufferView::texels`] says how many it covers).
    pub fn new(
        ctx: &Context,
        buffer: &Buffer,
        format: vk::Format,
        texel_bytes: u64,
        texels: u64,
    ) -> Result<BufferView> {
        let in_buffer = buffer.size() / texel_bytes;
        let texels = texels
            .min(in_buffer)
            .min(ctx.info().memory.max_texel_buffer_elements);
        if texels == 0 {
            return Err(GpuError::Invalid(format!(
                "a texel view of no texels ({} bytes, {texel_bytes} per texel)",
                buffer.size()
            )));
        }
        let ci = vk::BufferViewCreateInfo::default()
            .buffer(buffer.raw)
            .format(format)
            .offset(0)
            .range(texels * texel_bytes);
        // SAFETY: valid device; the buffer is live, has UNIFORM_TEXEL_BUFFER usage (the
        // validation layers check it) and holds the 1..=maxTexelBufferElements texels viewed.
        let raw = unsafe { ctx.dev.raw.create_buffer_view(&ci, None) }.vk("vkCreateBufferView")?;
        Ok(BufferView {
            dev: ctx.dev.clone(),
            raw,
            texels,
            whole: texels == in_buffer,
        })
    }

    /// A view of all of `buffer` as texels of `format`, `texel_bytes` each, or of the first
    /// `maxTexelBufferElements` of them ([`BufferView::covers_buffer`] says which).
    pub fn whole(
        ctx: &Context,
        buffer: &Buffer,
        format: vk::Format,
        texel_bytes: u64,
    ) -> Result<BufferView> {
        Self::new(
            ctx,
            buffer,
            format,
            texel_bytes,
            buffer.size() / texel_bytes,
        )
    }

    /// Whether the view covers every whole texel of its buffer (false where the device's
    /// `maxTexelBufferElements` clamped it): shaders may read the buffer through it.
    pub fn covers_buffer(&self) -> bool {
        self.whole
    }

    /// Texels the view covers.
    pub fn texels(&self) -> u64 {
        self.texels
    }
}

impl Drop for BufferView {
    fn drop(&mut self) {
        // SAFETY: no pending GPU work uses the view when its owner drops it.
        unsafe { self.dev.raw.destroy_buffer_view(self.raw, None) };
    }
}
