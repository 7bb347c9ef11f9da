//! Guide strands simulated on the GPU (`glsl/simulation/step.comp`, the TressFX model of
//! `hair::sim`): one dispatch per 60 Hz step, one invocation per guide, writing the control
//! points and frames every hair pass of the renderer reads ([`GuidePoints`]), so the
//! tessellated and compute-generated follow strands follow the simulated guides. No readback:
//! the state stays on the GPU from frame to frame.

use crate::gpu::{
    shaders, vk, Binding, BindingResource, Buffer, BufferView, Cmd, Context, DescriptorSet,
    MemoryLocation, Pipeline, Result,
};
use crate::hair::follow::GuideSet;
use crate::hair::sim::collision::MAX_SPHERES;
use crate::hair::sim::{CollisionShape, HeadPose, SimParams, SimState, STEP_HZ};
use crate::render::hair_data::GuidePoints;
use bytemuck::{Pod, Zeroable};
use glam::{UVec4, Vec3, Vec4};
use std::sync::Arc;

/// Mirrors `Sim` in `glsl/simulation/sim.glsl` (std140, vec4s only).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct SimUniforms {
    /// xyz gravity (scene units / s²), w seconds per substep.
    pub gravity: Vec4,
    /// x global, y local shape stiffness, z damping, w collision margin.
    pub stiffness: Vec4,
    /// x guides, y points per guide, z substeps, w attached vertices.
    pub counts: UVec4,
    /// x local shape, y edge length iterations, z spheres.
    pub iterations: UVec4,
    pub spheres: [Vec4; MAX_SPHERES],
}

impl SimUniforms {
    pub fn new(state: &SimState, params: &SimParams, shape: &CollisionShape) -> SimUniforms {
        let mut spheres = [Vec4::ZERO; MAX_SPHERES];
        let count = shape.spheres.len().min(MAX_SPHERES);
        spheres[..count].copy_from_slice(&shape.spheres[..count]);
        SimUniforms {
            gravity: params.gravity.extend(params.substep_seconds()),
            stiffness: Vec4::new(
                params.global_stiffness,
                params.local_stiffness,
                params.damping,
                shape.margin,
            ),
            counts: UVec4::new(
                state.guides as u32,
                state.points_per_guide as u32,
                params.substeps.max(1),
                params.pinned,
            ),
            iterations: UVec4::new(
                params.local_iterations,
                params.length_iterations,
                count as u32,
                0,
            ),
            spheres,
        }
    }
}

/// Mirrors `Step` in `glsl/simulation/sim.glsl` (push constants).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct StepPush {
    pub from: [Vec4; 2],
    pub to: [Vec4; 2],
    /// xyz wind acceleration, w seconds since the start (the step's first substep).
    pub wind: Vec4,
}

impl StepPush {
    /// Step number `step` (0-based) with the head moving `from` → `to`.
    pub fn new(step: u64, from: &HeadPose, to: &HeadPose, wind: Vec3) -> StepPush {
        StepPush {
            from: from.packed(),
            to: to.packed(),
            wind: wind.extend(step as f32 / STEP_HZ),
        }
    }
}

/// Invocations per workgroup of `glsl/simulation/step.comp`.
const WORKGROUP: u32 = 32;
const MAX_GROUPS_X: u32 = 65_535;

/// How a [`SimPass`] is made.
#[derive(Debug, Clone, Copy, Default)]
pub struct SimPassOptions {
    /// The positions and control points in host-visible memory (tests).
    pub readable: bool,
    /// Read the guide state through storage buffers even where texel buffer views would
    /// cover it (tests of the path a device with a small `maxTexelBufferElements` takes).
    pub storage_loads: bool,
}

/// The simulation's buffers and pipeline.
pub struct SimPass {
    pipeline: Pipeline,
    set: DescriptorSet,
    /// Read-only texel views of `positions`, `previous` and the rest pose (dropped before
    /// the buffers: fields drop in order).
    _views: [BufferView; 3],
    texel_loads: bool,
    _uniforms: Buffer,
    positions: Buffer,
    previous: Buffer,
    _rest: Buffer,
    /// The rest pose's positions and control points, copied back on [`SimPass::record_reset`].
    initial_positions: Buffer,
    initial_points: Buffer,
    initial_frames: Buffer,
    points: GuidePoints,
    guides: u32,
}

