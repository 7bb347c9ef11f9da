//! The built-in procedural head: an analytic signed distance function (SDF) in centimetres,
//! y up, facing +z, plus its triangle mesh and the scalp the default groom grows from.
//!
//! The shape is a smooth union of a cranium, a face/jaw and a nose (ellipsoids) and a neck
//! (rounded cylinder down to y = -20): about 16 cm wide, 21 cm deep and 23 cm from chin to crown
//! (crown at y = 12). Everything is deterministic; nothing here touches the GPU.

use glam::{Vec2, Vec3};

use super::mesh::Mesh;
use super::rng::Rng;

/// Cube-sphere subdivisions per cube-face edge for the head written to disk and rendered:
/// `12 * 28^2` = 9408 triangles.
pub const DEFAULT_MESH_RESOLUTION: usize = 28;
/// Linear RGB albedo of the skin.
pub const SKIN_ALBEDO: Vec3 = Vec3::new(0.62, 0.44, 0.36);
/// Linear RGB albedo of the scalp under the hair (a dark brown: real scalps are seen through
/// hair, and a bright one shows as white gaps between strands).
pub const SCALP_ALBEDO: Vec3 = Vec3::new(0.16, 0.09, 0.05);
/// Finer mesh used only as the area-sampling domain for scalp roots (not rendered).
const SAMPLING_RESOLUTION: usize = 48;
/// Scalp candidates per requested root before sample elimination (Yuksel 2015 suggests 3-5).
const CANDIDATES_PER_ROOT: usize = 4;
/// Rays are cast inward from this distance (cm) from the centre; the whole head lies within it.
const RAY_START: f32 = 40.0;
/// Rays steeper than this (-dir.y) start lower, up to `NECK_RAY_DROP` cm down the neck.
const NECK_RAYS_FROM: f32 = 0.3;
const NECK_RAY_DROP: f32 = 12.0;
/// |sdf| tolerance (cm) for points projected onto the surface.
const SURFACE_EPS: f32 = 2e-5;

/// Hairline height (cm) by azimuth around the cranium's vertical axis, in degrees from the front
/// (+z, the forehead) to the back (the nape); linear in between, mirrored left/right. It dips
/// at the temples, stays above the ears (~90 degrees) and reaches the nape at the back.
const HAIRLINE: [(f32, f32); 8] = [
    (0.0, 4.5),
    (30.0, 4.2),
    (55.0, 3.0),
    (80.0, 2.6),
    (105.0, 2.2),
    (125.0, -0.5),
    (150.0, -3.5),
    (180.0, -4.5),
];

#[derive(Debug, Clone, Copy, PartialEq)]
struct Ellipsoid {
    centre: Vec3,
    radii: Vec3,
}

impl Ellipsoid {
    /// Quílez's "improved" ellipsoid distance: exact zero set, unit gradient on the surface,
    /// a good approximation of the Euclidean distance nearby.
    fn sdf(&self, p: Vec3) -> f32 {
        let q = p - self.centre;
        let k1 = (q / (self.radii * self.radii)).length();
        if k1 == 0.0 {
            return -self.radii.min_element();
        }
        let k0 = (q / self.radii).length();
        k0 * (k0 - 1.0) / k1
    }
}

/// Polynomial smooth minimum with blend width `k` (cm). Its gradient is a convex combination of
/// the inputs' gradients, so it never makes the field steeper than its parts.
fn smin(a: f32, b: f32, k: f32) -> f32 {
    let h = (k - (a - b).abs()).max(0.0) / k;
    a.min(b) - h * h * k * 0.25
}

/// The analytic head. Construct with [`HeadShape::default`].
#[derive(Debug, Clone, PartialEq)]
pub struct HeadShape {
    cranium: Ellipsoid,
    face: Ellipsoid,
    nose: Ellipsoid,
    /// Neck: vertical rounded cylinder around `neck_axis` (x, z), spanning `neck_y` (min, max).
    neck_axis: Vec2,
    neck_radius: f32,
    neck_y: (f32, f32),
    neck_rounding: f32,
    /// Interior point from which the head is star-shaped; the mesh's rays start here.
    centre: Vec3,
}

