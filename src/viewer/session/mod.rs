//! One open viewer window: its GPU objects, camera, modes and the per-frame work.

mod controls;

use super::cli::ViewArgs;
use super::fly_camera::FlyCamera;
use super::hud::{Hud, Status};
use super::input::Input;
use super::modes;
use super::rungs::Rungs;
use super::sim_controls;
use super::storm::{Storm, StormStep};
use super::{Summary, ViewerError};
use crate::gpu::{
    surface_instance_extensions, Context, ContextOptions, FrameOutcome, ImageUse, Surface,
    Swapchain,
};
use crate::hair::follow::GuideSet;
use crate::render::overlay::OverlayPass;
use crate::render::{
    default_frame_state, FrameState, RenderSettings, RenderTargets, Renderer, TargetFormats,
};
use crate::scene::light::OrbitLight;
use crate::scene::Scene;
use controls::{as_drawn, build_renderer};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};
use winit::dpi::PhysicalSize;
use winit::event_loop::ActiveEventLoop;
use winit::window::Window;

/// Longest frame step the camera integrates, seconds: a stall must not teleport it.
const MAX_STEP: f32 = 0.25;
/// How often the window title shows a new frame time.
const TITLE_PERIOD: Duration = Duration::from_millis(250);

/// The GPU objects of a frame. `Session` waits for the device to go idle before they drop, in
/// field order: the users of the swapchain image first, then the swapchain and its surface.
struct Gpu {
    renderer: Renderer,
    overlay: OverlayPass,
    targets: RenderTargets,
    swapchain: Swapchain,
}

pub(super) struct Session {
    /// `None` only after `finish`.
    gpu: Option<Gpu>,
    /// `--budget-ms` (none when 0); holds GPU objects too, so it goes before the context.
    budget: Option<Rungs>,
    /// Dropped after the GPU objects (the device itself lives until the last of them is gone).
    ctx: Context,
    /// Dropped after the context: the surface (inside the swapchain) is gone by then, and it
    /// holds its own reference to the window anyway.
    pub window: Arc<Window>,
    pub input: Input,
    args: ViewArgs,
    scene: Scene,
    /// Guide strands picked for `RenderSettings::guides`, made on first use.
    guides: Option<(crate::scene::GuideSource, GuideSet)>,
    formats: TargetFormats,
    settings: RenderSettings,
    camera: FlyCamera,
    light: OrbitLight,
    hud: Hud,
    overlay_on: bool,
    light_paused: bool,
    /// Scene time of the last frame, seconds.
    time: f32,
    /// The simulation's clock, seconds (runs while the light is paused; a rebuilt renderer
    /// starts it over).
    sim_time: f32,
    /// Frames presented so far.
    frames: u32,
    resize_requested: bool,
    /// `--script-storm`; its frames are not counted in `frames`.
    storm: Option<Storm>,
    last_frame: Option<Instant>,
    last_present: Option<Instant>,
    last_title: Option<Instant>,
    /// A K-key screenshot waiting for the next presented frame.
    screenshot: Option<PathBuf>,
    saved: Option<PathBuf>,
}

/// What a key press asks of the event loop.
#[derive(Debug, PartialEq, Eq)]
pub(super) enum Flow {
    Continue,
    Exit,
}

