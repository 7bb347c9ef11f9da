//! How follow strands are laid out in tessellation patches and split into draws.
//!
//! A patch covers a run of consecutive segments of one owner's curve (a guide, or a growth-mesh
//! triangle for multi-strand; as long as [`PatchShape`] allows for the pass's output) and
//! generates up to 64 isolines (the minimum
//! `maxTessellationGenerationLevel`); owners with more strands get several *layers* of patches
//! whose line ids continue where the previous layer stopped. The groom interpolation's owners
//! are guides and its line ids global strand ids. Pure CPU code.

use crate::hair::apportion::distribute;
use crate::hair::follow::GuideSet;
use crate::hair::follow_groom::FollowStrands;
use crate::render::strands::{FollowKind, Interpolation, StrandSettings};

/// Isolines per patch, and isoline segments per patch, at most (Vulkan's guaranteed
/// tessellation level).
pub const MAX_LINES_PER_PATCH: u32 = crate::render::strands::MAX_TESS_LEVEL;

pub use crate::render::tess::patch_shape::{PatchOutput, PatchShape, RIBBON_VERTICES_PER_PATCH};

/// Lavapipe (Mesa 22.3–25) silently corrupts tessellated draws above ~65.5k evaluation vertices
/// per draw; draws there are split to stay at or below this many.
pub const LAVAPIPE_MAX_TES_VERTICES: u64 = 65_280;

/// Patch entries (mirrors `Patches` in `glsl/common/hair.glsl`) and the draws that cover them.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct PatchTable {
    /// `[owner, segment, first line id, line count]` per patch.
    pub patches: Vec<[u32; 4]>,
    /// `(first patch, patch count)` per draw.
    pub draws: Vec<(u32, u32)>,
    /// Follow strands generated (sum of lines over all layers).
    pub strands: u64,
}

impl PatchTable {
    /// Isolines over all patches (each follow strand once per patch it spans): an evaluation
    /// shader runs `segments + 1` times and the geometry shader `segments` times per line.
    pub fn lines(&self) -> u64 {
        self.patches.iter().map(|p| p[3] as u64).sum()
    }

    /// Isoline segments over all patches: the geometry shader runs once per segment.
    pub fn segments(&self, shape: &PatchShape) -> u64 {
        self.patches
            .iter()
            .map(|p| p[3] as u64 * shape.segments_at(p[1]) as u64)
            .sum()
    }

    /// Evaluation-shader invocations over all patches (`segments + 1` per isoline).
    pub fn tes_vertices_total(&self, shape: &PatchShape) -> u64 {
        self.patches
            .iter()
            .map(|p| patch_tes_vertices(p, shape))
            .sum()
    }

    /// Evaluation-shader invocations of one draw.
    pub fn tes_vertices(&self, draw: usize, shape: &PatchShape) -> u64 {
        let (first, count) = self.draws[draw];
        self.patches[first as usize..(first + count) as usize]
            .iter()
            .map(|p| patch_tes_vertices(p, shape))
            .sum()
    }
}

/// Evaluation-shader invocations of patch entry `p`: `segments + 1` for each of its lines.
fn patch_tes_vertices(p: &[u32; 4], shape: &PatchShape) -> u64 {
    p[3] as u64 * (shape.segments_at(p[1]) as u64 + 1)
}

/// Builds the patch table: `owner_lines[o]` follow strands for owner `o`, each owner's curve
/// cut into patches as `shape` says. Draws hold at most `max_tes_vertices` evaluation vertices
/// (a single patch larger than that still gets its own draw).
pub fn patch_table(owner_lines: &[u32], shape: &PatchShape, max_tes_vertices: u64) -> PatchTable {
    let mut table = PatchTable::default();
    for (owner, &lines) in owner_lines.iter().enumerate() {
        let mut first = 0;
        while first < lines {
            let count = (lines - first).min(MAX_LINES_PER_PATCH);
            for k in 0..shape.patches() {
                table
                    .patches
                    .push([owner as u32, k * shape.guide_segments, first, count]);
            }
            first += count;
        }
        table.strands += lines as u64;
    }
    let (mut start, mut vertices) = (0u32, 0u64);
    for (i, p) in table.patches.iter().enumerate() {
        let v = patch_tes_vertices(p, shape);
        if vertices + v > max_tes_vertices && i as u32 > start {
            table.draws.push((start, i as u32 - start));
            start = i as u32;
            vertices = 0;
        }
        vertices += v;
    }
    if (table.patches.len() as u32) > start {
        table
            .draws
            .push((start, table.patches.len() as u32 - start));
    }
    table
}

