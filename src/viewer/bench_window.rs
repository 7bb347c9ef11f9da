//! `vkhair bench --window`: the frame-time benchmark of [`crate::bench`], presented in a window.
//!
//! Every configuration renders the offscreen run's fixed camera path ([`frame_state`]) into
//! the same offscreen targets at its own width x height, so the GPU timestamps compare directly
//! with `vkhair bench`; each frame is then blitted to a swapchain image and presented. The
//! window is resized (and the swapchain recreated) whenever the next configuration's size
//! differs; the frames rendered while the window settles are not measured.
//!
//! CPU time differs from the offscreen run on purpose: `cpu_ms` runs from after
//! `Renderer::update` to after the present and the wait for the frame to complete, so it
//! includes acquire, record, submit, the blit, the present and, under fifo, the wait for vsync
//! (why the default present mode is immediate).

use super::{display_available, no_display, ViewerError};
use crate::bench::{frame_state, prepare, BenchConfig, BenchOptions, ConfigResult, Live};
use crate::gpu::{
    surface_instance_extensions, Cmd, Context, ContextOptions, DeviceInfo, FrameOutcome, ImageUse,
    PresentMode, Surface, Swapchain, SwapchainImage,
};
use crate::hair::follow::GuideSet;
use crate::scene::Scene;
use std::sync::Arc;
use std::time::{Duration, Instant};
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::window::{Window, WindowId};

/// How long the window may take to reach a configuration's size. A window manager may refuse
/// (a size larger than the screen); the frames are then measured anyway, because the GPU work
/// is done at the configuration's size whatever the window's, and only the blit scales.
const SETTLE_TIMEOUT: Duration = Duration::from_secs(2);

/// What a windowed run measured.
#[derive(Debug, Clone)]
pub struct WindowedBench {
    /// The device measured.
    pub device: DeviceInfo,
    /// In the order of the configurations.
    pub results: Vec<ConfigResult>,
    /// The present mode used (fifo when the one asked for is not supported).
    pub present_mode: PresentMode,
    /// Validation messages of the whole run, counted after its GPU objects were destroyed.
    pub validation: usize,
}

