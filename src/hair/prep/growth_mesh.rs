//! Automatic growth mesh: triangulating the guide roots over the scalp.
//!
//! The thesis made this mesh by hand (MeshLab ball pivoting, simplification, a hairline drawn in
//! Blender). Here it is a local Delaunay reconstruction (after Gopi, Krishnan & Silva 2000):
//!
//! 1. **Tangent planes.** Each guide root gets a normal from PCA of its `k` nearest guide roots
//!    (the direction of least spread). No global 2D parameterisation is used: a sphere or
//!    centroid projection folds on anything that is not a scalp cap (the TressFX bear is fur
//!    over a whole body, the Ratboy mohawk a curved strip) and wraps around at its seam.
//! 2. **Outward orientation.** Normals are made consistent by propagation over the k-nearest
//!    graph, most parallel neighbour first (Hoppe et al. 1992), but only between neighbours
//!    within 60° of each other: each connected "sheet" (the two sides of an ear, a leg) is
//!    oriented on its own. Hair grows out of the skin, so each sheet then takes the sign that
//!    most of its guides' first segments agree with; a sheet whose strands all lie tangent
//!    falls back to "away from the roots' centroid". (The first segment, not the mean strand
//!    point: hair combed along a convex scalp lies *below* the tangent plane at its root.)
//! 3. **Umbrellas.** Each root's neighbours on the same sheet (normals within 60°) are projected
//!    onto its tangent plane and triangulated (2D Delaunay, `delaunator`); the triangles around
//!    the root are votes for 3D triangles. A triangle voted by 2 or 3 of its corners is locally
//!    Delaunay for them.
//! 4. **Filtering.** Candidates are rejected when the face normal is more than `max_fold_deg`
//!    from a corner's normal (folds, crossings between close sheets), when an edge is longer
//!    than `max_edge_factor` × the local covering radius of the guide sampling (it spans a bald
//!    region, a concavity or the hull of the neighbourhood: inside a sampled region Delaunay
//!    edges are at most twice that radius), and, when the groom has at least 16 roots per
//!    guide, when no input root lies within 0.6 × the covering radius of the centroid (bald
//!    skin inside the triangle). The survivors are added best first (most votes, shortest
//!    relative edges) while every edge stays manifold and consistently oriented; a triangle
//!    voted once is added only when it closes a hole (two of its edges already on the
//!    boundary). The boundary therefore follows the hairline.
//! 5. **Vertex normals** are area-weighted sums of the (outward) face normals, falling back to
//!    the oriented PCA normal for roots that ended up in no triangle.

use std::collections::{BinaryHeap, HashMap};

use glam::{DVec3, Vec3};

use super::kdtree::KdTree;
use super::PrepParams;

/// Result of the triangulation: outward unit vertex normals and outward-wound triangles.
pub(crate) struct Triangulated {
    pub normals: Vec<Vec3>,
    pub triangles: Vec<[u32; 3]>,
    /// Candidate triangles considered (for error messages and the summary).
    pub candidates: usize,
}

