//! How well the guide strands and the growth mesh stand for the full groom.
//!
//! * **Reconstruction error**: for every input strand, the mean distance between its points and
//!   the points of the strand the renderer would produce at its root from the guides, averaged
//!   over strands and divided by the groom's bounding-box diagonal (so 0.01 = 1 % of the groom's
//!   size). *Single* = the nearest guide translated to the root (the thesis' single-strand
//!   interpolation); *multi* = barycentric blend of the three guides of the growth-mesh triangle
//!   under the root, each translated to the root (multi-strand interpolation). Roots that
//!   project onto no triangle fall back to single.
//! * **Coverage**: fraction of input roots within `coverage_factor` × the median guide spacing of
//!   a growth-mesh triangle (roots the tessellated follow strands can reach).
//!
//! Point correspondence: when a guide has as many points as the strand, point `k` is compared
//! with point `k` (what the GPU interpolation does). Otherwise the guide is resampled at the
//! strand's normalised arc-length parameters. All lookups go through kd-trees (guide roots,
//! triangle centroids), so 100k strands × 32 points take a few tens of milliseconds.

use std::fmt;
use std::time::Instant;

use glam::Vec3;

use super::guides::{arc_length_params, arc_length_params_into};
use super::kdtree::KdTree;
use super::{GrowthMesh, Guide, PrepParams};
use crate::hair::Groom;

/// Triangle candidates examined per root (nearest centroids).
const TRI_CANDIDATES: usize = 8;

/// Guides as root-relative shapes with arc-length tables, built once per evaluation.
struct Shapes {
    offsets: Vec<Vec<Vec3>>,
    params: Vec<Vec<f32>>,
}

impl Shapes {
    fn new(guides: &[Guide]) -> Self {
        Shapes {
            offsets: guides
                .iter()
                .map(|g| g.points.iter().map(|&p| p - g.points[0]).collect())
                .collect(),
            params: guides
                .iter()
                .map(|g| arc_length_params(&g.points))
                .collect(),
        }
    }

    /// Guide `g`'s root-relative offset for point `k` of a strand with parameters `strand_t`.
    fn offset(&self, g: usize, k: usize, strand_t: &[f32]) -> Vec3 {
        let off = &self.offsets[g];
        if off.len() == strand_t.len() {
            return off[k];
        }
        let t = strand_t[k];
        let gp = &self.params[g];
        // First guide point with parameter >= t (binary search; parameters are non-decreasing).
        let hi = gp.partition_point(|&x| x < t).clamp(1, gp.len() - 1);
        let (t0, t1) = (gp[hi - 1], gp[hi]);
        let f = if t1 > t0 { (t - t0) / (t1 - t0) } else { 0.0 };
        off[hi - 1].lerp(off[hi], f.clamp(0.0, 1.0))
    }
}

/// Finds the growth-mesh triangle under `p`: among the triangles with the nearest centroids,
/// the one whose plane projection of `p` lies inside it (barycentric ≥ −1e-3) and that is
/// closest to `p`, within `max_dist`. Returns the triangle index and clamped, normalised
/// barycentric weights.
pub(crate) fn enclosing_triangle(
    mesh: &GrowthMesh,
    centroids: &KdTree,
    p: Vec3,
    max_dist: f32,
    knn: &mut Vec<(u32, f32)>,
) -> Option<(usize, [f32; 3])> {
    centroids.k_nearest(p, TRI_CANDIDATES, knn);
    let mut best: Option<(usize, [f32; 3], f32)> = None;
    for &(t, _) in knn.iter() {
        let [a, b, c] = mesh.triangles[t as usize].map(|i| mesh.positions[i as usize]);
        let Some((w, plane_dist)) = barycentric(p, a, b, c) else {
            continue;
        };
        if w.iter().all(|&x| x >= -1e-3)
            && plane_dist <= max_dist
            && best.map_or(true, |b| plane_dist < b.2)
        {
            let w = w.map(|x| x.max(0.0));
            let s = w[0] + w[1] + w[2];
            best = Some((t as usize, w.map(|x| x / s), plane_dist));
        }
    }
    best.map(|(t, w, _)| (t, w))
}

/// Barycentric coordinates of `p` projected onto the plane of `abc`, and |distance| to that
/// plane; `None` for a degenerate triangle.
fn barycentric(p: Vec3, a: Vec3, b: Vec3, c: Vec3) -> Option<([f32; 3], f32)> {
    let n = (b - a).cross(c - a);
    let nn = n.length_squared();
    if nn <= f32::MIN_POSITIVE {
        return None;
    }
    let plane = (p - a).dot(n) / nn.sqrt();
    let wa = (c - b).cross(p - b).dot(n) / nn;
    let wb = (a - c).cross(p - c).dot(n) / nn;
    Some(([wa, wb, 1.0 - wa - wb], plane.abs()))
}

