//! The GPU side of the frame-time budget (`--budget-ms`): whether the camera moves, the rung
//! each frame is drawn at, the renderers and targets of the cheaper rungs (built on first use,
//! a few kept), and the frame that draws one and scales it onto the window-sized frame.

use super::budget::{ladder, Budget};
use super::ViewerError;
use crate::gpu::{Cmd, Context, Image, ImageUse};
use crate::render::{FrameState, RenderSettings, RenderTargets, Renderer, TargetFormats};
use std::time::{Duration, Instant};

/// Rungs kept built: the moving rung and the one before it, so a step back and forth does not
/// rebuild (each holds its own copy of the groom's GPU data).
const KEPT: usize = 2;

/// The camera counts as moving this long after the last input that moved it, so a drag's
/// pauses between mouse events do not flip between rungs.
const SETTLE: Duration = Duration::from_millis(300);

/// One built rung.
struct Rung {
    index: usize,
    /// `None`: a resolution rung, drawn by the still renderer.
    renderer: Option<Renderer>,
    /// At the rung's fraction of the window size; remade when the window is resized.
    targets: RenderTargets,
}

/// The frame being drawn.
#[derive(Debug, Clone, Copy)]
struct Current {
    rung: usize,
    moving: bool,
    /// A rung was built for it: the wait before it was the build, not the previous frame.
    built: bool,
}

pub(super) struct Rungs {
    budget: Budget,
    /// Built rungs, most recently used last. Dropped before the context (the session's field
    /// order), after the device is idle.
    built: Vec<Rung>,
    last_motion: Option<Instant>,
    current: Current,
    /// Rung of the last presented frame while its time can still be measured, and when its
    /// recording started (the frame before it had completed then).
    drawn: Option<(usize, Instant)>,
    /// Rung of each presented frame of a scripted run.
    log: Vec<usize>,
}

impl Rungs {
    /// `resolution_only`: see [`ladder`] (the still renderer simulates the guides, and a
    /// renderer of a rung's own would run a simulation of its own).
    pub fn new(budget_ms: f32, still: &RenderSettings, resolution_only: bool) -> Rungs {
        Rungs {
            budget: Budget::new(budget_ms, ladder(still, resolution_only)),
            built: Vec::new(),
            last_motion: None,
            current: Current {
                rung: 0,
                moving: false,
                built: false,
            },
            drawn: None,
            log: Vec::new(),
        }
    }

    /// The still settings changed (a mode key): the ladder and every measurement start over.
    /// The device must be idle (built rungs are dropped).
    pub fn reset(&mut self, still: &RenderSettings, resolution_only: bool) {
        let log = std::mem::take(&mut self.log);
        *self = Rungs {
            log,
            ..Rungs::new(self.budget.budget_ms(), still, resolution_only)
        };
    }

    /// Picks the rung of the next frame. `moved`: the camera moved this frame; `scripted`: in
    /// a scripted run, whether this frame counts as moving (time plays no part there). Makes
    /// the rung's targets if needed, at `still_formats` for a resolution rung, and otherwise
    /// its renderer too with `build` (the still settings at that rung, its target formats),
    /// after waiting for the device (making one may evict a rung the last frame drew with).
    #[allow(clippy::too_many_arguments)]
    pub fn begin(
        &mut self,
        ctx: &Context,
        moved: bool,
        scripted: Option<bool>,
        still: &RenderSettings,
        still_formats: TargetFormats,
        groom_strands: u32,
        build: impl FnOnce(&RenderSettings, TargetFormats) -> Result<Renderer, ViewerError>,
    ) -> Result<(), ViewerError> {
        let now = Instant::now();
        if moved {
            self.last_motion = Some(now);
        }
        let moving = scripted.unwrap_or_else(|| self.last_motion.is_some_and(|t| now - t < SETTLE));
        let rung = self.budget.rung_for(moving);
        self.current = Current {
            rung,
            moving,
            built: false,
        };
        if rung == 0 || self.built.iter().any(|r| r.index == rung) {
            return Ok(());
        }
        let quality = self.budget.ladder()[rung];
        let settings = quality.apply(still, groom_strands);
        ctx.wait_idle()?;
        let (formats, renderer) = if quality.needs_renderer(still.samples) {
            let formats = settings.target_formats(ctx.info());
            (formats, Some(build(&settings, formats)?))
        } else {
            (still_formats, None)
        };
        let targets = RenderTargets::new(ctx, settings.width, settings.height, formats)?;
        if self.built.len() >= KEPT {
            self.built.remove(0);
        }
        self.built.push(Rung {
            index: rung,
            renderer,
            targets,
        });
        self.current.built = true;
        Ok(())
    }