/// Triangulates `roots` (the guide roots). `growth[i]` is guide `i`'s outward hint (its first
/// segment). `cover[i]`, when known, is the radius within which guide `i` covers every input
/// root (from the farthest-point sampling); without it (every root is a guide) triangles are
/// judged by edge length against the nearest-neighbour spacing instead. `all_roots` is the
/// kd-tree of every input root with the number of roots per guide (for the bald-skin test).
pub(crate) fn triangulate(
    roots: &[Vec3],
    growth: &[Vec3],
    cover: Option<&[f32]>,
    all_roots: Option<(&KdTree, f32)>,
    params: &PrepParams,
) -> Triangulated {
    let n = roots.len();
    let k = params.neighbours.clamp(4, 64).min(n.saturating_sub(1));
    let tree = KdTree::new(roots);
    let centroid = roots.iter().copied().sum::<Vec3>() / n.max(1) as f32;

    // k nearest other guides of every guide (self and exact duplicates excluded).
    let mut knn = Vec::new();
    let neighbours: Vec<Vec<u32>> = (0..n)
        .map(|i| {
            tree.k_nearest(roots[i], k + 1, &mut knn);
            knn.iter()
                .filter(|e| e.0 as usize != i && e.1 > 0.0)
                .map(|e| e.0)
                .collect()
        })
        .collect();
    // Local guide spacing: the nearest-neighbour distance averaged over the neighbourhood.
    // Unlike the distance to the k-th neighbour it does not grow at the mesh boundary, where
    // the neighbours all lie on one side.
    let nearest: Vec<f32> = (0..n)
        .map(|i| {
            neighbours[i]
                .first()
                .map_or(0.0, |&j| roots[i].distance(roots[j as usize]))
        })
        .collect();
    let spacing: Vec<f32> = (0..n)
        .map(|i| {
            let nb = &neighbours[i][..neighbours[i].len().min(6)];
            let sum: f32 = nb.iter().map(|&j| nearest[j as usize]).sum::<f32>() + nearest[i];
            sum / (nb.len() + 1) as f32
        })
        .collect();
    let mut normals: Vec<Vec3> = (0..n)
        .map(|i| pca_normal(roots, i, &neighbours[i], growth[i], roots[i] - centroid))
        .collect();
    orient(&mut normals, &neighbours, growth, roots, centroid);

    // Local length scale of each guide: its covering radius when known, else the
    // nearest-neighbour spacing. Delaunay edges inside a sampled region are at most twice the
    // covering radius (the circumcircle is empty, so its radius is <= the covering radius
    // wherever the circumcentre lies among the roots).
    let scale: Vec<f32> = match cover {
        Some(c) => c.to_vec(),
        None => spacing,
    };
    let votes = umbrella_votes(roots, &normals, &neighbours, &scale, params);
    let candidates = votes.len();

    // Filter and rank the candidates; `badness` (≤ 1 passes) also orders the acceptance.
    let cos_fold = params.max_fold_deg.to_radians().cos();
    let mut ranked: Vec<([u32; 3], u8, f32)> = Vec::new();
    for (tri, v) in votes {
        let [a, b, c] = tri.map(|x| x as usize);
        let (pa, pb, pc) = (roots[a], roots[b], roots[c]);
        let mut face = (pb - pa).cross(pc - pa);
        let mut tri = tri;
        if face.dot(normals[a] + normals[b] + normals[c]) < 0.0 {
            face = -face;
            tri.swap(1, 2);
        }
        let Some(unit) = face.try_normalize() else {
            continue; // collinear corners
        };
        if [a, b, c].iter().any(|&x| unit.dot(normals[x]) < cos_fold) {
            continue;
        }
        let lens = [pa.distance(pb), pb.distance(pc), pc.distance(pa)];
        let badness = [(a, b), (b, c), (c, a)]
            .iter()
            .zip(lens)
            .map(|(&(x, y), len)| {
                let local = 0.5 * (scale[x] + scale[y]);
                len / (params.max_edge_factor * local).max(f32::MIN_POSITIVE)
            })
            .fold(0.0, f32::max);
        if let (Some(_), Some((tree, per_guide))) = (cover, all_roots) {
            // Bald-skin test, only where roots are dense enough to tell (>= 16 per guide):
            // inside a haired triangle the nearest root to the centroid is ~0.2 × the covering
            // radius away; a root-free disc of 0.6 × it occurs by chance < 0.1 % of the time
            // for Poisson-distributed roots.
            if per_guide >= 16.0 {
                let tau = 0.6 * (scale[a] + scale[b] + scale[c]) / 3.0;
                match tree.nearest((pa + pb + pc) / 3.0) {
                    Some((_, d2)) if d2 <= tau * tau => {}
                    _ => continue,
                }
            }
        }
        if badness > 1.0 {
            continue;
        }
        ranked.push((tri, v, badness));
    }
    ranked.sort_by(|x, y| y.1.cmp(&x.1).then(x.2.total_cmp(&y.2)).then(x.0.cmp(&y.0)));

    // Greedy manifold acceptance. `edges` counts triangles per undirected edge, `directed`
    // holds the oriented edges in use: a second triangle using the same directed edge would
    // overlap the first (or be wound inconsistently) and is rejected.
    let mut edges: HashMap<(u32, u32), u8> = HashMap::new();
    let mut directed: std::collections::HashSet<(u32, u32)> = Default::default();
    let mut triangles = Vec::new();
    let mut deferred = Vec::new();
    let und = |x: u32, y: u32| (x.min(y), x.max(y));
    let mut try_add = |t: [u32; 3],
                       need_boundary: bool,
                       edges: &mut HashMap<(u32, u32), u8>,
                       triangles: &mut Vec<[u32; 3]>| {
        let es = [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])];
        if es
            .iter()
            .any(|&(x, y)| directed.contains(&(x, y)) || edges.get(&und(x, y)) >= Some(&2))
        {
            return false;
        }
        if need_boundary {
            let open = es
                .iter()
                .filter(|&&(x, y)| edges.get(&und(x, y)) == Some(&1))
                .count();
            if open < 2 {
                return false;
            }
        }
        for &(x, y) in &es {
            directed.insert((x, y));
            *edges.entry(und(x, y)).or_insert(0) += 1;
        }
        triangles.push(t);
        true
    };
    for &(t, v, _) in &ranked {
        if v >= 2 {
            try_add(t, false, &mut edges, &mut triangles);
        } else {
            deferred.push(t);
        }
    }
    // Hole filling with singly-voted triangles; repeat while it makes progress (a filled
    // triangle can open the next one), at most 8 passes.
    for _ in 0..8 {
        let before = triangles.len();
        deferred.retain(|&t| !try_add(t, true, &mut edges, &mut triangles));
        if triangles.len() == before {
            break;
        }
    }

    // Area-weighted vertex normals (|cross| = 2 × area).
    let mut acc = vec![Vec3::ZERO; n];
    for t in &triangles {
        let [a, b, c] = t.map(|x| x as usize);
        let f = (roots[b] - roots[a]).cross(roots[c] - roots[a]);
        for x in [a, b, c] {
            acc[x] += f;
        }
    }
    for (i, a) in acc.iter().enumerate() {
        if let Some(u) = a.try_normalize() {
            normals[i] = u;
        }
    }
    Triangulated {
        normals,
        triangles,
        candidates,
    }
}

