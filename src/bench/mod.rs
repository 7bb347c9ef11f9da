//! The frame-time benchmark: per-pass GPU timestamps, CPU frame time and pipeline statistics
//! over a fixed camera path, for one or many configurations (sweeps, technique comparisons).
//!
//! Runs are reproducible: frame `i` of a configuration always has the same camera and light.
//! Speed is only ever measured here, never asserted by tests.

mod plan;
mod report;
pub mod suite;

pub use plan::{plan, Sweep};
pub use report::{write_reports, Report};

use crate::gpu::{Context, PipelineStatistics, QueryPool};
use crate::hair::follow::GuideSet;
use crate::render::{
    default_frame_state, Mark, RenderError, RenderSettings, RenderTargets, Renderer,
};
use crate::scene::Scene;
use glam::{Quat, Vec3};
use std::time::Instant;

/// One configuration to measure.
#[derive(Debug, Clone)]
pub struct BenchConfig {
    /// e.g. `tess strands=5000`.
    pub label: String,
    /// The swept variable and its value (`("technique", "tess")` for a comparison).
    pub variable: String,
    /// The swept value (`tess` for a comparison, `5000` for `strands=5000`).
    pub value: String,
    /// The settings of this configuration.
    pub settings: RenderSettings,
    /// Index into the scene list passed to [`run`].
    pub scene: usize,
}

/// One measured frame.
#[derive(Debug, Clone, Copy, Default)]
pub struct FrameSample {
    /// Wall time of record + submit + wait, milliseconds.
    pub cpu_ms: f64,
    /// GPU time from the first to the last timestamp, milliseconds.
    pub gpu_ms: f64,
    /// GPU time per pass (`Mark::PASSES`), milliseconds.
    pub passes_ms: [f64; Mark::PASSES.len()],
    /// Pipeline statistics of the whole frame (`None` without `pipelineStatisticsQuery`).
    pub statistics: Option<PipelineStatistics>,
}

/// Everything measured for one configuration.
#[derive(Debug, Clone)]
pub struct ConfigResult {
    /// What was measured.
    pub config: BenchConfig,
    /// The measured frames, warm-up excluded.
    pub frames: Vec<FrameSample>,
    /// GPU memory the configuration's renderer and targets allocated for buffers, bytes.
    pub buffer_bytes: u64,
    /// ... and for images, bytes.
    pub image_bytes: u64,
    /// Host-to-GPU bytes written per measured frame (uniforms; geometry is uploaded once).
    pub uploaded_per_frame: f64,
    /// Bytes uploaded when the renderer was created (geometry, guides, tables).
    pub uploaded_at_setup: u64,
    /// Strands the main pass draws.
    pub strands_drawn: u64,
    /// Strands of the groom the configuration drew from.
    pub groom_strands: usize,
    /// What draws the light's hair (`Renderer::light_hair`; `None` without shadows).
    pub light_hair: Option<&'static str>,
}

/// Order statistics of a sample set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    /// The 50th percentile.
    pub median: f64,
    /// The 95th percentile.
    pub p95: f64,
    /// The 99th percentile.
    pub p99: f64,
    /// The smallest value.
    pub min: f64,
    /// The largest value.
    pub max: f64,
}

