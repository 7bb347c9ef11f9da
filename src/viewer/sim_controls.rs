//! The viewer's controls of the guide simulation: Ctrl+drag turns the head, G toggles the
//! wind, B resets; and the simulation clock of interactive and scripted runs.

use super::keys::Action;
use crate::hair::sim::{motion::horizontal_axis, HeadPose, STEP_HZ};
use crate::render::simulation::{compose, Simulation};
use glam::{Quat, Vec3};

/// The most 60 Hz simulation steps one interactive frame runs.
const MAX_SIM_STEPS: u32 = 4;
/// Radians the head turns per pixel of Ctrl-drag.
const HEAD_DRAG_RADIANS: f32 = 0.005;

/// Turns the simulated head by a Ctrl-drag: right/left about the up axis, up/down about the
/// horizontal axis, around the collision shape's centre.
pub(super) fn drag_head(sim: &Simulation, (dx, dy): (f32, f32)) {
    if dx == 0.0 && dy == 0.0 {
        return;
    }
    let s = &sim.setup;
    let turn = Quat::from_axis_angle(s.up, dx * HEAD_DRAG_RADIANS)
        * Quat::from_axis_angle(horizontal_axis(s.up), dy * HEAD_DRAG_RADIANS);
    let delta = HeadPose::about(s.pivot, turn, Vec3::ZERO);
    sim.set_user_pose(compose(&delta, &sim.user_pose()));
}

/// Queues this frame's steps and returns the new clock. Scripted runs (`script`: the frame's
/// scene time) run every step up to `round(60 t)`, as `vkhair render --time t` does; an
/// interactive frame runs at most [`MAX_SIM_STEPS`], and a slow frame slows the hair down
/// (the clock waits for it) rather than piling up steps.
pub(super) fn advance(sim: &Simulation, script: Option<f32>, clock: f32, dt: f32) -> f32 {
    match script {
        Some(t) => {
            sim.advance_to(t, None);
            t
        }
        None => {
            let clock = clock + dt;
            sim.advance_to(clock, Some(MAX_SIM_STEPS));
            clock.min((sim.steps() as f32 + 0.5) / STEP_HZ)
        }
    }
}

/// The wind and reset keys; the message the overlay shows.
pub(super) fn key(sim: Option<&Simulation>, action: Action) -> String {
    match (sim, action) {
        (None, _) => "no simulation: start with --simulate or --motion".into(),
        (Some(sim), Action::Wind) => {
            let wind = if sim.settings().wind > 0.0 { 0.0 } else { 1.0 };
            sim.set_wind(wind);
            format!("wind {}", if wind > 0.0 { "on" } else { "off" })
        }
        (Some(sim), _) => {
            sim.reset();
            sim.set_user_pose(HeadPose::IDENTITY);
            "simulation reset".into()
        }
    }
}
