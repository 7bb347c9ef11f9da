//! The windowed viewer (`vkhair view`): a winit 0.30 application that renders the offscreen
//! frame of [`crate::render`] every frame, blits it to a swapchain image and presents it.
//!
//! Controls are in `keys::BINDINGS` (F1 shows them). `--frames N` makes a scripted run with
//! a fixed time step, so its last frame can be compared with `vkhair render`.

pub mod bench_window;
#[doc(hidden)]
pub mod budget;
mod cli;
mod fly_camera;
mod hud;
mod input;
mod keys;
mod modes;
mod rungs;
mod session;
mod sim_controls;
mod storm;

pub use cli::{ScriptResize, ViewArgs, SCRIPT_TIME_STEP};

use crate::gpu::GpuError;
use crate::render::RenderError;
use crate::scene::SceneError;
use session::{Flow, Session};
use std::fmt;
use std::path::PathBuf;
use winit::application::ApplicationHandler;
use winit::event::{ElementState, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::keyboard::{ModifiersState, PhysicalKey};
use winit::window::WindowId;

/// Pixels of touchpad scrolling that count as one wheel notch.
const PIXELS_PER_NOTCH: f64 = 40.0;

/// Why the viewer stopped.
#[derive(Debug, thiserror::Error)]
pub enum ViewerError {
    /// No window can be opened here; `vkhair` with no arguments then renders a PNG instead.
    #[error("{0}")]
    NoDisplay(String),
    /// A Vulkan call, a resource or a device feature.
    #[error(transparent)]
    Gpu(#[from] GpuError),
    /// Building or drawing a frame.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// Loading the scene's files.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The run had validation messages.
    #[error("{0} validation message(s) (see the log above)")]
    Validation(usize),
    /// Anything else (the window system's errors).
    #[error("{0}")]
    Other(String),
}

/// A one-line `NoDisplay` error: why, and what to run instead.
fn no_display(why: &str) -> ViewerError {
    let why = why.split_whitespace().collect::<Vec<_>>().join(" ");
    ViewerError::NoDisplay(format!(
        "{why}; to render without a window use `vkhair render` (writes a PNG)"
    ))
}

/// Whether a display server is named in the environment (X11 `DISPLAY` or `WAYLAND_DISPLAY`).
pub fn display_available() -> bool {
    ["DISPLAY", "WAYLAND_DISPLAY"]
        .iter()
        .any(|v| std::env::var_os(v).is_some_and(|s| !s.is_empty()))
}

/// What a finished run did.
#[derive(Debug, Clone)]
pub struct Summary {
    /// Frames presented.
    pub frames: u32,
    /// Final swapchain size, pixels.
    pub width: u32,
    /// (see `width`)
    pub height: u32,
    /// The settings shown at the end (technique, shading, shadows, ...).
    pub modes: String,
    /// The present mode the swapchain got.
    pub present_mode: String,
    /// The device's name.
    pub device: String,
    /// Smoothed frame time at the end, milliseconds.
    pub mean_ms: f32,
    /// The screenshot written, if any.
    pub screenshot: Option<PathBuf>,
    /// Validation messages of the run (before the device was destroyed).
    pub validation: usize,
    /// `--script-storm`: (resizes, of them reached, minimize/restore cycles) done.
    pub storm: Option<(u32, u32, u32)>,
    /// Swapchains created during the run, the first included.
    pub swapchains: u32,
    /// `--budget-ms` (none when off) and the rung of each scripted frame (0: full quality).
    pub budget: Option<(f32, Vec<usize>)>,
}

impl fmt::Display for Summary {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(
            f,
            "{} frames at {}x{} ({}, {}) on {}, {:.1} ms/frame",
            self.frames,
            self.width,
            self.height,
            self.modes,
            self.present_mode,
            self.device,
            self.mean_ms
        )?;
        if let Some(p) = &self.screenshot {
            write!(f, "; screenshot {}", p.display())?;
        }
        if let Some((resizes, reached, minimizes)) = self.storm {
            write!(
                f,
                "; storm: {resizes} resizes ({reached} reached), {minimizes} minimize/restore \
                 cycles, {} swapchains",
                self.swapchains
            )?;
        }
        if let Some((ms, rungs)) = self.budget.as_ref().filter(|b| !b.1.is_empty()) {
            let rungs: Vec<String> = rungs.iter().map(|r| r.to_string()).collect();
            write!(f, "; budget {ms} ms, rung per frame: {}", rungs.join(" "))?;
        }
        Ok(())
    }
}

/// Opens the window and runs until it is closed (or `--frames` are done). Fails with
/// `NoDisplay` when there is no display to open a window on, and with `Validation` when the
/// validation layer reported anything.
pub fn run(args: &ViewArgs) -> Result<Summary, ViewerError> {
    args.validate().map_err(ViewerError::Other)?;
    args.settings().validate()?;
    if !display_available() {
        return Err(no_display(
            "no display: neither DISPLAY nor WAYLAND_DISPLAY is set",
        ));
    }
    // Before loading the scene, so a missing display costs nothing.
    let event_loop =
        EventLoop::new().map_err(|e| no_display(&format!("cannot connect to the display: {e}")))?;
    let scene = args.scene.load()?;
    let mut app = App {
        args,
        scene: Some(scene),
        session: None,
        error: None,
        modifiers: ModifiersState::empty(),
    };
    let result = event_loop.run_app(&mut app);
    let summary = app.session.take().map(Session::finish);
    if let Some(e) = app.error.take() {
        return Err(e);
    }
    result.map_err(|e| ViewerError::Other(format!("the window's event loop failed: {e}")))?;
    let summary = summary.ok_or_else(|| ViewerError::Other("the window never opened".into()))?;
    if summary.validation > 0 {
        return Err(ViewerError::Validation(summary.validation));
    }
    Ok(summary)
}

struct App<'a> {
    args: &'a ViewArgs,
    /// Moved into the session when the window opens.
    scene: Option<crate::scene::Scene>,
    session: Option<Session>,
    /// The first error; the loop exits on it.
    error: Option<ViewerError>,
    modifiers: ModifiersState,
}

