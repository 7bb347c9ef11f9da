//! One substep of one guide strand: the CPU mirror of `glsl/simulation/step.comp`'s `main`.

use super::collision::push_out;
use super::motion::{quat_mul, rotate, rotation_between, HeadPose};
use super::SimParams;
use glam::{Vec3, Vec4};

/// What every strand of a substep shares.
pub(super) struct Substep<'a> {
    pub params: &'a SimParams,
    pub pose: &'a HeadPose,
    /// The collision spheres in the current pose.
    pub spheres: &'a [Vec4],
    pub margin: f32,
    /// Seconds since the start (the gusts' phase).
    pub time: f32,
}

/// `v / |v|`, or zero for a (near) zero vector; as `safe_normalize` in GLSL.
pub(super) fn safe_normalize(v: Vec3) -> Vec3 {
    let len = v.length();
    if len > 1e-20 {
        v / len
    } else {
        Vec3::ZERO
    }
}

fn fract(x: f32) -> f32 {
    x - x.floor()
}

/// The wind's strength factor on guide `g` at `time`: gusts of ±50 % at 0.7 Hz, out of phase
/// between guides (golden-ratio phases) so the groom ripples instead of swinging as one.
pub(super) fn gust(g: u32, time: f32) -> f32 {
    let phase = fract(0.7 * time + fract(g as f32 * 0.618034));
    1.0 + 0.5 * (std::f32::consts::TAU * phase).sin()
}

pub(super) fn substep(ctx: &Substep, g: u32, pos: &mut [Vec4], prev: &mut [Vec4], rest: &[Vec4]) {
    let p = ctx.params;
    let n = pos.len();
    // At least the root is attached, at most the whole strand.
    let pinned = (p.pinned as usize).clamp(1, n);
    let dt = p.substep_seconds();
    let wind = p.wind * gust(g, ctx.time);
    let xyz = |v: Vec4| v.truncate();
    // Verlet integration; attached vertices follow the head.
    for i in 0..n {
        let cur = xyz(pos[i]);
        let next = if i < pinned {
            ctx.pose.apply(xyz(rest[i]))
        } else {
            // Wind pushes across the strand, not along it (drag on a cylinder).
            let t = safe_normalize(cur - xyz(pos[i - 1]));
            let a = p.gravity + (wind - t * t.dot(wind));
            cur + (cur - xyz(prev[i])) * (1.0 - p.damping) + a * (dt * dt)
        };
        prev[i] = cur.extend(0.0);
        pos[i] = next.extend(pos[i].w);
    }
    // Global shape: toward the rest position carried by the head.
    for i in pinned..n {
        let target = ctx.pose.apply(xyz(rest[i]));
        let cur = xyz(pos[i]);
        pos[i] = (cur + (target - cur) * p.global_stiffness).extend(pos[i].w);
    }
    // Local shape: each edge toward its rest direction in the frame carried from the root.
    let q0: Vec4 = ctx.pose.rotation.into();
    for _ in 0..p.local_iterations {
        let mut frame = q0;
        for i in 0..n - 1 {
            let e = rotate(frame, xyz(rest[i + 1]) - xyz(rest[i]));
            let (a, b) = (xyz(pos[i]), xyz(pos[i + 1]));
            if i + 1 >= pinned {
                let d = (a + e - b) * p.local_stiffness;
                if i >= pinned {
                    pos[i] = (a - d * 0.5).extend(pos[i].w);
                    pos[i + 1] = (b + d * 0.5).extend(pos[i + 1].w);
                } else {
                    pos[i + 1] = (b + d).extend(pos[i + 1].w);
                }
            }
            let edge = xyz(pos[i + 1]) - xyz(pos[i]);
            frame = quat_mul(rotation_between(e, edge), frame).normalize();
        }
    }
    // Edge lengths (Gauss-Seidel from the root), attached vertices immovable.
    for _ in 0..p.length_iterations {
        for i in 0..n - 1 {
            if i + 1 < pinned {
                continue;
            }
            let (a, b) = (xyz(pos[i]), xyz(pos[i + 1]));
            let d = b - a;
            let len = d.length();
            if len <= 1e-20 {
                continue;
            }
            let c = d * (1.0 - rest[i].w / len);
            if i >= pinned {
                pos[i] = (a + c * 0.5).extend(pos[i].w);
                pos[i + 1] = (b - c * 0.5).extend(pos[i + 1].w);
            } else {
                pos[i + 1] = (b - c).extend(pos[i + 1].w);
            }
        }
    }
    // Last, from the root: every edge at its rest length exactly, and out of the head.
    for i in pinned..n {
        let a = xyz(pos[i - 1]);
        let b = a + safe_normalize(xyz(pos[i]) - a) * rest[i - 1].w;
        let b = collide(a, b, rest[i - 1].w, ctx.spheres, ctx.margin);
        pos[i] = b.extend(pos[i].w);
    }
}

/// `b` (at distance `len` from `a`) moved out of every sphere grown by `margin`, keeping its
/// distance to `a` when it can: onto the circle where the sphere of radius `len` about `a`
/// meets the sphere's surface, at the point nearest `b` (`a` is usually on or outside the
/// surface: the previous vertex, already resolved). When the circle is empty (`a` deeper
/// inside than `len`), the plain radial push. Two passes over the spheres, so a vertex pushed
/// from one overlapping sphere into another is pushed out of that one too.
/// (The shader jumps from one sphere that holds `b` to the next, the same result: a sphere
/// skipped here is one `b` is outside of, and `b` does not move meanwhile.)
pub(super) fn collide(a: Vec3, b: Vec3, len: f32, spheres: &[Vec4], margin: f32) -> Vec3 {
    let mut b = b;
    for s in spheres.iter().chain(spheres) {
        let (c, r) = (s.truncate(), s.w + margin);
        if (b - c).length_squared() >= r * r {
            continue;
        }
        let ac = c - a;
        let d = ac.length();
        // Distance from a to the circle's plane along a -> c, and the circle's radius.
        let h = (d * d + len * len - r * r) / (2.0 * d.max(1e-20));
        let rho2 = len * len - h * h;
        if d <= 1e-20 || rho2 <= 0.0 {
            b = push_out(b, std::slice::from_ref(s), margin);
            continue;
        }
        let u = ac / d;
        let ab = b - a;
        let mut perp = safe_normalize(ab - u * u.dot(ab));
        if perp == Vec3::ZERO {
            perp = safe_normalize(u.cross(if u.y.abs() < 0.9 { Vec3::Y } else { Vec3::X }));
        }
        b = a + u * h + perp * rho2.sqrt();
    }
    b
}

/// Per vertex, the rotation from the rest pose carried along the strand: the head's rotation
/// at the root, then at vertex `i + 1` the frame that took rest edge `i` onto the current one.
pub(super) fn frames(pose: &HeadPose, pos: &[Vec4], rest: &[Vec4]) -> Vec<Vec4> {
    let mut frame: Vec4 = pose.rotation.into();
    let mut out = Vec::with_capacity(pos.len());
    out.push(frame);
    for i in 0..pos.len() - 1 {
        let e = rotate(frame, rest[i + 1].truncate() - rest[i].truncate());
        let edge = pos[i + 1].truncate() - pos[i].truncate();
        frame = quat_mul(rotation_between(e, edge), frame).normalize();
        out.push(frame);
    }
    out
}
