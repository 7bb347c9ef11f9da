//! A static 3D kd-tree over points (strand roots, guide roots, triangle centroids).
//!
//! Built once, queried many times: every per-strand query in the preprocessing (guide spacing,
//! variation weights, nearest unused strand, reconstruction error, coverage) goes through it so
//! that nothing is O(strands × guides).
//!
//! Layout: an implicit balanced tree over a permuted copy of the points. The subtree over
//! `[lo, hi)` splits at `mid = (lo + hi) / 2` on `axis[mid]` (the axis of largest extent);
//! everything in `[lo, mid)` is `<=` the split point on that axis, everything in `(mid, hi)` is
//! `>=`. Subtrees of at most [`LEAF`] points are scanned linearly. Recursion depth is
//! `log2(n / LEAF)`, so queries never overflow the stack.

use glam::Vec3;

/// Largest subtree scanned linearly.
const LEAF: usize = 8;

pub(crate) struct KdTree {
    /// Points in tree order.
    pts: Vec<Vec3>,
    /// `idx[k]` is the caller's index of `pts[k]`.
    idx: Vec<u32>,
    /// Split axis (0, 1, 2) of the subtree whose midpoint is `k`; unused for leaves.
    axis: Vec<u8>,
}

impl KdTree {
    /// Builds a tree over `points`; query results are indices into `points`.
    /// Non-finite points must be filtered out by the caller ([`Groom::validate`] does).
    ///
    /// [`Groom::validate`]: crate::hair::Groom::validate
    pub fn new(points: &[Vec3]) -> Self {
        let mut items: Vec<(Vec3, u32)> = points
            .iter()
            .enumerate()
            .map(|(i, &p)| (p, i as u32))
            .collect();
        let mut axis = vec![0u8; items.len()];
        build(&mut items, 0, &mut axis);
        KdTree {
            pts: items.iter().map(|x| x.0).collect(),
            idx: items.iter().map(|x| x.1).collect(),
            axis,
        }
    }

    pub fn len(&self) -> usize {
        self.pts.len()
    }

    /// Nearest point accepted by `keep`, as `(index, squared distance)`; `None` when `keep`
    /// rejects every point. Rejected points are skipped without ending the search, so this is
    /// exact (used for "nearest unused strand").
    pub fn nearest_filtered(&self, q: Vec3, keep: impl Fn(u32) -> bool) -> Option<(u32, f32)> {
        let mut best = (u32::MAX, f32::INFINITY);
        self.nearest_rec(0, self.pts.len(), q, &keep, &mut best);
        (best.0 != u32::MAX).then_some(best)
    }

    /// Nearest point, as `(index, squared distance)`; `None` only for an empty tree.
    pub fn nearest(&self, q: Vec3) -> Option<(u32, f32)> {
        self.nearest_filtered(q, |_| true)
    }

    fn nearest_rec(
        &self,
        lo: usize,
        hi: usize,
        q: Vec3,
        keep: &impl Fn(u32) -> bool,
        best: &mut (u32, f32),
    ) {
        if hi - lo <= LEAF {
            for k in lo..hi {
                let d = self.pts[k].distance_squared(q);
                if d < best.1 && keep(self.idx[k]) {
                    *best = (self.idx[k], d);
                }
            }
            return;
        }
        let mid = (lo + hi) / 2;
        let a = self.axis[mid] as usize;
        let diff = q[a] - self.pts[mid][a];
        let d = self.pts[mid].distance_squared(q);
        if d < best.1 && keep(self.idx[mid]) {
            *best = (self.idx[mid], d);
        }
        let (first, second) = if diff < 0.0 {
            ((lo, mid), (mid + 1, hi))
        } else {
            ((mid + 1, hi), (lo, mid))
        };
        self.nearest_rec(first.0, first.1, q, keep, best);
        if diff * diff < best.1 {
            self.nearest_rec(second.0, second.1, q, keep, best);
        }
    }

    /// Calls `f(index, squared distance)` for every point with squared distance `< r2`.
    pub fn for_each_within(&self, q: Vec3, r2: f32, f: &mut impl FnMut(u32, f32)) {
        self.within_rec(0, self.pts.len(), q, r2, f);
    }

    fn within_rec(&self, lo: usize, hi: usize, q: Vec3, r2: f32, f: &mut impl FnMut(u32, f32)) {
        if hi - lo <= LEAF {
            for k in lo..hi {
                let d = self.pts[k].distance_squared(q);
                if d < r2 {
                    f(self.idx[k], d);
                }
            }
            return;
        }
        let mid = (lo + hi) / 2;
        let a = self.axis[mid] as usize;
        let diff = q[a] - self.pts[mid][a];
        let d = self.pts[mid].distance_squared(q);
        if d < r2 {
            f(self.idx[mid], d);
        }
        // Left holds coordinates <= the split, right >= it.
        if diff < 0.0 || diff * diff < r2 {
            self.within_rec(lo, mid, q, r2, f);
        }
        if diff >= 0.0 || diff * diff < r2 {
            self.within_rec(mid + 1, hi, q, r2, f);
        }
    }