impl Session {
    pub fn new(
        event_loop: &ActiveEventLoop,
        args: &ViewArgs,
        scene: Scene,
    ) -> Result<Session, ViewerError> {
        let attributes = Window::default_attributes()
            .with_title("vkhair")
            .with_inner_size(PhysicalSize::new(args.size().0, args.size().1));
        let window = Arc::new(
            event_loop
                .create_window(attributes)
                .map_err(|e| super::no_display(&format!("cannot open a window: {e}")))?,
        );
        let options = ContextOptions {
            instance_extensions: surface_instance_extensions(&*window)?,
            swapchain: true,
            ..args.device.context_options()
        };
        let ctx = Context::new(&options)?;
        let surface = Surface::new(&ctx, window.clone())?;
        let size = window.inner_size();
        let swapchain = Swapchain::new(&ctx, surface, size.width, size.height, args.present_mode)?;
        let mut hud = Hud::default();
        if swapchain.present_mode() != args.present_mode {
            hud.message(format!(
                "present mode {} is not supported: using {}",
                args.present_mode,
                swapchain.present_mode()
            ));
        }
        let mut settings = args.settings();
        // As `render_offscreen` does: 4x MSAA where the device has it (and the transparency
        // mode uses it: `for_settings`).
        settings.samples = if settings.samples >= 4 && ctx.info().msaa4 {
            4
        } else {
            1
        };
        let formats = settings.target_formats(ctx.info());
        let extent = swapchain.extent();
        (settings.width, settings.height) = (extent.width.max(1), extent.height.max(1));
        let framed = default_frame_state(&scene, &settings);
        let (min, max) = scene.bounds();
        // A number the +/- keys can scale.
        settings.strands.count = Some(
            settings
                .strands
                .count
                .unwrap_or(scene.groom.strand_count() as u32),
        );
        let mut guides = None;
        let renderer = build_renderer(&ctx, formats, &scene, &mut guides, &settings)?;
        let overlay = OverlayPass::new(&ctx, formats.color)?;
        let targets = RenderTargets::new(&ctx, settings.width, settings.height, formats)?;
        let simulating = renderer.simulation().is_some();
        let budget = (args.budget_ms > 0.0)
            .then(|| Rungs::new(args.budget_ms, &as_drawn(&settings, ctx.info()), simulating));
        Ok(Session {
            budget,
            gpu: Some(Gpu {
                renderer,
                overlay,
                targets,
                swapchain,
            }),
            ctx,
            window,
            input: Input::default(),
            args: args.clone(),
            scene,
            guides,
            formats,
            camera: FlyCamera::new(framed.camera, (max - min).length() * 0.5),
            light: framed.light,
            settings,
            hud,
            overlay_on: !args.no_overlay,
            light_paused: false,
            time: args.render.frame.time,
            sim_time: 0.0,
            frames: 0,
            resize_requested: false,
            storm: args.script_storm.map(|n| Storm::new(n, args.size())),
            last_frame: None,
            last_present: None,
            last_title: None,
            screenshot: None,
            saved: None,
        })
    }

    /// The window's inner size changed (zero while minimized).
    pub fn resized(&mut self, width: u32, height: u32) {
        if let Some(gpu) = &mut self.gpu {
            gpu.swapchain.resize(width, height);
        }
    }

