//! Graphics and compute pipelines (with their layouts), described by plain data.

use super::context::{Context, Device};
use super::descriptors::DescriptorSet;
use super::error::{GpuError, VkContext};
use super::rendering::Rendering;
use super::Result;
use ash::vk;
use std::sync::Arc;

/// The shader stage a SPIR-V module is made for; its entry point is always `main`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShaderStage {
    /// Vertex shader.
    Vertex,
    /// Tessellation control shader (needs `DeviceInfo::tessellation`).
    TessControl,
    /// Tessellation evaluation shader (needs `DeviceInfo::tessellation`).
    TessEvaluation,
    /// Geometry shader (needs `DeviceInfo::geometry_shader`).
    Geometry,
    /// Fragment shader.
    Fragment,
    /// Compute shader, the only stage of a compute pipeline.
    Compute,
}

impl ShaderStage {
    fn flag(self) -> vk::ShaderStageFlags {
        match self {
            ShaderStage::Vertex => vk::ShaderStageFlags::VERTEX,
            ShaderStage::TessControl => vk::ShaderStageFlags::TESSELLATION_CONTROL,
            ShaderStage::TessEvaluation => vk::ShaderStageFlags::TESSELLATION_EVALUATION,
            ShaderStage::Geometry => vk::ShaderStageFlags::GEOMETRY,
            ShaderStage::Fragment => vk::ShaderStageFlags::FRAGMENT,
            ShaderStage::Compute => vk::ShaderStageFlags::COMPUTE,
        }
    }
}

/// Vertex buffer bindings `(stride)` (per-vertex rate) and attributes
/// `(location, binding, format, offset)`.
#[derive(Debug, Clone, Default)]
pub struct VertexLayout {
    /// The stride in bytes of each binding; binding `i` is the `i`-th entry.
    pub bindings: Vec<u32>,
    /// `(location, binding, format, offset)` of each attribute, the offset in bytes within an
    /// element of its binding.
    pub attributes: Vec<(u32, u32, vk::Format, u32)>,
}

/// How a pipeline's fragments combine with its color attachments; the same blend state
/// applies to every attachment.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BlendMode {
    /// No blending: the fragment replaces what is there.
    Opaque,
    /// Straight alpha: `src.a * src + (1 - src.a) * dst`.
    Alpha,
    /// Color and alpha added: `src + dst`.
    Additive,
    /// Weighted blended order-independent transparency on every attachment: color added
    /// (`src + dst`), alpha multiplied by the source's transparency (`(1 - src.a) * dst.a`), so
    /// one blend state serves the accumulation and the weight targets without
    /// `independentBlend`.
    WeightedOit,
}

/// How line primitives are rasterized.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LineMode {
    /// The device's default one-pixel lines (rectangles where `strictLines`), aliased.
    #[default]
    Aliased,
    /// `VK_EXT_line_rasterization`'s rectangular smooth lines: each fragment's coverage of the
    /// one-pixel rectangle multiplies its alpha (needs `DeviceInfo::smooth_lines` and straight
    /// alpha blending to mean anything).
    Smooth,
}

