//! The head's collision shape: a few spheres fitted automatically inside the head mesh (or,
//! without a mesh, one sphere under the guide roots), in the head's rest frame.
//!
//! Fitting: candidate centres on a grid over the mesh's bounds; a candidate is inside when it
//! lies behind its nearest vertex's normal, and its radius is the distance to that nearest
//! vertex (the largest sphere about it that no mesh vertex enters). The largest candidates are
//! kept greedily, skipping centres already inside a kept sphere, so a few spheres cover the
//! skull, the face and the neck. Inscribed spheres stay inside the mesh, so hair is never
//! pushed off a scalp it rests on; [`CollisionShape::margin`] lifts pushed vertices a little
//! above the spheres so follow strands between guides stay clear of the surface.

use crate::geometry::mesh::Mesh;
use crate::hair::prep::KdTree;
use glam::{DVec3, Vec3, Vec4};

/// The most spheres a shape has (the simulation's uniform block holds this many).
pub const MAX_SPHERES: usize = 8;
/// Grid cells per axis over the mesh's bounds when looking for sphere centres.
const GRID: usize = 14;

/// Spheres `(centre xyz, radius)` in the head's rest frame, scene units.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CollisionShape {
    /// At most [`MAX_SPHERES`] spheres, each `(centre xyz, radius)`.
    pub spheres: Vec<Vec4>,
    /// How far above a sphere a pushed-out vertex is put, scene units.
    pub margin: f32,
}

impl CollisionShape {
    /// Spheres inside `mesh` (see the module docs); `None` when no grid point lies inside it
    /// (an open or inverted mesh).
    pub fn fit_mesh(mesh: &Mesh, margin: f32) -> Option<CollisionShape> {
        if mesh.positions.len() < 4 || mesh.normals.len() != mesh.positions.len() {
            return None;
        }
        let tree = KdTree::new(&mesh.positions);
        let (lo, hi) = mesh.bounds();
        let cell = (hi - lo) / GRID as f32;
        let mut candidates: Vec<Vec4> = Vec::new();
        for i in 0..GRID {
            for j in 0..GRID {
                for k in 0..GRID {
                    let c = lo + cell * Vec3::new(i as f32 + 0.5, j as f32 + 0.5, k as f32 + 0.5);
                    let Some((v, d2)) = tree.nearest(c) else {
                        continue;
                    };
                    let v = v as usize;
                    if (c - mesh.positions[v]).dot(mesh.normals[v]) < 0.0 {
                        candidates.push(c.extend(d2.sqrt()));
                    }
                }
            }
        }
        // Largest first; ties by position so the fit is deterministic.
        candidates.sort_by(|a, b| {
            b.w.total_cmp(&a.w)
                .then(a.x.total_cmp(&b.x))
                .then(a.y.total_cmp(&b.y))
                .then(a.z.total_cmp(&b.z))
        });
        let mut spheres: Vec<Vec4> = Vec::new();
        // Spheres smaller than this add little and cost every vertex a test.
        let smallest = candidates.first()?.w * 0.35;
        for c in candidates {
            if spheres.len() == MAX_SPHERES || c.w < smallest {
                break;
            }
            let covered = spheres
                .iter()
                .any(|s| s.truncate().distance(c.truncate()) < s.w * 0.8);
            if !covered {
                spheres.push(c);
            }
        }
        Some(CollisionShape { spheres, margin })
    }

    /// One sphere fitted to the guide roots (least squares), shrunk so every root lies on or
    /// outside it: the scalp of a groom that comes without a head mesh.
    pub fn fit_roots(roots: &[Vec3], margin: f32) -> Option<CollisionShape> {
        let points: Vec<DVec3> = roots.iter().map(|p| p.as_dvec3()).collect();
        let (centre, _) = crate::hair::orient::fit_sphere(&points)?;
        let centre = centre.as_vec3();
        let inner = roots
            .iter()
            .map(|r| r.distance(centre))
            .fold(f32::INFINITY, f32::min);
        (inner.is_finite() && inner > 0.0).then(|| CollisionShape {
            spheres: vec![centre.extend(inner * 0.98)],
            margin,
        })
    }

    /// The centre of the shape (mean of the sphere centres weighted by volume): the pivot of
    /// scripted motions.
    pub fn centre(&self) -> Option<Vec3> {
        let w: f32 = self.spheres.iter().map(|s| s.w.powi(3)).sum();
        (w > 0.0).then(|| {
            self.spheres
                .iter()
                .map(|s| s.truncate() * s.w.powi(3))
                .sum::<Vec3>()
                / w
        })
    }

    /// How deep `p` (rest frame) lies inside the shape: > 0 inside a sphere, scene units.
    pub fn depth(&self, p: Vec3) -> f32 {
        self.spheres
            .iter()
            .map(|s| s.w - p.distance(s.truncate()))
            .fold(f32::NEG_INFINITY, f32::max)
    }
}

/// Pushes `p` out of every sphere (already moved to the head's current pose) in order, to the
/// sphere's radius + `margin`; mirrored by `push_out` in `glsl/simulation/step.comp`. One pass: a
/// point pushed into an overlapping sphere stays there (callers pass again).
pub fn push_out(p: Vec3, spheres: &[Vec4], margin: f32) -> Vec3 {
    let mut p = p;
    for s in spheres {
        let d = p - s.truncate();
        let r = s.w + margin;
        let len2 = d.length_squared();
        if len2 < r * r && len2 > 1e-20 {
            p = s.truncate() + d * (r / len2.sqrt());
        }
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spheres_fit_inside_the_procedural_head() {
        let head = crate::geometry::head::HeadShape::default();
        let mesh = head.mesh(48);
        let shape = CollisionShape::fit_mesh(&mesh, 0.0).expect("a closed head");
        assert!(!shape.spheres.is_empty() && shape.spheres.len() <= MAX_SPHERES);
        // No mesh vertex inside any sphere (inscribed), and the largest fills a fair part of it.
        for v in &mesh.positions {
            assert!(
                shape.depth(*v) <= 1e-4,
                "vertex {v} inside by {}",
                shape.depth(*v)
            );
        }
        let (lo, hi) = mesh.bounds();
        assert!(shape.spheres[0].w > 0.25 * (hi - lo).min_element());
    }

    #[test]
    fn pushed_points_end_outside() {
        let spheres = [Vec4::new(0.0, 0.0, 0.0, 1.0), Vec4::new(3.0, 0.0, 0.0, 1.0)];
        let p = push_out(Vec3::new(0.2, 0.1, 0.0), &spheres, 0.01);
        assert!((p.length() - 1.01).abs() < 1e-5 && p.distance(Vec3::new(3.0, 0.0, 0.0)) >= 1.0);
        assert_eq!(
            push_out(Vec3::new(0.0, 3.0, 0.0), &spheres, 0.0),
            Vec3::new(0.0, 3.0, 0.0)
        );
    }
}