/// Distance from `p` to triangle `abc` (closest point, Ericson "Real-Time Collision Detection").
pub(crate) fn point_triangle_distance(p: Vec3, a: Vec3, b: Vec3, c: Vec3) -> f32 {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return p.distance(a);
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return p.distance(b);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return p.distance(a + ab * v);
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return p.distance(c);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return p.distance(a + ac * w);
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return p.distance(b + (c - b) * w);
    }
    let denom = 1.0 / (va + vb + vc);
    let (v, w) = (vb * denom, vc * denom);
    p.distance(a + ab * v + ac * w)
}

/// Kd-tree over triangle centroids.
pub(crate) fn centroid_tree(mesh: &GrowthMesh) -> KdTree {
    let c: Vec<Vec3> = mesh
        .triangles
        .iter()
        .map(|t| t.iter().map(|&i| mesh.positions[i as usize]).sum::<Vec3>() / 3.0)
        .collect();
    KdTree::new(&c)
}

/// Median distance from each guide root to its nearest distinct guide root (0 for < 2 guides).
pub(crate) fn median_spacing(positions: &[Vec3]) -> f32 {
    let tree = KdTree::new(positions);
    let mut knn = Vec::new();
    let mut d: Vec<f32> = positions
        .iter()
        .filter_map(|&p| {
            tree.k_nearest(p, 8, &mut knn);
            knn.iter().find(|e| e.1 > 0.0).map(|e| e.1.sqrt())
        })
        .collect();
    if d.is_empty() {
        return 0.0;
    }
    let mid = d.len() / 2;
    *d.select_nth_unstable_by(mid, f32::total_cmp).1
}

/// Both reconstruction errors (relative to the bounding-box diagonal) and the fraction of
/// strands that multi-strand interpolation had to hand to single (no triangle under the root).
pub(crate) struct Errors {
    pub single: f32,
    pub multi: f32,
    pub multi_fallback: f32,
}

/// Evaluates both reconstruction errors in one pass over the strands. `max_dist` bounds the
/// root-to-triangle distance for multi-strand interpolation.
pub(crate) fn reconstruction_errors(
    groom: &Groom,
    guides: &[Guide],
    mesh: &GrowthMesh,
    max_dist: f32,
) -> Errors {
    let n = groom.strand_count();
    let diag = groom
        .bounds()
        .map(|(lo, hi)| lo.distance(hi))
        .unwrap_or(0.0);
    if n == 0 || guides.is_empty() || diag <= 0.0 {
        return Errors {
            single: 0.0,
            multi: 0.0,
            multi_fallback: 0.0,
        };
    }
    let shapes = Shapes::new(guides);
    let roots: Vec<Vec3> = guides.iter().map(|g| g.root).collect();
    let guide_tree = KdTree::new(&roots);
    let centroids = centroid_tree(mesh);
    let (mut sum_single, mut sum_multi, mut fallbacks) = (0.0f64, 0.0f64, 0usize);
    let mut knn = Vec::new();
    let mut t_buf: Vec<f32> = Vec::new();
    for s in 0..n {
        let pts = groom.strand(s);
        let root = pts[0];
        arc_length_params_into(pts, &mut t_buf);
        let (g, _) = guide_tree.nearest(root).expect("non-empty guide tree");
        let g = g as usize;
        let mut e_single = 0.0f32;
        for (k, &p) in pts.iter().enumerate() {
            e_single += p.distance(root + shapes.offset(g, k, &t_buf));
        }
        let e_single = e_single / pts.len() as f32;
        sum_single += e_single as f64;
        let e_multi = match enclosing_triangle(mesh, &centroids, root, max_dist, &mut knn) {
            Some((t, w)) => {
                let tri = mesh.triangles[t].map(|i| i as usize);
                let mut e = 0.0f32;
                for (k, &p) in pts.iter().enumerate() {
                    let off = shapes.offset(tri[0], k, &t_buf) * w[0]
                        + shapes.offset(tri[1], k, &t_buf) * w[1]
                        + shapes.offset(tri[2], k, &t_buf) * w[2];
                    e += p.distance(root + off);
                }
                e / pts.len() as f32
            }
            None => {
                fallbacks += 1;
                e_single
            }
        };
        sum_multi += e_multi as f64;
    }
    Errors {
        single: (sum_single / n as f64) as f32 / diag,
        multi: (sum_multi / n as f64) as f32 / diag,
        multi_fallback: fallbacks as f32 / n as f32,
    }
}

/// Fraction of `roots` within `radius` of a growth-mesh triangle. Only the triangles with the
/// nearest centroids are tested, so a root next to a very large triangle may be missed: the
/// figure is a lower bound.
pub(crate) fn coverage(roots: &[Vec3], mesh: &GrowthMesh, radius: f32) -> f32 {
    if roots.is_empty() || mesh.triangles.is_empty() {
        return 0.0;
    }
    let centroids = centroid_tree(mesh);
    let mut knn = Vec::new();
    let covered = roots
        .iter()
        .filter(|&&r| {
            centroids.k_nearest(r, TRI_CANDIDATES, &mut knn);
            knn.iter().any(|&(t, _)| {
                let [a, b, c] = mesh.triangles[t as usize].map(|i| mesh.positions[i as usize]);
                point_triangle_distance(r, a, b, c) <= radius
            })
        })
        .count();
    covered as f32 / roots.len() as f32
}