/// The patch tables of every interpolation, and the groom's follow strands they draw.
#[derive(Debug, Clone)]
pub struct TessTables {
    pub single: PatchTable,
    pub multi: PatchTable,
    pub groom: PatchTable,
    /// The strands the groom table draws (resized to the requested count).
    pub follow: FollowStrands,
    /// How each strand's curve is cut into patches (the same in every table).
    pub shape: PatchShape,
}

impl TessTables {
    /// `(kind, table)` of each table, in draw order.
    pub fn each(&self) -> [(FollowKind, &PatchTable); 3] {
        [
            (FollowKind::Groom, &self.groom),
            (FollowKind::Single, &self.single),
            (FollowKind::Multi, &self.multi),
        ]
    }

    /// Follow strands of every table.
    pub fn strands(&self) -> u64 {
        self.each().iter().map(|(_, t)| t.strands).sum()
    }
}

/// Follow strands per owner of each table, before anything is built: cheap (a few numbers per
/// guide and triangle), so the sizes can be checked against the device before the strands are
/// made (`tess_budget`).
#[derive(Debug, Clone)]
pub struct TessPlan {
    pub groom: Vec<u32>,
    pub single: Vec<u32>,
    pub multi: Vec<u32>,
    /// How each strand's curve is cut into patches.
    pub shape: PatchShape,
}

impl TessPlan {
    /// `(kind, lines per owner)` of each table, in draw order.
    pub fn each(&self) -> [(FollowKind, &[u32]); 3] {
        [
            (FollowKind::Groom, &self.groom),
            (FollowKind::Single, &self.single),
            (FollowKind::Multi, &self.multi),
        ]
    }

    /// Patches [`patch_table`] makes for `lines` per owner.
    pub fn patches(&self, lines: &[u32]) -> u64 {
        layers(lines) * self.shape.patches() as u64
    }
}

/// Patch layers [`patch_table`] makes for `lines` per owner (64 lines a layer at most).
fn layers(lines: &[u32]) -> u64 {
    lines
        .iter()
        .map(|&l| l.div_ceil(MAX_LINES_PER_PATCH) as u64)
        .sum()
}

/// How many follow strands each owner of each table gets, and the patch shape for `output`
/// (see [`TessPlan`]).
pub fn tess_plan(guides: &GuideSet, params: &StrandSettings, output: PatchOutput) -> TessPlan {
    let mut plan = plan_lines(guides, params);
    let (mut lines, mut patch_layers) = (0u64, 0u64);
    for (_, owners) in plan.each() {
        lines += owners.iter().map(|&l| l as u64).sum::<u64>();
        patch_layers += layers(owners);
    }
    let per_patch = PatchShape::segments_per_patch_for(output, lines, patch_layers);
    plan.shape = PatchShape::new(guides.points_per_guide, params.segments, per_patch);
    plan
}

/// The lines of every table, with whole-curve patches ([`tess_plan`] sets the output's shape).
fn plan_lines(guides: &GuideSet, params: &StrandSettings) -> TessPlan {
    let input = guides.follow.strand_count();
    let mut plan = TessPlan {
        groom: Vec::new(),
        single: Vec::new(),
        multi: Vec::new(),
        shape: PatchShape::new(
            guides.points_per_guide,
            params.segments,
            MAX_LINES_PER_PATCH,
        ),
    };
    if params.interpolation == Interpolation::Groom {
        // As `FollowStrands::resized` shares them out.
        let count = params.strand_count(input);
        let per_guide = guides.follow.per_guide();
        plan.groom = if count == input as u64 || input == 0 {
            per_guide
        } else {
            let weights: Vec<f32> = per_guide.iter().map(|&c| c as f32).collect();
            distribute(count, &weights)
        };
        return plan;
    }
    let (single, multi) = params.split(!guides.triangles.is_empty(), input);
    // Single-strand: strands per guide in proportion to the input strands it stands for.
    // Without a groom, in proportion to the scalp area around it (a third of each adjacent
    // triangle): guides outside every triangle are isolated (their neighbourhood was cut as
    // bald) and grow none, unless there is no growth mesh at all, when all get the same.
    let mut weights = vec![0.0f32; guides.guide_count()];
    if input > 0 {
        for (w, n) in weights.iter_mut().zip(guides.follow.per_guide()) {
            *w = n as f32;
        }
    } else {
        for (t, tri) in guides.triangles.iter().enumerate() {
            let a = guides.triangle_area(t) / 3.0;
            for &g in tri {
                weights[g as usize] += a;
            }
        }
        if guides.triangles.is_empty() {
            weights.iter_mut().for_each(|w| *w = 1.0);
        }
    }
    plan.single = distribute(single, &weights);
    let areas: Vec<f32> = (0..guides.triangles.len())
        .map(|t| guides.triangle_area(t))
        .collect();
    plan.multi = distribute(multi, &areas);
    plan
}

