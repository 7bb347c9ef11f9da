//! Choosing guide strands: roots, farthest-point sampling (optionally weighted by how much
//! neighbouring strands differ), the thesis' "nearest unused strand per growth-mesh vertex"
//! matching, and building [`Guide`]s with tapered thickness.

use glam::Vec3;

use super::kdtree::KdTree;
use super::{Guide, PrepParams};
use crate::hair::Groom;

/// Root (first point) of every strand, indexed by strand.
pub(crate) fn roots(groom: &Groom) -> Vec<Vec3> {
    (0..groom.strand_count())
        .map(|i| groom.points[groom.strand_offsets[i] as usize])
        .collect()
}

/// Point of `strand` at parameter `t` in [0, 1], linear by point index (cheap; used where only a
/// shape comparison is needed, not the arc-length resampling of the quality metrics).
fn sample_by_index(strand: &[Vec3], t: f32) -> Vec3 {
    let x = t * (strand.len() - 1) as f32;
    let i = (x as usize).min(strand.len() - 2);
    strand[i].lerp(strand[i + 1], x - i as f32)
}

/// Per-root FPS priority weights in `[1, 1 + 3 × strength]`: how fast the strand shape changes
/// around each root, relative to the groom's median.
///
/// For root `j` and its 6 nearest roots `n`, the root-relative shapes are compared at 8
/// parameters; the mean point distance divided by the root distance `|r_j − r_n|` is a shape
/// gradient (unitless, independent of root density). Where it is high (partings, curls,
/// whorls), farthest-point sampling with priority `distance × weight` places guides up to
/// `1 + 3 × strength` times closer together. Duplicate roots (distance 0) are skipped.
pub(crate) fn variation_weights(
    groom: &Groom,
    roots: &[Vec3],
    tree: &KdTree,
    strength: f32,
) -> Vec<f32> {
    const SAMPLES: usize = 8;
    let mut knn = Vec::with_capacity(8);
    let mut grad: Vec<f32> = Vec::with_capacity(roots.len());
    for (j, &rj) in roots.iter().enumerate() {
        let sj = groom.strand(j);
        tree.k_nearest(rj, 7, &mut knn);
        let (mut sum, mut count) = (0.0f32, 0u32);
        for &(n, d2) in &knn {
            if d2 <= 0.0 {
                continue; // itself or a duplicate root: no meaningful gradient
            }
            let sn = groom.strand(n as usize);
            let rn = roots[n as usize];
            let mut diff = 0.0;
            for s in 0..SAMPLES {
                let t = s as f32 / (SAMPLES - 1) as f32;
                diff += ((sample_by_index(sj, t) - rj) - (sample_by_index(sn, t) - rn)).length();
            }
            sum += diff / SAMPLES as f32 / d2.sqrt();
            count += 1;
        }
        grad.push(if count > 0 { sum / count as f32 } else { 0.0 });
    }
    let mut sorted = grad.clone();
    sorted.sort_unstable_by(f32::total_cmp);
    let median = sorted.get(sorted.len() / 2).copied().unwrap_or(0.0);
    if median <= f32::MIN_POSITIVE {
        return vec![1.0; roots.len()];
    }
    grad.iter()
        .map(|&g| 1.0 + strength * (g / median).min(3.0))
        .collect()
}

/// Result of [`farthest_point_sample`].
pub(crate) struct Sampling {
    /// Picked root indices, in pick order.
    pub picks: Vec<usize>,
    /// Final covering score: every root `j` has `distance to the nearest pick × weight_j <=
    /// radius` (with unit weights, the covering radius). 0 when every distinct root was picked.
    pub radius: f32,
}

