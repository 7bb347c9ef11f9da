//! What a groom file does not say but a renderer needs: which way is up, and whether its
//! thickness is a real fiber diameter or a placeholder.
//!
//! **Up.** Two cues from the strands themselves, each a direction with a strength in [0, 1]:
//! * the *scalp cap*: hair grows out of a convex surface; a sphere fitted to the roots has the
//!   head's center, and the roots' centroid lies above it (the scalp, a mohawk's crest) —
//!   strength: how far, relative to the sphere's radius;
//! * *hanging*: long hair falls (tips below roots) — strength: how consistently.
//!
//! The cap counts three times (a mohawk stands up, a ponytail hangs; both have a cap on top). A file
//! is taken as z-up only when +z clearly scores better than +y; fur all over a body gives weak
//! cues and stays as written.
//!
//! **Thickness.** A thickness that is the same at every point is the file's default; when it
//! lies outside [`PLAUSIBLE_THICKNESS`] of the groom's bounding-box diagonal (human hair is
//! ~80 µm on a ~40 cm groom, 2e-4) it is replaced by [`TYPICAL_THICKNESS`] × the diagonal.

use super::Groom;
use glam::{DMat4, DVec3, DVec4, Vec3};

/// Fiber diameter relative to the groom's bounding-box diagonal that a uniform thickness may
/// have and still be taken as meant.
pub const PLAUSIBLE_THICKNESS: (f32, f32) = (1e-5, 5e-4);
/// The fiber diameter given to a groom with a placeholder thickness, relative to its diagonal.
pub const TYPICAL_THICKNESS: f32 = 2.5e-4;
/// How much more the scalp cap counts than hanging (a mohawk stands up, a ponytail hangs).
const CAP_WEIGHT: f64 = 3.0;
/// The score +z must beat +y by (and reach) for a file to be taken as z-up.
const Z_UP_MARGIN: f64 = 0.25;

/// Which way a groom's file is up, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct UpDetection {
    /// `true`: the file is z-up (convert with `(x, y, z) -> (x, z, -y)`).
    pub z_up: bool,
    /// The cues and scores behind the decision, in words, for the log.
    pub reason: String,
}

/// A direction and how much to trust it.
fn cue(v: DVec3, strength: f64) -> (DVec3, f64) {
    (v.normalize_or_zero(), strength.clamp(0.0, 1.0))
}

/// Least-squares sphere through `points` (centered and scaled for conditioning): `(center,
/// radius)`, or `None` when the points are (nearly) coplanar or too few.
pub(crate) fn fit_sphere(points: &[DVec3]) -> Option<(DVec3, f64)> {
    let n = points.len() as f64;
    let mean = points.iter().copied().sum::<DVec3>() / n;
    let scale = (points.iter().map(|p| p.distance_squared(mean)).sum::<f64>() / n).sqrt();
    if scale.is_nan() || scale <= 0.0 {
        return None;
    }
    // |q|² = 2 q·c + k for q = (p − mean) / scale: linear in (c, k).
    let (mut ata, mut atb) = (DMat4::ZERO, DVec4::ZERO);
    for p in points {
        let q = (*p - mean) / scale;
        let row = DVec4::new(2.0 * q.x, 2.0 * q.y, 2.0 * q.z, 1.0);
        ata += DMat4::from_cols(row * row.x, row * row.y, row * row.z, row * row.w);
        atb += row * q.length_squared();
    }
    if ata.determinant().abs() < 1e-9 * n.powi(4) {
        return None;
    }
    let x = ata.inverse() * atb;
    let c = x.truncate();
    let r2 = x.w + c.length_squared();
    // A radius far beyond the points' spread is a plane, not a head.
    (r2 > 0.0 && r2 < 100.0).then(|| (mean + c * scale, r2.sqrt() * scale))
}

