//! The groom's own strands as follow strands of the guides (the default interpolation).
//!
//! Every input strand is assigned to its nearest guide (by root) and stored as the offsets of
//! its interpolating B-spline control points from its guide's, so the tessellated rest pose *is*
//! the input groom, and a strand moves with its guide when the guide moves. Offsets and the
//! fiber diameter are half floats (8 bytes a control point): the offsets are small next to the
//! scene, and the CPU reference below decodes the same halves as the evaluation shader.
//!
//! More strands than the groom has densify between real ones: a generated strand blends two
//! neighbouring input strands (root included) with a weight in [¼, ¾]. Fewer strands keep an
//! even subset per guide (each guide's strands are in a hashed order, so any prefix is spread)
//! and widen to keep the coverage. Mirrored by `glsl/tess/eval.glsl`.

use super::bspline::{eval_strand, interpolating_control_points, resample};
use super::follow::GuideSet;
use super::prep::KdTree;
use super::Groom;
use crate::geometry::rng::{pcg_hash, unit_float};
use glam::Vec3;
use half::f16;
use std::collections::TryReserveError;

/// Follow strands drawn by the `groom` interpolation, grouped by guide.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FollowStrands {
    /// Control points per strand: the guides' `points_per_guide + 2`.
    pub controls_per_strand: usize,
    /// Strands of guide `g` are `first[g]..first[g + 1]` (`guide_count + 1` entries).
    pub first: Vec<u32>,
    /// Per strand control point: half floats `(x, y)` and `(z, fiber diameter)` of the offset
    /// from the guide's control point, packed as GLSL's `packHalf2x16`.
    pub offsets: Vec<[u32; 2]>,
    /// Per strand: root color and opacity, `packUnorm4x8` of linear RGBA.
    pub colors: Vec<u32>,
    /// Strands of the input groom these stand for (the width scale of a subset is relative to
    /// it).
    pub input_strands: usize,
}

impl FollowStrands {
    /// Number of follow strands over all guides (one color per strand).
    pub fn strand_count(&self) -> usize {
        self.colors.len()
    }

    /// Strands per guide.
    pub fn per_guide(&self) -> Vec<u32> {
        self.first.windows(2).map(|w| w[1] - w[0]).collect()
    }

    /// The decoded offsets and diameters of strand `i`.
    pub fn decoded(&self, i: usize) -> Vec<(Vec3, f32)> {
        let n = self.controls_per_strand;
        self.offsets[i * n..(i + 1) * n]
            .iter()
            .map(|&[xy, zw]| {
                let (x, y) = unpack_half2(xy);
                let (z, w) = unpack_half2(zw);
                (Vec3::new(x, y, z), w)
            })
            .collect()
    }

    /// Largest offset of any control point of guide `g`'s strands from the guide's (how far
    /// its follow strands reach: the culling margin).
    pub fn reach(&self, g: usize) -> f32 {
        (self.first[g]..self.first[g + 1])
            .flat_map(|i| self.decoded(i as usize))
            .map(|(o, _)| o.length())
            .fold(0.0, f32::max)
    }
}

/// `packHalf2x16`: `a` in the low 16 bits.
pub fn pack_half2(a: f32, b: f32) -> u32 {
    f16::from_f32(a).to_bits() as u32 | (f16::from_f32(b).to_bits() as u32) << 16
}

/// `unpackHalf2x16`.
pub fn unpack_half2(v: u32) -> (f32, f32) {
    (
        f16::from_bits(v as u16).to_f32(),
        f16::from_bits((v >> 16) as u16).to_f32(),
    )
}

fn pack_unorm4(c: [f32; 4]) -> u32 {
    c.iter().enumerate().fold(0u32, |acc, (k, &x)| {
        acc | (((x.clamp(0.0, 1.0) * 255.0).round() as u32) << (8 * k))
    })
}

/// One strand's absolute control points and diameters before encoding.
struct Controls {
    points: Vec<Vec3>,
    thickness: Vec<f32>,
    color: [f32; 4],
}

/// The groom's strands as follow strands of `guides` (see the module docs).
pub fn from_groom(groom: &Groom, guides: &GuideSet) -> FollowStrands {
    let k = guides.points_per_guide;
    let roots: Vec<Vec3> = (0..guides.guide_count()).map(|g| guides.root(g)).collect();
    let tree = KdTree::new(&roots);
    let mut owned: Vec<Vec<usize>> = vec![Vec::new(); guides.guide_count()];
    for s in 0..groom.strand_count() {
        let root = groom.strand(s)[0];
        if let Some((g, _)) = tree.nearest(root) {
            owned[g as usize].push(s);
        }
    }
    // The groom is already in memory, so its own size is no risk here: plain allocation.
    let mut out = Encoder::new(guides, groom.strand_count(), groom.strand_count(), 1.0)
        .unwrap_or_else(|e| panic!("follow strands of a loaded groom: {e}"));
    for (g, list) in owned.iter_mut().enumerate() {
        // A hashed order: any prefix of a guide's strands is an even subset (LOD, --strands).
        list.sort_by_key(|&s| (pcg_hash(s as u32), s));
        for &s in list.iter() {
            out.push(&controls_of(groom, s, k), g);
        }
    }
    out.finish()
}