/// Measures every configuration in a window, frame `i` of each with the camera of the
/// offscreen run's frame `i` (see the module docs for what `cpu_ms` includes). `context` gives
/// the device and validation; the surface extensions and the swapchain are added here.
/// `progress` is told `(done, total)` measured and warmup frames.
///
/// Fails with `NoDisplay` where no window can open, and with "window closed" when the window
/// is closed before the run is complete.
pub fn run_windowed(
    context: &ContextOptions,
    scenes: &[Scene],
    configs: &[BenchConfig],
    options: &BenchOptions,
    present_mode: PresentMode,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<WindowedBench, ViewerError> {
    if configs.is_empty() {
        return Err(ViewerError::Other("no configuration to measure".into()));
    }
    if !display_available() {
        return Err(no_display(
            "no display: neither DISPLAY nor WAYLAND_DISPLAY is set",
        ));
    }
    let event_loop =
        EventLoop::new().map_err(|e| no_display(&format!("cannot connect to the display: {e}")))?;
    let mut app = App {
        context,
        scenes,
        configs,
        options,
        present_mode,
        progress,
        run: None,
        finished: None,
        error: None,
    };
    let result = event_loop.run_app(&mut app);
    // The GPU objects go before the event loop does, whatever ended the run.
    app.run = None;
    if let Some(e) = app.error.take() {
        return Err(e);
    }
    result.map_err(|e| ViewerError::Other(format!("the window's event loop failed: {e}")))?;
    app.finished
        .take()
        .ok_or_else(|| ViewerError::Other("the window never opened".into()))
}

/// The GPU objects, dropped in field order with the device idle (see `Drop for Run`): the
/// renderers before the swapchain, which goes (with its surface) before the context.
struct Gpu {
    /// Per configuration: `Some` from its first frame to its last.
    lives: Vec<Option<Live>>,
    swapchain: Swapchain,
}

/// The window waiting to reach `size` since `since`.
struct Settle {
    size: (u32, u32),
    since: Instant,
    warned: bool,
}

/// The open window and the run's progress.
struct Run {
    /// `None` only after `finish`.
    gpu: Option<Gpu>,
    ctx: Context,
    /// After the context: the surface holds its own reference anyway.
    window: Arc<Window>,
    /// Guide strands per scene, shared by the configurations that use the same count.
    guides: Vec<Option<(crate::scene::GuideSource, GuideSet)>>,
    /// Per configuration, once its last frame is done.
    results: Vec<Option<ConfigResult>>,
    /// Frames done (measured and warmup), over all configurations.
    step: usize,
    settle: Option<Settle>,
}

impl Run {
    fn open(app: &App, event_loop: &ActiveEventLoop) -> Result<Run, ViewerError> {
        let first = &app.configs[0].settings;
        let attributes = Window::default_attributes()
            .with_title("vkhair bench")
            .with_inner_size(PhysicalSize::new(first.width, first.height));
        let window = Arc::new(
            event_loop
                .create_window(attributes)
                .map_err(|e| no_display(&format!("cannot open a window: {e}")))?,
        );
        let options = ContextOptions {
            instance_extensions: surface_instance_extensions(&*window)?,
            swapchain: true,
            ..app.context.clone()
        };
        let ctx = Context::new(&options)?;
        let surface = Surface::new(&ctx, window.clone())?;
        let size = window.inner_size();
        let swapchain = Swapchain::new(&ctx, surface, size.width, size.height, app.present_mode)?;
        Ok(Run {
            gpu: Some(Gpu {
                lives: app.configs.iter().map(|_| None).collect(),
                swapchain,
            }),
            ctx,
            window,
            guides: vec![None; app.scenes.len()],
            results: vec![None; app.configs.len()],
            step: 0,
            settle: None,
        })
    }

    /// Destroys the GPU objects (device idle first), then counts the validation messages.
    fn finish(mut self) -> WindowedBench {
        let _ = self.ctx.wait_idle();
        let present_mode = self
            .gpu
            .as_ref()
            .map_or(PresentMode::Fifo, |g| g.swapchain.present_mode());
        self.gpu = None;
        WindowedBench {
            device: self.ctx.info().clone(),
            results: self.results.drain(..).flatten().collect(),
            present_mode,
            validation: self.ctx.validation().count(),
        }
    }
}

impl Drop for Run {
    fn drop(&mut self) {
        // The GPU objects drop after this body; none may still be in use by the device.
        let _ = self.ctx.wait_idle();
    }
}

struct App<'a> {
    context: &'a ContextOptions,
    scenes: &'a [Scene],
    configs: &'a [BenchConfig],
    options: &'a BenchOptions,
    present_mode: PresentMode,
    progress: &'a mut dyn FnMut(usize, usize),
    run: Option<Run>,
    finished: Option<WindowedBench>,
    /// The first error; the loop exits on it.
    error: Option<ViewerError>,
}