impl Default for HeadShape {
    fn default() -> Self {
        HeadShape {
            // Crown at y = 12, back of the skull at z = -10.8, 15.6 cm wide.
            cranium: Ellipsoid {
                centre: Vec3::new(0.0, 3.0, -1.0),
                radii: Vec3::new(7.8, 9.0, 9.8),
            },
            // Face and jaw: chin at y = -11.
            face: Ellipsoid {
                centre: Vec3::new(0.0, -3.5, 2.0),
                radii: Vec3::new(6.2, 7.5, 6.8),
            },
            // Nose tip at z = 10.4.
            nose: Ellipsoid {
                centre: Vec3::new(0.0, -1.0, 8.6),
                radii: Vec3::new(1.0, 2.4, 1.8),
            },
            neck_axis: Vec2::new(0.0, -1.5),
            neck_radius: 5.2,
            neck_y: (-20.0, -2.0),
            neck_rounding: 1.0,
            centre: Vec3::new(0.0, 0.0, -0.5),
        }
    }
}

impl HeadShape {
    /// Signed distance in cm: negative inside, roughly Euclidean near the surface.
    pub fn sdf(&self, p: Vec3) -> f32 {
        let head = smin(self.cranium.sdf(p), self.face.sdf(p), 3.0);
        let head = smin(head, self.nose.sdf(p), 1.0);
        smin(head, self.neck_sdf(p), 3.0)
    }

    fn neck_sdf(&self, p: Vec3) -> f32 {
        // Quílez's rounded cylinder: exact distance to a cylinder with rounded rims.
        let half = 0.5 * (self.neck_y.1 - self.neck_y.0);
        let mid = 0.5 * (self.neck_y.1 + self.neck_y.0);
        let r = self.neck_rounding;
        let d = Vec2::new(
            (Vec2::new(p.x, p.z) - self.neck_axis).length() - (self.neck_radius - r),
            (p.y - mid).abs() - (half - r),
        );
        d.x.max(d.y).min(0.0) + d.max(Vec2::ZERO).length() - r
    }

    /// Finite-difference gradient (tetrahedral stencil, 4 evaluations), not normalised.
    fn gradient(&self, p: Vec3) -> Vec3 {
        const H: f32 = 1e-3;
        let k = [
            Vec3::new(1.0, -1.0, -1.0),
            Vec3::new(-1.0, -1.0, 1.0),
            Vec3::new(-1.0, 1.0, -1.0),
            Vec3::new(1.0, 1.0, 1.0),
        ];
        k.iter().map(|&k| k * self.sdf(p + k * H)).sum::<Vec3>() / (4.0 * H)
    }

    /// Outward unit normal (normalised SDF gradient); +Y where the gradient vanishes.
    pub fn normal(&self, p: Vec3) -> Vec3 {
        self.gradient(p).try_normalize().unwrap_or(Vec3::Y)
    }

    /// An interior point (cm) that sees the whole head: the origin of the mesh's rays (lowered
    /// down the neck for steep ones). Outward normals satisfy `dot(n, p - centre) > 0`.
    pub fn centre(&self) -> Vec3 {
        self.centre
    }

    /// Moves `p` onto the surface with Newton steps along the gradient (|sdf| < 2e-5 cm for
    /// points within a few cm of it).
    pub fn project(&self, mut p: Vec3) -> Vec3 {
        for _ in 0..12 {
            let d = self.sdf(p);
            if d.abs() < SURFACE_EPS {
                break;
            }
            let g = self.gradient(p);
            let g2 = g.length_squared();
            if g2 < 1e-12 {
                break;
            }
            p -= g * (d / g2);
        }
        p
    }

