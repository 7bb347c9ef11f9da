//! The head mesh with Blinn-Phong under the orbiting point light.

use crate::geometry::head::SKIN_ALBEDO;
use crate::geometry::mesh::Mesh;
use crate::gpu::{
    shaders, vk, BlendMode, Buffer, Cmd, Context, DescriptorSet, GraphicsPipelineDesc, Pipeline,
    Result, ShaderStage, VertexLayout,
};
use crate::render::formats::{HairFragments, OutputKind, TargetFormats};
use crate::render::frame::Frame;
use bytemuck::{Pod, Zeroable};
use glam::Vec4;

/// Mirrors `HeadPush` in `glsl/head/head.frag`. The diffuse albedo is per vertex (the mesh's
/// colors, or skin when it has none).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct HeadMaterial {
    /// rgb: specular color, a: Blinn-Phong exponent.
    pub specular: Vec4,
}

impl Default for HeadMaterial {
    fn default() -> Self {
        HeadMaterial {
            specular: Vec4::new(0.12, 0.12, 0.12, 32.0),
        }
    }
}

pub struct HeadPass {
    pipeline: Pipeline,
    vertices: Buffer,
    indices: Buffer,
    index_count: u32,
    material: HeadMaterial,
    shaded: bool,
}

impl HeadPass {
    pub fn new(
        ctx: &Context,
        formats: &TargetFormats,
        frame_set: &DescriptorSet,
        mesh: &Mesh,
    ) -> Result<HeadPass> {
        let albedo = |i: usize| mesh.colors.get(i).copied().unwrap_or(SKIN_ALBEDO);
        let interleaved: Vec<[f32; 9]> = mesh
            .positions
            .iter()
            .zip(&mesh.normals)
            .enumerate()
            .map(|(i, (p, n))| {
                let c = albedo(i);
                [p.x, p.y, p.z, n.x, n.y, n.z, c.x, c.y, c.z]
            })
            .collect();
        let vertices = Buffer::with_data(
            ctx,
            "head vertices",
            bytemuck::cast_slice(&interleaved),
            vk::BufferUsageFlags::VERTEX_BUFFER,
        )?;
        let indices = Buffer::with_data(
            ctx,
            "head indices",
            bytemuck::cast_slice(&mesh.indices),
            vk::BufferUsageFlags::INDEX_BUFFER,
        )?;
        let mut stages = vec![(ShaderStage::Vertex, shaders::HEAD_HEAD_VERT)];
        stages.extend(
            // The head is not in the deep-opacity pass (hair only).
            formats
                .fragment(&HairFragments {
                    shaded: shaders::HEAD_HEAD_FRAG,
                    wboit: shaders::HEAD_HEAD_FRAG,
                    kbuffer: shaders::HEAD_HEAD_FRAG,
                    fiber: shaders::HEAD_HEAD_FRAG,
                    opacity: shaders::HEAD_HEAD_FRAG,
                })
                .map(|f| (ShaderStage::Fragment, f)),
        );
        let mut desc = GraphicsPipelineDesc::new("head", &stages);
        desc.vertex = VertexLayout {
            bindings: vec![36],
            attributes: vec![
                (0, 0, vk::Format::R32G32B32_SFLOAT, 0),
                (1, 0, vk::Format::R32G32B32_SFLOAT, 12),
                (2, 0, vk::Format::R32G32B32_SFLOAT, 24),
            ],
        };
        desc.cull_mode = vk::CullModeFlags::BACK;
        formats.configure(&mut desc, BlendMode::Opaque);
        desc.sets = std::slice::from_ref(&frame_set);
        desc.push_constant_size = if formats.kind == OutputKind::Shaded {
            std::mem::size_of::<HeadMaterial>() as u32
        } else {
            0
        };
        let pipeline = Pipeline::graphics(ctx, &desc)?;
        Ok(HeadPass {
            pipeline,
            vertices,
            indices,
            index_count: mesh.indices.len() as u32,
            material: HeadMaterial::default(),
            shaded: formats.kind == OutputKind::Shaded,
        })
    }

    pub fn record(&self, cmd: &Cmd, frame: &Frame) {
        cmd.bind_pipeline(&self.pipeline);
        cmd.bind_descriptor_set(&self.pipeline, 0, frame.set);
        if self.shaded {
            cmd.push_constants(&self.pipeline, bytemuck::bytes_of(&self.material));
        }
        cmd.bind_vertex_buffers(0, &[&self.vertices]);
        cmd.bind_index_buffer(&self.indices);
        cmd.draw_indexed(self.index_count, 0, 0);
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn head_material_matches_glsl_push_block() {
        assert_eq!(std::mem::size_of::<super::HeadMaterial>(), 16);
    }
}
