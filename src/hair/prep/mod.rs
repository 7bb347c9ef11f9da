//! Guide strands and growth mesh: the preprocessing of thesis chapters 4 and 5, automated.
//!
//! The renderer draws only a few hundred **guide strands** and fills the scalp on the GPU with
//! **follow strands** interpolated over the **growth mesh**, a triangle mesh whose vertices are
//! the guide roots. The thesis built that mesh by hand (MeshLab + Blender, 418 vertices) and
//! then picked, per vertex, the nearest not-yet-picked strand. This module does both:
//!
//! * [`prep`]: fully automatic. Farthest-point sampling of the roots picks `guides` strands
//!   spread evenly over the scalp (optionally denser where neighbouring strands differ), and a
//!   local-Delaunay reconstruction triangulates their roots so that the mesh boundary follows
//!   the hairline (see `growth_mesh.rs` for the algorithm).
//! * [`guides_from_growth_mesh`]: the thesis workflow with a user-made mesh: welds duplicate
//!   vertices and gives every vertex its nearest unused strand, translated onto the vertex.
//!
//! Both return a [`Prepared`] with a [`PrepSummary`] of quality figures (coverage and
//! single/multi-strand reconstruction error, see `quality.rs`), and [`write_outputs`] saves
//! `growth_mesh.obj`, `guides.hair` and `summary.txt`.
//!
//! Units are the groom's (centimetres for the default scene). Everything is deterministic.

mod error;
mod growth_mesh;
mod guides;
mod kdtree;
mod quality;

use std::fmt;
use std::path::Path;
use std::time::Instant;

use glam::Vec3;

pub use error::PrepError;

use crate::hair::Groom;
use crate::scene::mesh::Mesh;
use kdtree::KdTree;

/// Tuning of the preprocessing. `Default` gives the thesis' 418 guides.
#[derive(Debug, Clone, PartialEq)]
pub struct PrepParams {
    /// Number of guide strands = growth-mesh vertices (thesis: 418). When the groom has fewer
    /// strands (or fewer distinct root positions), every distinct root becomes a guide and a
    /// warning is recorded in [`PrepSummary::warnings`].
    pub guides: usize,
    /// How much denser guides get where neighbouring strands differ more (0 = evenly spread).
    /// A root's sampling priority is `distance × (1 + variation_weight × min(g / median g, 3))`,
    /// `g` being the local strand-shape gradient.
    pub variation_weight: f32,
    /// A growth-mesh edge longer than this × the local guide spacing (nearest-guide distance
    /// averaged over the 6 nearest guides) spans a bald region or a concavity and is rejected.
    pub max_edge_factor: f32,
    /// Guide roots used for each tangent plane and local triangulation (clamped to 4..=64).
    pub neighbours: usize,
    /// Largest angle in degrees between a triangle's normal and its corners' normals; more is a
    /// fold (or a crossing between close surfaces) and the triangle is rejected.
    pub max_fold_deg: f32,
    /// Thickness taper: guide thickness is the file's, multiplied by 1 up to this fraction of
    /// the strand's arc length, then by a smoothstep down to `tip_thickness` at the tip.
    /// `>= 1.0` keeps the file's thickness unchanged.
    pub taper_start: f32,
    /// Thickness factor at the tip (0 = the thesis' zero-width last point).
    pub tip_thickness: f32,
    /// Coverage radius, as a fraction of the median guide spacing: a root closer than this to a
    /// triangle counts as covered, and multi-strand interpolation accepts roots this far from a
    /// triangle's plane.
    pub coverage_factor: f32,
    /// User meshes: vertices closer than this fraction of the mesh's bounding-box diagonal are
    /// welded into one (0 = bitwise-identical positions only).
    pub weld_epsilon: f32,
    /// User meshes: the median vertex-to-nearest-root distance may be at most this fraction of
    /// the groom's bounding-box diagonal, else [`PrepError::MeshFarFromRoots`].
    pub max_root_distance: f32,
}

impl Default for PrepParams {
    fn default() -> Self {
        PrepParams {
            guides: 418,
            variation_weight: 0.0,
            max_edge_factor: 2.5,
            neighbours: 12,
            max_fold_deg: 60.0,
            taper_start: 0.5,
            tip_thickness: 0.0,
            coverage_factor: 0.5,
            weld_epsilon: 1e-6,
            max_root_distance: 0.05,
        }
    }
}

