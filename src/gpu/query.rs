//! Timestamp and pipeline-statistics query pools.

use super::context::{Context, Device};
use super::error::{GpuError, VkContext};
use super::Result;
use ash::vk;
use std::sync::Arc;

/// The pipeline statistics vkhair records, in the order Vulkan reports them.
pub const STATISTICS: vk::QueryPipelineStatisticFlags = vk::QueryPipelineStatisticFlags::from_raw(
    vk::QueryPipelineStatisticFlags::INPUT_ASSEMBLY_VERTICES.as_raw()
        | vk::QueryPipelineStatisticFlags::INPUT_ASSEMBLY_PRIMITIVES.as_raw()
        | vk::QueryPipelineStatisticFlags::VERTEX_SHADER_INVOCATIONS.as_raw()
        | vk::QueryPipelineStatisticFlags::GEOMETRY_SHADER_INVOCATIONS.as_raw()
        | vk::QueryPipelineStatisticFlags::GEOMETRY_SHADER_PRIMITIVES.as_raw()
        | vk::QueryPipelineStatisticFlags::CLIPPING_INVOCATIONS.as_raw()
        | vk::QueryPipelineStatisticFlags::CLIPPING_PRIMITIVES.as_raw()
        | vk::QueryPipelineStatisticFlags::FRAGMENT_SHADER_INVOCATIONS.as_raw()
        | vk::QueryPipelineStatisticFlags::TESSELLATION_CONTROL_SHADER_PATCHES.as_raw()
        | vk::QueryPipelineStatisticFlags::TESSELLATION_EVALUATION_SHADER_INVOCATIONS.as_raw(),
);

/// One pipeline-statistics result.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PipelineStatistics {
    /// Vertices the input assembler read.
    pub input_vertices: u64,
    /// Primitives the input assembler assembled.
    pub input_primitives: u64,
    /// Vertex shader invocations.
    pub vertex_invocations: u64,
    /// Geometry shader invocations.
    pub geometry_invocations: u64,
    /// Primitives the geometry shaders emitted.
    pub geometry_primitives: u64,
    /// Primitives that reached the clipping stage.
    pub clipping_invocations: u64,
    /// Primitives that clipping passed on to rasterization.
    pub clipping_primitives: u64,
    /// Fragment shader invocations.
    pub fragment_invocations: u64,
    /// Patches the tessellation control shaders processed.
    pub tess_control_patches: u64,
    /// Tessellation evaluation shader invocations.
    pub tess_evaluation_invocations: u64,
}

/// A pool of timestamp or pipeline-statistics queries ([`PipelineStatistics`]), written with
/// [`Cmd::reset_queries`], [`Cmd::timestamp`] and [`Cmd::begin_query`]; its results are read
/// back once the submission that wrote them has completed.
///
/// [`Cmd::reset_queries`]: super::Cmd::reset_queries
/// [`Cmd::timestamp`]: super::Cmd::timestamp
/// [`Cmd::begin_query`]: super::Cmd::begin_query
pub struct QueryPool {
    dev: Arc<Device>,
    pub(crate) raw: vk::QueryPool,
    pub(crate) count: u32,
    kind: vk::QueryType,
}

impl QueryPool {
    /// A timestamp pool; an error naming what is missing on a device without timestamps on
    /// its graphics queue.
    pub fn timestamps(ctx: &Context, count: u32) -> Result<QueryPool> {
        let info = ctx.info();
        if !info.timestamps {
            return Err(GpuError::Unsupported {
                device: info.name.clone(),
                feature: "timestamps on the graphics queue (timestampValidBits)",
                what: "GPU timing (`vkhair bench`)".into(),
                alternative: "`vkhair render` and `vkhair view` run without it".into(),
            });
        }
        Self::new(
            ctx,
            vk::QueryType::TIMESTAMP,
            count,
            vk::QueryPipelineStatisticFlags::empty(),
        )
    }

    /// A pipeline-statistics pool; `None` when the device lacks `pipelineStatisticsQuery`.
    pub fn statistics(ctx: &Context, count: u32) -> Result<Option<QueryPool>> {
        if !ctx.info().pipeline_statistics {
            return Ok(None);
        }
        Self::new(ctx, vk::QueryType::PIPELINE_STATISTICS, count, STATISTICS).map(Some)
    }

    fn new(
        ctx: &Context,
        kind: vk::QueryType,
        count: u32,
        stats: vk::QueryPipelineStatisticFlags,
    ) -> Result<QueryPool> {
        let ci = vk::QueryPoolCreateInfo::default()
            .query_type(kind)
            .query_count(count)
            .pipeline_statistics(stats);
        // SAFETY: valid device; statistics pools are made only when the feature is enabled.
        let raw = unsafe { ctx.dev.raw.create_query_pool(&ci, None) }.vk("vkCreateQueryPool")?;
        Ok(QueryPool {
            dev: ctx.dev.clone(),
            raw,
            count,
            kind,
        })
    }

    /// The number of queries in the pool.
    pub fn count(&self) -> u32 {
        self.count
    }

    /// Raw timestamps in ticks (multiply by `DeviceInfo::timestamp_period_ns`), waiting for
    /// them to be available.
    pub fn timestamp_ticks(&self) -> Result<Vec<u64>> {
        assert_eq!(self.kind, vk::QueryType::TIMESTAMP);
        let mut out = vec![0u64; self.count as usize];
        // SAFETY: all queries were written by a submission the caller waited for.
        unsafe {
            self.dev.raw.get_query_pool_results(
                self.raw,
                0,
                &mut out,
                vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WAIT,
            )
        }
        .vk("vkGetQueryPoolResults")?;
        Ok(out)
    }

    /// The statistics of every query of a pipeline-statistics pool, in query order, waiting for
    /// them to be available.
    pub fn statistics_results(&self) -> Result<Vec<PipelineStatistics>> {
        assert_eq!(self.kind, vk::QueryType::PIPELINE_STATISTICS);
        let mut raw = vec![[0u64; 10]; self.count as usize];
        // SAFETY: as above; each result is 10 u64 values in the flag bit order.
        unsafe {
            self.dev.raw.get_query_pool_results(
                self.raw,
                0,
                &mut raw,
                vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WAIT,
            )
        }
        .vk("vkGetQueryPoolResults")?;
        Ok(raw
            .into_iter()
            .map(|r| PipelineStatistics {
                input_vertices: r[0],
                input_primitives: r[1],
                vertex_invocations: r[2],
                geometry_invocations: r[3],
                geometry_primitives: r[4],
                clipping_invocations: r[5],
                clipping_primitives: r[6],
                fragment_invocations: r[7],
                tess_control_patches: r[8],
                tess_evaluation_invocations: r[9],
            })
            .collect())
    }
}

impl Drop for QueryPool {
    fn drop(&mut self) {
        // SAFETY: no pending GPU work uses the pool when its owner drops it.
        unsafe { self.dev.raw.destroy_query_pool(self.raw, None) };
    }
}
