//! Follow strands: the strands the tessellation stages generate around guide strands, and the
//! CPU reference of that generation (mirrored by `glsl/common/strand.glsl`).
//!
//! A follow strand's identity is `(owner, line)`: the owner is its guide (single-strand mode) or
//! its growth-mesh triangle (multi-strand mode) and `line` its isoline index within the owner.
//! Every random choice derives from [`strand_seed`] of that pair, never from per-patch or
//! per-draw state, so a strand is the same in every patch of its owner and never breaks at patch
//! boundaries.

use super::bspline::{eval_strand, interpolating_control_points, resample};
use super::follow_groom::FollowStrands;
use crate::geometry::rng::{pcg_hash, unit_float};
use glam::{Vec2, Vec3};

/// Guide strands ready for the GPU: all resampled to the same point count, with the growth mesh
/// that connects their roots.
#[derive(Debug, Clone)]
pub struct GuideSet {
    /// Points per guide (the same for all), ≥ 2.
    pub points_per_guide: usize,
    /// `points_per_guide` points per guide, root first.
    pub points: Vec<Vec3>,
    /// Fiber diameter per point, scene units.
    pub thickness: Vec<f32>,
    /// Linear RGB per guide (its root color).
    pub colors: Vec<Vec3>,
    /// Growth-mesh normal at each guide root (unit).
    pub normals: Vec<Vec3>,
    /// Growth-mesh triangles, as indices of their 3 guides.
    pub triangles: Vec<[u32; 3]>,
    /// The groom's strands relative to these guides (empty until [`GuideSet::attach_groom`]).
    pub follow: FollowStrands,
    /// Per guide, the radius of the disc its single-strand follow strands fill: that of the
    /// input strands it stands for (`√2 ×` their RMS root distance, the radius of a uniform
    /// disc with that RMS); empty without a groom.
    pub follow_radius: Vec<f32>,
}

impl GuideSet {
    /// Number of guide strands.
    pub fn guide_count(&self) -> usize {
        self.colors.len()
    }

    /// The `points_per_guide` points of guide `g`, root first.
    pub fn guide(&self, g: usize) -> &[Vec3] {
        &self.points[g * self.points_per_guide..(g + 1) * self.points_per_guide]
    }

    /// Root point of guide `g` (its first point).
    pub fn root(&self, g: usize) -> Vec3 {
        self.points[g * self.points_per_guide]
    }

    /// Builds a set from guide polylines of any point counts, resampling each to `points`.
    pub fn from_polylines(
        guides: &[(Vec<Vec3>, Vec<f32>, Vec3, Vec3)],
        triangles: Vec<[u32; 3]>,
        points: usize,
    ) -> GuideSet {
        let n = points.max(2);
        let mut set = GuideSet {
            points_per_guide: n,
            points: vec![],
            thickness: vec![],
            colors: vec![],
            normals: vec![],
            triangles,
            follow: FollowStrands::default(),
            follow_radius: vec![],
        };
        for (pts, th, color, normal) in guides {
            let (p, t) = resample(pts, th, n);
            set.points.extend(p);
            set.thickness.extend(t);
            set.colors.push(*color);
            set.normals.push(normal.normalize_or(Vec3::Y));
        }
        set
    }

    /// The guides and growth mesh of a preprocessing run, resampled to the longest guide's point
    /// count (so one patch layout fits all).
    pub fn from_prepared(prepared: &super::prep::Prepared) -> GuideSet {
        let points = prepared
            .guides
            .iter()
            .map(|g| g.points.len())
            .max()
            .unwrap_or(2);
        GuideSet::from_prepared_with(prepared, points)
    }

    /// [`GuideSet::from_prepared`] for `groom`, with its strands attached: every curve gets
    /// the point count of the groom's longest strand (so no strand loses detail), at most
    /// [`MAX_POINTS_PER_STRAND`].
    pub fn for_groom(prepared: &super::prep::Prepared, groom: &super::Groom) -> GuideSet {
        let points = (0..groom.strand_count())
            .map(|s| groom.strand_range(s).len())
            .max()
            .unwrap_or(2)
            .clamp(2, MAX_POINTS_PER_STRAND);
        let mut set = GuideSet::from_prepared_with(prepared, points);
        set.attach_groom(groom);
        set
    }