impl App<'_> {
    fn frames_per_config(&self) -> usize {
        self.options.warmup + self.options.frames
    }

    fn total(&self) -> usize {
        self.frames_per_config() * self.configs.len()
    }

    /// The configuration and frame index of step `step`: one configuration after another, or
    /// round-robin frame by frame when interleaved.
    fn slot(&self, step: usize) -> (usize, usize) {
        let (c, n) = (self.configs.len(), self.frames_per_config());
        if self.options.interleave {
            (step % c, step / c)
        } else {
            (step / n, step % n)
        }
    }

    fn fail(&mut self, event_loop: &ActiveEventLoop, e: ViewerError) {
        log::debug!("bench window stops: {e}");
        self.error.get_or_insert(e);
        event_loop.exit();
    }

    /// Renders, presents and (once the window has the configuration's size) measures the next
    /// frame. `Ok(false)`: every frame is done.
    fn frame(&mut self) -> Result<bool, ViewerError> {
        let (n, total) = (self.frames_per_config(), self.total());
        let step = self.run.as_ref().map_or(total, |r| r.step);
        if step >= total {
            return Ok(false);
        }
        let (c, i) = self.slot(step);
        let Some(run) = self.run.as_mut() else {
            return Ok(false);
        };
        let config = &self.configs[c];
        let Some(gpu) = run.gpu.as_mut() else {
            return Ok(false);
        };
        let live = match &mut gpu.lives[c] {
            Some(live) => live,
            empty => empty.insert(prepare(&run.ctx, self.scenes, &mut run.guides, config)?),
        };

        let want = (config.settings.width, config.settings.height);
        let e = gpu.swapchain.extent();
        let settled = if (e.width, e.height) == want {
            run.settle = None;
            true
        } else {
            match &mut run.settle {
                Some(s) if s.size == want => {
                    let late = s.since.elapsed() >= SETTLE_TIMEOUT;
                    if late && !s.warned {
                        log::warn!(
                            "the window stays {}x{} instead of {}x{}: measuring anyway (the blit scales)",
                            e.width, e.height, want.0, want.1
                        );
                        s.warned = true;
                    }
                    late
                }
                _ => {
                    let size = PhysicalSize::new(want.0, want.1);
                    if let Some(size) = run.window.request_inner_size(size) {
                        // Applied at once: no Resized event follows.
                        gpu.swapchain.resize(size.width, size.height);
                    }
                    run.settle = Some(Settle {
                        size: want,
                        since: Instant::now(),
                        warned: false,
                    });
                    false
                }
            }
        };

        let state = frame_state(&self.scenes[config.scene], &config.settings, i, n);
        let (_, _, up0) = run.ctx.memory_stats();
        // The previous frame has completed (waited for below), so its uniforms may change.
        if let Some(sim) = live.renderer.simulation() {
            sim.advance_steps(1);
        }
        live.renderer.update(&state)?;
        let t0 = Instant::now();
        let record = |cmd: &Cmd, image: &SwapchainImage| -> Result<(), ViewerError> {
            live.probe
                .record(cmd, &live.renderer, &live.targets, &state);
            cmd.blit_to_swapchain(live.targets.output(), ImageUse::ColorAttachment, image);
            Ok(())
        };
        let outcome = gpu.swapchain.frame(&run.ctx, false, record)?;
        if let FrameOutcome::Skipped = outcome {
            if gpu.swapchain.extent().width == 0 {
                std::thread::sleep(Duration::from_millis(20)); // minimized: do not spin
            }
            return Ok(true);
        }
        // The frame's fence belongs to the swapchain, which waits for it only before the next
        // frame; with one frame in flight and nothing else submitted, the device is idle
        // exactly when that fence signals, and the timestamps can be read.
        run.ctx.wait_idle()?;
        let cpu_ms = t0.elapsed().as_secs_f64() * 1e3;
        let (_, _, up1) = run.ctx.memory_stats();
        if !settled {
            return Ok(true); // the same frame again once the window has its size
        }
        if i >= self.options.warmup {
            let sample = live.probe.sample(&run.ctx, cpu_ms)?;
            live.result.push(sample, up1.saturating_sub(up0));
        }
        if i + 1 == n {
            // Its last frame: free its renderer now, as the offscreen run does.
            if let Some(done) = gpu.lives[c].take() {
                run.results[c] = Some(done.result);
            }
        }
        run.step += 1;
        (self.progress)(run.step, total);
        Ok(run.step < total)
    }
}

impl ApplicationHandler for App<'_> {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        // Desktop platforms resume once; a second resume keeps the open window.
        if self.run.is_some() || self.finished.is_some() || self.error.is_some() {
            return;
        }
        match Run::open(self, event_loop) {
            Ok(run) => {
                run.window.request_redraw();
                self.run = Some(run);
            }
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let result = match event {
            WindowEvent::CloseRequested => {
                let done = self.run.as_ref().map_or(0, |r| r.step);
                Err(ViewerError::Other(format!(
                    "window closed after {done} of {} frames: no report written",
                    self.total()
                )))
            }
            WindowEvent::Resized(size) => {
                if let Some(gpu) = self.run.as_mut().and_then(|r| r.gpu.as_mut()) {
                    gpu.swapchain.resize(size.width, size.height);
                }
                Ok(true)
            }
            WindowEvent::RedrawRequested => self.frame(),
            _ => Ok(true),
        };
        match result {
            Ok(true) => {}
            Ok(false) => {
                self.finished = self.run.take().map(Run::finish);
                event_loop.exit();
            }
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        // Render continuously; the renderer (and presentation under fifo) paces the loop.
        if let Some(run) = &self.run {
            if !event_loop.exiting() {
                run.window.request_redraw();
            }
        }
    }
}