/// Everything that defines a graphics pipeline. Viewport and scissor are always dynamic.
pub struct GraphicsPipelineDesc<'a> {
    /// A name for logs.
    pub name: &'a str,
    /// Every shader stage with its SPIR-V words.
    pub stages: &'a [(ShaderStage, &'a [u32])],
    /// The vertex buffer bindings and attributes (none by default).
    pub vertex: VertexLayout,
    /// How vertices assemble into primitives.
    pub topology: vk::PrimitiveTopology,
    /// Whether the index `0xFFFF_FFFF` restarts a strip (indexed draws of strip topologies).
    pub primitive_restart: bool,
    /// Control points per patch (for `PATCH_LIST`).
    pub patch_control_points: u32,
    /// Filled or line polygons (`LINE` needs `DeviceInfo::fill_mode_non_solid`).
    pub polygon_mode: vk::PolygonMode,
    /// Which faces to cull; front faces wind counter-clockwise.
    pub cull_mode: vk::CullModeFlags,
    /// Whether fragments are depth-tested (`LESS_OR_EQUAL`).
    pub depth_test: bool,
    /// Whether fragments that pass write depth.
    pub depth_write: bool,
    /// Constant and slope-scaled depth bias (shadow maps).
    pub depth_bias: Option<(f32, f32)>,
    /// How fragments blend with every color attachment.
    pub blend: BlendMode,
    /// How line primitives are rasterized.
    pub line_mode: LineMode,
    /// The formats of the color attachments it draws to, in attachment order.
    pub color_formats: &'a [vk::Format],
    /// The depth attachment's format, if it has one.
    pub depth_format: Option<vk::Format>,
    /// Samples per pixel of every attachment.
    pub samples: vk::SampleCountFlags,
    /// Descriptor sets whose layouts make the pipeline layout: set `i` is the `i`-th entry.
    pub sets: &'a [&'a DescriptorSet],
    /// Bytes of push constants at offset 0 for all stages (a multiple of 4; 0: none).
    pub push_constant_size: u32,
    /// 32-bit specialization constants `(constant_id, value)` given to every stage (a stage
    /// without that id ignores it).
    pub specialization: &'a [(u32, u32)],
}

impl<'a> GraphicsPipelineDesc<'a> {
    /// Defaults: triangle list, fill, no culling, depth test and write, opaque, 1 sample.
    pub fn new(name: &'a str, stages: &'a [(ShaderStage, &'a [u32])]) -> Self {
        GraphicsPipelineDesc {
            name,
            stages,
            vertex: VertexLayout::default(),
            topology: vk::PrimitiveTopology::TRIANGLE_LIST,
            primitive_restart: false,
            patch_control_points: 0,
            polygon_mode: vk::PolygonMode::FILL,
            cull_mode: vk::CullModeFlags::NONE,
            depth_test: true,
            depth_write: true,
            depth_bias: None,
            blend: BlendMode::Opaque,
            line_mode: LineMode::Aliased,
            color_formats: &[],
            depth_format: None,
            samples: vk::SampleCountFlags::TYPE_1,
            sets: &[],
            push_constant_size: 0,
            specialization: &[],
        }
    }
}

/// A pipeline and its layout.
pub struct Pipeline {
    dev: Arc<Device>,
    pub(crate) raw: vk::Pipeline,
    pub(crate) layout: vk::PipelineLayout,
    pub(crate) bind_point: vk::PipelineBindPoint,
    pub(crate) push_stages: vk::ShaderStageFlags,
    pub(crate) push_constant_size: u32,
}

struct Modules<'a> {
    dev: &'a Device,
    raw: Vec<vk::ShaderModule>,
}

impl Drop for Modules<'_> {
    fn drop(&mut self) {
        for &m in &self.raw {
            // SAFETY: modules are only needed during pipeline creation, which has returned.
            unsafe { self.dev.raw.destroy_shader_module(m, None) };
        }
    }
}

fn modules<'a>(dev: &'a Device, stages: &[(ShaderStage, &[u32])]) -> Result<Modules<'a>> {
    let mut out = Modules {
        dev,
        raw: Vec::new(),
    };
    for (_, code) in stages {
        let ci = vk::ShaderModuleCreateInfo::default().code(code);
        // SAFETY: `code` is SPIR-V produced by build.rs.
        out.raw
            .push(unsafe { dev.raw.create_shader_module(&ci, None) }.vk("vkCreateShaderModule")?);
    }
    Ok(out)
}

fn layout(
    dev: &Device,
    sets: &[&DescriptorSet],
    push_size: u32,
    stages: vk::ShaderStageFlags,
) -> Result<vk::PipelineLayout> {
    let set_layouts: Vec<_> = sets.iter().map(|s| s.layout).collect();
    let ranges = [vk::PushConstantRange {
        stage_flags: stages,
        offset: 0,
        size: push_size,
    }];
    let mut ci = vk::PipelineLayoutCreateInfo::default().set_layouts(&set_layouts);
    if push_size > 0 {
        ci = ci.push_constant_ranges(&ranges);
    }
    // SAFETY: valid device; the set layouts are alive.
    unsafe { dev.raw.create_pipeline_layout(&ci, None) }.vk("vkCreatePipelineLayout")
}