/// Unit normal of the plane of least spread of root `i` and its neighbours (not yet oriented).
/// For a neighbourhood that is (nearly) a line, the normal is the outward `hint` (growth
/// direction, else away from the centroid) made perpendicular to that line.
fn pca_normal(roots: &[Vec3], i: usize, nb: &[u32], hint: Vec3, radial: Vec3) -> Vec3 {
    let pts: Vec<DVec3> = std::iter::once(i as u32)
        .chain(nb.iter().copied())
        .map(|j| roots[j as usize].as_dvec3())
        .collect();
    let mean = pts.iter().copied().sum::<DVec3>() / pts.len() as f64;
    let mut cov = [[0.0f64; 3]; 3];
    for p in &pts {
        let d = *p - mean;
        for (r, row) in cov.iter_mut().enumerate() {
            for (c, v) in row.iter_mut().enumerate() {
                *v += d[r] * d[c];
            }
        }
    }
    let (vals, vecs) = sym_eigen(cov);
    if vals[1] > 1e-6 * vals[2] && vals[2] > 0.0 {
        return vecs[0].as_vec3().normalize();
    }
    let line = vecs[2].as_vec3();
    for h in [hint, radial, Vec3::Y, Vec3::X] {
        if let Some(u) = (h - line * h.dot(line)).try_normalize() {
            return u;
        }
    }
    Vec3::Y
}

/// Eigen-decomposition of a symmetric 3×3 matrix by cyclic Jacobi rotations; eigenvalues
/// ascending with their unit eigenvectors. Converges in a handful of sweeps; capped at 50.
#[allow(clippy::needless_range_loop)] // rows p and q are updated together
pub(crate) fn sym_eigen(m: [[f64; 3]; 3]) -> ([f64; 3], [DVec3; 3]) {
    let mut a = m;
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _ in 0..50 {
        let off = a[0][1].abs() + a[0][2].abs() + a[1][2].abs();
        let scale = a[0][0].abs() + a[1][1].abs() + a[2][2].abs();
        if off <= 1e-15 * scale || off == 0.0 {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            for row in a.iter_mut() {
                let (akp, akq) = (row[p], row[q]);
                row[p] = c * akp - s * akq;
                row[q] = s * akp + c * akq;
            }
            for k in 0..3 {
                let (apk, aqk) = (a[p][k], a[q][k]);
                a[p][k] = c * apk - s * aqk;
                a[q][k] = s * apk + c * aqk;
            }
            for row in v.iter_mut() {
                let (vkp, vkq) = (row[p], row[q]);
                row[p] = c * vkp - s * vkq;
                row[q] = s * vkp + c * vkq;
            }
        }
    }
    let mut order = [0usize, 1, 2];
    order.sort_by(|&x, &y| a[x][x].total_cmp(&a[y][y]));
    let vals = order.map(|i| a[i][i]);
    let vecs = order.map(|i| DVec3::new(v[0][i], v[1][i], v[2][i]));
    (vals, vecs)
}