impl SimPass {
    pub fn new(
        ctx: &Context,
        guides: &GuideSet,
        params: &SimParams,
        shape: &CollisionShape,
        options: SimPassOptions,
    ) -> Result<SimPass> {
        let state = SimState::new(guides);
        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
        let copy = vk::BufferUsageFlags::TRANSFER_SRC | vk::BufferUsageFlags::TRANSFER_DST;
        // The guide state the step reads is also a uniform texel buffer (see `views` below).
        let state_usage = storage | copy | vk::BufferUsageFlags::UNIFORM_TEXEL_BUFFER;
        let location = if options.readable {
            MemoryLocation::GpuToCpu
        } else {
            MemoryLocation::GpuOnly
        };
        let with = |name: &str, bytes: &[u8]| Buffer::with_data(ctx, name, bytes, storage | copy);
        let positions_bytes: &[u8] = bytemuck::cast_slice(&state.positions);
        let initial_positions = with("simulated guides at rest", positions_bytes)?;
        let state_bytes = positions_bytes.len() as u64;
        let positions = Buffer::new(
            ctx,
            "simulated guide positions",
            state_bytes,
            state_usage,
            location,
        )?;
        let previous = Buffer::new(
            ctx,
            "simulated guide previous positions",
            state_bytes,
            state_usage,
            location,
        )?;
        let rest = Buffer::with_data(
            ctx,
            "guide rest pose",
            bytemuck::cast_slice(&state.rest),
            state_usage,
        )?;
        // A texel fetch is one 16-byte load per lane on a CPU driver; a storage-buffer load
        // is one per lane and component. Where the state has more vertices than the device's
        // `maxTexelBufferElements` (Vulkan guarantees only 65,536: 4,096 guides of 16 points),
        // the step reads the storage buffers (`TEXEL_LOADS` in the shader); the views, clamped
        // to the limit, are still bound.
        let rgba32f = vk::Format::R32G32B32A32_SFLOAT;
        let views = [
            BufferView::whole(ctx, &positions, rgba32f, 16)?,
            BufferView::whole(ctx, &previous, rgba32f, 16)?,
            BufferView::whole(ctx, &rest, rgba32f, 16)?,
        ];
        let texel_loads = !options.storage_loads && views.iter().all(BufferView::covers_buffer);
        let (control_points, frames) = state.control_points(&HeadPose::IDENTITY);
        let initial_points = with(
            "guide control points at rest",
            bytemuck::cast_slice(&control_points),
        )?;
        let initial_frames = with("guide frames at rest", bytemuck::cast_slice(&frames))?;
        // Read by the hair passes as storage buffers and texel views (GuidePoints::USAGE).
        let points_buffer = |name: &str, bytes: u64| {
            Buffer::new(ctx, name, bytes, GuidePoints::USAGE | copy, location).map(Arc::new)
        };
        let points = GuidePoints {
            control_points: points_buffer("simulated guide control points", initial_points.size())?,
            frames: points_buffer("simulated guide frames", initial_frames.size())?,
        };
        let uniforms = Buffer::new(
            ctx,
            "simulation uniforms",
            std::mem::size_of::<SimUniforms>() as u64,
            vk::BufferUsageFlags::UNIFORM_BUFFER,
            MemoryLocation::CpuToGpu,
        )?;
        uniforms.write(
            0,
            bytemuck::bytes_of(&SimUniforms::new(&state, params, shape)),
        )?;
        let stages = vk::ShaderStageFlags::COMPUTE;
        let mut bindings = vec![Binding {
            binding: 0,
            stages,
            resource: BindingResource::UniformBuffer(&uniforms),
        }];
        // Binding order of `glsl/simulation/sim.glsl`.
        let storage_buffers = [
            &positions,
            &previous,
            &rest,
            &*points.control_points,
            &*points.frames,
        ];
        bindings.extend(storage_buffers.iter().zip(1..).map(|(b, binding)| Binding {
            binding,
            stages,
            resource: BindingResource::StorageBuffer(b),
        }));
        bindings.extend(views.iter().zip(6..).map(|(v, binding)| Binding {
            binding,
            stages,
            resource: BindingResource::UniformTexelBuffer(v),
        }));
        let set = DescriptorSet::new(ctx, &bindings)?;
        // `POINTS`, `PINNED` and `SPHERES` of the shader (see there why they are constants);
        // a shape without spheres gets the zero sphere of the uniforms, which holds nothing.
        let n = state.points_per_guide as u32;
        let spheres = shape.spheres.len().clamp(1, MAX_SPHERES) as u32;
        let pipeline = Pipeline::compute_specialized(
            ctx,
            shaders::SIMULATION_STEP_COMP,
            &[&set],
            std::mem::size_of::<StepPush>() as u32,
            &[
                (0, n),
                (1, params.pinned.clamp(1, n)),
                (2, spheres),
                (3, texel_loads as u32),
            ],
        )?;
        let pass = SimPass {
            pipeline,
            set,
            _views: views,
            texel_loads,
            _uniforms: uniforms,
            positions,
            previous,
            _rest: rest,
            initial_positions,
            initial_points,
            initial_frames,
            points,
            guides: state.guides as u32,
        };
        ctx.submit_and_wait(|cmd| {
            pass.record_reset(cmd);
            Ok(())
        })?;
        Ok(pass)
    }