    /// The outermost surface point along the ray from the centre in direction `dir` (unit).
    /// Sphere-traces inward from outside, then bisects the bracketing interval: robust even
    /// where the blended shape is not exactly star-shaped (the outer sheet wins).
    fn ray_surface(&self, dir: Vec3) -> Vec3 {
        let origin = self.ray_origin(dir);
        let f = |t: f32| self.sdf(origin + dir * t);
        let (mut t_out, mut t_in) = (RAY_START, 0.0);
        let mut t = RAY_START;
        while t > 0.0 {
            let v = f(t);
            if v <= 0.0 {
                t_in = t;
                break;
            }
            t_out = t;
            // 0.9: the ellipsoid distance is only approximately a lower bound.
            t -= (0.9 * v).max(1e-3);
        }
        for _ in 0..40 {
            let mid = 0.5 * (t_in + t_out);
            if f(mid) > 0.0 {
                t_out = mid;
            } else {
                t_in = mid;
            }
        }
        self.project(origin + dir * (0.5 * (t_in + t_out)))
    }

    /// Where the ray in direction `dir` starts: the centre, lowered down the neck axis for
    /// steeply downward rays. From the centre alone the long neck would get only a narrow cone
    /// of directions (stretched triangles, a jagged bottom rim); sliding the origin down spreads
    /// them. The drop grows monotonically with steepness, so rays never cross on the neck.
    fn ray_origin(&self, dir: Vec3) -> Vec3 {
        let steep = ((-dir.y - NECK_RAYS_FROM) / (1.0 - NECK_RAYS_FROM)).max(0.0);
        self.centre - Vec3::Y * (NECK_RAY_DROP * steep)
    }

