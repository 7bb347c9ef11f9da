//! USD `BasisCurves` evaluation: which polyline the renderer gets for a curve of control
//! vertices, and how per-vertex / per-segment attributes follow it.
//!
//! The renderer draws polylines, so cubic curves are *evaluated*: the polyline lies on the curve.
//! - `linear`: the control vertices themselves.
//! - `catmullRom`, `bspline`: the curve at every segment boundary (knot), that is one point per
//!   segment plus the end. For Catmull-Rom these are exactly control vertices (1..n-2, or all of
//!   them when pinned); for a B-spline a knot is `(P[i-1] + 4 P[i] + P[i+1]) / 6`, so a
//!   non-periodic B-spline of n vertices becomes n - 2 points (pinned: n, through both ends).
//! - `bezier`: the on-curve vertices (every third) plus the curve at t = 1/3 and 2/3 of each
//!   segment, so a curve of 3k + 1 vertices becomes 3k + 1 points on it.
//!
//! Wrap, as USD defines it: `nonperiodic`; `periodic` closes the curve (the polyline repeats its
//! first point at the end); `pinned` adds phantom vertices `2 P[0] - P[1]` and
//! `2 P[n-1] - P[n-2]` so B-spline and Catmull-Rom curves reach both end vertices (for linear and
//! bezier curves pinned is the same as nonperiodic).