    fn from_prepared_with(prepared: &super::prep::Prepared, points: usize) -> GuideSet {
        let guides: Vec<_> = prepared
            .guides
            .iter()
            .map(|g| {
                (
                    g.points.clone(),
                    g.thickness.clone(),
                    g.colors.first().copied().unwrap_or(Vec3::ONE),
                    g.normal,
                )
            })
            .collect();
        GuideSet::from_polylines(&guides, prepared.growth_mesh.triangles.clone(), points)
    }

    /// Expresses `groom`'s strands relative to these guides (the `groom` interpolation) and
    /// measures each guide's follow radius from the strands it stands for.
    pub fn attach_groom(&mut self, groom: &super::Groom) {
        self.follow = super::follow_groom::from_groom(groom, self);
        self.follow_radius = (0..self.guide_count())
            .map(|g| {
                let range = self.follow.first[g] as usize..self.follow.first[g + 1] as usize;
                let n = range.len().max(1) as f32;
                let mean_sq: f32 = range
                    .map(|i| self.follow.decoded(i)[1].0.length_squared())
                    .sum::<f32>()
                    / n;
                (2.0 * mean_sq).sqrt()
            })
            .collect();
    }

    /// The padded B-spline control points of guide `g` (`points_per_guide + 2`): the curve
    /// passes through every point of the guide.
    pub fn control_points_of(&self, g: usize) -> Vec<Vec3> {
        interpolating_control_points(self.guide(g))
    }

    /// Padded control points of every guide, `points_per_guide + 2` each, with thickness in w.
    pub fn control_points(&self) -> Vec<[f32; 4]> {
        let n = self.points_per_guide;
        let mut out = Vec::with_capacity(self.guide_count() * (n + 2));
        for g in 0..self.guide_count() {
            let th = &self.thickness[g * n..(g + 1) * n];
            let padded = self.control_points_of(g);
            for (k, p) in padded.iter().enumerate() {
                let t = th[k.saturating_sub(1).min(n - 1)];
                out.push([p.x, p.y, p.z, t]);
            }
        }
        out
    }

    /// Per guide, up to [`FAN_SIZE`] growth-mesh triangles around its root (the largest when it
    /// has more) and their count in the last slot: where single-strand roots are projected.
    pub fn fans(&self) -> Vec<[u32; FAN_SIZE + 1]> {
        let mut fans: Vec<Vec<u32>> = vec![Vec::new(); self.guide_count()];
        for (t, tri) in self.triangles.iter().enumerate() {
            for &g in tri {
                fans[g as usize].push(t as u32);
            }
        }
        fans.into_iter()
            .map(|mut f| {
                f.sort_by(|&a, &b| {
                    self.triangle_area(b as usize)
                        .total_cmp(&self.triangle_area(a as usize))
                        .then(a.cmp(&b))
                });
                f.truncate(FAN_SIZE);
                let mut out = [0u32; FAN_SIZE + 1];
                out[..f.len()].copy_from_slice(&f);
                out[FAN_SIZE] = f.len() as u32;
                out
            })
            .collect()
    }

    /// Area of growth-mesh triangle `t`.
    pub fn triangle_area(&self, t: usize) -> f32 {
        let [a, b, c] = self.triangles[t].map(|g| self.root(g as usize));
        0.5 * (b - a).cross(c - a).length()
    }
}

/// How follow strands are placed (single-strand interpolation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FollowParams {
    /// Radius of the disc around every guide root, scene units; `None`: each guide's own
    /// [`GuideSet::follow_radius`], measured from the strands it stands for.
    pub radius: Option<f32>,
    /// Offset scale at the tip relative to the root: > 1 spreads, < 1 clumps (single-strand).
    pub tip_spread: f32,
    /// Strands are shortened by up to this fraction (0 = all full length, the default: the
    /// guides are input strands, so their lengths are the groom's).
    pub length_jitter: f32,
}

impl Default for FollowParams {
    fn default() -> Self {
        FollowParams {
            radius: None,
            tip_spread: 1.3,
            length_jitter: 0.0,
        }
    }
}