    /// The `k` nearest points as `(index, squared distance)`, nearest first, written into `out`
    /// (cleared first; fewer than `k` when the tree is smaller).
    pub fn k_nearest(&self, q: Vec3, k: usize, out: &mut Vec<(u32, f32)>) {
        out.clear();
        if k == 0 {
            return;
        }
        self.knn_rec(0, self.pts.len(), q, k, out);
    }

    fn knn_rec(&self, lo: usize, hi: usize, q: Vec3, k: usize, out: &mut Vec<(u32, f32)>) {
        if hi - lo <= LEAF {
            for j in lo..hi {
                push_bounded(out, k, (self.idx[j], self.pts[j].distance_squared(q)));
            }
            return;
        }
        let mid = (lo + hi) / 2;
        let a = self.axis[mid] as usize;
        let diff = q[a] - self.pts[mid][a];
        push_bounded(out, k, (self.idx[mid], self.pts[mid].distance_squared(q)));
        let (first, second) = if diff < 0.0 {
            ((lo, mid), (mid + 1, hi))
        } else {
            ((mid + 1, hi), (lo, mid))
        };
        self.knn_rec(first.0, first.1, q, k, out);
        let worst = if out.len() < k {
            f32::INFINITY
        } else {
            out[k - 1].1
        };
        if diff * diff < worst {
            self.knn_rec(second.0, second.1, q, k, out);
        }
    }
}

/// Inserts into a list sorted by distance, keeping at most `k` entries (k is small: ≤ 64).
fn push_bounded(out: &mut Vec<(u32, f32)>, k: usize, item: (u32, f32)) {
    if out.len() == k {
        if item.1 >= out[k - 1].1 {
            return;
        }
        out.pop();
    }
    let pos = out.partition_point(|e| e.1 <= item.1);
    out.insert(pos, item);
}

fn build(items: &mut [(Vec3, u32)], offset: usize, axis: &mut [u8]) {
    if items.len() <= LEAF {
        return;
    }
    let (lo, hi) = items.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), it| (lo.min(it.0), hi.max(it.0)),
    );
    let ext = hi - lo;
    let a = if ext.x >= ext.y && ext.x >= ext.z {
        0
    } else if ext.y >= ext.z {
        1
    } else {
        2
    };
    let mid = items.len() / 2;
    items.select_nth_unstable_by(mid, |p, q| p.0[a].total_cmp(&q.0[a]));
    axis[offset + mid] = a as u8;
    let (left, rest) = items.split_at_mut(mid);
    build(left, offset, axis);
    build(&mut rest[1..], offset + mid + 1, axis);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::rng::Rng;

    fn cloud(n: usize, seed: u64) -> Vec<Vec3> {
        let mut rng = Rng::new(seed);
        (0..n)
            .map(|_| Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32() * 0.1))
            .collect()
    }

    #[test]
    fn matches_brute_force() {
        let pts = cloud(2000, 1);
        let tree = KdTree::new(&pts);
        let mut rng = Rng::new(9);
        let mut out = Vec::new();
        for _ in 0..200 {
            let q = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32());
            let mut brute: Vec<(u32, f32)> = pts
                .iter()
                .enumerate()
                .map(|(i, p)| (i as u32, p.distance_squared(q)))
                .collect();
            brute.sort_by(|a, b| a.1.total_cmp(&b.1));
            assert_eq!(tree.nearest(q).unwrap().1, brute[0].1);
            tree.k_nearest(q, 7, &mut out);
            let d: Vec<f32> = out.iter().map(|e| e.1).collect();
            let bd: Vec<f32> = brute[..7].iter().map(|e| e.1).collect();
            assert_eq!(d, bd);
            let r2 = brute[20].1;
            let mut within = Vec::new();
            tree.for_each_within(q, r2, &mut |i, _| within.push(i));
            within.sort();
            let mut bw: Vec<u32> = brute.iter().filter(|e| e.1 < r2).map(|e| e.0).collect();
            bw.sort();
            assert_eq!(within, bw);
            // Filtered: only odd indices.
            let odd = tree.nearest_filtered(q, |i| i % 2 == 1).unwrap();
            let bodd = brute.iter().find(|e| e.0 % 2 == 1).unwrap();
            assert_eq!(odd.1, bodd.1);
        }
    }

    #[test]
    fn duplicates_and_tiny_trees() {
        let pts = vec![Vec3::ONE; 50];
        let tree = KdTree::new(&pts);
        let mut out = Vec::new();
        tree.k_nearest(Vec3::ZERO, 60, &mut out);
        assert_eq!(out.len(), 50);
        assert!(KdTree::new(&[]).nearest(Vec3::ZERO).is_none());
        assert!(tree.nearest_filtered(Vec3::ZERO, |_| false).is_none());
    }
}
