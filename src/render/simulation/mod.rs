//! The simulation clock of a renderer: which 60 Hz steps a frame runs, the head's pose at
//! each (scripted motion, then the viewer's drag on top), and resets. Frame time `t` shows
//! step `round(t · 60)`, whatever the frame rate: a frame that falls behind runs several steps,
//! and the viewer caps them (the hair then runs slower than the clock, never unstably).

#[doc(hidden)]
pub mod pass;

use crate::gpu::{Cmd, Context};
use crate::hair::follow::GuideSet;
use crate::hair::sim::{CollisionShape, HeadPose, SimParams, SimSettings, MAX_SPHERES, STEP_HZ};
use crate::render::error::Result;
use crate::render::settings::RenderSettings;
use crate::render::simulation::pass::{SimPass, SimPassOptions, StepPush};
use crate::scene::Scene;
use glam::Vec3;
use std::cell::{Cell, RefCell};

/// The collision margin: pushed-out guide vertices sit this fraction of the groom's size above
/// the head's spheres, so follow strands between guides clear the scalp.
pub const MARGIN_OF_GROOM: f32 = 0.005;

/// Scene data the simulation derives its parameters from.
#[derive(Debug, Clone)]
pub struct SimSetup {
    /// The TressFX model's parameters, derived from the scene.
    pub params: SimParams,
    /// What the guides collide with.
    pub shape: CollisionShape,
    /// The pivot of scripted motions.
    pub pivot: Vec3,
    /// The scene's up axis (the importers turn every groom y-up).
    pub up: Vec3,
    /// The scene's bounding-box diagonal.
    pub scene_size: f32,
    /// The wind at strength 1 ([`SimParams::breeze`]).
    pub breeze: Vec3,
}

impl SimSetup {
    /// Parameters from the groom's size; the collision shape a TressFX project gives, else
    /// one fitted to the head mesh (or to the guide roots without one). A project's local
    /// shape iterations apply unless `settings` set them.
    pub fn new(scene: &Scene, guides: &GuideSet, settings: &SimSettings) -> SimSetup {
        let up = Vec3::Y;
        let groom_size = scene
            .groom
            .bounds()
            .map(|(lo, hi)| lo.distance(hi))
            .unwrap_or(1.0);
        let margin = MARGIN_OF_GROOM * groom_size;
        let roots: Vec<Vec3> = (0..guides.guide_count()).map(|g| guides.root(g)).collect();
        let project = scene.tressfx.as_ref();
        let spheres = project.map_or(&[][..], |t| &t.collision_spheres[..]);
        let given = (!spheres.is_empty()).then(|| CollisionShape {
            spheres: spheres.iter().take(MAX_SPHERES).copied().collect(),
            margin,
        });
        // Roots sit on the scalp, outside the collision shape: spheres that swallow the roots
        // were made for another mesh or scale, and would blow the hair off the head.
        let given = given.filter(|shape| {
            let inside = roots
                .iter()
                .filter(|r| {
                    shape
                        .spheres
                        .iter()
                        .any(|c| r.distance(c.truncate()) < c.w - margin)
                })
                .count();
            let fits = inside * 20 <= roots.len();
            if !fits {
                log::warn!(
                    "the TressFX project's collision spheres hold {} of {} guide roots inside \
                     them (made for another mesh or scale): colliding with a shape fitted to the \
                     head instead",
                    inside,
                    roots.len()
                );
            }
            fits
        });
        let shape = given
            .or_else(|| {
                let head = scene.head.as_ref();
                head.and_then(|m| CollisionShape::fit_mesh(m, margin))
            })
            .or_else(|| CollisionShape::fit_roots(&roots, margin))
            .unwrap_or_default();
        let (lo, hi) = scene.bounds();
        SimSetup {
            params: SimSettings {
                local_iterations: settings
                    .local_iterations
                    .or(project.and_then(|t| t.local_iterations)),
                ..*settings
            }
            .params(groom_size, up),
            pivot: shape.centre().unwrap_or((lo + hi) * 0.5),
            shape,
            up,
            scene_size: lo.distance(hi),
            breeze: SimParams::breeze(groom_size, up, Vec3::X),
        }
    }
}

/// A renderer's simulation: the GPU pass and its clock.
pub struct Simulation {
    /// The GPU step and the guides' state.
    pub pass: SimPass,
    /// What the parameters were derived from.
    pub setup: SimSetup,
    settings: Cell<SimSettings>,
    /// Steps run so far.
    done: Cell<u64>,
    /// The viewer's drag, applied on top of the scripted motion.
    user: Cell<HeadPose>,
    /// The user pose the last step ended in.
    user_last: Cell<HeadPose>,
    pending: RefCell<Vec<StepPush>>,
    reset: Cell<bool>,
}