/// Detects the up axis of `groom` as written (see the module docs).
pub fn detect_up(groom: &Groom) -> UpDetection {
    let n = groom.strand_count();
    if n == 0 {
        return UpDetection {
            z_up: false,
            reason: "no strands: kept as written".into(),
        };
    }
    let (mut hang, mut hang_len, mut growth) = (DVec3::ZERO, 0.0f64, DVec3::ZERO);
    let mut roots = Vec::with_capacity(n);
    for s in 0..n {
        let p = groom.strand(s);
        let (root, tip) = (p[0].as_dvec3(), p[p.len() - 1].as_dvec3());
        hang += tip - root;
        hang_len += (tip - root).length();
        growth += (p[1] - p[0]).as_dvec3().normalize_or_zero();
        roots.push(root);
    }
    let centroid = roots.iter().copied().sum::<DVec3>() / n as f64;
    // The scalp cap: from the fitted head center out to the roots' centroid; strength 0 for
    // roots all around a body, ~½ for a scalp, more for a crest.
    let cap = match fit_sphere(&roots) {
        Some((center, radius)) => cue(centroid - center, (centroid - center).length() / radius),
        None => cue(growth, 0.0),
    };
    let fall = cue(
        -hang,
        if hang_len > 0.0 {
            hang.length() / hang_len
        } else {
            0.0
        },
    );
    let score = |axis: DVec3| CAP_WEIGHT * cap.1 * cap.0.dot(axis) + fall.1 * fall.0.dot(axis);
    let (y, z) = (score(DVec3::Y), score(DVec3::Z));
    let z_up = z > Z_UP_MARGIN && z > y + Z_UP_MARGIN;
    let axis = |v: DVec3| {
        let names = ["x", "y", "z"];
        let k = (0..3)
            .max_by(|&i, &j| v[i].abs().total_cmp(&v[j].abs()))
            .unwrap_or(1);
        format!("{}{}", if v[k] < 0.0 { "-" } else { "+" }, names[k])
    };
    UpDetection {
        z_up,
        reason: format!(
            "roots cap toward {} (strength {:.2}), strands run toward {} (strength {:.2}); \
             score +y {y:.2}, +z {z:.2}",
            axis(cap.0),
            cap.1,
            axis(-fall.0),
            fall.1
        ),
    }
}

/// The fiber diameter a groom with a placeholder thickness gets, with the reason, or `None`
/// when its thickness is kept (it varies, or it is plausible).
pub fn placeholder_thickness(groom: &Groom) -> Option<(f32, String)> {
    let first = *groom.thickness.first()?;
    if groom.thickness.iter().any(|&t| t != first) {
        return None;
    }
    let (lo, hi) = groom.bounds()?;
    let diag = lo.distance(hi);
    if diag <= 0.0 {
        return None;
    }
    let relative = first / diag;
    if (PLAUSIBLE_THICKNESS.0..=PLAUSIBLE_THICKNESS.1).contains(&relative) {
        return None;
    }
    let t = TYPICAL_THICKNESS * diag;
    Some((
        t,
        format!(
            "every point has thickness {first}, {relative:.1e} of the groom's {diag:.4} diagonal \
             (plausible: {:.0e} to {:.0e}): a placeholder, replaced by {t:.3e}",
            PLAUSIBLE_THICKNESS.0, PLAUSIBLE_THICKNESS.1
        ),
    ))
}

/// `(x, y, z) -> (x, z, -y)`: a z-up point in the y-up scene.
pub fn z_up_to_y_up(p: Vec3) -> Vec3 {
    Vec3::new(p.x, p.z, -p.y)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Strands on a spherical cap around +`up`, growing outward then falling along −`up` when
    /// `hang`, else standing along +`up`.
    fn head(up: Vec3, hang: bool) -> Groom {
        let (a, b) = if up.y.abs() > 0.5 {
            (Vec3::X, Vec3::Z)
        } else {
            (Vec3::X, Vec3::Y)
        };
        let mut g = Groom::new();
        for i in 0..200 {
            let phi = i as f32 * 2.4;
            let theta = (i as f32 / 200.0).sqrt() * 1.2;
            let n = up * theta.cos() + (a * phi.cos() + b * phi.sin()) * theta.sin();
            let root = n * 10.0;
            for k in 0..8 {
                let t = k as f32;
                let fall = if hang {
                    -up * t * t * 0.4
                } else {
                    up * t * 0.5
                };
                g.points.push(root + n * t * 0.5 + fall);
                g.thickness.push(0.01);
                g.transparency.push(0.0);
                g.colors.push(Vec3::ONE);
            }
            g.end_strand();
        }
        g
    }

    #[test]
    fn z_up_heads_are_detected_and_y_up_ones_kept() {
        assert!(detect_up(&head(Vec3::Z, true)).z_up);
        assert!(!detect_up(&head(Vec3::Y, true)).z_up);
        // A mohawk stands up: the cap still says where up is.
        assert!(detect_up(&head(Vec3::Z, false)).z_up);
        assert!(!detect_up(&head(Vec3::Y, false)).z_up);
    }

    #[test]
    fn only_uniform_implausible_thickness_is_replaced() {
        let mut g = head(Vec3::Y, true);
        let (lo, hi) = g.bounds().unwrap();
        let diag = lo.distance(hi);
        assert!(
            placeholder_thickness(&g).is_none(),
            "0.01 on a ~30 unit groom"
        );
        g.thickness.iter_mut().for_each(|t| *t = 0.5);
        let (t, why) = placeholder_thickness(&g).unwrap();
        assert!((t - TYPICAL_THICKNESS * diag).abs() < 1e-6, "{why}");
        g.thickness[3] = 0.4;
        assert!(
            placeholder_thickness(&g).is_none(),
            "a varying thickness is the file's"
        );
    }
}
