//! The application's own geometry: a box drawn in a render pass of its own before vkhair's
//! passes, and a pass loading the same attachments after them.

use super::vulkan::{buffer, AppObjects};
use super::{COLOR_FORMAT, DEPTH_FORMAT};
use anyhow::Result;
use ash::vk;
use glam::{Mat4, Vec3};
use vkhair::gpu::shaders;
use vkhair::render::BACKGROUND;

/// The application's render pass, framebuffer and pipeline for its box.
pub struct BoxPass {
    render_pass: vk::RenderPass,
    /// The same attachments loaded in their attachment layouts, for a pass after vkhair's.
    over_pass: vk::RenderPass,
    framebuffer: vk::Framebuffer,
    layout: vk::PipelineLayout,
    pipeline: vk::Pipeline,
    vertices: vk::Buffer,
    extent: vk::Extent2D,
}

/// The box's push constants (`glsl/examples/box.vert`).
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct BoxPush {
    view_proj: Mat4,
    color: [f32; 4],
}

impl BoxPass {
    pub unsafe fn new(
        device: &ash::Device,
        memory: &vk::PhysicalDeviceMemoryProperties,
        (color, depth): (vk::Image, vk::Image),
        (w, h): (u32, u32),
        app: &mut AppObjects,
    ) -> Result<BoxPass> {
        let view = |image, format, aspect| {
            device.create_image_view(
                &vk::ImageViewCreateInfo::default()
                    .image(image)
                    .view_type(vk::ImageViewType::TYPE_2D)
                    .format(format)
                    .subresource_range(vk::ImageSubresourceRange {
                        aspect_mask: aspect,
                        base_mip_level: 0,
                        level_count: 1,
                        base_array_layer: 0,
                        layer_count: 1,
                    }),
                None,
            )
        };
        let color_view = view(color, COLOR_FORMAT, vk::ImageAspectFlags::COLOR)?;
        app.views.push(color_view);
        let depth_view = view(depth, DEPTH_FORMAT, vk::ImageAspectFlags::DEPTH)?;
        app.views.push(depth_view);
        let attachments = [
            vk::AttachmentDescription::default()
                .format(COLOR_FORMAT)
                .samples(vk::SampleCountFlags::TYPE_1)
                .load_op(vk::AttachmentLoadOp::CLEAR)
                .store_op(vk::AttachmentStoreOp::STORE)
                .initial_layout(vk::ImageLayout::UNDEFINED)
                .final_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL),
            vk::AttachmentDescription::default()
                .format(DEPTH_FORMAT)
                .samples(vk::SampleCountFlags::TYPE_1)
                .load_op(vk::AttachmentLoadOp::CLEAR)
                .store_op(vk::AttachmentStoreOp::STORE)
                .initial_layout(vk::ImageLayout::UNDEFINED)
                .final_layout(vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL),
        ];
        let color_ref = [vk::AttachmentReference::default()
            .attachment(0)
            .layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)];
        let depth_ref = vk::AttachmentReference::default()
            .attachment(1)
            .layout(vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL);
        let subpass = [vk::SubpassDescription::default()
            .pipeline_bind_point(vk::PipelineBindPoint::GRAPHICS)
            .color_attachments(&color_ref)
            .depth_stencil_attachment(&depth_ref)];
        // Both passes wait for earlier writes to the attachments and make their own visible to
        // whatever comes after (vkhair's passes order themselves after them too); the same
        // dependencies, as compatible render passes need.
        let dependencies = [
            vk::SubpassDependency::default()
                .src_subpass(vk::SUBPASS_EXTERNAL)
                .dst_subpass(0)
                .src_stage_mask(vk::PipelineStageFlags::ALL_COMMANDS)
                .src_access_mask(vk::AccessFlags::MEMORY_WRITE)
                .dst_stage_mask(
                    vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT
                        | vk::PipelineStageFlags::EARLY_FRAGMENT_TESTS,
                )
                .dst_access_mask(
                    vk::AccessFlags::COLOR_ATTACHMENT_READ
                        | vk::AccessFlags::COLOR_ATTACHMENT_WRITE
                        | vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_READ
                        | vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_WRITE,
                ),
            vk::SubpassDependency::default()
                .src_subpass(0)
                .dst_subpass(vk::SUBPASS_EXTERNAL)
                .src_stage_mask(
                    vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT
                        | vk::PipelineStageFlags::LATE_FRAGMENT_TESTS,
                )
                .src_access_mask(
                    vk::AccessFlags::COLOR_ATTACHMENT_WRITE
                        | vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_WRITE,
                )
                .dst_stage_mask(vk::PipelineStageFlags::ALL_COMMANDS)
                .dst_access_mask(vk::AccessFlags::MEMORY_READ | vk::AccessFlags::MEMORY_WRITE),
        ];
        let render_pass = device.create_render_pass(
            &vk::RenderPassCreateInfo::default()
                .attachments(&attachments)
                .subpasses(&subpass)
                .dependencies(&dependencies),
            None,
        )?;
        app.render_pass = render_pass;
        let loaded = [
            attachments[0]
                .load_op(vk::AttachmentLoadOp::LOAD)
                .initial_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL),
            attachments[1]
                .load_op(vk::AttachmentLoadOp::LOAD)
                .initial_layout(vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL),
        ];
        let over_pass = device.create_render_pass(
            &vk::RenderPassCreateInfo::default()
                .attachments(&loaded)
                .subpasses(&subpass)
                .dependencies(&dependencies),
            None,
        )?;
        app.over_pass = over_pass;
        let views = [color_view, depth_view];
        let framebuffer = device.create_framebuffer(
            &vk::FramebufferCreateInfo::default()
                .render_pass(render_pass)
                .attachments(&views)
                .width(w)
                .height(h)
                .layers(1),
            None,
        )?;
        app.framebuffer = framebuffer;
        let push = [vk::PushConstantRange::default()
            .stage_flags(vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT)
            .size(std::mem::size_of::<BoxPush>() as u32)];
        let layout = device.create_pipeline_layout(
            &vk::PipelineLayoutCreateInfo::default().push_constant_ranges(&push),
            None,
        )?;
        app.layout = layout;
        let module = |code: &[u32]| {
            device.create_shader_module(&vk::ShaderModuleCreateInfo::default().code(code), None)
        };
        let vert = module(shaders::EXAMPLES_BOX_VERT)?;
        app.modules.push(vert);
        let frag = module(shaders::EXAMPLES_BOX_FRAG)?;
        app.modules.push(frag);
        let stages = [
            vk::PipelineShaderStageCreateInfo::default()
                .stage(vk::ShaderStageFlags::VERTEX)
                .module(vert)
                .name(c"main"),
            vk::PipelineShaderStageCreateInfo::default()
                .stage(vk::ShaderStageFlags::FRAGMENT)
                .module(frag)
                .name(c"main"),
        ];
        let bindings = [vk::VertexInputBindingDescription::default()
            .binding(0)
            .stride(12)];
        let attributes = [vk::VertexInputAttributeDescription::default()
            .location(0)
            .binding(0)
            .format(vk::Format::R32G32B32_SFLOAT)];
        let vertex_input = vk::PipelineVertexInputStateCreateInfo::default()
            .vertex_binding_descriptions(&bindings)
            .vertex_attribute_descriptions(&attributes);
        let assembly = vk::PipelineInputAssemblyStateCreateInfo::default()
            .topology(vk::PrimitiveTopology::TRIANGLE_LIST);
        let extent = vk::Extent2D {
            width: w,
            height: h,
        };
        let viewports = [vk::Viewport {
            x: 0.0,
            y: 0.0,
            width: w as f32,
            height: h as f32,
            min_depth: 0.0,
            max_depth: 1.0,
        }];
        let scissors = [vk::Rect2D {
            offset: vk::Offset2D::default(),
            extent,
        }];
        let viewport = vk::PipelineViewportStateCreateInfo::default()
            .viewports(&viewports)
            .scissors(&scissors);
        let raster = vk::PipelineRasterizationStateCreateInfo::default()
            .polygon_mode(vk::PolygonMode::FILL)
            .cull_mode(vk::CullModeFlags::NONE)
            .line_width(1.0);
        let multisample = vk::PipelineMultisampleStateCreateInfo::default()
            .rasterization_samples(vk::SampleCountFlags::TYPE_1);
        let depth_state = vk::PipelineDepthStencilStateCreateInfo::default()
            .depth_test_enable(true)
            .depth_write_enable(true)
            .depth_compare_op(vk::CompareOp::LESS);
        let blend_attachments = [vk::PipelineColorBlendAttachmentState::default()
            .color_write_mask(vk::ColorComponentFlags::RGBA)];
        let blend =
            vk::PipelineColorBlendStateCreateInfo::default().attachments(&blend_attachments);
        let info = [vk::GraphicsPipelineCreateInfo::default()
            .stages(&stages)
            .vertex_input_state(&vertex_input)
            .input_assembly_state(&assembly)
            .viewport_state(&viewport)
            .rasterization_state(&raster)
            .multisample_state(&multisample)
            .depth_stencil_state(&depth_state)
            .color_blend_state(&blend)
            .layout(layout)
            .render_pass(render_pass)];
        let pipeline = device
            .create_graphics_pipelines(vk::PipelineCache::null(), &info, None)
            .map_err(|(_, e)| e)?[0];
        app.pipeline = pipeline;
        let (vertices, vertex_memory) =
            buffer(device, memory, 36 * 12, vk::BufferUsageFlags::VERTEX_BUFFER)?;
        app.buffers.push((vertices, vertex_memory));
        // The unit box's 12 triangles, moved into place by `record`.
        let corners = box_triangles();
        let bytes = bytemuck::cast_slice::<[f32; 3], u8>(&corners);
        let mapped = device.map_memory(
            vertex_memory,
            0,
            bytes.len() as u64,
            vk::MemoryMapFlags::empty(),
        )?;
        std::ptr::copy_nonoverlapping(bytes.as_ptr(), mapped as *mut u8, bytes.len());
        device.unmap_memory(vertex_memory);
        Ok(BoxPass {
            render_pass,
            over_pass,
            framebuffer,
            layout,
            pipeline,
            vertices,
            extent,
        })
    }

    /// Begins and ends the application's pass over the finished frame (it would draw an
    /// overlay): its images must be in the attachment layouts it loads them in.
    pub unsafe fn record_over(&self, device: &ash::Device, cb: vk::CommandBuffer) {
        device.cmd_begin_render_pass(
            cb,
            &vk::RenderPassBeginInfo::default()
                .render_pass(self.over_pass)
                .framebuffer(self.framebuffer)
                .render_area(vk::Rect2D {
                    offset: vk::Offset2D::default(),
                    extent: self.extent,
                }),
            vk::SubpassContents::INLINE,
        );
        device.cmd_end_render_pass(cb);
    }

    /// Clears the frame to vkhair's background and the far plane, then draws the box from
    /// `lo` to `hi` when given.
    pub unsafe fn record(
        &self,
        device: &ash::Device,
        cb: vk::CommandBuffer,
        view_proj: Mat4,
        bounds: Option<(Vec3, Vec3)>,
    ) {
        let clear = [
            vk::ClearValue {
                color: vk::ClearColorValue {
                    float32: BACKGROUND,
                },
            },
            vk::ClearValue {
                depth_stencil: vk::ClearDepthStencilValue {
                    depth: 1.0,
                    stencil: 0,
                },
            },
        ];
        device.cmd_begin_render_pass(
            cb,
            &vk::RenderPassBeginInfo::default()
                .render_pass(self.render_pass)
                .framebuffer(self.framebuffer)
                .render_area(vk::Rect2D {
                    offset: vk::Offset2D::default(),
                    extent: self.extent,
                })
                .clear_values(&clear),
            vk::SubpassContents::INLINE,
        );
        if let Some((lo, hi)) = bounds {
            let model = Mat4::from_translation(lo) * Mat4::from_scale(hi - lo);
            let push = BoxPush {
                view_proj: view_proj * model,
                color: [0.55, 0.35, 0.2, 1.0],
            };
            device.cmd_bind_pipeline(cb, vk::PipelineBindPoint::GRAPHICS, self.pipeline);
            device.cmd_push_constants(
                cb,
                self.layout,
                vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT,
                0,
                bytemuck::bytes_of(&push),
            );
            device.cmd_bind_vertex_buffers(cb, 0, &[self.vertices], &[0]);
            device.cmd_draw(cb, 36, 1, 0, 0);
        }
        device.cmd_end_render_pass(cb);
    }
}