    /// Renders and presents one frame. `Ok(false)`: a scripted run is complete.
    pub fn redraw(&mut self) -> Result<bool, ViewerError> {
        if self.gpu.is_none() {
            return Ok(false);
        }
        let now = Instant::now();
        let dt = self
            .last_frame
            .map_or(0.0, |t| (now - t).as_secs_f32())
            .min(MAX_STEP);
        self.last_frame = Some(now);
        let (dx, dy) = self.input.take_look();
        self.camera.look(dx, dy);
        let scroll = self.input.take_scroll();
        self.camera.scroll(scroll);
        // --script-fly: the first frames of a scripted run fly forward at the fixed time step.
        let scripted = self.args.frames.is_some();
        let script_fly = scripted && self.frames < self.args.script_fly;
        let (movement, fly_dt) = if script_fly {
            (glam::Vec3::Z, super::SCRIPT_TIME_STEP)
        } else {
            (self.input.movement(), dt)
        };
        self.camera.fly(movement, fly_dt);
        let moved = dx != 0.0 || dy != 0.0 || scroll != 0.0 || movement != glam::Vec3::ZERO;
        self.begin_budget(moved, scripted.then_some(script_fly));
        let samples = self.settings.effective_samples(self.ctx.info());
        let budget_line = self.budget.as_ref().map(|b| b.line(samples));
        let Some(gpu) = self.gpu.as_mut() else {
            return Ok(false);
        };
        if self.args.frames.is_some() {
            self.time = self.args.script_time(self.frames);
        } else if !self.light_paused {
            self.time += dt;
        }
        let head_drag = self.input.take_head_drag();
        if let Some(sim) = gpu.renderer.simulation() {
            sim_controls::drag_head(sim, head_drag);
            let script = self.args.frames.map(|_| self.args.script_time(self.frames));
            self.sim_time = sim_controls::advance(sim, script, self.sim_time, dt);
        }
        let storming = self.storm.as_ref().is_some_and(|s| !s.done());
        if let Some(storm) = &mut self.storm {
            let e = gpu.swapchain.extent();
            match storm.next_step((e.width, e.height)) {
                StormStep::Resize(w, h) => {
                    if let Some(size) = self.window.request_inner_size(PhysicalSize::new(w, h)) {
                        gpu.swapchain.resize(size.width, size.height);
                    }
                }
                // X servers without a window manager ignore minimizing; a zero-size surface is
                // what a minimized window gives the swapchain, so the storm says so itself.
                StormStep::Minimize => {
                    self.window.set_minimized(true);
                    gpu.swapchain.resize(0, 0);
                }
                StormStep::Restore => {
                    self.window.set_minimized(false);
                    let size = self.window.inner_size();
                    gpu.swapchain.resize(size.width, size.height);
                }
                StormStep::Wait | StormStep::Done => {}
            }
        }
        if let Some(r) = self
            .args
            .script_resize
            .filter(|r| r.at_frame == self.frames && !self.resize_requested)
        {
            self.resize_requested = true;
            if let Some(size) = self
                .window
                .request_inner_size(PhysicalSize::new(r.width, r.height))
            {
                gpu.swapchain.resize(size.width, size.height); // applied at once: no Resized event
            }
        }
        let last_scripted = !storming && self.args.frames.is_some_and(|n| self.frames + 1 >= n);
        let capture = if last_scripted {
            self.args.screenshot.clone()
        } else {
            self.screenshot.take()
        };
        let modes_line = modes::describe(&self.settings);
        let extent = gpu.swapchain.extent();
        let present_mode = gpu.swapchain.present_mode().to_string();
        let hair_line = format!(
            "{} strands drawn; groom {}",
            gpu.renderer.strands_drawn(),
            self.scene.describe()
        );
        let panels = if self.overlay_on {
            self.hud.panels(&Status {
                hair: &hair_line,
                modes: &modes_line,
                width: extent.width,
                height: extent.height,
                present_mode: &present_mode,
                time: self.time,
                light_paused: self.light_paused,
                speed: self.camera.speed(),
                budget: budget_line.as_deref(),
            })
        } else {
            Vec::new()
        };

        let Gpu {
            renderer,
            overlay,
            targets,
            swapchain,
        } = gpu;
        let (ctx, scene, formats, light, time) =
            (&self.ctx, &self.scene, self.formats, self.light, self.time);
        let (camera, settings) = (&mut self.camera, &mut self.settings);
        let mut cheaper = self.budget.as_mut().filter(|b| b.cheaper());
        let mut started = None;
        let outcome = swapchain.frame(
            ctx,
            capture.is_some(),
            |cmd, image| -> Result<(), ViewerError> {
                // The previous frame has completed: from here to the next frame's start is
                // this frame's cost, as the budget measures it.
                started = Some(Instant::now());
                let e = image.extent;
                if targets.output().extent() != e {
                    // The previous frame has completed (see `Swapchain::frame`): the old targets
                    // may go. The framed camera follows the new aspect ratio.
                    *targets = RenderTargets::new(ctx, e.width, e.height, formats)?;
                    // The k-buffer's lists grow with the window.
                    renderer.fit(ctx, e.width, e.height)?;
                    (settings.width, settings.height) = (e.width, e.height);
                    camera.set_home(default_frame_state(scene, settings).camera);
                }
                let state = FrameState {
                    camera: camera.camera(),
                    light,
                    time,
                    width: e.width,
                    height: e.height,
                    matrices: None,
                };
                match &mut cheaper {
                    Some(rungs) => rungs.record(ctx, cmd, &state, renderer, targets.output())?,
                    None => {
                        renderer.update(&state)?;
                        renderer.render_frame(cmd, targets, &state);
                    }
                }
                if !panels.is_empty() {
                    overlay.set_panels(&panels)?;
                    overlay.record(cmd, targets.output());
                }
                cmd.blit_to_swapchain(targets.output(), ImageUse::ColorAttachment, image);
                Ok(())
            },
        )?;
        let captured = match outcome {
            FrameOutcome::Skipped => {
                if let Some(b) = &mut self.budget {
                    b.skipped();
                }
                if !last_scripted {
                    self.screenshot = self.screenshot.take().or(capture);
                }
                if swapchain.extent().width == 0 {
                    std::thread::sleep(Duration::from_millis(20)); // minimized: do not spin
                }
                return Ok(true);
            }
            FrameOutcome::Presented { captured } => captured,
        };
        if let Some(t) = self.last_present {
            self.hud.timer.push((now - t).as_secs_f32());
        }
        if let (Some(b), Some(started)) = (&mut self.budget, started) {
            b.presented(started, scripted && !storming);
        }
        self.last_present = Some(now);
        if !storming {
            self.frames += 1;
        }
        if let Some(path) = capture {
            // Without TRANSFER_SRC swapchain images, read the blit's source instead (the same
            // pixels); the blit left it in TransferSrc use.
            let image = match captured {
                Some(i) => i,
                None => ctx.read_rgba8(targets.output(), ImageUse::TransferSrc)?,
            };
            image.save(&path).map_err(|e| {
                ViewerError::Other(format!(
                    "{}: writing the screenshot failed: {e}",
                    path.display()
                ))
            })?;
            self.hud.message(format!("saved {}", path.display()));
            self.saved = Some(path);
        }
        if self
            .last_title
            .map_or(true, |t| t.elapsed() >= TITLE_PERIOD)
        {
            self.window.set_title(&self.hud.title(&modes_line));
            self.last_title = Some(now);
        }
        match self.args.frames {
            Some(n) if self.frames >= n => {
                if let Some(r) = self.args.script_resize {
                    let e = swapchain.extent();
                    if (e.width, e.height) != (r.width, r.height) {
                        return Err(ViewerError::Other(format!(
                            "the scripted resize to {}x{} did not happen by frame {n} (the window is {}x{})",
                            r.width, r.height, e.width, e.height
                        )));
                    }
                }
                Ok(false)
            }
            _ => Ok(true),
        }
    }