    /// Whether the step reads the guide state through texel views (else storage buffers).
    pub fn texel_loads(&self) -> bool {
        self.texel_loads
    }

    /// The control points and frames the hair passes read.
    pub fn points(&self) -> &GuidePoints {
        &self.points
    }

    /// Puts every guide back at rest in the rest pose (before any step of a new run).
    pub fn record_reset(&self, cmd: &Cmd) {
        cmd.buffer_writes_barrier();
        let size = self.initial_positions.size();
        cmd.copy_buffer(&self.initial_positions, &self.positions, size);
        cmd.copy_buffer(&self.initial_positions, &self.previous, size);
        let points = &self.points;
        cmd.copy_buffer(
            &self.initial_points,
            &points.control_points,
            self.initial_points.size(),
        );
        cmd.copy_buffer(
            &self.initial_frames,
            &points.frames,
            self.initial_frames.size(),
        );
        cmd.buffer_writes_barrier();
    }

    /// Records one dispatch per step. The barriers order each step after the previous one
    /// and after the last frame's reads of the control points, and the last step before the
    /// hair passes read them.
    pub fn record(&self, cmd: &Cmd, steps: &[StepPush]) {
        if steps.is_empty() {
            return;
        }
        let groups = self.guides.div_ceil(WORKGROUP).max(1);
        let (x, y) = if groups <= MAX_GROUPS_X {
            (groups, 1)
        } else {
            (MAX_GROUPS_X, groups.div_ceil(MAX_GROUPS_X))
        };
        cmd.bind_pipeline(&self.pipeline);
        cmd.bind_descriptor_set(&self.pipeline, 0, &self.set);
        for step in steps {
            cmd.buffer_writes_barrier();
            cmd.push_constants(&self.pipeline, bytemuck::bytes_of(step));
            cmd.dispatch(x, y, 1);
        }
        cmd.buffer_writes_barrier();
    }

    /// The guide positions (xyz, w diameter); needs `readable` and a finished submission.
    pub fn read_positions(&self) -> Result<Vec<Vec4>> {
        Ok(bytemuck::pod_collect_to_vec::<u8, Vec4>(
            &self.positions.read()?,
        ))
    }

    /// The control points and frames; needs `readable` and a finished submission.
    pub fn read_points(&self) -> Result<(Vec<[f32; 4]>, Vec<Vec4>)> {
        Ok((
            bytemuck::pod_collect_to_vec::<u8, [f32; 4]>(&self.points.control_points.read()?),
            bytemuck::pod_collect_to_vec::<u8, Vec4>(&self.points.frames.read()?),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layouts_match_glsl() {
        assert_eq!(std::mem::size_of::<SimUniforms>(), 64 + 16 * MAX_SPHERES);
        assert_eq!(std::mem::size_of::<StepPush>(), 80);
    }
}