/// The patch tables of every interpolation mode for a pass that makes `output` of them (pure
/// CPU; also used by tests and benchmarks). Fails only when the groom's follow strands cannot
/// be allocated (check the sizes first with `tess_budget::check`, which says which limit they
/// exceed).
pub fn tess_tables(
    guides: &GuideSet,
    params: &StrandSettings,
    output: PatchOutput,
    max_tes_vertices: u64,
) -> Result<TessTables, std::collections::TryReserveError> {
    let plan = tess_plan(guides, params, output);
    let table = |lines: &[u32]| patch_table(lines, &plan.shape, max_tes_vertices);
    let mut tables = TessTables {
        single: PatchTable::default(),
        multi: PatchTable::default(),
        groom: PatchTable::default(),
        follow: FollowStrands::default(),
        shape: plan.shape,
    };
    if params.interpolation == Interpolation::Groom {
        let count = plan.groom.iter().map(|&l| l as usize).sum();
        tables.follow = guides.follow.resized(guides, count)?;
        let mut groom = table(&tables.follow.per_guide());
        // Line ids of the groom table are global strand ids.
        for p in &mut groom.patches {
            p[2] += tables.follow.first[p[0] as usize];
        }
        tables.groom = groom;
        return Ok(tables);
    }
    tables.single = table(&plan.single);
    tables.multi = table(&plan.multi);
    Ok(tables)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn owners_above_64_lines_get_layers_with_continuing_ids() {
        // 4 points, 130 segments: 3 patches of one guide segment, 43 isoline segments each.
        let shape = PatchShape::new(4, 130, 64);
        assert_eq!(
            (shape.guide_segments, shape.segments, shape.patches()),
            (1, 43, 3)
        );
        let t = patch_table(&[150, 10], &shape, u64::MAX);
        assert_eq!(t.strands, 160);
        // 150 = 64 + 64 + 22 lines in 3 layers of 3 patches, then 10 lines in one layer.
        assert_eq!(t.patches.len(), 4 * 3);
        assert_eq!(t.patches[0], [0, 0, 0, 64]);
        assert_eq!(t.patches[3], [0, 0, 64, 64]);
        assert_eq!(t.patches[8], [0, 2, 128, 22]);
        assert_eq!(t.patches[9], [1, 0, 0, 10]);
        assert_eq!(t.draws, vec![(0, 12)]);
    }

    #[test]
    fn draws_stay_under_the_vertex_limit() {
        let lines = vec![64u32; 418];
        // 15 patches of one guide segment and 16 isoline segments each.
        let shape = PatchShape::per_guide_segment(16, 16);
        let t = patch_table(&lines, &shape, LAVAPIPE_MAX_TES_VERTICES);
        let covered: u32 = t.draws.iter().map(|d| d.1).sum();
        assert_eq!(covered as usize, t.patches.len());
        for d in 0..t.draws.len() {
            assert!(t.tes_vertices(d, &shape) <= LAVAPIPE_MAX_TES_VERTICES);
        }
        // 64 lines x 17 vertices = 1088 per patch: 60 patches per draw, as the lavapipe note says.
        assert_eq!(t.draws[0].1, 60);
        assert_eq!(patch_table(&lines, &shape, u64::MAX).draws.len(), 1);
    }
}