    /// Destroys every GPU object (device idle first), then counts the validation messages
    /// of the whole run; the context and window go when `self` drops.
    pub fn finish(mut self) -> Summary {
        let _ = self.ctx.wait_idle();
        let extent = self
            .gpu
            .as_ref()
            .map(|g| g.swapchain.extent())
            .unwrap_or_default();
        let present_mode = self
            .gpu
            .as_ref()
            .map(|g| g.swapchain.present_mode().to_string())
            .unwrap_or_default();
        let swapchains = self.gpu.as_ref().map_or(0, |g| g.swapchain.created());
        let budget = self.budget.as_mut().map(Rungs::finish);
        self.gpu = None;
        Summary {
            swapchains,
            frames: self.frames,
            width: extent.width,
            height: extent.height,
            modes: modes::describe(&self.settings),
            present_mode,
            device: self.ctx.info().name.clone(),
            mean_ms: self.hud.timer.ms(),
            screenshot: self.saved.take(),
            validation: self.ctx.validation().count(),
            storm: self
                .storm
                .as_ref()
                .map(|s| (s.resizes, s.reached, s.minimizes)),
            budget,
        }
    }
}

impl Drop for Session {
    fn drop(&mut self) {
        // The GPU objects drop after this body; none may still be in use by the device.
        let _ = self.ctx.wait_idle();
    }
}
