//! Guide-strand simulation, the TressFX model (Han & Harada 2012): Verlet integration with
//! damping, gravity and wind; global shape constraints (every vertex pulled toward its rest
//! position carried by the head); local shape constraints (each edge pulled toward its rest
//! direction in the frame carried along the strand from the root: bending and twisting); edge
//! length constraints (inextensible hair); collision with the head's spheres. A fixed 60 Hz
//! step of [`SimParams::substeps`] substeps, so the result of frame `n` does not depend on the
//! frame rate.
//!
//! This is the CPU reference of `glsl/simulation/step.comp`: the same data layout ([`SimState`]'s
//! vectors are the GPU buffers), the same operations in the same order, one strand at a time.

pub mod collision;
pub mod motion;
mod strand;

pub use collision::{CollisionShape, MAX_SPHERES};
pub use motion::{HeadPose, Motion};

use super::follow::GuideSet;
use glam::{Vec3, Vec4};

/// The simulation's fixed step: 60 Hz.
pub const STEP_HZ: f32 = 60.0;

/// The latest scene time a simulated frame may show, seconds: a frame at time T runs
/// round(60 T) steps from rest, and each step is a GPU dispatch, so the time bounds the work
/// and the memory of one frame.
pub const MAX_SIM_SECONDS: f32 = 600.0;

/// A human head of hair spans about this much (bounding-box diagonal, metres; README's "~40 cm
/// groom"): how metres are found in a groom of unknown units.
pub const HUMAN_GROOM_DIAGONAL_M: f32 = 0.4;

/// Simulation parameters. Forces are accelerations in scene units per s²; stiffnesses are
/// the fraction of the error corrected per substep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimParams {
    /// Substeps per 60 Hz step.
    pub substeps: u32,
    /// Fraction of the velocity lost per substep.
    pub damping: f32,
    /// Global shape stiffness: pull toward the rest position carried by the head.
    pub global_stiffness: f32,
    /// Local shape stiffness: pull of each edge toward its rest direction in the local frame.
    pub local_stiffness: f32,
    /// Passes of the local shape constraints per substep.
    pub local_iterations: u32,
    /// Passes of the edge length constraints per substep (Gauss-Seidel from the root).
    pub length_iterations: u32,
    /// Vertices from the root that are attached to the head (moved, not simulated).
    pub pinned: u32,
    /// Scene units per s² (down the scene's up axis).
    pub gravity: Vec3,
    /// Wind acceleration at full strength, scene units per s² (0: no wind).
    pub wind: Vec3,
}

impl SimParams {
    /// Parameters for a groom of bounding-box diagonal `groom_size` (scene units) in a scene
    /// whose up axis is `up`: gravity is 9.81 m/s² with metres taken from the groom's size
    /// (see [`HUMAN_GROOM_DIAGONAL_M`]), so any unit (cm, m, TressFX's) falls alike.
    pub fn for_groom(groom_size: f32, up: Vec3) -> SimParams {
        let metre = groom_size.max(1e-6) / HUMAN_GROOM_DIAGONAL_M;
        let up = up.normalize_or(Vec3::Y);
        SimParams {
            substeps: 2,
            damping: 0.08,
            global_stiffness: 0.2,
            local_stiffness: 0.8,
            local_iterations: 2,
            length_iterations: 3,
            pinned: 2,
            gravity: -9.81 * metre * up,
            wind: Vec3::ZERO,
        }
    }

    /// The default wind of the viewer's wind key: 4 m/s² (a breeze on hair) across the up axis
    /// along `direction`.
    pub fn breeze(groom_size: f32, up: Vec3, direction: Vec3) -> Vec3 {
        let metre = groom_size.max(1e-6) / HUMAN_GROOM_DIAGONAL_M;
        let d = direction - up * up.dot(direction);
        d.normalize_or(motion::horizontal_axis(up)) * 4.0 * metre
    }

    /// Seconds per substep.
    pub fn substep_seconds(&self) -> f32 {
        1.0 / (STEP_HZ * self.substeps.max(1) as f32)
    }
}

/// The state of every guide strand, laid out as the GPU buffers (`render::sim_pass`).
#[derive(Debug, Clone, PartialEq)]
pub struct SimState {
    /// Number of guide strands.
    pub guides: usize,
    /// Points per guide (the same for all), `n`: guide `g` owns entries `g * n..(g + 1) * n`.
    pub points_per_guide: usize,
    /// Current positions; w: fiber diameter (constant, carried to the control points).
    pub positions: Vec<Vec4>,
    /// Positions one substep ago (Verlet); w unused.
    pub previous: Vec<Vec4>,
    /// Rest positions in the head's rest frame; w: rest length of the edge to the next vertex
    /// (0 at the tip).
    pub rest: Vec<Vec4>,
    /// Steps taken.
    pub steps: u64,
}

