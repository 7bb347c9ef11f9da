//! TressFX's follow hairs: the strands TressFX generates around each guide strand of a `.tfx`
//! at load time (`TressFXAsset::GenerateFollowHairs` in AMD's TressFX 4.1, the same in
//! TressFX 3's loader).
//!
//! For every guide, each of its `per_guide` follow hairs takes one random root offset, uniform
//! in the square `[-radius, radius]²` of the plane perpendicular to the guide's first segment
//! (the basis of TressFX's `GetTangentVectors`), and vertex `k` of `N` is the guide's vertex `k`
//! plus that offset times `1 + tip_separation · k / N`: the follow hair parts from its guide
//! toward the tip. The strands are interleaved as TressFX stores them: each guide, then its
//! follow hairs. TressFX draws its offsets from C's unseeded `rand()`; here they come from a
//! generator seeded by the guide's index, so a groom is the same on every run and machine.

use glam::Vec3;

use crate::geometry::rng::Rng;
use crate::hair::prep::KdTree;
use crate::hair::Groom;

/// The three parameters of TressFX's generation, resolved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FollowHairs {
    /// Follow hairs per guide (`numFollowHairsPerGuideHair`); 0 draws the guides alone.
    pub per_guide: u32,
    /// Half-width of the square of root offsets (`maxRadiusAroundGuideHair`), scene units.
    pub radius: f32,
    /// How much farther apart the tips are than the roots (`tipSeparationFactor`): the offset
    /// grows by this factor from root to tip.
    pub tip_separation: f32,
}

/// TressFX's `GetTangentVectors`: an orthonormal pair perpendicular to the unit vector `n`.
pub fn tangent_vectors(n: Vec3) -> (Vec3, Vec3) {
    if n.z.abs() > 0.707 {
        let a = n.y * n.y + n.z * n.z;
        let k = 1.0 / a.sqrt();
        let t0 = Vec3::new(0.0, -n.z * k, n.y * k);
        (t0, Vec3::new(a * k, -n.x * t0.z, n.x * t0.y))
    } else {
        let a = n.x * n.x + n.y * n.y;
        let k = 1.0 / a.sqrt();
        let t0 = Vec3::new(-n.y * k, n.x * k, 0.0);
        (t0, Vec3::new(-n.z * t0.y, n.z * t0.x, a * k))
    }
}

/// The offset of follow hair `j` of guide `guide` at its root: in the plane of `t0` and `t1`.
pub fn root_offset(guide: usize, j: u32, radius: f32, (t0, t1): (Vec3, Vec3)) -> Vec3 {
    let mut rng = Rng::new(((guide as u64) << 20) ^ u64::from(j) ^ 0x7f4a_7c15_5eed);
    let a = rng.range(-radius, radius);
    let b = rng.range(-radius, radius);
    a * t0 + b * t1
}

/// `guides` with `p.per_guide` follow hairs after each guide, as TressFX generates them. Every
/// attribute of a follow hair's vertex is its guide vertex's.
pub fn generate(guides: &Groom, p: &FollowHairs) -> Groom {
    let mut out = Groom::new();
    let copies = 1 + p.per_guide as usize;
    out.points.reserve(guides.point_count() * copies);
    for g in 0..guides.strand_count() {
        let range = guides.strand_range(g);
        let strand = &guides.points[range.clone()];
        let n = strand.len();
        let axis = (strand.get(1).copied().unwrap_or(strand[0]) - strand[0]).normalize_or_zero();
        let basis = if axis == Vec3::ZERO {
            (Vec3::X, Vec3::Z)
        } else {
            tangent_vectors(axis)
        };
        for j in 0..=p.per_guide {
            let offset = if j == 0 {
                Vec3::ZERO
            } else {
                root_offset(g, j, p.radius, basis)
            };
            for (k, i) in range.clone().enumerate() {
                let factor = 1.0 + p.tip_separation * k as f32 / n as f32;
                out.points.push(guides.points[i] + offset * factor);
                out.thickness.push(guides.thickness[i]);
                out.transparency.push(guides.transparency[i]);
                out.colors.push(guides.colors[i]);
            }
            out.end_strand();
        }
    }
    out
}