impl Pipeline {
    /// A graphics pipeline for dynamic rendering, or for a compatible render pass on devices
    /// without it; fails with [`GpuError::MissingFeature`] for smooth lines the device lacks.
    pub fn graphics(ctx: &Context, d: &GraphicsPipelineDesc) -> Result<Pipeline> {
        let dev = &ctx.dev;
        if d.line_mode == LineMode::Smooth && !ctx.info().smooth_lines {
            return Err(GpuError::MissingFeature {
                device: ctx.info().name.clone(),
                feature: "smoothLines (VK_EXT_line_rasterization)",
            });
        }
        let push_stages = d
            .stages
            .iter()
            .fold(vk::ShaderStageFlags::empty(), |acc, (s, _)| acc | s.flag());
        let layout = layout(dev, d.sets, d.push_constant_size, push_stages)?;
        let mods = modules(dev, d.stages)?;
        let (entries, data) = specialization_data(d.specialization);
        let specialization = vk::SpecializationInfo::default()
            .map_entries(&entries)
            .data(&data);
        let stage_infos: Vec<_> = d
            .stages
            .iter()
            .zip(&mods.raw)
            .map(|((s, _), &m)| {
                let info = vk::PipelineShaderStageCreateInfo::default()
                    .stage(s.flag())
                    .module(m)
                    .name(c"main");
                if d.specialization.is_empty() {
                    info
                } else {
                    info.specialization_info(&specialization)
                }
            })
            .collect();
        let bindings: Vec<_> = d
            .vertex
            .bindings
            .iter()
            .enumerate()
            .map(|(i, &stride)| vk::VertexInputBindingDescription {
                binding: i as u32,
                stride,
                input_rate: vk::VertexInputRate::VERTEX,
            })
            .collect();
        let attributes: Vec<_> = d
            .vertex
            .attributes
            .iter()
            .map(
                |&(location, binding, format, offset)| vk::VertexInputAttributeDescription {
                    location,
                    binding,
                    format,
                    offset,
                },
            )
            .collect();
        let vertex_input = vk::PipelineVertexInputStateCreateInfo::default()
            .vertex_binding_descriptions(&bindings)
            .vertex_attribute_descriptions(&attributes);
        let input_assembly = vk::PipelineInputAssemblyStateCreateInfo::default()
            .topology(d.topology)
            .primitive_restart_enable(d.primitive_restart);
        let tessellation = vk::PipelineTessellationStateCreateInfo::default()
            .patch_control_points(d.patch_control_points);
        let viewport = vk::PipelineViewportStateCreateInfo::default()
            .viewport_count(1)
            .scissor_count(1);
        let (bias_on, bias_const, bias_slope) = d
            .depth_bias
            .map_or((false, 0.0, 0.0), |(c, s)| (true, c, s));
        let raster = vk::PipelineRasterizationStateCreateInfo::default()
            .polygon_mode(d.polygon_mode)
            .cull_mode(d.cull_mode)
            .front_face(vk::FrontFace::COUNTER_CLOCKWISE)
            .line_width(1.0)
            .depth_bias_enable(bias_on)
            .depth_bias_constant_factor(bias_const)
            .depth_bias_slope_factor(bias_slope);
        let mut line_state = vk::PipelineRasterizationLineStateCreateInfoEXT::default()
            .line_rasterization_mode(vk::LineRasterizationModeEXT::RECTANGULAR_SMOOTH);
        let raster = match d.line_mode {
            LineMode::Aliased => raster,
            LineMode::Smooth => raster.push_next(&mut line_state),
        };
        let multisample =
            vk::PipelineMultisampleStateCreateInfo::default().rasterization_samples(d.samples);
        let depth = vk::PipelineDepthStencilStateCreateInfo::default()
            .depth_test_enable(d.depth_test)
            .depth_write_enable(d.depth_write)
            .depth_compare_op(vk::CompareOp::LESS_OR_EQUAL);
        let blend_attachment = {
            let a = vk::PipelineColorBlendAttachmentState::default()
                .color_write_mask(vk::ColorComponentFlags::RGBA);
            match d.blend {
                BlendMode::Opaque => a,
                BlendMode::Alpha => a
                    .blend_enable(true)
                    .src_color_blend_factor(vk::BlendFactor::SRC_ALPHA)
                    .dst_color_blend_factor(vk::BlendFactor::ONE_MINUS_SRC_ALPHA)
                    .color_blend_op(vk::BlendOp::ADD)
                    .src_alpha_blend_factor(vk::BlendFactor::ONE)
                    .dst_alpha_blend_factor(vk::BlendFactor::ONE_MINUS_SRC_ALPHA)
                    .alpha_blend_op(vk::BlendOp::ADD),
                BlendMode::Additive => a
                    .blend_enable(true)
                    .src_color_blend_factor(vk::BlendFactor::ONE)
                    .dst_color_blend_factor(vk::BlendFactor::ONE)
                    .color_blend_op(vk::BlendOp::ADD)
                    .src_alpha_blend_factor(vk::BlendFactor::ONE)
                    .dst_alpha_blend_factor(vk::BlendFactor::ONE)
                    .alpha_blend_op(vk::BlendOp::ADD),
                BlendMode::WeightedOit => a
                    .blend_enable(true)
                    .src_color_blend_factor(vk::BlendFactor::ONE)
                    .dst_color_blend_factor(vk::BlendFactor::ONE)
                    .color_blend_op(vk::BlendOp::ADD)
                    .src_alpha_blend_factor(vk::BlendFactor::ZERO)
                    .dst_alpha_blend_factor(vk::BlendFactor::ONE_MINUS_SRC_ALPHA)
                    .alpha_blend_op(vk::BlendOp::ADD),
            }
        };
        let blend_attachments = vec![blend_attachment; d.color_formats.len()];
        let blend =
            vk::PipelineColorBlendStateCreateInfo::default().attachments(&blend_attachments);
        let dynamic_states = [vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR];
        let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic_states);
        // Dynamic rendering names the attachment formats; a render pass stands for them on
        // devices without it (any compatible one will do: see `RenderPasses::compatible`).
        let mut rendering = vk::PipelineRenderingCreateInfo::default()
            .color_attachment_formats(d.color_formats)
            .depth_attachment_format(d.depth_format.unwrap_or(vk::Format::UNDEFINED));
        let render_pass = match dev.rendering {
            Rendering::RenderPass => {
                match dev.render_passes.compatible(
                    &dev.raw,
                    d.color_formats,
                    d.depth_format,
                    d.samples,
                ) {
                    Ok(p) => Some(p),
                    Err(e) => {
                        // SAFETY: the layout is unused.
                        unsafe { dev.raw.destroy_pipeline_layout(layout, None) };
                        return Err(e);
                    }
                }
            }
            _ => None,
        };
        let mut ci = vk::GraphicsPipelineCreateInfo::default()
            .stages(&stage_infos)
            .vertex_input_state(&vertex_input)
            .input_assembly_state(&input_assembly)
            .viewport_state(&viewport)
            .rasterization_state(&raster)
            .multisample_state(&multisample)
            .depth_stencil_state(&depth)
            .color_blend_state(&blend)
            .dynamic_state(&dynamic)
            .layout(layout);
        ci = match render_pass {
            Some(p) => ci.render_pass(p).subpass(0),
            None => ci.push_next(&mut rendering),
        };
        if d.patch_control_points > 0 {
            ci = ci.tessellation_state(&tessellation);
        }
        // SAFETY: every pointer in `ci` refers to locals alive for the call; the layout and
        // modules are valid.
        let result = unsafe {
            dev.raw
                .create_graphics_pipelines(vk::PipelineCache::null(), &[ci], None)
        };
        let raw = match result {
            Ok(p) => p[0],
            Err((_, r)) => {
                // SAFETY: the layout is unused.
                unsafe { dev.raw.destroy_pipeline_layout(layout, None) };
                return Err(GpuError::Vk {
                    call: "vkCreateGraphicsPipelines",
                    result: r,
                });
            }
        };
        log::debug!("pipeline `{}` created", d.name);
        Ok(Pipeline {
            dev: dev.clone(),
            raw,
            layout,
            bind_point: vk::PipelineBindPoint::GRAPHICS,
            push_stages,
            push_constant_size: d.push_constant_size,
        })
    }

    /// A compute pipeline of one SPIR-V module; `sets` and `push_constant_size` as in
    /// [`GraphicsPipelineDesc`].
    pub fn compute(
        ctx: &Context,
        code: &[u32],
        sets: &[&DescriptorSet],
        push_constant_size: u32,
    ) -> Result<Pipeline> {
        Self::compute_specialized(ctx, code, sets, push_constant_size, &[])
    }

    /// [`Pipeline::compute`] with 32-bit specialization constants `(constant_id, value)`: the
    /// driver compiles the shader with them as constants (loop bounds it can unroll, array
    /// sizes it can keep in registers).
    pub fn compute_specialized(
        ctx: &Context,
        code: &[u32],
        sets: &[&DescriptorSet],
        push_constant_size: u32,
        constants: &[(u32, u32)],
    ) -> Result<Pipeline> {
        let dev = &ctx.dev;
        let stages = vk::ShaderStageFlags::COMPUTE;
        let layout = layout(dev, sets, push_constant_size, stages)?;
        let mods = modules(dev, &[(ShaderStage::Compute, code)])?;
        let (entries, data) = specialization_data(constants);
        let specialization = vk::SpecializationInfo::default()
            .map_entries(&entries)
            .data(&data);
        let mut stage = vk::PipelineShaderStageCreateInfo::default()
            .stage(stages)
            .module(mods.raw[0])
            .name(c"main");
        if !constants.is_empty() {
            stage = stage.specialization_info(&specialization);
        }
        let ci = vk::ComputePipelineCreateInfo::default()
            .stage(stage)
            .layout(layout);
        // SAFETY: valid module and layout.
        let result = unsafe {
            dev.raw
                .create_compute_pipelines(vk::PipelineCache::null(), &[ci], None)
        };
        let raw = match result {
            Ok(p) => p[0],
            Err((_, r)) => {
                // SAFETY: the layout is unused.
                unsafe { dev.raw.destroy_pipeline_layout(layout, None) };
                return Err(GpuError::Vk {
                    call: "vkCreateComputePipelines",
                    result: r,
                });
            }
        };
        Ok(Pipeline {
            dev: dev.clone(),
            raw,
            layout,
            bind_point: vk::PipelineBindPoint::COMPUTE,
            push_stages: stages,
            push_constant_size,
        })
    }
}

impl Drop for Pipeline {
    fn drop(&mut self) {
        // SAFETY: no pending GPU work uses the pipeline when its owner drops it.
        unsafe {
            self.dev.raw.destroy_pipeline(self.raw, None);
            self.dev.raw.destroy_pipeline_layout(self.layout, None);
        }
    }
}

/// The map entries and data of 32-bit specialization constants `(constant_id, value)`.
fn specialization_data(constants: &[(u32, u32)]) -> (Vec<vk::SpecializationMapEntry>, Vec<u8>) {
    let entries = constants
        .iter()
        .zip(0u32..)
        .map(|(&(id, _), k)| vk::SpecializationMapEntry {
            constant_id: id,
            offset: 4 * k,
            size: 4,
        })
        .collect();
    let data = constants
        .iter()
        .flat_map(|&(_, v)| v.to_ne_bytes())
        .collect();
    (entries, data)
}