impl SimState {
    /// The guides of `set` at rest.
    pub fn new(set: &GuideSet) -> SimState {
        let n = set.points_per_guide;
        let mut rest = Vec::with_capacity(set.points.len());
        for g in 0..set.guide_count() {
            let pts = set.guide(g);
            for i in 0..n {
                let len = if i + 1 < n {
                    pts[i].distance(pts[i + 1])
                } else {
                    0.0
                };
                rest.push(pts[i].extend(len));
            }
        }
        let positions: Vec<Vec4> = set
            .points
            .iter()
            .zip(&set.thickness)
            .map(|(p, &t)| p.extend(t))
            .collect();
        SimState {
            guides: set.guide_count(),
            points_per_guide: n,
            previous: positions.clone(),
            positions,
            rest,
            steps: 0,
        }
    }

    /// Back to the rest pose carried by `pose`, at rest (the viewer's reset).
    pub fn reset(&mut self, pose: &HeadPose) {
        for (p, r) in self.positions.iter_mut().zip(&self.rest) {
            *p = pose.apply(r.truncate()).extend(p.w);
        }
        self.previous.clone_from(&self.positions);
        self.steps = 0;
    }

    /// One 60 Hz step while the head moves from `from` to `to`, every guide, with `shape`
    /// (rest frame) as the obstacle.
    pub fn step(
        &mut self,
        params: &SimParams,
        shape: &CollisionShape,
        from: &HeadPose,
        to: &HeadPose,
    ) {
        let n = self.points_per_guide;
        let time = self.steps as f32 / STEP_HZ;
        for sub in 0..params.substeps.max(1) {
            let f = (sub + 1) as f32 / params.substeps.max(1) as f32;
            let pose = from.lerp(to, f);
            let spheres: Vec<Vec4> = shape
                .spheres
                .iter()
                .map(|s| pose.apply(s.truncate()).extend(s.w))
                .collect();
            let ctx = strand::Substep {
                params,
                pose: &pose,
                spheres: &spheres,
                margin: shape.margin,
                time,
            };
            for g in 0..self.guides {
                let r = g * n..(g + 1) * n;
                strand::substep(
                    &ctx,
                    g as u32,
                    &mut self.positions[r.clone()],
                    &mut self.previous[r.clone()],
                    &self.rest[r],
                );
            }
        }
        self.steps += 1;
    }

    /// Padded interpolating B-spline control points of every guide with the diameter in w
    /// (the layout of `GuideSet::control_points`, which the hair passes read), and per control
    /// point the rotation (quaternion xyzw) from the rest pose that its follow strands' offsets
    /// turn by, for `pose`.
    pub fn control_points(&self, pose: &HeadPose) -> (Vec<[f32; 4]>, Vec<Vec4>) {
        let n = self.points_per_guide;
        let mut points = Vec::with_capacity(self.guides * (n + 2));
        let mut frames = Vec::with_capacity(self.guides * (n + 2));
        for g in 0..self.guides {
            let pos = &self.positions[g * n..(g + 1) * n];
            let p: Vec<Vec3> = pos.iter().map(|v| v.truncate()).collect();
            let padded = super::bspline::interpolating_control_points(&p);
            for (k, c) in padded.iter().enumerate() {
                let t = pos[k.saturating_sub(1).min(n - 1)].w;
                points.push([c.x, c.y, c.z, t]);
            }
            let f = strand::frames(pose, pos, &self.rest[g * n..(g + 1) * n]);
            frames.push(f[0]);
            frames.extend_from_slice(&f);
            frames.push(f[n - 1]);
        }
        (points, frames)
    }

    /// Guide `g`'s current positions.
    pub fn guide(&self, g: usize) -> impl Iterator<Item = Vec3> + '_ {
        let n = self.points_per_guide;
        self.positions[g * n..(g + 1) * n]
            .iter()
            .map(|v| v.truncate())
    }
}

/// What the command line and the viewer choose of a simulation (the rest is derived from the
/// groom by [`SimParams::for_groom`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimSettings {
    /// The scripted head motion.
    pub motion: Motion,
    /// Wind strength: 0 calm, 1 the breeze of [`SimParams::breeze`].
    pub wind: f32,
    /// `None`: the defaults of [`SimParams::for_groom`].
    pub substeps: Option<u32>,
    /// Local shape passes per substep (at most 16); `None`: the defaults of
    /// [`SimParams::for_groom`].
    pub local_iterations: Option<u32>,
}

impl Default for SimSettings {
    fn default() -> Self {
        SimSettings {
            motion: Motion::None,
            wind: 0.0,
            substeps: None,
            local_iterations: None,
        }
    }
}

impl SimSettings {
    /// The parameters for a groom of bounding-box diagonal `groom_size` in a scene whose up
    /// axis is `up`.
    pub fn params(&self, groom_size: f32, up: Vec3) -> SimParams {
        let mut p = SimParams::for_groom(groom_size, up);
        if let Some(s) = self.substeps {
            p.substeps = s.clamp(1, 16);
        }
        if let Some(i) = self.local_iterations {
            p.local_iterations = i.min(16);
        }
        p.wind = SimParams::breeze(groom_size, up, Vec3::X) * self.wind;
        p
    }
}

#[cfg(test)]
mod tests;
