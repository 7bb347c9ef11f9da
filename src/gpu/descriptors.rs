//! A descriptor set that owns its layout and pool: made once per pass from the resources it
//! binds, rebuilt when they change (e.g. on resize).

use super::buffer_view::BufferView;
use super::context::{Context, Device};
use super::error::VkContext;
use super::memory::{Buffer, Image, Sampler};
use super::Result;
use ash::vk;
use std::sync::Arc;

/// The resource one [`Binding`] points at; its variant sets the descriptor type.
pub enum BindingResource<'a> {
    /// A whole buffer as a uniform buffer (`uniform` block).
    UniformBuffer(&'a Buffer),
    /// A whole buffer as a storage buffer (`buffer` block).
    StorageBuffer(&'a Buffer),
    /// A uniform texel buffer (`samplerBuffer`).
    UniformTexelBuffer(&'a BufferView),
    /// A combined image sampler; the image must be in `ShaderRead` use when drawn.
    SampledImage(&'a Image, &'a Sampler),
    /// A storage image; it must be in `Storage` use (GENERAL layout) when drawn.
    StorageImage(&'a Image),
}

/// One binding of a [`DescriptorSet`]: a single descriptor (array size 1).
pub struct Binding<'a> {
    /// The `binding = N` index in the shaders' `layout` qualifier.
    pub binding: u32,
    /// The shader stages that access it.
    pub stages: vk::ShaderStageFlags,
    /// What it points at.
    pub resource: BindingResource<'a>,
}

/// A descriptor set with its own layout and pool, written once when made; pipelines using it
/// are made against its layout. The resources it points at must outlive every use of it.
pub struct DescriptorSet {
    dev: Arc<Device>,
    pub(crate) layout: vk::DescriptorSetLayout,
    pool: vk::DescriptorPool,
    pub(crate) raw: vk::DescriptorSet,
}

fn kind(r: &BindingResource) -> vk::DescriptorType {
    match r {
        BindingResource::UniformBuffer(_) => vk::DescriptorType::UNIFORM_BUFFER,
        BindingResource::StorageBuffer(_) => vk::DescriptorType::STORAGE_BUFFER,
        BindingResource::UniformTexelBuffer(_) => vk::DescriptorType::UNIFORM_TEXEL_BUFFER,
        BindingResource::SampledImage(..) => vk::DescriptorType::COMBINED_IMAGE_SAMPLER,
        BindingResource::StorageImage(_) => vk::DescriptorType::STORAGE_IMAGE,
    }
}

impl DescriptorSet {
    /// Makes the layout, pool and set for `bindings` and writes every descriptor. `bindings`
    /// must not be empty and their `binding` indices must be distinct.
    pub fn new(ctx: &Context, bindings: &[Binding]) -> Result<DescriptorSet> {
        let dev = &ctx.dev;
        let layout_bindings: Vec<_> = bindings
            .iter()
            .map(|b| {
                vk::DescriptorSetLayoutBinding::default()
                    .binding(b.binding)
                    .descriptor_type(kind(&b.resource))
                    .descriptor_count(1)
                    .stage_flags(b.stages)
            })
            .collect();
        let layout_ci = vk::DescriptorSetLayoutCreateInfo::default().bindings(&layout_bindings);
        // SAFETY: valid device and create info.
        let layout = unsafe { dev.raw.create_descriptor_set_layout(&layout_ci, None) }
            .vk("vkCreateDescriptorSetLayout")?;
        let sizes: Vec<_> = bindings
            .iter()
            .map(|b| vk::DescriptorPoolSize {
                ty: kind(&b.resource),
                descriptor_count: 1,
            })
            .collect();
        let pool_ci = vk::DescriptorPoolCreateInfo::default()
            .max_sets(1)
            .pool_sizes(&sizes);
        // SAFETY: valid device; an empty `sizes` is allowed only with bindings, which is the
        // case whenever a pass asks for a set.
        let pool = unsafe { dev.raw.create_descriptor_pool(&pool_ci, None) }
            .vk("vkCreateDescriptorPool")?;
        let layouts = [layout];
        let ai = vk::DescriptorSetAllocateInfo::default()
            .descriptor_pool(pool)
            .set_layouts(&layouts);
        // SAFETY: the pool has room for exactly this set.
        let raw =
            unsafe { dev.raw.allocate_descriptor_sets(&ai) }.vk("vkAllocateDescriptorSets")?[0];

        let buffer_infos: Vec<_> = bindings
            .iter()
            .map(|b| match b.resource {
                BindingResource::UniformBuffer(buf) | BindingResource::StorageBuffer(buf) => {
                    [vk::DescriptorBufferInfo {
                        buffer: buf.raw,
                        offset: 0,
                        range: vk::WHOLE_SIZE,
                    }]
                }
                BindingResource::SampledImage(..)
                | BindingResource::StorageImage(_)
                | BindingResource::UniformTexelBuffer(_) => [vk::DescriptorBufferInfo::default()],
            })
            .collect();
        let image_infos: Vec<_> = bindings
            .iter()
            .map(|b| match b.resource {
                BindingResource::SampledImage(img, sampler) => [vk::DescriptorImageInfo {
                    sampler: sampler.raw,
                    image_view: img.view,
                    image_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
                }],
                BindingResource::StorageImage(img) => [vk::DescriptorImageInfo {
                    sampler: vk::Sampler::null(),
                    image_view: img.view,
                    image_layout: vk::ImageLayout::GENERAL,
                }],
                _ => [vk::DescriptorImageInfo::default()],
            })
            .collect();
        let texel_views: Vec<_> = bindings
            .iter()
            .map(|b| match b.resource {
                BindingResource::UniformTexelBuffer(view) => [view.raw],
                _ => [vk::BufferView::null()],
            })
            .collect();
        let writes: Vec<_> = bindings
            .iter()
            .enumerate()
            .map(|(i, b)| {
                let w = vk::WriteDescriptorSet::default()
                    .dst_set(raw)
                    .dst_binding(b.binding)
                    .descriptor_type(kind(&b.resource));
                match b.resource {
                    BindingResource::SampledImage(..) | BindingResource::StorageImage(_) => {
                        w.image_info(&image_infos[i])
                    }
                    BindingResource::UniformTexelBuffer(_) => w.texel_buffer_view(&texel_views[i]),
                    _ => w.buffer_info(&buffer_infos[i]),
                }
            })
            .collect();
        // SAFETY: every write refers to live resources of the declared types.
        unsafe { dev.raw.update_descriptor_sets(&writes, &[]) };
        Ok(DescriptorSet {
            dev: dev.clone(),
            layout,
            pool,
            raw,
        })
    }
}

impl Drop for DescriptorSet {
    fn drop(&mut self) {
        // SAFETY: no pending GPU work uses the set when its owner drops it; destroying the pool
        // frees the set.
        unsafe {
            self.dev.raw.destroy_descriptor_pool(self.pool, None);
            self.dev
                .raw
                .destroy_descriptor_set_layout(self.layout, None);
        }
    }
}