    /// Whether the frame is drawn at a cheaper rung (by [`Rungs::record`]) rather than by the
    /// still renderer.
    pub fn cheaper(&self) -> bool {
        self.current.rung > 0
    }

    /// The overlay's line, e.g. `budget 33 ms, moving: 1x MSAA, 75% res (41 ms)`.
    pub fn line(&self, still_samples: u32) -> String {
        let rung = self.current.rung;
        let cost = self
            .budget
            .cost(rung)
            .map_or(String::new(), |c| format!(" ({c:.0} ms)"));
        format!(
            "budget {} ms, {}: {}{cost}",
            self.budget.budget_ms(),
            if self.current.moving {
                "moving"
            } else {
                "still"
            },
            self.budget.ladder()[rung].describe(still_samples)
        )
    }

    /// Records the current (cheaper) rung for a window of `state.width` × `state.height`,
    /// with its own renderer or `still`, scaled onto `output` (the window-sized frame, last
    /// used as a color attachment or a transfer source), which is left in `ColorAttachment`
    /// use as [`Renderer::render_frame`] leaves it. Remakes the rung's targets after a resize
    /// (the previous frame has completed, see `Swapchain::frame`).
    pub fn record(
        &mut self,
        ctx: &Context,
        cmd: &Cmd,
        state: &FrameState,
        still: &Renderer,
        output: &Image,
    ) -> Result<(), ViewerError> {
        let index = self.current.rung;
        let quality = self.budget.ladder()[index];
        let at = self
            .built
            .iter()
            .position(|r| r.index == index)
            .expect("`begin` builds the rung");
        let rung = self.built.remove(at);
        self.built.push(rung);
        let rung = self.built.last_mut().expect("just pushed");
        let (width, height) = quality.extent(state.width, state.height);
        let e = rung.targets.output().extent();
        if (e.width, e.height) != (width, height) {
            rung.targets = RenderTargets::new(ctx, width, height, rung.targets.formats)?;
        }
        let state = FrameState {
            width,
            height,
            ..*state
        };
        let renderer = rung.renderer.as_ref().unwrap_or(still);
        renderer.update(&state)?;
        renderer.render_frame(cmd, &rung.targets, &state);
        cmd.blit(
            rung.targets.output(),
            ImageUse::ColorAttachment,
            output,
            &[ImageUse::ColorAttachment, ImageUse::TransferSrc],
            ImageUse::ColorAttachment,
        );
        Ok(())
    }

    /// The frame was presented; its recording started at `started` (when the frame before it
    /// had completed), which ends the previous frame's measured time. `log`: a scripted frame.
    pub fn presented(&mut self, started: Instant, log: bool) {
        if let Some((rung, previous)) = self.drawn {
            if !self.current.built {
                let ms = (started - previous).as_secs_f32() * 1e3;
                self.budget.record(rung, ms);
            }
        }
        self.drawn = Some((self.current.rung, started));
        if log {
            self.log.push(self.current.rung);
        }
    }

    /// Nothing was presented (a minimized window): the next frame's wait is not a frame's.
    pub fn skipped(&mut self) {
        self.drawn = None;
    }

    /// The budget and the rung of each scripted frame; drops the built rungs (the device
    /// must be idle).
    pub fn finish(&mut self) -> (f32, Vec<usize>) {
        self.built.clear();
        (self.budget.budget_ms(), std::mem::take(&mut self.log))
    }
}