/// The median distance from a guide's root to the nearest other guide root (roots at the same
/// place not counted); `None` with fewer than two distinct roots.
pub fn median_root_spacing(guides: &Groom) -> Option<f32> {
    let roots: Vec<Vec3> = (0..guides.strand_count())
        .map(|g| guides.points[guides.strand_range(g).start])
        .collect();
    let tree = KdTree::new(&roots);
    let mut nearest: Vec<f32> = roots
        .iter()
        .filter_map(|&q| tree.nearest_filtered(q, |j| roots[j as usize] != q))
        .map(|(_, d2)| d2.sqrt())
        .collect();
    if nearest.is_empty() {
        return None;
    }
    nearest.sort_by(f32::total_cmp);
    Some(nearest[nearest.len() / 2])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn guides() -> Groom {
        let mut g = Groom::new();
        for s in 0..3 {
            for k in 0..8 {
                let x = s as f32 * 2.0;
                g.points.push(Vec3::new(x, -(k as f32), 0.3 * k as f32));
                g.thickness.push(0.01 * (k + 1) as f32);
                g.transparency.push(0.0);
                g.colors.push(Vec3::new(0.1 * s as f32, 0.2, 0.3));
            }
            g.end_strand();
        }
        g
    }

    #[test]
    fn tangent_vectors_are_an_orthonormal_basis_of_the_normal_plane() {
        for n in [
            Vec3::X,
            Vec3::Y,
            Vec3::Z,
            -Vec3::Z,
            Vec3::new(1.0, 2.0, -3.0).normalize(),
        ] {
            let (t0, t1) = tangent_vectors(n);
            for (a, b) in [(t0, n), (t1, n), (t0, t1)] {
                assert!(a.dot(b).abs() < 1e-6, "{n}");
            }
            assert!((t0.length() - 1.0).abs() < 1e-6 && (t1.length() - 1.0).abs() < 1e-6);
        }
    }

    /// The CPU reference of TressFX's generation, vertex by vertex: interleaving, the square
    /// in the normal plane, the growth toward the tip, the copied attributes.
    #[test]
    fn follow_hairs_are_generated_as_tressfx_generates_them() {
        let g = guides();
        let p = FollowHairs {
            per_guide: 5,
            radius: 0.4,
            tip_separation: 2.0,
        };
        let out = generate(&g, &p);
        assert_eq!(out.strand_count(), 3 * 6);
        assert!(out.validate().is_ok());
        for s in 0..g.strand_count() {
            let guide = g.strand(s);
            let axis = (guide[1] - guide[0]).normalize();
            let (t0, t1) = tangent_vectors(axis);
            assert_eq!(out.strand(s * 6), guide, "the guide comes first, unchanged");
            let mut offsets = Vec::new();
            for j in 1..6 {
                let follow = out.strand(s * 6 + j);
                let offset = follow[0] - guide[0];
                assert!(offset.dot(axis).abs() < 1e-5, "in the plane of the root");
                assert!(offset.dot(t0).abs() <= 0.4 + 1e-6 && offset.dot(t1).abs() <= 0.4 + 1e-6);
                for (k, (f, v)) in follow.iter().zip(guide).enumerate() {
                    let want = *v + offset * (1.0 + 2.0 * k as f32 / 8.0);
                    assert!(f.distance(want) < 1e-5, "vertex {k}");
                }
                let first = out.strand_range(s * 6 + j).start;
                let guide_first = g.strand_range(s).start;
                assert_eq!(
                    out.thickness[first..first + 8],
                    g.thickness[guide_first..guide_first + 8]
                );
                assert_eq!(out.colors[first], g.colors[guide_first]);
                offsets.push(offset);
            }
            // Distinct offsets, spread over the square rather than bunched.
            let spread = offsets.iter().map(|o| o.length()).fold(0.0f32, f32::max);
            assert!(spread > 0.1, "{offsets:?}");
        }
        // The same groom every time.
        assert_eq!(generate(&g, &p).points, out.points);
        let none = generate(&g, &FollowHairs { per_guide: 0, ..p });
        assert_eq!(none.points, g.points);
    }

    #[test]
    fn root_spacing_is_the_nearest_neighbour_median() {
        assert_eq!(median_root_spacing(&guides()), Some(2.0));
    }
}