use std::ops::{Add, Mul, Sub};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Basis {
    Linear,
    Bezier,
    BSpline,
    CatmullRom,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Wrap {
    NonPeriodic,
    Periodic,
    Pinned,
}

/// A value that can be blended along a curve (f32, Vec3).
pub(super) trait Blend:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<f32, Output = Self>
{
}
impl<T: Copy + Add<Output = T> + Sub<Output = T> + Mul<f32, Output = T>> Blend for T {}

/// Linear blend that returns `a` or `b` bit-exactly at t = 0 or 1.
fn lerp<T: Blend>(a: T, b: T, t: f32) -> T {
    if t == 0.0 {
        a
    } else if t == 1.0 {
        b
    } else {
        a * (1.0 - t) + b * t
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Shape {
    pub basis: Basis,
    pub wrap: Wrap,
}

impl std::fmt::Display for Shape {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        let basis = match self.basis {
            Basis::Linear => "linear",
            Basis::Bezier => "cubic bezier",
            Basis::BSpline => "cubic bspline",
            Basis::CatmullRom => "cubic catmullRom",
        };
        let wrap = match self.wrap {
            Wrap::NonPeriodic => "nonperiodic",
            Wrap::Periodic => "periodic",
            Wrap::Pinned => "pinned",
        };
        write!(f, "{basis} {wrap}")
    }
}

impl Shape {
    /// Segment count of a curve of `n` control vertices, or what a valid count looks like.
    pub(super) fn segments(self, n: usize) -> Result<usize, String> {
        use Basis::*;
        use Wrap::*;
        let (ok, segments, need) = match (self.basis, self.wrap) {
            (Linear, Periodic) => (n >= 2, n, "at least 2"),
            (Linear, _) => (n >= 2, n.saturating_sub(1), "at least 2"),
            (Bezier, Periodic) => (n >= 3 && n % 3 == 0, n / 3, "3k (k >= 1)"),
            (Bezier, _) => (
                n >= 4 && (n - 1) % 3 == 0,
                n.saturating_sub(1) / 3,
                "3k + 1 (k >= 1)",
            ),
            (_, NonPeriodic) => (n >= 4, n.saturating_sub(3), "at least 4"),
            (_, Pinned) => (n >= 2, n.saturating_sub(1), "at least 2"),
            (_, Periodic) => (n >= 3, n, "at least 3"),
        };
        if ok {
            Ok(segments)
        } else {
            Err(need.into())
        }
    }

    /// Count of "varying" values (one per segment boundary) of a curve of `segments` segments.
    pub(super) fn varying(self, segments: usize) -> usize {
        segments + usize::from(self.wrap != Wrap::Periodic)
    }

    /// The polyline's samples as (segment, t in [0, 1]), root first; at least 2.
    pub(super) fn samples(self, segments: usize) -> impl Iterator<Item = (usize, f32)> {
        let ts: &'static [f32] = if self.basis == Basis::Bezier {
            &[0.0, 1.0 / 3.0, 2.0 / 3.0]
        } else {
            &[0.0]
        };
        let inner = (0..segments).flat_map(move |s| ts.iter().map(move |&t| (s, t)));
        inner.chain(std::iter::once((segments.saturating_sub(1), 1.0)))
    }

    /// The curve of control values `c` (one curve, `segments(c.len())` valid) at (segment, t).
    pub(super) fn eval<T: Blend>(self, c: &[T], segment: usize, t: f32) -> T {
        let n = c.len();
        let periodic = self.wrap == Wrap::Periodic;
        if self.basis == Basis::Linear {
            let b = if periodic {
                (segment + 1) % n
            } else {
                segment + 1
            };
            return lerp(c[segment], c[b], t);
        }
        // Control vertex i of the extended curve: wrapped, or a pinned phantom at -1 and n.
        let at = |i: isize| -> T {
            if periodic {
                c[i.rem_euclid(n as isize) as usize]
            } else if i < 0 {
                c[0] * 2.0 - c[1]
            } else if i as usize >= n {
                c[n - 1] * 2.0 - c[n - 2]
            } else {
                c[i as usize]
            }
        };
        let s = segment as isize;
        let first = match (self.basis, self.wrap) {
            (Basis::Bezier, _) => 3 * s,
            (_, Wrap::NonPeriodic) => s,
            _ => s - 1,
        };
        let p = [at(first), at(first + 1), at(first + 2), at(first + 3)];
        let (u, t2, t3) = (1.0 - t, t * t, t * t * t);
        let w = match self.basis {
            Basis::Bezier if t == 0.0 => return p[0],
            Basis::Bezier if t == 1.0 => return p[3],
            Basis::CatmullRom if t == 0.0 => return p[1],
            Basis::CatmullRom if t == 1.0 => return p[2],
            Basis::Bezier => [u * u * u, 3.0 * t * u * u, 3.0 * t2 * u, t3],
            Basis::CatmullRom => [
                0.5 * (-t3 + 2.0 * t2 - t),
                0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
                0.5 * (-3.0 * t3 + 4.0 * t2 + t),
                0.5 * (t3 - t2),
            ],
            _ => [
                u * u * u / 6.0,
                (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0,
                (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0,
                t3 / 6.0,
            ],
        };
        p[0] * w[0] + p[1] * w[1] + p[2] * w[2] + p[3] * w[3]
    }

    /// "varying" values `v` (one per segment boundary of one curve) at (segment, t).
    pub(super) fn eval_varying<T: Blend>(self, v: &[T], segment: usize, t: f32) -> T {
        lerp(v[segment], v[(segment + 1) % v.len()], t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn polyline(shape: Shape, c: &[f32]) -> Vec<f32> {
        let segments = shape.segments(c.len()).unwrap();
        shape
            .samples(segments)
            .map(|(s, t)| shape.eval(c, s, t))
            .collect()
    }

    fn shape(basis: Basis, wrap: Wrap) -> Shape {
        Shape { basis, wrap }
    }

    #[test]
    fn counts_follow_usd() {
        let bez = shape(Basis::Bezier, Wrap::NonPeriodic);
        assert_eq!(bez.segments(7), Ok(2));
        assert!(bez.segments(6).is_err());
        assert_eq!(shape(Basis::BSpline, Wrap::NonPeriodic).segments(4), Ok(1));
        assert!(shape(Basis::BSpline, Wrap::NonPeriodic)
            .segments(3)
            .is_err());
        assert_eq!(shape(Basis::CatmullRom, Wrap::Pinned).segments(2), Ok(1));
        assert_eq!(shape(Basis::BSpline, Wrap::Periodic).segments(5), Ok(5));
        assert_eq!(shape(Basis::Linear, Wrap::Periodic).varying(4), 4);
        assert_eq!(bez.varying(2), 3);
    }

    #[test]
    fn polylines_lie_on_the_curve() {
        let c = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        // A uniform B-spline of evenly spaced values reproduces them at interior knots.
        let bs = polyline(shape(Basis::BSpline, Wrap::NonPeriodic), &c);
        assert_eq!(bs.len(), 5);
        assert!(
            bs.iter()
                .zip(1..)
                .all(|(&v, i)| (v - i as f32).abs() < 1e-5),
            "{bs:?}"
        );
        let pinned = polyline(shape(Basis::BSpline, Wrap::Pinned), &c);
        assert_eq!(pinned.len(), 7);
        assert!((pinned[0] - 0.0).abs() < 1e-6 && (pinned[6] - 6.0).abs() < 1e-5);
        assert_eq!(polyline(shape(Basis::CatmullRom, Wrap::Pinned), &c), c);
        assert_eq!(
            polyline(shape(Basis::CatmullRom, Wrap::NonPeriodic), &c),
            &c[1..6]
        );
        let bez = polyline(shape(Basis::Bezier, Wrap::NonPeriodic), &c);
        assert_eq!(bez.len(), 7);
        assert!(
            bez.iter().zip(&c).all(|(a, b)| (a - b).abs() < 1e-5),
            "{bez:?}"
        );
        let closed = polyline(shape(Basis::Linear, Wrap::Periodic), &[1.0, 2.0, 3.0]);
        assert_eq!(closed, [1.0, 2.0, 3.0, 1.0]);
        let ring = polyline(shape(Basis::BSpline, Wrap::Periodic), &[0.0, 6.0, 0.0]);
        assert_eq!(ring.len(), 4);
        assert!(
            (ring[1] - 4.0).abs() < 1e-6 && ring[0] == ring[3],
            "{ring:?}"
        );
    }
}