impl Simulation {
    /// The guide simulation `settings` ask for, when the technique draws follow strands (the
    /// others draw the rest pose).
    pub(crate) fn for_settings(
        ctx: &Context,
        scene: &Scene,
        guides: Option<&GuideSet>,
        settings: &RenderSettings,
    ) -> Result<Option<Simulation>> {
        match (&settings.sim, guides) {
            (Some(s), Some(g)) if settings.technique.draws_follow_strands() => {
                Ok(Some(Simulation::new(ctx, scene, g, s)?))
            }
            (Some(_), _) => {
                log::warn!(
                    "the {} technique draws the hair in its rest pose: only the techniques that \
                     draw follow strands (tess, tess-lines, lines, ribbons, raster) simulate",
                    settings.technique
                );
                Ok(None)
            }
            (None, _) => Ok(None),
        }
    }

    /// The simulation of `guides` in `scene` as `settings` asks, at rest.
    pub fn new(
        ctx: &Context,
        scene: &Scene,
        guides: &GuideSet,
        settings: &SimSettings,
    ) -> Result<Simulation> {
        let setup = SimSetup::new(scene, guides, settings);
        let pass = SimPass::new(
            ctx,
            guides,
            &setup.params,
            &setup.shape,
            SimPassOptions::default(),
        )?;
        Ok(Simulation {
            pass,
            setup,
            settings: Cell::new(*settings),
            done: Cell::new(0),
            user: Cell::new(HeadPose::IDENTITY),
            user_last: Cell::new(HeadPose::IDENTITY),
            pending: RefCell::new(Vec::new()),
            reset: Cell::new(false),
        })
    }

    /// The head's pose after `step` steps with the viewer's pose `user`.
    fn pose_at(&self, step: u64, user: &HeadPose) -> HeadPose {
        let s = &self.setup;
        let scripted = self
            .settings
            .get()
            .motion
            .pose(step as f32 / STEP_HZ, s.pivot, s.up);
        compose(user, &scripted)
    }

    /// The head's pose now (the head mesh's model matrix).
    pub fn pose(&self) -> HeadPose {
        self.pose_at(self.done.get(), &self.user_last.get())
    }

    /// Queues the steps up to `time` seconds (step `round(time · 60)`), at most `max_steps`
    /// of them; a time before the last step starts over from rest.
    pub fn advance_to(&self, time: f32, max_steps: Option<u32>) {
        let target = (time.max(0.0) * STEP_HZ).round() as u64;
        if target < self.done.get() || self.reset.get() {
            self.reset.set(true);
            self.done.set(0);
            self.pending.borrow_mut().clear();
            self.user_last.set(self.user.get());
        }
        let mut count = target - self.done.get();
        if let Some(m) = max_steps {
            count = count.min(m as u64);
        }
        let (from_user, to_user) = (self.user_last.get(), self.user.get());
        let wind = self.setup.breeze * self.settings.get().wind;
        let mut pending = self.pending.borrow_mut();
        let start = self.done.get();
        for k in 0..count {
            let step = start + k;
            // The drag moves the head smoothly across this frame's steps.
            let f0 = k as f32 / count as f32;
            let f1 = (k + 1) as f32 / count as f32;
            let from = self.pose_at(step, &from_user.lerp(&to_user, f0));
            let to = self.pose_at(step + 1, &from_user.lerp(&to_user, f1));
            pending.push(StepPush::new(step, &from, &to, wind));
        }
        if count > 0 {
            self.user_last.set(to_user);
        }
        self.done.set(start + count);
    }

    /// Queues the next `count` steps (one per frame: a benchmark's 60 Hz frames).
    pub fn advance_steps(&self, count: u32) {
        self.advance_to((self.done.get() + count as u64) as f32 / STEP_HZ, None);
    }

    /// Records the queued steps (and a reset first if one is due).
    pub fn record(&self, cmd: &Cmd) {
        if self.reset.replace(false) {
            self.pass.record_reset(cmd);
        }
        self.pass.record(cmd, &self.pending.borrow());
        self.pending.borrow_mut().clear();
    }

    /// Starts over from rest at the next [`Simulation::advance_to`] (the viewer's reset key).
    pub fn reset(&self) {
        self.reset.set(true);
    }

    /// Steps run so far (the simulation's clock, in 60 Hz steps).
    pub fn steps(&self) -> u64 {
        self.done.get()
    }

    /// The viewer's head pose, on top of the scripted motion.
    pub fn set_user_pose(&self, pose: HeadPose) {
        self.user.set(pose);
    }

    /// The pose the application (the viewer's drag) gives the head, on top of the motion.
    pub fn user_pose(&self) -> HeadPose {
        self.user.get()
    }

    /// The simulation's settings (wind as last set).
    pub fn settings(&self) -> SimSettings {
        self.settings.get()
    }

    /// Wind on or off; wind strength changes take effect at the next step (pushed per step).
    pub fn set_wind(&self, wind: f32) {
        let mut s = self.settings.get();
        s.wind = wind;
        self.settings.set(s);
    }
}

/// `a ∘ b`: first `b`, then `a`.
pub fn compose(a: &HeadPose, b: &HeadPose) -> HeadPose {
    HeadPose {
        rotation: (a.rotation * b.rotation).normalize(),
        translation: a.apply(b.translation),
    }
}
