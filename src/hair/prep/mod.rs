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
mod user_mesh;

use std::fmt;
use std::path::Path;
use std::time::Instant;

use glam::Vec3;

pub use error::PrepError;
pub(crate) use kdtree::KdTree;
pub use quality::PrepSummary;
pub use user_mesh::{guides_from_growth_mesh, guides_from_mesh};

use crate::geometry::mesh::Mesh;
use crate::hair::Groom;
use quality::summarize;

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
    /// A growth-mesh edge longer than this × the local length scale spans a bald region or a
    /// concavity and is rejected. The scale is the covering radius of the guide sampling
    /// (inside a sampled region Delaunay edges are at most 2 ×); when every root is a guide it
    /// is the nearest-guide distance averaged over the 6 nearest guides.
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
            max_edge_factor: 3.0,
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
    /// Vertex positions, one per guide: the guide roots, scene units.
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
            colors: Vec::new(),
            indices: self.triangles.iter().flatten().copied().collect(),
        }
    }
}

/// Result of [`prep`] or [`guides_from_growth_mesh`].
#[derive(Debug, Clone, PartialEq)]
pub struct Prepared {
    /// Guide `i` belongs to growth-mesh vertex `i`. From [`prep`] they come in sampling order:
    /// any prefix is itself spread evenly (a level of detail).
    pub guides: Vec<Guide>,
    /// The triangle mesh over the guide roots that follow strands are interpolated across.
    pub growth_mesh: GrowthMesh,
    /// Quality figures and warnings of the run.
    pub summary: PrepSummary,
}

impl Prepared {
    /// The guides as a [`Groom`] (for `guides.hair`).
    pub fn guides_groom(&self) -> Groom {
        let mut g = Groom::new();
        for guide in &self.guides {
            g.points.extend_from_slice(&guide.points);
            g.thickness.extend_from_slice(&guide.thickness);
            g.transparency.extend_from_slice(&guide.transparency);
            g.colors.extend_from_slice(&guide.colors);
            g.end_strand();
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
    let sampling =
        guides::farthest_point_sample(&roots, &tree, &weights, params.guides, &mut fps_progress);
    let picks = sampling.picks;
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
    let growth: Vec<Vec3> = picks
        .iter()
        .map(|&s| growth_hint(groom.strand(s)))
        .collect();
    // Local covering radius of each guide: every root j satisfies distance × weight_j <=
    // sampling.radius, so around guide i roots are within radius / weight_i of a guide.
    let cover: Option<Vec<f32>> = (sampling.radius > 0.0).then(|| {
        picks
            .iter()
            .map(|&s| sampling.radius / weights[s])
            .collect()
    });
    let per_guide = roots.len() as f32 / picks.len() as f32;
    let tri = growth_mesh::triangulate(
        &pick_roots,
        &growth,
        cover.as_deref(),
        Some((&tree, per_guide)),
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

pub(super) fn check_groom(groom: &Groom) -> Result<(), PrepError> {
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
pub(super) fn growth_hint(strand: &[Vec3]) -> Vec3 {
    strand[1] - strand[0]
}

pub(super) fn bounds_diagonal(points: &[Vec3]) -> f32 {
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