/// The unit cube's 12 triangles, corners 0 to 1.
fn box_triangles() -> Vec<[f32; 3]> {
    let c = |i: u32| [(i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32];
    let faces = [
        [0, 1, 3, 2],
        [4, 6, 7, 5],
        [0, 4, 5, 1],
        [2, 3, 7, 6],
        [0, 2, 6, 4],
        [1, 5, 7, 3],
    ];
    faces
        .iter()
        .flat_map(|f| [f[0], f[1], f[2], f[0], f[2], f[3]].map(c))
        .collect()
}

/// A pixel rectangle inside the box's front face (`z = hi.z`, the face toward the camera)
/// through `view_proj`: the face's projected corners, the rectangle between its inner edges.
pub fn inner_rect(view_proj: Mat4, lo: Vec3, hi: Vec3, (w, h): (u32, u32)) -> (u32, u32, u32, u32) {
    let pixel = |x: f32, y: f32| {
        let clip = view_proj * Vec3::new(x, y, hi.z).extend(1.0);
        (
            (clip.x / clip.w * 0.5 + 0.5) * w as f32,
            (clip.y / clip.w * 0.5 + 0.5) * h as f32,
        )
    };
    let (a, b, c, d) = (
        pixel(lo.x, lo.y),
        pixel(hi.x, lo.y),
        pixel(lo.x, hi.y),
        pixel(hi.x, hi.y),
    );
    // y grows downward: the face's top edge is at `hi.y`.
    let x0 = a.0.max(c.0).ceil();
    let x1 = b.0.min(d.0).floor();
    let y0 = c.1.max(d.1).ceil();
    let y1 = a.1.min(b.1).floor();
    let clamp = |v: f32, m: u32| v.clamp(0.0, m as f32) as u32;
    (clamp(x0, w), clamp(y0, h), clamp(x1, w), clamp(y1, h))
}