impl GuideSet {
    /// The single-strand disc radius of guide `g` under `params`; without a measured radius
    /// (no groom attached), half the distance to the nearest other guide root.
    pub fn radius(&self, g: usize, params: &FollowParams) -> f32 {
        if let Some(r) = params.radius {
            return r;
        }
        if let Some(&r) = self.follow_radius.get(g) {
            return r;
        }
        let root = self.root(g);
        let nearest = (0..self.guide_count())
            .filter(|&h| h != g)
            .map(|h| self.root(h).distance(root))
            .fold(f32::INFINITY, f32::min);
        if nearest.is_finite() {
            0.5 * nearest
        } else {
            0.0
        }
    }
}

/// The most B-spline points a tessellated strand keeps (longer strands are resampled): one
/// patch per segment, and patch tables grow with it.
pub const MAX_POINTS_PER_STRAND: usize = 64;

/// Growth-mesh triangles kept per guide for projecting single-strand roots (fits a `uvec4[2]`).
pub const FAN_SIZE: usize = 7;

/// Salt that keeps multi-strand identities apart from single-strand ones.
pub const MULTI_SALT: u32 = 0x8000_0000;

/// The seed of follow strand `(owner, line)`; mirrored in GLSL.
pub fn strand_seed(owner: u32, line: u32) -> u32 {
    pcg_hash(pcg_hash(owner) ^ line)
}

/// The `k`-th random number in [0, 1) of a strand.
pub fn strand_random(seed: u32, k: u32) -> f32 {
    unit_float(pcg_hash(seed.wrapping_add(k)))
}

/// An orthonormal basis of the plane perpendicular to unit `n` (same construction as GLSL).
pub fn tangent_basis(n: Vec3) -> (Vec3, Vec3) {
    let a = if n.y.abs() < 0.9 { Vec3::Y } else { Vec3::X };
    let b1 = n.cross(a).normalize();
    (b1, n.cross(b1))
}

/// Root offset of a single-strand follow strand: uniform in the disc of `radius`.
pub fn disc_offset(seed: u32, normal: Vec3, radius: f32) -> Vec3 {
    let r = radius * strand_random(seed, 0).sqrt();
    let phi = std::f32::consts::TAU * strand_random(seed, 1);
    let (b1, b2) = tangent_basis(normal);
    r * (phi.cos() * b1 + phi.sin() * b2)
}

/// Uniform barycentric coordinates of a multi-strand follow strand (folded square sampling).
pub fn barycentric(seed: u32) -> Vec3 {
    let mut uv = Vec2::new(strand_random(seed, 0), strand_random(seed, 1));
    if uv.x + uv.y > 1.0 {
        uv = Vec2::ONE - uv;
    }
    Vec3::new(1.0 - uv.x - uv.y, uv.x, uv.y)
}

/// Fraction of its guide's length a follow strand keeps, in `[1 − jitter, 1]`.
pub fn length_fraction(seed: u32, jitter: f32) -> f32 {
    1.0 - jitter * strand_random(seed, 2)
}

/// Where the line `root + offset + λ·normal` meets triangle `abc`, if it does (edges included
/// with a small tolerance so neighbouring triangles leave no gap).
pub fn project_on_triangle(point: Vec3, normal: Vec3, a: Vec3, b: Vec3, c: Vec3) -> Option<Vec3> {
    let n = (b - a).cross(c - a);
    let denom = n.dot(normal);
    if denom.abs() < 1e-12 {
        return None;
    }
    let q = point + normal * ((a - point).dot(n) / denom);
    let eps = -1e-5 * n.length_squared();
    let inside = (b - a).cross(q - a).dot(n) >= eps
        && (c - b).cross(q - b).dot(n) >= eps
        && (a - c).cross(q - c).dot(n) >= eps;
    inside.then_some(q)
}

/// Halvings tried before a root that falls off the growth mesh (past the hairline) gives up
/// and sits on its guide's root.
pub const ROOT_PROJECTION_TRIES: u32 = 4;

/// The disc offset of a single-strand root, projected along the guide normal onto the growth
/// mesh around the guide (its fan), so the root lies on the mesh; offsets that leave the mesh
/// are halved until they land on it. Guides without triangles keep the tangent-plane offset.
pub fn offset_on_mesh(set: &GuideSet, fan: &[u32; FAN_SIZE + 1], g: usize, offset: Vec3) -> Vec3 {
    let count = fan[FAN_SIZE] as usize;
    if count == 0 {
        return offset;
    }
    let (root, normal) = (set.root(g), set.normals[g]);
    let mut o = offset;
    for _ in 0..ROOT_PROJECTION_TRIES {
        for &t in &fan[..count] {
            let [a, b, c] = set.triangles[t as usize].map(|i| set.root(i as usize));
            if let Some(q) = project_on_triangle(root + o, normal, a, b, c) {
                return q - root;
            }
        }
        o *= 0.5;
    }
    Vec3::ZERO
}