fn controls_of(groom: &Groom, s: usize, k: usize) -> Controls {
    let range = groom.strand_range(s);
    let (points, thickness) = resample(
        &groom.points[range.clone()],
        &groom.thickness[range.clone()],
        k,
    );
    let c = groom.colors[range.start];
    Controls {
        points: interpolating_control_points(&points),
        thickness,
        color: [c.x, c.y, c.z, 1.0 - groom.transparency[range.start]],
    }
}

/// Encodes strands one at a time as offsets from their guides (diameters times `width`), so
/// only the encoded result is held: 8 bytes a control point and 4 a strand
/// ([`FollowStrands::bytes_per_strand`]), not each strand's absolute points as well.
struct Encoder {
    out: FollowStrands,
    guide_controls: Vec<Vec<Vec3>>,
    width: f32,
}

impl Encoder {
    /// Room for `capacity` strands, reserved up front: an impossible size is an error here,
    /// not an abort halfway through.
    fn new(
        guides: &GuideSet,
        capacity: usize,
        input_strands: usize,
        width: f32,
    ) -> Result<Encoder, TryReserveError> {
        let n = guides.points_per_guide + 2;
        let mut out = FollowStrands {
            controls_per_strand: n,
            first: vec![0; guides.guide_count() + 1],
            input_strands,
            ..FollowStrands::default()
        };
        out.offsets.try_reserve_exact(capacity.saturating_mul(n))?;
        out.colors.try_reserve_exact(capacity)?;
        let guide_controls = (0..guides.guide_count())
            .map(|g| guides.control_points_of(g))
            .collect();
        Ok(Encoder {
            out,
            guide_controls,
            width,
        })
    }

    /// Appends strand `c` of guide `g` (guides in non-decreasing order).
    fn push(&mut self, c: &Controls, g: usize) {
        let n = self.out.controls_per_strand;
        self.out.first[g + 1] += 1;
        for (j, p) in c.points.iter().enumerate() {
            let o = *p - self.guide_controls[g][j];
            // Diameter of control point j: the resampled point it stands for (phantoms copy
            // their neighbour), as the guides' own control points do.
            let t = c.thickness[j.saturating_sub(1).min(n - 3)] * self.width;
            self.out
                .offsets
                .push([pack_half2(o.x, o.y), pack_half2(o.z, t)]);
        }
        self.out.colors.push(pack_unorm4(c.color));
    }

    fn finish(mut self) -> FollowStrands {
        for g in 0..self.out.first.len() - 1 {
            self.out.first[g + 1] += self.out.first[g];
        }
        self.out
    }
}

impl FollowStrands {
    /// Strand `i`'s absolute control points, given its guide's (`base`).
    fn absolute_points(&self, base: &[Vec3], i: usize) -> Vec<Vec3> {
        self.decoded(i)
            .iter()
            .zip(base)
            .map(|((o, _), b)| *b + *o)
            .collect()
    }

    fn controls(&self, base: &[Vec3], i: usize) -> Controls {
        let d = self.decoded(i);
        let c = self.colors[i];
        Controls {
            points: self.absolute_points(base, i),
            thickness: d[1..d.len() - 1].iter().map(|(_, t)| *t).collect(),
            color: std::array::from_fn(|k| ((c >> (8 * k)) & 0xff) as f32 / 255.0),
        }
    }

    /// Bytes of CPU memory one strand of guides with `points_per_guide` points takes
    /// (its offsets and color).
    pub fn bytes_per_strand(points_per_guide: usize) -> u64 {
        (points_per_guide as u64 + 2) * 8 + 4
    }

    /// `count` strands from these (see the module docs): an even subset, widened by
    /// `input / count`, or every strand plus generated ones between neighbours. Fails, having
    /// allocated nothing large, when the result cannot be reserved.
    pub fn resized(
        &self,
        guides: &GuideSet,
        count: usize,
    ) -> Result<FollowStrands, TryReserveError> {
        let have = self.strand_count();
        if count == have || have == 0 {
            return Ok(self.clone());
        }
        let width = if count < have {
            have as f32 / count.max(1) as f32
        } else {
            1.0
        };
        let mut out = Encoder::new(guides, count, self.input_strands, width)?;
        let per_guide = self.per_guide();
        let weights: Vec<f32> = per_guide.iter().map(|&c| c as f32).collect();
        let shares = super::apportion::distribute(count as u64, &weights);
        let roots: Vec<Vec3> = (0..have)
            .map(|i| guides.root(self.owner(i)) + self.decoded(i)[1].0)
            .collect();
        let tree = KdTree::new(&roots);
        // Each guide's control points once, not once per strand.
        let bases: Vec<Vec<Vec3>> = (0..guides.guide_count())
            .map(|g| guides.control_points_of(g))
            .collect();
        let mut near = Vec::new();
        for (g, (&m, &n)) in shares.iter().zip(&per_guide).enumerate() {
            let first = self.first[g] as usize;
            for j in 0..m as usize {
                let a = first + j % n as usize;
                let mut c = self.controls(&bases[g], a);
                if j >= n as usize {
                    // A generated strand between `a` and one of its nearest input neighbours.
                    let seed = pcg_hash(pcg_hash(a as u32) ^ j as u32);
                    tree.k_nearest(roots[a], 4, &mut near);
                    let pick = 1 + (seed as usize % near.len().saturating_sub(1).max(1));
                    if let Some(&(b, _)) = near.get(pick.min(near.len() - 1)) {
                        let b = b as usize;
                        let other = self.controls(&bases[self.owner(b)], b);
                        let w = 0.25 + 0.5 * unit_float(pcg_hash(seed));
                        for (p, q) in c.points.iter_mut().zip(&other.points) {
                            *p = p.lerp(*q, w);
                        }
                        for (t, u) in c.thickness.iter_mut().zip(&other.thickness) {
                            *t += (u - *t) * w;
                        }
                    }
                }
                out.push(&c, g);
            }
        }
        Ok(out.finish())
    }