/// Quality figures of a preprocessing run.
#[derive(Debug, Clone, PartialEq)]
pub struct PrepSummary {
    /// Strands in the input groom.
    pub strands: usize,
    /// Guides asked for (`PrepParams::guides`, or the user mesh's vertex count).
    pub requested_guides: usize,
    /// Guides made (= growth-mesh vertices).
    pub guides: usize,
    /// Growth-mesh triangles.
    pub triangles: usize,
    /// Median distance between neighbouring guide roots, scene units.
    pub median_spacing: f32,
    /// Fraction of input roots near a growth-mesh triangle (see `PrepParams::coverage_factor`).
    pub coverage: f32,
    /// Mean single-strand reconstruction error / bounding-box diagonal.
    pub error_single: f32,
    /// Mean multi-strand reconstruction error / bounding-box diagonal.
    pub error_multi: f32,
    /// Fraction of strands whose root lies under no triangle (multi fell back to single).
    pub multi_fallback: f32,
    /// Wall-clock time of the whole run, quality evaluation included.
    pub seconds: f64,
    /// Fallbacks taken (fewer strands than guides, far user-mesh vertices, ...).
    pub warnings: Vec<String>,
}

impl fmt::Display for PrepSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "guides: {} (requested {}) of {} strands",
            self.guides, self.requested_guides, self.strands
        )?;
        writeln!(
            f,
            "growth mesh: {} triangles, median guide spacing {:.4}",
            self.triangles, self.median_spacing
        )?;
        writeln!(f, "coverage: {:.1} % of roots", 100.0 * self.coverage)?;
        writeln!(
            f,
            "reconstruction error (of the bounding-box diagonal): single {:.3} %, multi {:.3} % \
             ({:.1} % of strands under no triangle)",
            100.0 * self.error_single,
            100.0 * self.error_multi,
            100.0 * self.multi_fallback
        )?;
        writeln!(f, "time: {:.3} s", self.seconds)?;
        for w in &self.warnings {
            writeln!(f, "warning: {w}")?;
        }
        Ok(())
    }
}

#[allow(clippy::too_many_arguments)]
pub(super) fn summarize(
    groom: &Groom,
    roots: &[Vec3],
    guides: &[Guide],
    mesh: &GrowthMesh,
    params: &PrepParams,
    requested: usize,
    warnings: Vec<String>,
    start: Instant,
) -> PrepSummary {
    let spacing = median_spacing(&mesh.positions);
    let radius = params.coverage_factor * spacing;
    let errors = reconstruction_errors(groom, guides, mesh, radius);
    PrepSummary {
        strands: groom.strand_count(),
        requested_guides: requested,
        guides: guides.len(),
        triangles: mesh.triangles.len(),
        median_spacing: spacing,
        coverage: coverage(roots, mesh, radius),
        error_single: errors.single,
        error_multi: errors.multi,
        multi_fallback: errors.multi_fallback,
        seconds: start.elapsed().as_secs_f64(),
        warnings,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn point_triangle_distance_regions() {
        let (a, b, c) = (Vec3::ZERO, Vec3::X, Vec3::Y);
        assert!((point_triangle_distance(Vec3::new(0.2, 0.2, 1.0), a, b, c) - 1.0).abs() < 1e-6);
        assert!(
            (point_triangle_distance(Vec3::new(-1.0, -1.0, 0.0), a, b, c) - 2f32.sqrt()).abs()
                < 1e-6
        );
        assert!((point_triangle_distance(Vec3::new(0.5, -2.0, 0.0), a, b, c) - 2.0).abs() < 1e-6);
        assert!(
            (point_triangle_distance(Vec3::new(1.0, 1.0, 0.0), a, b, c) - 0.5f32.sqrt()).abs()
                < 1e-6
        );
    }

    #[test]
    fn barycentric_inside_and_out() {
        let (a, b, c) = (Vec3::ZERO, Vec3::X, Vec3::Y);
        let (w, d) = barycentric(Vec3::new(0.25, 0.25, 0.5), a, b, c).unwrap();
        assert!((w[0] - 0.5).abs() < 1e-6 && (w[1] - 0.25).abs() < 1e-6 && (d - 0.5).abs() < 1e-6);
        let (w, _) = barycentric(Vec3::new(2.0, 0.0, 0.0), a, b, c).unwrap();
        assert!(w[0] < 0.0);
        assert!(barycentric(Vec3::ZERO, a, a, b).is_none());
    }
}