/// CPU reference: point at parameter `s` (0 root … 1 full guide length) of single-strand follow
/// strand `line` of guide `g` (`fan` = `set.fans()[g]`).
pub fn single_strand_point(
    set: &GuideSet,
    params: &FollowParams,
    fan: &[u32; FAN_SIZE + 1],
    g: usize,
    line: u32,
    s: f32,
) -> Vec3 {
    let seed = strand_seed(g as u32, line);
    let offset = offset_on_mesh(
        set,
        fan,
        g,
        disc_offset(seed, set.normals[g], set.radius(g, params)),
    );
    let spread = 1.0 + (params.tip_spread - 1.0) * s;
    eval_strand(&set.control_points_of(g), s) + offset * spread
}

/// CPU reference: point at `s` of multi-strand follow strand `line` of triangle `t`
/// (Tariq & Bavoil 2008: the barycentric blend of the triangle's three guides).
pub fn multi_strand_point(set: &GuideSet, t: usize, line: u32, s: f32) -> Vec3 {
    let w = barycentric(strand_seed(t as u32 | MULTI_SALT, line));
    let tri = set.triangles[t];
    (0..3)
        .map(|k| w[k] * eval_strand(&set.control_points_of(tri[k] as usize), s))
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set() -> GuideSet {
        let g = |x: f32| {
            (
                vec![
                    Vec3::new(x, 0.0, 0.0),
                    Vec3::new(x, -1.0, 0.1),
                    Vec3::new(x, -2.0, 0.3),
                ],
                vec![0.02, 0.015, 0.01],
                Vec3::ONE,
                Vec3::Y,
            )
        };
        GuideSet::from_polylines(&[g(0.0), g(1.0), g(0.5)], vec![[0, 1, 2]], 5)
    }

    #[test]
    fn identities_do_not_depend_on_the_patch() {
        // The offset is a function of (guide, line) only: evaluating at both ends of a patch
        // boundary gives the same point.
        let s = set();
        let p = FollowParams::default();
        let joint = 1.0 / 4.0;
        let fan = s.fans()[1];
        let a = single_strand_point(&s, &p, &fan, 1, 7, joint - 1e-7);
        let b = single_strand_point(&s, &p, &fan, 1, 7, joint + 1e-7);
        assert!(a.distance(b) < 1e-4);
    }

    #[test]
    fn single_strand_roots_lie_in_the_disc_and_plane() {
        let s = set();
        let p = FollowParams::default();
        let fan = s.fans()[0];
        for line in 0..200 {
            let root = single_strand_point(&s, &p, &fan, 0, line, 0.0);
            let d = root - s.root(0);
            assert!(d.length() <= s.radius(0, &p) * 1.0001);
            // The guides' roots span the plane y = 0: projected roots stay in it.
            assert!(d.dot(s.normals[0]).abs() < 1e-5);
            assert!(root.x >= -1e-5 && root.x <= 1.0 + 1e-5);
        }
    }

    #[test]
    fn multi_strand_roots_lie_in_their_triangle() {
        let s = set();
        for line in 0..200 {
            let w = barycentric(strand_seed(MULTI_SALT, line));
            assert!(w.min_element() >= 0.0 && (w.element_sum() - 1.0).abs() < 1e-6);
            let root = multi_strand_point(&s, 0, line, 0.0);
            assert!(root.y.abs() < 1e-6 && root.z.abs() < 1e-6 && (0.0..=1.0).contains(&root.x));
        }
    }

    #[test]
    fn control_points_are_padded_per_guide() {
        let s = set();
        let c = s.control_points();
        assert_eq!(c.len(), 3 * 7);
        // Phantom before the root mirrors the first segment.
        let root = Vec3::from_slice(&c[1][..3]);
        let phantom = Vec3::from_slice(&c[0][..3]);
        let next = Vec3::from_slice(&c[2][..3]);
        assert!((phantom - (2.0 * root - next)).length() < 1e-6);
    }
}
