//! Uniform cubic B-splines through strand polylines, and arc-length resampling.
//!
//! The thesis duplicated the first and last control points, which starts the curve at
//! `(5·p0 + p1) / 6`: the root floats off the scalp. Here every strand gets two *phantom*
//! control points, `p₋₁ = 2·p0 − p1` and `pₙ = 2·pₙ₋₁ − pₙ₋₂`. With them the uniform cubic
//! B-spline starts exactly at the root (`(p₋₁ + 4·p0 + p1) / 6 = p0`), ends exactly at the tip,
//! leaves the root along `p1 − p0`, and is C2 everywhere. Segment `i` of a strand with `n` points
//! uses control points `i..i + 4` of the padded list (`n − 1` segments). `glsl/common/strand.glsl`
//! evaluates the same basis.

use glam::Vec3;

/// Uniform cubic B-spline basis weights at `t` in [0, 1] (thesis eq. after 6.2; the thesis's
/// shader has `-3u` in `b0`, which is the same polynomial written as `(1 − u)³ / 6`).
pub fn basis(t: f32) -> [f32; 4] {
    let it = 1.0 - t;
    let t2 = t * t;
    let t3 = t2 * t;
    [
        it * it * it / 6.0,
        (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0,
        (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0,
        t3 / 6.0,
    ]
}

/// Evaluates one segment from its 4 control points.
pub fn eval_segment(c: &[Vec3; 4], t: f32) -> Vec3 {
    let b = basis(t);
    c[0] * b[0] + c[1] * b[1] + c[2] * b[2] + c[3] * b[3]
}

/// `points` with a phantom control point before the root and after the tip (`n + 2` points).
/// A single-point strand gets two copies of its point on each side.
pub fn padded_control_points(points: &[Vec3]) -> Vec<Vec3> {
    let n = points.len();
    let mut out = Vec::with_capacity(n + 2);
    match n {
        0 => {}
        1 => out.extend([points[0]; 3]),
        _ => {
            out.push(2.0 * points[0] - points[1]);
            out.extend_from_slice(points);
            out.push(2.0 * points[n - 1] - points[n - 2]);
        }
    }
    out
}

/// Padded control points (`n + 2`) whose B-spline passes *through* every point of `points`
/// (not only the ends): the interior control points solve `(c[i−1] + 4·c[i] + c[i+1]) / 6 =
/// p[i]` (a diagonally dominant tridiagonal system, Thomas algorithm) with `c[0] = p[0]` and
/// `c[n−1] = p[n−1]`, then get the phantoms of [`padded_control_points`]. The curve is the
/// groom's own shape at every input point instead of a smoothed approximation that shrinks
/// curls.
pub fn interpolating_control_points(points: &[Vec3]) -> Vec<Vec3> {
    let n = points.len();
    if n < 3 {
        return padded_control_points(points);
    }
    // Unknowns c[1..n-1]; row i: c[i-1] + 4 c[i] + c[i+1] = 6 p[i].
    let m = n - 2;
    let mut rhs: Vec<Vec3> = (1..n - 1).map(|i| 6.0 * points[i]).collect();
    rhs[0] -= points[0];
    rhs[m - 1] -= points[n - 1];
    let mut diag = vec![4.0f32; m];
    for i in 1..m {
        let w = 1.0 / diag[i - 1];
        diag[i] -= w;
        let prev = rhs[i - 1];
        rhs[i] -= w * prev;
    }
    let mut c = vec![Vec3::ZERO; n];
    c[0] = points[0];
    c[n - 1] = points[n - 1];
    c[m] = rhs[m - 1] / diag[m - 1];
    for i in (0..m - 1).rev() {
        c[i + 1] = (rhs[i] - c[i + 2]) / diag[i];
    }
    padded_control_points(&c)
}

/// Evaluates the whole strand at global parameter `s` in [0, 1] (root to tip), given its padded
/// control points (`n + 2` for `n` points). Segment `i = floor(s · (n − 1))`.
pub fn eval_strand(padded: &[Vec3], s: f32) -> Vec3 {
    let segments = padded.len().saturating_sub(3).max(1);
    let x = s.clamp(0.0, 1.0) * segments as f32;
    let i = (x.floor() as usize).min(segments - 1);
    let c = [padded[i], padded[i + 1], padded[i + 2], padded[i + 3]];
    eval_segment(&c, x - i as f32)
}

/// Resamples a polyline to `count` points (≥ 2) evenly spaced by arc length; the first and last
/// points are kept exactly. Values attached to the points (`attrs`) are interpolated alike.
pub fn resample(points: &[Vec3], attrs: &[f32], count: usize) -> (Vec<Vec3>, Vec<f32>) {
    let count = count.max(2);
    let n = points.len();
    if n < 2 {
        let p = points.first().copied().unwrap_or(Vec3::ZERO);
        let a = attrs.first().copied().unwrap_or(0.0);
        return (vec![p; count], vec![a; count]);
    }
    let mut cumulative = Vec::with_capacity(n);
    cumulative.push(0.0f32);
    for w in points.windows(2) {
        cumulative.push(cumulative.last().unwrap() + w[0].distance(w[1]));
    }
    let total = *cumulative.last().unwrap();
    let attr = |i: usize| attrs.get(i).copied().unwrap_or(0.0);
    let (mut out, mut out_attrs) = (Vec::with_capacity(count), Vec::with_capacity(count));
    let mut seg = 0;
    for k in 0..count {
        let target = total * k as f32 / (count - 1) as f32;
        while seg + 2 < n && cumulative[seg + 1] < target {
            seg += 1;
        }
        let len = cumulative[seg + 1] - cumulative[seg];
        let t = if len > 0.0 {
            ((target - cumulative[seg]) / len).clamp(0.0, 1.0)
        } else {
            0.0
        };
        out.push(points[seg].lerp(points[seg + 1], t));
        out_attrs.push(attr(seg) + (attr(seg + 1) - attr(seg)) * t);
    }
    out[0] = points[0];
    out[count - 1] = points[n - 1];
    (out, out_attrs)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn strand() -> Vec<Vec3> {
        vec![
            Vec3::ZERO,
            Vec3::new(0.0, -1.0, 0.2),
            Vec3::new(0.3, -2.0, 0.5),
            Vec3::new(0.2, -3.2, 1.0),
            Vec3::new(-0.4, -4.0, 1.1),
        ]
    }

    #[test]
    fn basis_is_a_partition_of_unity() {
        for i in 0..=10 {
            let b = basis(i as f32 / 10.0);
            assert!((b.iter().sum::<f32>() - 1.0).abs() < 1e-6);
            assert!(b.iter().all(|&w| w >= 0.0));
        }
    }

    #[test]
    fn curve_starts_at_the_root_and_ends_at_the_tip() {
        let pts = strand();
        let padded = padded_control_points(&pts);
        assert!(eval_strand(&padded, 0.0).distance(pts[0]) < 1e-6);
        assert!(eval_strand(&padded, 1.0).distance(pts[4]) < 1e-6);
    }

    #[test]
    fn curve_is_c1_at_segment_joints() {
        let padded = padded_control_points(&strand());
        let h = 1e-3;
        for joint in 1..4 {
            let s = joint as f32 / 4.0;
            let left = (eval_strand(&padded, s - 1e-6) - eval_strand(&padded, s - h)) / h;
            let right = (eval_strand(&padded, s + h) - eval_strand(&padded, s + 1e-6)) / h;
            assert!(eval_strand(&padded, s - 1e-6).distance(eval_strand(&padded, s + 1e-6)) < 1e-4);
            assert!(
                (left - right).length() < 0.05 * left.length(),
                "kink at joint {joint}: {left} vs {right}"
            );
        }
    }

    #[test]
    fn root_tangent_follows_the_first_segment() {
        let pts = strand();
        let padded = padded_control_points(&pts);
        let d = (eval_strand(&padded, 1e-3) - pts[0]).normalize();
        assert!(d.dot((pts[1] - pts[0]).normalize()) > 0.999);
    }

    #[test]
    fn interpolating_control_points_pass_through_every_point() {
        let pts = strand();
        let padded = interpolating_control_points(&pts);
        assert_eq!(padded.len(), pts.len() + 2);
        for (i, p) in pts.iter().enumerate() {
            let s = i as f32 / (pts.len() - 1) as f32;
            assert!(eval_strand(&padded, s).distance(*p) < 1e-5, "point {i}");
        }
        // The approximating control points miss the interior points.
        let plain = padded_control_points(&pts);
        assert!(eval_strand(&plain, 0.25).distance(pts[1]) > 1e-2);
    }

    #[test]
    fn resample_keeps_ends_and_spacing() {
        let pts = strand();
        let th = [1.0, 0.8, 0.6, 0.4, 0.2];
        let (r, a) = resample(&pts, &th, 9);
        assert_eq!(r.len(), 9);
        assert_eq!(r[0], pts[0]);
        assert_eq!(r[8], pts[4]);
        assert!((a[0] - 1.0).abs() < 1e-6 && (a[8] - 0.2).abs() < 1e-6);
        let d: Vec<f32> = r.windows(2).map(|w| w[0].distance(w[1])).collect();
        let mean = d.iter().sum::<f32>() / d.len() as f32;
        // Even arc length along the polyline; chords are a little shorter across corners.
        assert!(d.iter().all(|x| (x - mean).abs() < 0.2 * mean), "{d:?}");
    }
}
