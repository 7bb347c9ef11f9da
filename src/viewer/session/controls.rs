//! The session's controls: mode keys (which rebuild the renderer) and the frame-time budget's
//! rung for the next frame (which may build one).

use super::{Flow, Session};
use crate::gpu::Context;
use crate::hair::follow::GuideSet;
use crate::render::{RenderSettings, RenderTargets, Renderer, TargetFormats};
use crate::scene::Scene;
use crate::viewer::hud;
use crate::viewer::keys::Action;
use crate::viewer::modes::{self, Change};
use crate::viewer::sim_controls;
use crate::viewer::ViewerError;
use std::path::PathBuf;
use std::time::Instant;

/// `s` with the sample count it is drawn with (a coverage transparency mode draws one), so the
/// budget's ladder starts from what the still frame really is.
pub(super) fn as_drawn(s: &RenderSettings, info: &crate::gpu::DeviceInfo) -> RenderSettings {
    RenderSettings {
        samples: s.effective_samples(info),
        ..s.clone()
    }
}

pub(super) fn build_renderer(
    ctx: &Context,
    formats: TargetFormats,
    scene: &Scene,
    guides: &mut Option<(crate::scene::GuideSource, GuideSet)>,
    settings: &RenderSettings,
) -> Result<Renderer, ViewerError> {
    if settings.technique.uses_guides() && guides.as_ref().map(|g| &g.0) != Some(&settings.guides) {
        *guides = Some((
            settings.guides.clone(),
            scene
                .guides_from(&settings.guides)
                .map_err(crate::render::RenderError::from)?,
        ));
    }
    let g = guides
        .as_ref()
        .filter(|_| settings.technique.uses_guides())
        .map(|g| &g.1);
    Ok(Renderer::new(ctx, formats, scene, g, settings)?)
}

impl Session {
    /// A non-movement key was pressed; `shift` reverses mode cycling.
    pub fn trigger(&mut self, action: Action, shift: bool) -> Flow {
        match action {
            Action::Quit => return Flow::Exit,
            Action::ResetCamera => {
                self.camera.reset();
                self.hud.message("camera reset");
            }
            Action::PauseLight => {
                self.light_paused = !self.light_paused;
                self.hud.message(if self.light_paused {
                    "light paused"
                } else {
                    "light orbiting"
                });
            }
            Action::Wind | Action::ResetSimulation => {
                let sim = self.gpu.as_ref().and_then(|g| g.renderer.simulation());
                if action == Action::ResetSimulation && sim.is_some() {
                    self.sim_time = 0.0;
                }
                self.hud.message(sim_controls::key(sim, action));
            }
            Action::Help => self.hud.show_help = !self.hud.show_help,
            Action::Overlay => self.overlay_on = !self.overlay_on,
            Action::Screenshot => self.screenshot = Some(PathBuf::from(hud::screenshot_name())),
            _ => self.switch_mode(action, shift),
        }
        Flow::Continue
    }

    /// Applies a mode key and rebuilds the renderer; on failure keeps the old one.
    fn switch_mode(&mut self, action: Action, shift: bool) {
        let mut next = self.settings.clone();
        let message = match modes::apply(action, &mut next, shift) {
            Change::Unavailable(m) if m.is_empty() => return,
            Change::Unavailable(m) => m,
            Change::Applied(m) => {
                let Some(gpu) = &mut self.gpu else { return };
                let started = Instant::now();
                // The renderer being replaced may still be in use by the last frame.
                if let Err(e) = self.ctx.wait_idle() {
                    self.hud.message(format!("{m}: {e}"));
                    return;
                }
                // A transparency mode has its own targets (OIT images, sample count).
                let formats = next.target_formats(self.ctx.info());
                let targets = if formats == self.formats {
                    Ok(None)
                } else {
                    let e = gpu.targets.output().extent();
                    RenderTargets::new(&self.ctx, e.width, e.height, formats).map(Some)
                };
                let built = targets.map_err(Into::into).and_then(|t| {
                    build_renderer(&self.ctx, formats, &self.scene, &mut self.guides, &next)
                        .map(|r| (r, t))
                });
                match built {
                    Ok((r, t)) => {
                        gpu.renderer = r;
                        if let Some(t) = t {
                            gpu.targets = t;
                        }
                        self.formats = formats;
                        if let Some(b) = &mut self.budget {
                            // The cheaper rungs were made from the old settings.
                            let simulating = gpu.renderer.simulation().is_some();
                            b.reset(&as_drawn(&next, self.ctx.info()), simulating);
                        }
                        self.settings = next;
                        self.sim_time = 0.0;
                        format!(
                            "{m} ({:.0} ms to rebuild)",
                            started.elapsed().as_secs_f64() * 1e3
                        )
                    }
                    Err(e) => format!("{m}: failed, keeping {}: {e}", self.settings.technique),
                }
            }
        };
        self.hud.message(message);
    }

    /// Picks the budget's rung for this frame, building it if needed. A rung that fails to
    /// build turns the budget off: full quality from then on, and a message says why.
    pub(super) fn begin_budget(&mut self, moved: bool, scripted: Option<bool>) {
        let (Some(b), Some(gpu)) = (&mut self.budget, &self.gpu) else {
            return;
        };
        let (ctx, scene, guides) = (&self.ctx, &self.scene, &mut self.guides);
        let strands = scene.groom.strand_count() as u32;
        let begun = b.begin(
            ctx,
            moved,
            scripted,
            &as_drawn(&self.settings, ctx.info()),
            *gpu.renderer.formats(),
            strands,
            |s, formats| build_renderer(ctx, formats, scene, guides, s),
        );
        if let Err(e) = begun {
            self.hud
                .message(format!("budget off: a cheaper frame failed to build: {e}"));
            self.budget = None;
        }
    }
}