/// One guide strand: a strand of the input groom, translated so its root sits on its
/// growth-mesh vertex.
#[derive(Debug, Clone, PartialEq)]
pub struct Guide {
    /// Index of the strand in the input groom.
    pub source_strand: usize,
    /// Root position = `points[0]` = growth-mesh vertex.
    pub root: Vec3,
    /// Points root to tip (as many as the source strand).
    pub points: Vec<Vec3>,
    /// Per-point fiber diameter: the file's, tapered (see [`PrepParams::taper_start`]).
    pub thickness: Vec<f32>,
    /// Per-point transparency from the file.
    pub transparency: Vec<f32>,
    /// Per-point linear RGB color from the file.
    pub colors: Vec<Vec3>,
    /// Outward unit normal of the growth mesh at the root.
    pub normal: Vec3,
}

/// The growth mesh: vertex `i` is guide `i`'s root.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct GrowthMesh {
    pub positions: Vec<Vec3>,
    /// Outward unit vertex normals (area-weighted from the triangles).
    pub normals: Vec<Vec3>,
    /// The three guides of each triangle, wound counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
}

impl GrowthMesh {
    /// As a renderable / writable [`Mesh`] (same vertices, flattened indices).
    pub fn to_mesh(&self) -> Mesh {
        Mesh {
            positions: self.positions.clone(),
            normals: self.normals.clone(),
            indices: self.triangles.iter().flatten().copied().collect(),
        }
    }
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

/// Result of [`prep`] or [`guides_from_growth_mesh`].
#[derive(Debug, Clone, PartialEq)]
pub struct Prepared {
    /// Guide `i` belongs to growth-mesh vertex `i`. From [`prep`] they come in sampling order:
    /// any prefix is itself spread evenly (a level of detail).
    pub guides: Vec<Guide>,
    pub growth_mesh: GrowthMesh,
    pub summary: PrepSummary,
}

impl Prepared {
    /// The guides as a [`Groom`] (for `guides.hair`).
    pub fn guides_groom(&self) -> Groom {
        let mut g = Groom {
            points: Vec::new(),
            strand_offsets: vec![0],
            thickness: Vec::new(),
            transparency: Vec::new(),
            colors: Vec::new(),
        };
        for guide in &self.guides {
            g.points.extend_from_slice(&guide.points);
            g.thickness.extend_from_slice(&guide.thickness);
            g.transparency.extend_from_slice(&guide.transparency);
            g.colors.extend_from_slice(&guide.colors);
            g.strand_offsets.push(g.points.len() as u32);
        }
        g
    }
}

/// Automatic guides and growth mesh (see the module docs). `progress`, if given, is called with
/// the completed fraction in [0, 1].
///
/// Fallbacks and errors: fewer strands (or distinct roots) than `params.guides` → all distinct
/// roots become guides, with a warning; fewer than 3 distinct roots → [`PrepError::TooFewRoots`];
/// collinear roots → [`PrepError::CollinearRoots`]; nothing triangulable →
/// [`PrepError::NoTriangles`]. Planar root sets are fine.
pub fn prep(
    groom: &Groom,
    params: &PrepParams,
    progress: Option<&dyn Fn(f32)>,
) -> Result<Prepared, PrepError> {
    let start = Instant::now();
    let report = |x: f32| {
        if let Some(p) = progress {
            p(x)
        }
    };
    check_groom(groom)?;
    if params.guides < 3 {
        return Err(PrepError::TooFewGuides(params.guides));
    }
    let roots = guides::roots(groom);
    let tree = KdTree::new(&roots);
    report(0.05);
    let weights = if params.variation_weight > 0.0 {
        guides::variation_weights(groom, &roots, &tree, params.variation_weight)
    } else {
        vec![1.0; roots.len()]
    };
    report(0.15);
    let mut fps_progress = |x: f32| report(0.15 + 0.4 * x);
    let picks = guides::farthest_point_sample(&roots, &weights, params.guides, &mut fps_progress);
    let mut warnings = Vec::new();
    if picks.len() < 3 {
        return Err(PrepError::TooFewRoots {
            distinct: picks.len(),
        });
    }
    if picks.len() < params.guides {
        let w = format!(
            "the groom has {} strands with {} distinct roots, fewer than the {} guides \
             requested: every distinct root became a guide",
            roots.len(),
            picks.len(),
            params.guides
        );
        log::warn!("{w}");
        warnings.push(w);
    }
    let pick_roots: Vec<Vec3> = picks.iter().map(|&s| roots[s]).collect();
    let spread = line_spread(&pick_roots);
    if spread < 1e-4 {
        return Err(PrepError::CollinearRoots { spread });
    }
    let mut guide_list: Vec<Guide> = picks
        .iter()
        .map(|&s| guides::make_guide(groom, s, roots[s], params))
        .collect();
    report(0.6);
    let growth: Vec<Vec3> = picks.iter().map(|&s| growth_hint(groom.strand(s))).collect();
    let tri = growth_mesh::triangulate(
        &pick_roots,
        &growth,
        &tree,
        roots.len() as f32 / picks.len() as f32,
        params,
    );
    if tri.triangles.is_empty() {
        return Err(PrepError::NoTriangles {
            candidates: tri.candidates,
        });
    }
    for (g, &n) in guide_list.iter_mut().zip(&tri.normals) {
        g.normal = n;
    }
    let growth_mesh = GrowthMesh {
        positions: pick_roots,
        normals: tri.normals,
        triangles: tri.triangles,
    };
    report(0.75);
    let summary = summarize(
        groom,
        &roots,
        &guide_list,
        &growth_mesh,
        params,
        params.guides,
        warnings,
        start,
    );
    report(1.0);
    Ok(Prepared {
        guides: guide_list,
        growth_mesh,
        summary,
    })
}

/// The thesis workflow: guides for a user-made growth mesh (e.g. an OBJ edited in Blender).
///
/// Vertices closer than `params.weld_epsilon` × the mesh diagonal are merged (OBJ loaders repeat
/// vertices), triangles are remapped and collapsed ones dropped. Each distinct vertex, in order,
/// takes its nearest strand not taken by an earlier vertex (kd-tree search that skips taken
/// strands), translated so its root sits on the vertex. Strands may have any segment count.
/// Normals are area-weighted from the triangles; if they mostly point against the hair growth
/// the whole mesh's winding is flipped (it stays consistent). A vertex in no triangle gets its
/// guide's growth direction.
pub fn guides_from_growth_mesh(
    groom: &Groom,
    mesh_positions: &[Vec3],
    mesh_triangles: &[[u32; 3]],
    params: &PrepParams,
    progress: Option<&dyn Fn(f32)>,
) -> Result<Prepared, PrepError> {
    let start = Instant::now();
    let report = |x: f32| {
        if let Some(p) = progress {
            p(x)
        }
    };
    check_groom(groom)?;
    if mesh_positions.is_empty() {
        return Err(PrepError::InvalidMesh("no vertices".into()));
    }
    if let Some(i) = mesh_positions.iter().position(|p| !p.is_finite()) {
        return Err(PrepError::InvalidMesh(format!("vertex {i} is not finite")));
    }
    if let Some(t) = mesh_triangles
        .iter()
        .find(|t| t.iter().any(|&i| i as usize >= mesh_positions.len()))
    {
        return Err(PrepError::InvalidMesh(format!(
            "triangle {t:?} indexes past the {} vertices",
            mesh_positions.len()
        )));
    }
    let mesh_diag = bounds_diagonal(mesh_positions);
    let (positions, triangles) =
        guides::weld(mesh_positions, mesh_triangles, params.weld_epsilon * mesh_diag);
    let roots = guides::roots(groom);
    if positions.len() > roots.len() {
        return Err(PrepError::MoreVerticesThanStrands {
            vertices: positions.len(),
            strands: roots.len(),
        });
    }
    let tree = KdTree::new(&roots);
    report(0.1);
    let mut near: Vec<f32> = positions
        .iter()
        .map(|&v| tree.nearest(v).map_or(f32::INFINITY, |(_, d2)| d2.sqrt()))
        .collect();
    let groom_diag = bounds_diagonal(&groom.points);
    let tolerance = params.max_root_distance * groom_diag;
    let mid = near.len() / 2;
    let median = *near.select_nth_unstable_by(mid, f32::total_cmp).1;
    if median > tolerance {
        return Err(PrepError::MeshFarFromRoots {
            median_distance: median,
            tolerance,
        });
    }
    let matches = guides::match_unused(&tree, &positions);
    let mut warnings = Vec::new();
    let far = matches.iter().filter(|m| m.1 > tolerance).count();
    if far > 0 {
        let w = format!(
            "{far} growth-mesh vertices got a strand rooted more than {tolerance:.4} away"
        );
        log::warn!("{w}");
        warnings.push(w);
    }
    if triangles.is_empty() {
        let w = "the growth mesh has no triangles: only single-strand interpolation is possible";
        log::warn!("{w}");
        warnings.push(w.to_string());
    }
    report(0.4);
    let mut guide_list: Vec<Guide> = matches
        .iter()
        .zip(&positions)
        .map(|(&(s, _), &v)| guides::make_guide(groom, s, v, params))
        .collect();
    let growth: Vec<Vec3> = matches
        .iter()
        .map(|&(s, _)| growth_hint(groom.strand(s)))
        .collect();
    let mut growth_mesh = GrowthMesh {
        positions,
        normals: Vec::new(),
        triangles,
    };
    let mut acc = area_weighted_normals(&growth_mesh);
    let vote: f32 = acc.iter().zip(&growth).map(|(n, g)| n.dot(*g)).sum();
    if vote < 0.0 {
        for t in &mut growth_mesh.triangles {
            t.swap(1, 2);
        }
        acc.iter_mut().for_each(|n| *n = -*n);
    }
    let centroid = growth_mesh.positions.iter().copied().sum::<Vec3>()
        / growth_mesh.positions.len() as f32;
    growth_mesh.normals = acc
        .iter()
        .zip(&growth)
        .zip(&growth_mesh.positions)
        .map(|((n, g), p)| {
            n.try_normalize()
                .or_else(|| g.try_normalize())
                .or_else(|| (*p - centroid).try_normalize())
                .unwrap_or(Vec3::Y)
        })
        .collect();
    for (g, &n) in guide_list.iter_mut().zip(&growth_mesh.normals) {
        g.normal = n;
    }
    report(0.6);
    let summary = summarize(
        groom,
        &roots,
        &guide_list,
        &growth_mesh,
        params,
        mesh_positions.len(),
        warnings,
        start,
    );
    report(1.0);
    Ok(Prepared {
        guides: guide_list,
        growth_mesh,
        summary,
    })
}

/// [`guides_from_growth_mesh`] for a loaded [`Mesh`] (e.g. from [`Mesh::load_obj`]).
pub fn guides_from_mesh(
    groom: &Groom,
    mesh: &Mesh,
    params: &PrepParams,
    progress: Option<&dyn Fn(f32)>,
) -> Result<Prepared, PrepError> {
    if mesh.indices.len() % 3 != 0 {
        return Err(PrepError::InvalidMesh(format!(
            "{} indices is not a triangle list",
            mesh.indices.len()
        )));
    }
    let tris: Vec<[u32; 3]> = mesh
        .indices
        .chunks_exact(3)
        .map(|t| [t[0], t[1], t[2]])
        .collect();
    guides_from_growth_mesh(groom, &mesh.positions, &tris, params, progress)
}

/// Mean single-strand reconstruction error of `prepared` for `groom`, relative to the groom's
/// bounding-box diagonal (see `quality.rs`).
pub fn reconstruction_error_single(groom: &Groom, prepared: &Prepared) -> f32 {
    errors(groom, prepared).single
}

/// Mean multi-strand (barycentric) reconstruction error, relative to the bounding-box diagonal.
pub fn reconstruction_error_multi(groom: &Groom, prepared: &Prepared) -> f32 {
    errors(groom, prepared).multi
}

/// Fraction of `groom`'s roots within `coverage_factor` × the median guide spacing of a
/// growth-mesh triangle.
pub fn coverage(groom: &Groom, prepared: &Prepared, coverage_factor: f32) -> f32 {
    let radius = coverage_factor * quality::median_spacing(&prepared.growth_mesh.positions);
    quality::coverage(&guides::roots(groom), &prepared.growth_mesh, radius)
}

fn errors(groom: &Groom, prepared: &Prepared) -> quality::Errors {
    let radius = PrepParams::default().coverage_factor
        * quality::median_spacing(&prepared.growth_mesh.positions);
    quality::reconstruction_errors(groom, &prepared.guides, &prepared.growth_mesh, radius)
}

/// Writes `growth_mesh.obj`, `guides.hair` and `summary.txt` into `dir` (created if missing).
pub fn write_outputs(prepared: &Prepared, dir: &Path) -> Result<(), PrepError> {
    let fail = |path: &Path, e: &dyn fmt::Display| PrepError::Write {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    std::fs::create_dir_all(dir).map_err(|e| fail(dir, &e))?;
    let mesh_path = dir.join("growth_mesh.obj");
    prepared
        .growth_mesh
        .to_mesh()
        .write_obj(&mesh_path)
        .map_err(|e| fail(&mesh_path, &e))?;
    let hair_path = dir.join("guides.hair");
    let info = format!("vkhair guide strands ({})", prepared.guides.len());
    crate::hair::write_hair_file(&hair_path, &prepared.guides_groom(), &info)
        .map_err(|e| fail(&hair_path, &e))?;
    let summary_path = dir.join("summary.txt");
    std::fs::write(&summary_path, prepared.summary.to_string())
        .map_err(|e| fail(&summary_path, &e))?;
    Ok(())
}

fn check_groom(groom: &Groom) -> Result<(), PrepError> {
    if groom.strand_offsets.len() <= 1 && groom.points.is_empty() {
        return Err(PrepError::NoStrands);
    }
    groom.validate().map_err(PrepError::InvalidGroom)?;
    if groom.strand_count() == 0 {
        return Err(PrepError::NoStrands);
    }
    Ok(())
}

/// Outward hint of a strand: its first segment (hair leaves the skin). Not the mean point: a
/// strand combed along a convex scalp lies *below* the tangent plane at its root.
fn growth_hint(strand: &[Vec3]) -> Vec3 {
    strand[1] - strand[0]
}

fn bounds_diagonal(points: &[Vec3]) -> f32 {
    let Some(&first) = points.first() else {
        return 0.0;
    };
    let (lo, hi) = points
        .iter()
        .fold((first, first), |(lo, hi), &p| (lo.min(p), hi.max(p)));
    lo.distance(hi)
}

/// Spread across the principal line relative to the spread along it: sqrt(λ₂ / λ₁) of the
/// covariance (0 for collinear points, ~1 for a round patch).
fn line_spread(points: &[Vec3]) -> f32 {
    let mean = points.iter().map(|p| p.as_dvec3()).sum::<glam::DVec3>() / points.len() as f64;
    let mut cov = [[0.0f64; 3]; 3];
    for p in points {
        let d = p.as_dvec3() - mean;
        for (r, row) in cov.iter_mut().enumerate() {
            for (c, v) in row.iter_mut().enumerate() {
                *v += d[r] * d[c];
            }
        }
    }
    let (vals, _) = growth_mesh::sym_eigen(cov);
    if vals[2] <= 0.0 {
        return 0.0;
    }
    (vals[1].max(0.0) / vals[2]).sqrt() as f32
}

fn area_weighted_normals(mesh: &GrowthMesh) -> Vec<Vec3> {
    let mut acc = vec![Vec3::ZERO; mesh.positions.len()];
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
        let f = (b - a).cross(c - a);
        for &i in t {
            acc[i as usize] += f;
        }
    }
    acc
}

#[allow(clippy::too_many_arguments)]
fn summarize(
    groom: &Groom,
    roots: &[Vec3],
    guides: &[Guide],
    mesh: &GrowthMesh,
    params: &PrepParams,
    requested: usize,
    warnings: Vec<String>,
    start: Instant,
) -> PrepSummary {
    let spacing = quality::median_spacing(&mesh.positions);
    let radius = params.coverage_factor * spacing;
    let errors = quality::reconstruction_errors(groom, guides, mesh, radius);
    PrepSummary {
        strands: groom.strand_count(),
        requested_guides: requested,
        guides: guides.len(),
        triangles: mesh.triangles.len(),
        median_spacing: spacing,
        coverage: quality::coverage(roots, mesh, radius),
        error_single: errors.single,
        error_multi: errors.multi,
        multi_fallback: errors.multi_fallback,
        seconds: start.elapsed().as_secs_f64(),
        warnings,
    }
}