    /// A closed triangle mesh of the surface: a cube-sphere with `resolution` quads per cube-face
    /// edge (`12 * resolution^2` triangles), its vertices cast onto the surface along rays from
    /// the interior (see `ray_origin`).
    /// Normals are the analytic SDF normals; triangles are CCW seen from outside.
    pub fn mesh(&self, resolution: usize) -> Mesh {
        let n = resolution.max(1);
        let side = n + 1;
        // Cube lattice points are shared between faces (edges, corners): index them densely by
        // lattice coordinate so each one becomes exactly one vertex (watertight by construction).
        let mut lattice = vec![u32::MAX; side * side * side];
        let mut mesh = Mesh::default();
        let mut vertex = |mesh: &mut Mesh, c: [usize; 3]| -> u32 {
            let slot = &mut lattice[(c[0] * side + c[1]) * side + c[2]];
            if *slot == u32::MAX {
                // tan warp: equal angles instead of equal cube steps, so cells are near-uniform.
                let dir = Vec3::from_array(c.map(|i| {
                    (std::f32::consts::FRAC_PI_4 * (2.0 * i as f32 / n as f32 - 1.0)).tan()
                }))
                .normalize();
                let p = self.ray_surface(dir);
                *slot = mesh.positions.len() as u32;
                mesh.positions.push(p);
                mesh.normals.push(self.normal(p));
                mesh.colors.push(self.albedo(p));
            }
            *slot
        };
        for axis in 0..3 {
            for high in [false, true] {
                let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
                let corner = |i: usize, j: usize| {
                    let mut c = [0; 3];
                    c[axis] = if high { n } else { 0 };
                    c[u] = i;
                    c[v] = j;
                    c
                };
                // (u, v, axis) is a right-handed cycle, so increasing (i, j) is CCW seen from
                // +axis; the low face is seen from -axis and flips.
                for j in 0..n {
                    for i in 0..n {
                        let q = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)]
                            .map(|(a, b)| vertex(&mut mesh, corner(a, b)));
                        let p = q.map(|k| mesh.positions[k as usize]);
                        // Split along the shorter diagonal for better-shaped triangles.
                        let tris = if p[0].distance_squared(p[2]) <= p[1].distance_squared(p[3]) {
                            [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]
                        } else {
                            [[q[0], q[1], q[3]], [q[1], q[2], q[3]]]
                        };
                        for [a, b, c] in tris {
                            let t = if high { [a, b, c] } else { [a, c, b] };
                            mesh.indices.extend_from_slice(&t);
                        }
                    }
                }
            }
        }
        mesh
    }

    /// Hairline height (cm) at point `p`'s azimuth around the cranium axis.
    fn hairline_y(&self, p: Vec3) -> f32 {
        let az = p.x.atan2(p.z - self.cranium.centre.z).abs().to_degrees();
        let k = HAIRLINE
            .windows(2)
            .position(|w| az <= w[1].0)
            .unwrap_or(HAIRLINE.len() - 2);
        let ((a0, y0), (a1, y1)) = (HAIRLINE[k], HAIRLINE[k + 1]);
        y0 + (y1 - y0) * ((az - a0) / (a1 - a0)).clamp(0.0, 1.0)
    }

    /// Linear RGB albedo of the surface at `p`: skin, blending over 1 cm into a darker scalp
    /// above the hairline, so the scalp between strands reads as hair-covered rather than bare.
    pub fn albedo(&self, p: Vec3) -> Vec3 {
        let t = ((p.y - self.hairline_y(p)) / 1.0 + 0.5).clamp(0.0, 1.0);
        let t = t * t * (3.0 - 2.0 * t);
        SKIN_ALBEDO.lerp(SCALP_ALBEDO, t)
    }

    /// Whether a surface point lies on the scalp: the upper/back cranium above the hairline
    /// (y > ~4.5 over the forehead, above the ears at the sides, down to y > -4.5 at the nape).
    /// The face, the ears' region and the neck are excluded.
    pub fn scalp_region(&self, p: Vec3) -> bool {
        p.y > self.hairline_y(p)
    }

    /// `n` hair roots `(position, outward unit normal)` evenly spread over the scalp, exactly on
    /// the surface (|sdf| < 1e-4 cm), deterministic for the generator's state.
    ///
    /// Candidates are drawn uniformly by area (`4 n` of them, from a fine mesh, projected onto
    /// the SDF), then thinned to `n` by weighted sample elimination (Yuksel 2015, "Sample
    /// Elimination for Generating Poisson Disk Sample Sets"), which gives blue-noise spacing
    /// with an exact count. Roots come in the (random) candidate order.
    pub fn sample_scalp(&self, rng: &mut Rng, n: usize) -> Vec<(Vec3, Vec3)> {
        if n == 0 {
            return Vec::new();
        }
        let fine = self.mesh(SAMPLING_RESOLUTION);
        // Candidate pool: triangles touching the scalp; points outside it are rejected below.
        let tris: Vec<[Vec3; 3]> = fine
            .indices
            .chunks_exact(3)
            .map(|t| t.iter().map(|&i| fine.positions[i as usize]))
            .map(|mut t| [(); 3].map(|_| t.next().unwrap()))
            .filter(|t| t.iter().any(|&p| self.scalp_region(p)))
            .collect();
        let mut cumulative = Vec::with_capacity(tris.len());
        let mut total = 0.0f64;
        for [a, b, c] in &tris {
            total += 0.5 * f64::from((*b - *a).cross(*c - *a).length());
            cumulative.push(total);
        }
        let want = n * CANDIDATES_PER_ROOT;
        let mut candidates = Vec::with_capacity(want);
        let mut attempts = 0usize;
        while candidates.len() < want && attempts < 100 * want && !tris.is_empty() {
            attempts += 1;
            let x = f64::from(rng.next_f32()) * total;
            let k = cumulative.partition_point(|&c| c <= x).min(tris.len() - 1);
            let [a, b, c] = tris[k];
            // Uniform point in a triangle (square-root warp of the barycentrics).
            let (r1, r2) = (rng.next_f32().sqrt(), rng.next_f32());
            let p = self.project(a * (1.0 - r1) + b * (r1 * (1.0 - r2)) + c * (r1 * r2));
            if self.scalp_region(p) && self.sdf(p).abs() < 1e-4 {
                candidates.push(p);
            }
        }
        let area = (total * candidates.len() as f64 / attempts.max(1) as f64) as f32;
        sample_elimination(&candidates, n, area)
            .into_iter()
            .map(|i| (candidates[i], self.normal(candidates[i])))
            .collect()
    }
}