/// Orients `normals` outward in place (see the module docs, step 2).
fn orient(
    normals: &mut [Vec3],
    neighbours: &[Vec<u32>],
    growth: &[Vec3],
    roots: &[Vec3],
    centroid: Vec3,
) {
    /// Normals propagate only between neighbours within 60° of each other (up to sign).
    const SAME_SHEET: f32 = 0.5;
    let n = normals.len();
    // Symmetric adjacency: the k-nearest relation is not symmetric.
    let mut adj: Vec<Vec<u32>> = neighbours.to_vec();
    for (i, nb) in neighbours.iter().enumerate() {
        for &j in nb {
            adj[j as usize].push(i as u32);
        }
    }
    let mut sheet = vec![u32::MAX; n];
    let mut members: Vec<usize> = Vec::new();
    // Max-heap of (|n_from · n_to| in millionths, to, from): most parallel neighbour first.
    let mut pq: BinaryHeap<(u32, u32, u32)> = BinaryHeap::new();
    let mut sheets = 0u32;
    for start in 0..n {
        if sheet[start] != u32::MAX {
            continue;
        }
        members.clear();
        sheet[start] = sheets;
        members.push(start);
        let push_edges = |i: usize, normals: &[Vec3], sheet: &[u32], pq: &mut BinaryHeap<_>| {
            for &j in &adj[i] {
                let w = normals[i].dot(normals[j as usize]).abs();
                if sheet[j as usize] == u32::MAX && w >= SAME_SHEET {
                    pq.push(((w * 1e6) as u32, j, i as u32));
                }
            }
        };
        push_edges(start, normals, &sheet, &mut pq);
        while let Some((_, j, from)) = pq.pop() {
            let j = j as usize;
            if sheet[j] != u32::MAX {
                continue;
            }
            if normals[j].dot(normals[from as usize]) < 0.0 {
                normals[j] = -normals[j];
            }
            sheet[j] = sheets;
            members.push(j);
            push_edges(j, normals, &sheet, &mut pq);
        }
        // Outward vote of the sheet: the strands leave the skin along +n. A sheet whose strands
        // all lie tangent (no clear vote) is oriented away from the centroid instead.
        let vote: f32 = members
            .iter()
            .map(|&i| normals[i].dot(growth[i].normalize_or_zero()))
            .sum();
        let vote = if vote.abs() >= 0.05 * members.len() as f32 {
            vote
        } else {
            members
                .iter()
                .map(|&i| normals[i].dot((roots[i] - centroid).normalize_or_zero()))
                .sum()
        };
        if vote < 0.0 {
            for &i in &members {
                normals[i] = -normals[i];
            }
        }
        sheets += 1;
    }
}

/// Votes of the local Delaunay umbrellas: sorted corner triple → number of corners whose
/// umbrella contains the triangle (1..=3).
fn umbrella_votes(
    roots: &[Vec3],
    normals: &[Vec3],
    neighbours: &[Vec<u32>],
    scale: &[f32],
    params: &PrepParams,
) -> HashMap<[u32; 3], u8> {
    let mut votes: HashMap<[u32; 3], u8> = HashMap::new();
    let mut local: Vec<u32> = Vec::new();
    let mut pts2: Vec<delaunator::Point> = Vec::new();
    for i in 0..roots.len() {
        let n = normals[i];
        let u = n.any_orthonormal_vector();
        let v = n.cross(u);
        local.clear();
        pts2.clear();
        local.push(i as u32);
        pts2.push(delaunator::Point { x: 0.0, y: 0.0 });
        let reach = params.max_edge_factor * scale[i] * 1.5;
        for &j in &neighbours[i] {
            let d = roots[j as usize] - roots[i];
            // Other sheets (normals more than 60° apart) and far roots cannot form a valid
            // triangle with `i`; leaving them out keeps them from blocking valid ones.
            if normals[j as usize].dot(n) < 0.5 || d.length() > reach {
                continue;
            }
            local.push(j);
            pts2.push(delaunator::Point {
                x: d.dot(u) as f64,
                y: d.dot(v) as f64,
            });
        }
        if pts2.len() < 3 {
            continue;
        }
        let tri = delaunator::triangulate(&pts2);
        for t in tri.triangles.chunks_exact(3) {
            if !t.contains(&0) {
                continue;
            }
            let mut key = [local[t[0]], local[t[1]], local[t[2]]];
            key.sort_unstable();
            *votes.entry(key).or_insert(0) += 1;
        }
    }
    votes
}