/// Farthest-point sampling of up to `n` roots: each pick is the root maximising
/// `distance to the nearest pick × weight`. Starts at the root nearest the centroid.
///
/// With unit weights every root ends up within the final covering radius of a guide and no two
/// guides are closer than it: guides are spread evenly over the scalp. Stops early when every
/// remaining root coincides with a pick (duplicate roots), so the result may be shorter than `n`.
///
/// Each root's distance to its nearest pick lives in a lazy max-heap of scores; a new pick can
/// only lower the distances of roots closer to it than the current best score / min weight, so
/// only those (found with the kd-tree) are updated. The first pick touches every root, later
/// ones shrinking neighbourhoods: about `roots × π ln n` updates in all, so even `n` = every
/// root stays fast (the naive loop would be `n × roots`).
pub(crate) fn farthest_point_sample(
    roots: &[Vec3],
    tree: &KdTree,
    weights: &[f32],
    n: usize,
    progress: &mut dyn FnMut(f32),
) -> Sampling {
    use std::collections::BinaryHeap;
    if roots.is_empty() || n == 0 {
        return Sampling {
            picks: Vec::new(),
            radius: 0.0,
        };
    }
    let centroid = roots.iter().copied().sum::<Vec3>() / roots.len() as f32;
    let first = tree.nearest(centroid).map_or(0, |(i, _)| i as usize);
    let w_min = weights
        .iter()
        .copied()
        .fold(f32::INFINITY, f32::min)
        .max(1e-6);
    // Scores are squared distance × squared weight (ranks like distance × weight); non-negative
    // f32 bit patterns order like the values, so the heap holds (bits, root).
    let mut dist2 = vec![f32::INFINITY; roots.len()];
    let mut score = vec![f32::INFINITY; roots.len()];
    let mut heap: BinaryHeap<(u32, u32)> = BinaryHeap::with_capacity(roots.len());
    let mut picks = Vec::with_capacity(n.min(roots.len()));
    let mut next = first;
    let mut reach2 = f32::INFINITY;
    let radius = loop {
        picks.push(next);
        let p = roots[next];
        tree.for_each_within(p, reach2, &mut |j, d| {
            let j = j as usize;
            if d < dist2[j] {
                dist2[j] = d;
                score[j] = d * weights[j] * weights[j];
                heap.push((score[j].to_bits(), j as u32));
            }
        });
        // Drop stale entries (a root's score only ever decreases).
        let top = loop {
            match heap.peek() {
                Some(&(bits, j)) if bits != score[j as usize].to_bits() => {
                    heap.pop();
                }
                other => break other.copied(),
            }
        };
        let Some((bits, best)) = top.filter(|&(bits, _)| f32::from_bits(bits) > 0.0) else {
            break 0.0; // every root coincides with a pick
        };
        let best_score = f32::from_bits(bits);
        if picks.len() == n {
            break best_score.sqrt();
        }
        next = best as usize;
        // Roots whose distance the next pick can lower lie within its score / min weight.
        reach2 = best_score / (w_min * w_min) * 1.0001;
        if picks.len() % 32 == 0 {
            progress(picks.len() as f32 / n as f32);
        }
    };
    Sampling { picks, radius }
}

/// Builds the guide for `strand`, translated so that its root sits at `root_at`.
///
/// Thickness taper: the file's per-point thickness is multiplied by a factor of the point's
/// arc-length parameter `t` ∈ [0, 1]: 1 up to `params.taper_start`, then a smoothstep down to
/// `params.tip_thickness` at the tip. With the defaults (0.5, 0.0) the tip has zero width, as
/// the thesis' geometry shader expects for the last point of a strand. `taper_start >= 1` keeps
/// the file's thickness untouched (e.g. when the file is already tapered).
pub(crate) fn make_guide(
    groom: &Groom,
    strand: usize,
    root_at: Vec3,
    params: &PrepParams,
) -> Guide {
    let range = groom.strand_range(strand);
    let pts = &groom.points[range.clone()];
    let offset = root_at - pts[0];
    let params_t = arc_length_params(pts);
    let thickness = groom.thickness[range.clone()]
        .iter()
        .zip(&params_t)
        .map(|(&w, &t)| w * taper(t, params.taper_start, params.tip_thickness))
        .collect();
    Guide {
        source_strand: strand,
        root: root_at,
        points: pts.iter().map(|&p| p + offset).collect(),
        thickness,
        transparency: groom.transparency[range.clone()].to_vec(),
        colors: groom.colors[range].to_vec(),
        normal: Vec3::ZERO,
    }
}

/// Thickness factor at arc-length parameter `t` (see [`make_guide`]).
fn taper(t: f32, start: f32, tip: f32) -> f32 {
    if start >= 1.0 || t <= start {
        return 1.0;
    }
    let x = ((t - start) / (1.0 - start)).clamp(0.0, 1.0);
    let s = x * x * (3.0 - 2.0 * x);
    1.0 + (tip - 1.0) * s
}

/// Normalised cumulative arc length of each point: 0 at the root, 1 at the tip. A strand of
/// zero length gets parameters by index.
pub(crate) fn arc_length_params(pts: &[Vec3]) -> Vec<f32> {
    let mut out = Vec::with_capacity(pts.len());
    arc_length_params_into(pts, &mut out);
    out
}

/// [`arc_length_params`] into a reused buffer.
pub(crate) fn arc_length_params_into(pts: &[Vec3], out: &mut Vec<f32>) {
    out.clear();
    let mut total = 0.0f32;
    out.push(0.0);
    for w in pts.windows(2) {
        total += w[0].distance(w[1]);
        out.push(total);
    }
    if total <= 0.0 {
        let last = (pts.len().max(2) - 1) as f32;
        out.iter_mut()
            .enumerate()
            .for_each(|(i, t)| *t = i as f32 / last);
    } else {
        out.iter_mut().for_each(|t| *t /= total);
    }
}

