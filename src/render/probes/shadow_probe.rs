//! Reads the shadow lookup of the main pass at chosen world points: runs the light's passes for
//! a frame, then a compute shader that calls the same `shadow_visibility` as the fragment
//! shaders. For tests and diagnostics.

use crate::gpu::{
    shaders, vk, Binding, BindingResource, Buffer, Context, DescriptorSet, MemoryLocation, Pipeline,
};
use crate::render::error::Result;
use crate::render::frame::FrameState;
use crate::render::renderer::Renderer;
use glam::Vec3;

impl Renderer {
    /// Light visibility in [0, 1] at each `(point, bias scale)` for the frame `state`.
    pub fn probe_shadows(
        &self,
        ctx: &Context,
        state: &FrameState,
        points: &[(Vec3, f32)],
    ) -> Result<Vec<f32>> {
        self.update(state)?;
        let data: Vec<[f32; 4]> = points.iter().map(|(p, b)| [p.x, p.y, p.z, *b]).collect();
        let input = Buffer::with_data(
            ctx,
            "probe points",
            bytemuck::cast_slice(&data),
            vk::BufferUsageFlags::STORAGE_BUFFER,
        )?;
        let output = Buffer::new(
            ctx,
            "probe visibility",
            4 * points.len() as u64,
            vk::BufferUsageFlags::STORAGE_BUFFER,
            MemoryLocation::GpuToCpu,
        )?;
        let stages = vk::ShaderStageFlags::COMPUTE;
        let set = DescriptorSet::new(
            ctx,
            &[
                Binding {
                    binding: 0,
                    stages,
                    resource: BindingResource::StorageBuffer(&input),
                },
                Binding {
                    binding: 1,
                    stages,
                    resource: BindingResource::StorageBuffer(&output),
                },
            ],
        )?;
        let pipeline = Pipeline::compute(
            ctx,
            shaders::PROBES_SHADOWS_COMP,
            &[self.frame_set(), &set],
            0,
        )?;
        ctx.submit_and_wait(|cmd| {
            self.record_light_passes(cmd, state);
            cmd.bind_pipeline(&pipeline);
            cmd.bind_descriptor_set(&pipeline, 0, self.frame_set());
            cmd.bind_descriptor_set(&pipeline, 1, &set);
            cmd.dispatch((points.len() as u32).div_ceil(64), 1, 1);
            cmd.buffer_writes_barrier();
            Ok(())
        })?;
        let bytes = output.read()?;
        Ok(bytemuck::cast_slice::<u8, f32>(&bytes[..4 * points.len()]).to_vec())
    }
}
