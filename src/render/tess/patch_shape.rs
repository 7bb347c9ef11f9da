//! How the tessellated techniques cut each follow strand's curve into patches: a few long
//! patches, as long as the pass's output allows on llvmpipe. Pure CPU code, mirrored by
//! `glsl/tess/patch_span.glsl`.

use crate::render::hair_data::PatchSpan;
use crate::render::strands::MAX_TESS_LEVEL as MAX_LINES_PER_PATCH;

/// Ribbon vertices one patch's geometry shader may emit: llvmpipe's geometry stage slows down
/// sharply past about a thousand output vertices a patch, and shorter patches evaluate their
/// end points more often (the patch lengths tried: `docs/performance.md`).
pub const RIBBON_VERTICES_PER_PATCH: u32 = 1024;

/// What a tessellated pass makes of its isolines, which decides how long its patches are.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PatchOutput {
    /// Lines, or ribbons with no fragment data (the light's depth): whole curves per patch.
    Lines,
    /// Shaded camera-facing ribbons from the geometry shader: patches of at most
    /// [`RIBBON_VERTICES_PER_PATCH`] ribbon vertices, for the table's mean lines per patch.
    Ribbons,
}

/// How each follow strand's curve is cut into patches: a patch covers `guide_segments`
/// consecutive segments of its owner's curve (the last patch what is left) and is tessellated
/// into `segments` isoline segments (proportionally fewer for a shorter last patch). Why long
/// patches: every patch evaluates its end points once more, and on llvmpipe a tessellated
/// frame costs about the same per evaluation. Mirrored by `glsl/tess/patch_span.glsl`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PatchShape {
    /// Segments of the owner's curve (points per guide - 1), `Hair::counts.x - 1`.
    pub curve: u32,
    /// Guide segments per patch, `Hair::counts.w`.
    pub guide_segments: u32,
    /// Isoline segments of a full patch, `Hair::counts.y`.
    pub segments: u32,
}

impl PatchShape {
    /// The fewest patches that give each strand `segments` isoline segments, at most
    /// `per_patch` (and 64) in each, for guides of `points_per_guide` points.
    pub fn new(points_per_guide: usize, segments: u32, per_patch: u32) -> PatchShape {
        let curve = points_per_guide.saturating_sub(1).max(1) as u32;
        let segments = segments.max(1);
        let per_patch = per_patch.clamp(1, MAX_LINES_PER_PATCH);
        // Rounding the guide segments up can give a patch more than `per_patch`: add patches
        // until it fits, down to one guide segment a patch.
        let mut patches = segments.div_ceil(per_patch).min(curve);
        loop {
            let guide_segments = curve.div_ceil(patches);
            let share = Self::share(segments, guide_segments, curve);
            if share <= per_patch || patches >= curve {
                return PatchShape {
                    curve,
                    guide_segments,
                    segments: share.min(MAX_LINES_PER_PATCH),
                };
            }
            patches += 1;
        }
    }

    /// One guide segment per patch, `segments` isoline segments each (the compute generation's
    /// layout: `glsl/compute_strands/strands.comp` reads `Hair::counts.y` as segments per guide segment).
    pub fn per_guide_segment(points_per_guide: usize, segments: u32) -> PatchShape {
        PatchShape {
            curve: points_per_guide.saturating_sub(1).max(1) as u32,
            guide_segments: 1,
            segments,
        }
    }

    /// What `Hair::counts` carries of the shape.
    pub fn span(&self) -> PatchSpan {
        PatchSpan {
            guide_segments: self.guide_segments,
            segments: self.segments,
        }
    }

    /// `total * part / whole` rounded half up, at least 1 (integer arithmetic, as the shader).
    fn share(total: u32, part: u32, whole: u32) -> u32 {
        ((2 * total as u64 * part as u64 + whole as u64) / (2 * whole as u64)).max(1) as u32
    }

    /// Patches along one owner's curve.
    pub fn patches(&self) -> u32 {
        self.curve.div_ceil(self.guide_segments)
    }

    /// Guide segments of the patch that starts at guide segment `first`.
    pub fn span_at(&self, first: u32) -> u32 {
        self.guide_segments.min(self.curve - first)
    }

    /// Isoline segments of the patch that starts at guide segment `first`.
    pub fn segments_at(&self, first: u32) -> u32 {
        match self.span_at(first) {
            span if span == self.guide_segments => self.segments,
            span => Self::share(self.segments, span, self.guide_segments),
        }
    }

    /// Isoline segments of one whole strand.
    pub fn strand_segments(&self) -> u32 {
        (0..self.patches())
            .map(|k| self.segments_at(k * self.guide_segments))
            .sum()
    }

    /// Isoline segments per patch for `output`, when the patches hold `lines` isolines in `layers`
    /// patch layers in total.
    pub(crate) fn segments_per_patch_for(output: PatchOutput, lines: u64, layers: u64) -> u32 {
        match output {
            PatchOutput::Lines => MAX_LINES_PER_PATCH,
            PatchOutput::Ribbons => {
                // Each ribbon segment is 4 vertices.
                let mean_lines = (lines as f64 / layers.max(1) as f64).max(1.0);
                (RIBBON_VERTICES_PER_PATCH as f64 / (4.0 * mean_lines)) as u32
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn patches_cover_whole_curves_up_to_64_segments() {
        // The thesis scene's 16-point guides: one patch per strand, main pass and light's.
        for segments in [30, 10, 64] {
            let shape = PatchShape::new(16, segments, 64);
            assert_eq!((shape.patches(), shape.segments), (1, segments));
            assert_eq!(shape.strand_segments(), segments);
        }
        // 100 segments over 15 guide segments: patches of 8 and 7 guide segments, 53 + 46.
        let shape = PatchShape::new(16, 100, 64);
        assert_eq!((shape.patches(), shape.guide_segments), (2, 8));
        assert_eq!((shape.segments_at(0), shape.segments_at(8)), (53, 46));
        assert_eq!(shape.span_at(8), 7);
        // More segments than 64 per guide segment: one guide segment per patch, clamped.
        let shape = PatchShape::new(3, 200, 64);
        assert_eq!((shape.patches(), shape.segments), (2, 64));
        // Ribbons of 30 lines a patch: 8 segments (960 ribbon vertices) a patch.
        assert_eq!(
            PatchShape::segments_per_patch_for(PatchOutput::Ribbons, 12_500, 418),
            8
        );
        let shape = PatchShape::new(16, 30, 8);
        assert_eq!(
            (shape.patches(), shape.guide_segments, shape.segments),
            (4, 4, 8)
        );
        assert_eq!((shape.segments_at(12), shape.strand_segments()), (6, 30));
        // Every patch stays within the tessellation level, whatever is asked.
        for points in [2, 3, 5, 16, 33, 100] {
            for segments in [1, 7, 30, 64, 65, 129, 1000] {
                let shape = PatchShape::new(points, segments, 64);
                for k in 0..shape.patches() {
                    let s = shape.segments_at(k * shape.guide_segments);
                    assert!(
                        (1..=MAX_LINES_PER_PATCH).contains(&s),
                        "{points} {segments}"
                    );
                }
                assert!(shape.patches() * shape.guide_segments >= shape.curve);
                for per_patch in [1, 5, 8, 13] {
                    let shape = PatchShape::new(points, segments, per_patch);
                    assert!(shape.segments <= per_patch || shape.guide_segments == 1);
                }
            }
        }
    }
}