/// Merges growth-mesh vertices closer than `eps` (0 = exact duplicates only), as the thesis'
/// `FillPoints` does for Assimp's repeated vertices. Returns the distinct positions (first
/// occurrence order) and the triangles remapped onto them; triangles that collapse (two equal
/// corners) are dropped. Uses a hash grid of cell `eps`, so it is linear in the vertex count.
pub(crate) fn weld(
    positions: &[Vec3],
    triangles: &[[u32; 3]],
    eps: f32,
) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    use std::collections::HashMap;
    let mut out: Vec<Vec3> = Vec::new();
    let mut remap = Vec::with_capacity(positions.len());
    if eps > 0.0 {
        let key = |p: Vec3| {
            let c = (p / eps).floor();
            (c.x as i64, c.y as i64, c.z as i64)
        };
        let mut grid: HashMap<(i64, i64, i64), Vec<u32>> = HashMap::new();
        for &p in positions {
            let (x, y, z) = key(p);
            let mut found = None;
            'search: for dx in -1..=1 {
                for dy in -1..=1 {
                    for dz in -1..=1 {
                        if let Some(list) = grid.get(&(x + dx, y + dy, z + dz)) {
                            if let Some(&i) =
                                list.iter().find(|&&i| out[i as usize].distance(p) <= eps)
                            {
                                found = Some(i);
                                break 'search;
                            }
                        }
                    }
                }
            }
            let i = found.unwrap_or_else(|| {
                out.push(p);
                let i = (out.len() - 1) as u32;
                grid.entry((x, y, z)).or_default().push(i);
                i
            });
            remap.push(i);
        }
    } else {
        let mut seen: HashMap<[u32; 3], u32> = HashMap::new();
        for &p in positions {
            let i = *seen
                .entry(p.to_array().map(f32::to_bits))
                .or_insert_with(|| {
                    out.push(p);
                    (out.len() - 1) as u32
                });
            remap.push(i);
        }
    }
    let tris = triangles
        .iter()
        .map(|t| t.map(|v| remap[v as usize]))
        .filter(|t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
        .collect();
    (out, tris)
}

/// For each vertex in order, the nearest strand root not taken by an earlier vertex, as
/// `(strand, distance)`. Exact (the kd-tree search skips taken strands instead of scanning all
/// of them). The caller guarantees `vertices.len() <= strands in tree`.
pub(crate) fn match_unused(tree: &KdTree, vertices: &[Vec3]) -> Vec<(usize, f32)> {
    let mut used = vec![false; tree.len()];
    vertices
        .iter()
        .map(|&v| {
            let (s, d2) = tree
                .nearest_filtered(v, |i| !used[i as usize])
                .expect("fewer vertices than strands");
            used[s as usize] = true;
            (s as usize, d2.sqrt())
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::rng::Rng;

    /// The textbook O(n × roots) loop, for comparison.
    fn naive_fps(roots: &[Vec3], first: usize, n: usize) -> Vec<usize> {
        let mut d = vec![f32::INFINITY; roots.len()];
        let mut picks = vec![first];
        while picks.len() < n {
            let p = roots[*picks.last().unwrap()];
            for (dj, r) in d.iter_mut().zip(roots) {
                *dj = dj.min(r.distance_squared(p));
            }
            let best = (0..roots.len())
                .max_by(|&a, &b| d[a].total_cmp(&d[b]))
                .unwrap();
            picks.push(best);
        }
        picks
    }

    #[test]
    fn heap_fps_matches_naive_fps() {
        let mut rng = Rng::new(3);
        let roots: Vec<Vec3> = (0..3000)
            .map(|_| Vec3::new(rng.next_f32(), rng.next_f32(), 0.2 * rng.next_f32()))
            .collect();
        let tree = KdTree::new(&roots);
        let s = farthest_point_sample(&roots, &tree, &vec![1.0; roots.len()], 200, &mut |_| {});
        assert_eq!(s.picks, naive_fps(&roots, s.picks[0], 200));
        // Covering radius: every root within it of a pick, no two picks closer than it.
        for r in &roots {
            let d = s
                .picks
                .iter()
                .map(|&p| roots[p].distance(*r))
                .fold(f32::MAX, f32::min);
            assert!(d <= s.radius * 1.0001);
        }
        // Asking for every root picks each once and reports radius 0.
        let all = farthest_point_sample(&roots, &tree, &vec![1.0; roots.len()], 5000, &mut |_| {});
        assert_eq!(all.picks.len(), roots.len());
        assert_eq!(all.radius, 0.0);
    }

    #[test]
    fn weld_merges_close_vertices() {
        let pos = [Vec3::ZERO, Vec3::X, Vec3::new(1e-7, 0.0, 0.0), Vec3::Y];
        let (p, t) = weld(&pos, &[[0, 1, 3], [2, 1, 3], [0, 2, 1]], 1e-5);
        assert_eq!(p.len(), 3);
        assert_eq!(t, vec![[0, 1, 2], [0, 1, 2]]);
        let (p, _) = weld(&pos, &[], 0.0);
        assert_eq!(p.len(), 4);
    }
}
