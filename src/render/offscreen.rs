//! One frame rendered offscreen and read back: the path of `vkhair render` and of the tests.

use crate::gpu::{Context, ImageUse, PipelineStatistics, QueryPool};
use crate::render::error::Result;
use crate::render::frame::FrameState;
use crate::render::renderer::Renderer;
use crate::render::settings::RenderSettings;
use crate::render::targets::RenderTargets;
use crate::scene::camera::Camera;
use crate::scene::light::OrbitLight;
use crate::scene::Scene;

/// One frame rendered offscreen and read back ([`render_offscreen`]).
pub struct OffscreenFrame {
    /// The frame's output, sRGB bytes.
    pub image: image::RgbaImage,
    /// The camera, light and time it was drawn at.
    pub state: FrameState,
    /// Pipeline statistics of the whole frame (`None` without `pipelineStatisticsQuery`).
    pub statistics: Option<PipelineStatistics>,
    /// The k-buffer's use of its node pool (the `kbuffer` transparency mode).
    pub kbuffer: Option<crate::render::transparency::kbuffer::KBufferStats>,
    /// What drew the light's hair (`Renderer::light_hair`).
    pub light_hair: Option<&'static str>,
    /// Where the main pass shaded the hair (`Renderer::shading_rate`).
    pub shading_rate: crate::render::ShadingRate,
    /// Strands the main pass drew (`Renderer::strands_drawn`).
    pub strands_drawn: u64,
}

/// The frame state at `settings.time` with the camera framed on the scene and the light
/// orbiting it.
pub fn default_frame_state(scene: &Scene, settings: &RenderSettings) -> FrameState {
    let (min, max) = scene.bounds();
    let aspect = settings.width as f32 / settings.height.max(1) as f32;
    let center = (min + max) * 0.5;
    FrameState {
        camera: Camera::frame_bounds(min, max, aspect)
            .moved_away(settings.camera_distance.max(1e-3)),
        light: OrbitLight::around(center, (max - min).length() * 0.5),
        time: settings.time,
        width: settings.width,
        height: settings.height,
        matrices: None,
    }
}

/// Renders one frame of `scene` with `settings` on `ctx` (the guide strands picked when the
/// technique draws them) and reads it back: what `vkhair render` does.
pub fn render_offscreen(
    ctx: &Context,
    scene: &Scene,
    settings: &RenderSettings,
) -> Result<OffscreenFrame> {
    settings.validate()?;
    let formats = settings.target_formats(ctx.info());
    let guides = settings.guides_for(scene)?;
    let renderer = Renderer::new(ctx, formats, scene, guides.as_ref(), settings)?;
    let targets = RenderTargets::new(ctx, settings.width, settings.height, formats)?;
    let state = default_frame_state(scene, settings);
    if let Some(sim) = renderer.simulation() {
        sim.advance_to(settings.time, None);
    }
    renderer.update(&state)?;
    let queries = QueryPool::statistics(ctx, 1)?;
    ctx.submit_and_wait(|cmd| {
        if let Some(q) = &queries {
            cmd.reset_queries(q);
            cmd.begin_query(q, 0);
        }
        renderer.render_frame(cmd, &targets, &state);
        if let Some(q) = &queries {
            cmd.end_query(q, 0);
        }
        Ok(())
    })?;
    let statistics = match &queries {
        Some(q) => q.statistics_results()?.first().copied(),
        None => None,
    };
    let image = ctx.read_rgba8(targets.output(), ImageUse::ColorAttachment)?;
    Ok(OffscreenFrame {
        image,
        state,
        statistics,
        kbuffer: renderer.kbuffer_stats()?,
        light_hair: renderer.light_hair(),
        shading_rate: renderer.shading_rate(),
        strands_drawn: renderer.strands_drawn(),
    })
}