/// Indices (ascending) of `keep` well-spread points out of `points`, which cover a surface of
/// `area` cm^2. Repeatedly removes the point with the most crowded neighbourhood.
fn sample_elimination(points: &[Vec3], keep: usize, area: f32) -> Vec<usize> {
    let m = points.len();
    if keep >= m {
        return (0..m).collect();
    }
    // Neighbour distance of a hexagonal packing of `keep` points; weights vanish beyond it.
    let d_max = (2.0 * area / (3f32.sqrt() * keep as f32)).sqrt();
    // Yuksel's lower clamp: stops very close pairs from dominating (beta 0.65, gamma 1.5).
    let d_min = d_max * (1.0 - (keep as f32 / m as f32).powf(1.5)) * 0.65;
    let weight = |d: f32| (1.0 - d.max(d_min) / d_max).powi(8);

    let cell = |p: Vec3| (p / d_max).floor().as_ivec3();
    let mut grid: std::collections::HashMap<glam::IVec3, Vec<u32>> = Default::default();
    for (i, &p) in points.iter().enumerate() {
        grid.entry(cell(p)).or_default().push(i as u32);
    }
    // Neighbour lists in CSR form; the visiting order is fixed, so sums are reproducible.
    let (mut start, mut nbrs) = (vec![0usize], Vec::new());
    let mut w = vec![0.0f32; m];
    for (i, &p) in points.iter().enumerate() {
        let c = cell(p);
        for dz in -1..=1 {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let Some(list) = grid.get(&(c + glam::IVec3::new(dx, dy, dz))) else {
                        continue;
                    };
                    for &j in list {
                        let d = p.distance(points[j as usize]);
                        if j as usize != i && d < d_max {
                            let wij = weight(d);
                            nbrs.push((j, wij));
                            w[i] += wij;
                        }
                    }
                }
            }
        }
        start.push(nbrs.len());
    }
    // Max-heap on weight; weights only decrease, so an entry is stale unless it matches.
    // Non-negative f32 bit patterns order like the floats; ties go to the larger index.
    let mut heap: std::collections::BinaryHeap<(u32, u32)> =
        (0..m).map(|i| (w[i].to_bits(), i as u32)).collect();
    let mut removed = vec![false; m];
    let mut remaining = m;
    while remaining > keep {
        let Some((bits, i)) = heap.pop() else { break };
        let i = i as usize;
        if removed[i] || bits != w[i].to_bits() {
            continue;
        }
        removed[i] = true;
        remaining -= 1;
        for &(j, wij) in &nbrs[start[i]..start[i + 1]] {
            let j = j as usize;
            if !removed[j] {
                w[j] = (w[j] - wij).max(0.0);
                heap.push((w[j].to_bits(), j as u32));
            }
        }
    }
    (0..m).filter(|&i| !removed[i]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn proportions_and_sign() {
        let h = HeadShape::default();
        assert!(h.sdf(h.centre()) < -5.0);
        assert!(h.sdf(Vec3::new(0.0, 30.0, 0.0)) > 10.0);
        let (lo, hi) = h.mesh(16).bounds();
        let size = hi - lo;
        assert!((14.0..18.0).contains(&size.x), "{size}");
        assert!((19.0..23.0).contains(&size.z), "{size}");
        assert!((11.0..13.0).contains(&hi.y) && (-21.0..-19.0).contains(&lo.y));
    }

    #[test]
    fn scalp_excludes_face_and_neck() {
        let h = HeadShape::default();
        assert!(h.scalp_region(Vec3::new(0.0, 12.0, -1.0)));
        assert!(h.scalp_region(Vec3::new(0.0, -3.0, -9.0)));
        assert!(!h.scalp_region(Vec3::new(0.0, 0.0, 9.0)));
        assert!(!h.scalp_region(Vec3::new(7.8, 0.0, -1.0)));
        assert!(!h.scalp_region(Vec3::new(0.0, -8.0, -6.0)));
    }
}