impl App<'_> {
    fn fail(&mut self, event_loop: &ActiveEventLoop, e: ViewerError) {
        log::debug!("viewer stops: {e}");
        self.error.get_or_insert(e);
        event_loop.exit();
    }
}

impl ApplicationHandler for App<'_> {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        // Desktop platforms resume once; a second resume keeps the open window.
        let Some(scene) = self.scene.take() else {
            return;
        };
        match Session::new(event_loop, self.args, scene) {
            Ok(s) => {
                s.window.request_redraw();
                self.session = Some(s);
            }
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        if let WindowEvent::ModifiersChanged(m) = &event {
            self.modifiers = m.state();
            if let Some(s) = self.session.as_mut() {
                s.input.ctrl = self.modifiers.control_key();
            }
        }
        let shift = self.modifiers.shift_key();
        let Some(s) = self.session.as_mut() else {
            return;
        };
        let mut failed = None;
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => s.resized(size.width, size.height),
            WindowEvent::Focused(false) => s.input.clear(),
            WindowEvent::KeyboardInput { event, .. } => {
                let PhysicalKey::Code(code) = event.physical_key else {
                    return;
                };
                let Some(action) = keys::action_for(code) else {
                    return;
                };
                let pressed = event.state == ElementState::Pressed;
                if action.is_held() {
                    s.input.key(action, pressed);
                } else if pressed && !event.repeat && s.trigger(action, shift) == Flow::Exit {
                    event_loop.exit();
                }
            }
            WindowEvent::MouseInput { state, .. } => {
                s.input.mouse_button(state == ElementState::Pressed)
            }
            WindowEvent::CursorMoved { position, .. } => {
                s.input.cursor_moved(position.x, position.y)
            }
            WindowEvent::MouseWheel { delta, .. } => s.input.scrolled(match delta {
                MouseScrollDelta::LineDelta(_, y) => y,
                MouseScrollDelta::PixelDelta(p) => (p.y / PIXELS_PER_NOTCH) as f32,
            }),
            WindowEvent::RedrawRequested => match s.redraw() {
                Ok(true) => {}
                Ok(false) => event_loop.exit(),
                Err(e) => failed = Some(e),
            },
            _ => {}
        }
        if let Some(e) = failed {
            self.fail(event_loop, e);
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        // Render continuously; presentation (fifo) or the renderer's cost paces the loop.
        if let Some(s) = &self.session {
            if !event_loop.exiting() {
                s.window.request_redraw();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_display_errors_are_one_line_and_point_to_render() {
        let ViewerError::NoDisplay(m) = no_display("cannot connect:\n  X11 said no") else {
            unreachable!()
        };
        assert_eq!(m.lines().count(), 1);
        assert!(
            m.contains("cannot connect: X11 said no") && m.contains("vkhair render"),
            "{m}"
        );
    }

    #[test]
    fn the_summary_names_frames_size_and_screenshot() {
        let s = Summary {
            frames: 30,
            width: 320,
            height: 200,
            modes: "brute  4x MSAA".into(),
            present_mode: "fifo".into(),
            device: "llvmpipe".into(),
            mean_ms: 4.3,
            screenshot: Some(PathBuf::from("shot.png")),
            validation: 0,
            storm: None,
            swapchains: 2,
            budget: None,
        };
        assert_eq!(s.to_string(), "30 frames at 320x200 (brute  4x MSAA, fifo) on llvmpipe, 4.3 ms/frame; screenshot shot.png");
        let storm = Summary {
            storm: Some((100, 99, 100)),
            screenshot: None,
            ..s
        };
        assert!(
            storm.to_string().ends_with(
                "; storm: 100 resizes (99 reached), 100 minimize/restore cycles, 2 swapchains"
            ),
            "{storm}"
        );
    }
}