    /// The guide that owns strand `i`.
    pub fn owner(&self, i: usize) -> usize {
        self.first.partition_point(|&f| f as usize <= i) - 1
    }
}

/// CPU reference of the evaluation shader: point at `s` (0 root … 1 tip) of follow strand `i`.
pub fn groom_strand_point(guides: &GuideSet, follow: &FollowStrands, i: usize, s: f32) -> Vec3 {
    let base = guides.control_points_of(follow.owner(i));
    eval_strand(&follow.absolute_points(&base, i), s)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn groom() -> Groom {
        let mut g = Groom::new();
        for i in 0..40 {
            let x = (i % 8) as f32 * 0.1;
            let z = (i / 8) as f32 * 0.1;
            for k in 0..6 {
                let t = k as f32;
                g.points.push(Vec3::new(
                    x + 0.05 * (t * 1.3 + i as f32).sin(),
                    -t * 0.3,
                    z,
                ));
                g.thickness.push(0.01);
                g.transparency.push(0.0);
                g.colors.push(Vec3::new(0.5, 0.3, 0.1));
            }
            g.end_strand();
        }
        g
    }

    fn guides(groom: &Groom) -> GuideSet {
        let pick = [0usize, 7, 32, 39, 20];
        let polylines: Vec<_> = pick
            .iter()
            .map(|&s| {
                let r = groom.strand_range(s);
                (
                    groom.points[r.clone()].to_vec(),
                    groom.thickness[r].to_vec(),
                    Vec3::ONE,
                    Vec3::Y,
                )
            })
            .collect();
        GuideSet::from_polylines(&polylines, vec![], 6)
    }

    #[test]
    fn the_rest_pose_is_the_input_groom() {
        let g = groom();
        let set = guides(&g);
        let f = from_groom(&g, &set);
        assert_eq!(f.strand_count(), 40);
        assert_eq!(f.first.last().copied(), Some(40));
        for i in 0..f.strand_count() {
            // Find which input strand this is by its root, then compare every input point.
            let root = groom_strand_point(&set, &f, i, 0.0);
            let s = (0..40)
                .min_by(|&a, &b| {
                    g.strand(a)[0]
                        .distance(root)
                        .total_cmp(&g.strand(b)[0].distance(root))
                })
                .unwrap();
            // Ends exactly (to half precision), and every resampled point on the polyline.
            let pts = g.strand(s);
            assert!(groom_strand_point(&set, &f, i, 1.0).distance(pts[5]) < 1e-3);
            for k in 0..=5 {
                let q = groom_strand_point(&set, &f, i, k as f32 / 5.0);
                let d = pts
                    .windows(2)
                    .map(|w| {
                        let t = ((q - w[0]).dot(w[1] - w[0]) / w[0].distance_squared(w[1]))
                            .clamp(0.0, 1.0);
                        q.distance(w[0].lerp(w[1], t))
                    })
                    .fold(f32::INFINITY, f32::min);
                assert!(d < 1e-3, "strand {s} point {k}: {d} off the input polyline");
            }
        }
    }

    #[test]
    fn resizing_keeps_every_guide_share_and_widens_subsets() {
        let g = groom();
        let set = guides(&g);
        let f = from_groom(&g, &set);
        let more = f.resized(&set, 100).unwrap();
        assert_eq!(more.strand_count(), 100);
        let fewer = f.resized(&set, 10).unwrap();
        assert_eq!(fewer.strand_count(), 10);
        let (_, t) = fewer.decoded(0)[2];
        assert!((t - 0.04).abs() < 1e-4, "4x fewer strands, 4x wider: {t}");
        // Generated strands lie between input strands: their roots stay within the groom.
        for i in 0..100 {
            let r = groom_strand_point(&set, &more, i, 0.0);
            assert!(r.x > -0.1 && r.x < 0.8 && r.z > -0.05 && r.z < 0.45 && r.y.abs() < 1e-3);
        }
    }

    #[test]
    fn halves_round_trip() {
        let v = pack_half2(0.5, -3.25);
        assert_eq!(unpack_half2(v), (0.5, -3.25));
    }
}