impl Summary {
    /// Nearest-rank percentiles; `None` for an empty set.
    pub fn of(values: &[f64]) -> Option<Summary> {
        if values.is_empty() {
            return None;
        }
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        let rank =
            |p: f64| v[(((p / 100.0) * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1];
        Some(Summary {
            median: rank(50.0),
            p95: rank(95.0),
            p99: rank(99.0),
            min: v[0],
            max: v[v.len() - 1],
        })
    }
}

/// Frames per configuration and how they are scheduled.
#[derive(Debug, Clone, Copy)]
pub struct BenchOptions {
    /// Measured frames per configuration.
    pub frames: usize,
    /// Unmeasured frames first, per configuration.
    pub warmup: usize,
    /// Round-robin over configurations frame by frame (so drift and heat affect all alike)
    /// instead of one configuration after another.
    pub interleave: bool,
}

/// The camera of frame `i` of `n`: the framed camera orbited a quarter turn around the head
/// over the run.
pub fn frame_state(
    scene: &Scene,
    settings: &RenderSettings,
    i: usize,
    n: usize,
) -> crate::render::FrameState {
    let mut state = default_frame_state(scene, settings);
    let angle = std::f32::consts::FRAC_PI_2 * i as f32 / n.max(1) as f32;
    let c = &mut state.camera;
    c.eye = c.target + Quat::from_axis_angle(Vec3::Y, angle) * (c.eye - c.target);
    state
}

/// GPU timestamps and pipeline statistics of one frame: record with [`FrameProbe::record`]
/// inside the frame's command buffer, read with [`FrameProbe::sample`] after it completed.
pub struct FrameProbe {
    timer: QueryPool,
    statistics: Option<QueryPool>,
}

impl FrameProbe {
    /// The query pools of one frame on `ctx` (statistics where the device has them).
    pub fn new(ctx: &Context) -> Result<FrameProbe, RenderError> {
        Ok(FrameProbe {
            timer: QueryPool::timestamps(ctx, Mark::COUNT)?,
            statistics: QueryPool::statistics(ctx, 1)?,
        })
    }

    /// Records the frame, with timestamps at each pass and statistics around it all.
    pub fn record(
        &self,
        cmd: &crate::gpu::Cmd,
        renderer: &Renderer,
        targets: &RenderTargets,
        state: &crate::render::FrameState,
    ) {
        cmd.reset_queries(&self.timer);
        if let Some(q) = &self.statistics {
            cmd.reset_queries(q);
            cmd.begin_query(q, 0);
        }
        renderer.render_frame_timed(cmd, targets, state, Some(&self.timer));
        if let Some(q) = &self.statistics {
            cmd.end_query(q, 0);
        }
    }

    /// The measured frame; `cpu_ms` is the caller's wall time for it.
    pub fn sample(&self, ctx: &Context, cpu_ms: f64) -> Result<FrameSample, RenderError> {
        let ticks = self.timer.timestamp_ticks()?;
        let ns = ctx.info().timestamp_period_ns as f64;
        let ms = |ticks: u64| ticks as f64 * ns * 1e-6;
        let marks: [u64; Mark::COUNT as usize] = std::array::from_fn(|m| ticks[m]);
        let statistics = match &self.statistics {
            Some(q) => q.statistics_results()?.first().copied(),
            None => None,
        };
        Ok(FrameSample {
            cpu_ms,
            gpu_ms: ms(marks[Mark::End as usize].wrapping_sub(marks[Mark::Start as usize])),
            passes_ms: Mark::passes(&marks).map(ms),
            statistics,
        })
    }
}

impl ConfigResult {
    /// Adds a measured frame, with the host bytes uploaded for it.
    pub fn push(&mut self, frame: FrameSample, uploaded: u64) {
        let n = self.frames.len() as f64;
        self.uploaded_per_frame = (self.uploaded_per_frame * n + uploaded as f64) / (n + 1.0);
        self.frames.push(frame);
    }
}

/// One configuration being measured: its renderer, targets, probe and result so far.
pub struct Live {
    /// The configuration's renderer.
    pub renderer: Renderer,
    /// Its targets, at the configuration's size.
    pub targets: RenderTargets,
    /// The queries of its frames.
    pub probe: FrameProbe,
    /// What was measured so far.
    pub result: ConfigResult,
}

/// Builds the renderer and targets of `config` and an empty result, measuring the memory and
/// uploads of their creation. `guides` caches each scene's guide strands between
/// configurations. Shared by the offscreen run and the windowed one (`viewer::bench_window`).
pub fn prepare(
    ctx: &Context,
    scenes: &[Scene],
    guides: &mut [Option<(crate::scene::GuideSource, GuideSet)>],
    config: &BenchConfig,
) -> Result<Live, RenderError> {
    let s = &config.settings;
    let scene = &scenes[config.scene];
    if s.technique.uses_guides()
        && guides[config.scene]
            .as_ref()
            .map_or(true, |(source, _)| *source != s.guides)
    {
        guides[config.scene] = Some((s.guides.clone(), scene.guides_from(&s.guides)?));
    }
    let guide_set = guides[config.scene].as_ref().map(|(_, g)| g);
    let (b0, i0, u0) = ctx.memory_stats();
    let formats = s.target_formats(ctx.info());
    let renderer = Renderer::new(ctx, formats, scene, guide_set, s)?;
    let targets = RenderTargets::new(ctx, s.width, s.height, formats)?;
    let (b1, i1, u1) = ctx.memory_stats();
    let strands_drawn = renderer.strands_drawn();
    let light_hair = renderer.light_hair();
    Ok(Live {
        renderer,
        targets,
        probe: FrameProbe::new(ctx)?,
        result: ConfigResult {
            config: config.clone(),
            frames: Vec::new(),
            buffer_bytes: b1.saturating_sub(b0),
            image_bytes: i1.saturating_sub(i0),
            uploaded_per_frame: 0.0,
            uploaded_at_setup: u1.saturating_sub(u0),
            strands_drawn,
            groom_strands: scene.groom.strand_count(),
            light_hair,
        },
    })
}

fn measure(
    ctx: &Context,
    scene: &Scene,
    live: &mut Live,
    i: usize,
    n: usize,
    keep: bool,
) -> Result<(), RenderError> {
    let state = frame_state(scene, &live.result.config.settings, i, n);
    let (_, _, up0) = ctx.memory_stats();
    // A moving groom: one 60 Hz step per frame, the simulate pass's time.
    if let Some(sim) = live.renderer.simulation() {
        sim.advance_steps(1);
    }
    live.renderer.update(&state)?;
    let t0 = Instant::now();
    ctx.submit_and_wait(|cmd| {
        live.probe
            .record(cmd, &live.renderer, &live.targets, &state);
        Ok(())
    })?;
    let cpu_ms = t0.elapsed().as_secs_f64() * 1e3;
    let (_, _, up1) = ctx.memory_stats();
    if keep {
        let sample = live.probe.sample(ctx, cpu_ms)?;
        live.result.push(sample, up1 - up0);
    }
    Ok(())
}

/// Measures every configuration. `progress` is told `(done, total)` frames.
pub fn run(
    ctx: &Context,
    scenes: &[Scene],
    configs: &[BenchConfig],
    options: &BenchOptions,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Vec<ConfigResult>, RenderError> {
    let mut guides: Vec<Option<(crate::scene::GuideSource, GuideSet)>> = vec![None; scenes.len()];
    let total = configs.len() * (options.frames + options.warmup);
    let mut done = 0;
    let n = options.frames + options.warmup;
    if options.interleave {
        let mut live: Vec<Live> = configs
            .iter()
            .map(|c| prepare(ctx, scenes, &mut guides, c))
            .collect::<Result<_, _>>()?;
        for i in 0..n {
            for l in live.iter_mut() {
                measure(
                    ctx,
                    &scenes[l.result.config.scene],
                    l,
                    i,
                    n,
                    i >= options.warmup,
                )?;
                done += 1;
                progress(done, total);
            }
        }
        Ok(live.into_iter().map(|l| l.result).collect())
    } else {
        let mut out = Vec::new();
        for c in configs {
            let mut l = prepare(ctx, scenes, &mut guides, c)?;
            for i in 0..n {
                measure(ctx, &scenes[c.scene], &mut l, i, n, i >= options.warmup)?;
                done += 1;
                progress(done, total);
            }
            out.push(l.result);
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_use_nearest_rank() {
        let v: Vec<f64> = (1..=100).map(|x| x as f64).collect();
        let s = Summary::of(&v).unwrap();
        assert_eq!(
            (s.median, s.p95, s.p99, s.min, s.max),
            (50.0, 95.0, 99.0, 1.0, 100.0)
        );
        assert_eq!(Summary::of(&[3.0]).unwrap().p99, 3.0);
        assert!(Summary::of(&[]).is_none());
    }
}
