//! What shapes the strands a technique draws: how many follow strands, how many segments, how
//! they are interpolated from the guides, how their ribbons look, and their level of detail.
//! Shared by every technique that draws guides or follow strands (tess, tess-lines, lines,
//! ribbons, raster; guides take the ribbons).

use crate::hair::follow::FollowParams;

/// The most isolines, and isoline segments, one tessellation patch generates: Vulkan's
/// guaranteed `maxTessellationGenerationLevel`. The compute-generated strands keep the same
/// bound on segments per guide segment, so both paths evaluate the same curves.
pub const MAX_TESS_LEVEL: u32 = 64;

/// How follow strands are interpolated from guides.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, clap::ValueEnum)]
pub enum Interpolation {
    /// The groom's own strands, stored relative to their nearest guide (the default: the rest
    /// pose is the input; see `hair::follow_groom`).
    Groom,
    /// Around one guide, offset in a disc at its root.
    Single,
    /// Barycentric blend of a growth-mesh triangle's three guides (Tariq & Bavoil 2008).
    Multi,
    /// A fraction multi-strand, the rest single-strand (`StrandSettings::mix_fraction`).
    Mix,
}

impl Interpolation {
    /// Every mode, in the command line's order.
    pub const ALL: [Interpolation; 4] = [
        Interpolation::Groom,
        Interpolation::Single,
        Interpolation::Multi,
        Interpolation::Mix,
    ];
}

display_as_value_name!(Interpolation);

/// What a patch table's owners and lines are (`Hair::counts.z` in `glsl/common/hair.glsl`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FollowKind {
    /// Owner: a guide; lines: disc offsets around it.
    Single = 0,
    /// Owner: a growth-mesh triangle; lines: barycentric blends of its guides.
    Multi = 1,
    /// Owner: a guide; lines: the stored strands `first line id + i` (global strand ids).
    Groom = 2,
}

/// How ribbons look.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RibbonParams {
    /// Multiplies the fiber diameter.
    pub width_scale: f32,
    /// Ribbons are at least this wide, in pixels (narrower ones are widened and fade).
    pub min_pixels: f32,
    /// The fade of a widened ribbon stops at this opacity. 1 (the default) draws every strand
    /// at least a pixel wide and opaque, as brute-force lines are, so the tessellated hair
    /// covers what the input covers; 0 fades in proportion to the true width.
    pub min_opacity: f32,
    /// Relative per-strand brightness variation.
    pub color_jitter: f32,
    /// Opacity of every ribbon.
    pub opacity: f32,
    /// Fraction of the width the ribbon loses from root (s = 0) to tip (s = 1), on top of the
    /// groom's own thickness taper.
    pub taper: f32,
}

impl Default for RibbonParams {
    fn default() -> Self {
        RibbonParams {
            width_scale: 2.5,
            min_pixels: 1.0,
            min_opacity: 1.0,
            color_jitter: 0.3,
            opacity: 1.0,
            taper: 0.5,
        }
    }
}

/// Dynamic level of detail and culling of tessellated hair (thesis chapter 9, future work).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LodParams {
    /// Thin strands and segments with distance: an owner whose root is `d` away keeps
    /// `clamp(full_detail_distance / d, min_fraction, 1)` of them (widening the rest).
    pub enabled: bool,
    /// Scene units; 0 = the distance of the automatically framed camera.
    pub full_detail_distance: f32,
    /// The smallest fraction of strands and segments LOD keeps.
    pub min_fraction: f32,
    /// Drop patches outside the view frustum (never changes what is visible).
    pub cull: bool,
}

impl Default for LodParams {
    fn default() -> Self {
        LodParams {
            enabled: false,
            full_detail_distance: 0.0,
            min_fraction: 0.1,
            cull: true,
        }
    }
}

impl LodParams {
    /// Neither LOD nor culling (the capture of every vertex).
    pub const OFF: LodParams = LodParams {
        enabled: false,
        full_detail_distance: 0.0,
        min_fraction: 1.0,
        cull: false,
    };

    /// `Hair::lod` in `glsl/common/hair.glsl`.
    pub fn uniform(&self) -> glam::Vec4 {
        let flag = |b: bool| if b { 1.0 } else { 0.0 };
        glam::Vec4::new(
            flag(self.enabled),
            self.full_detail_distance,
            self.min_fraction,
            flag(self.cull),
        )
    }
}

/// CPU mirror of the control shader's LOD: `(lines, segments)` of a patch whose owner root is
/// `distance` away (same f32 arithmetic as `glsl/tess/control.glsl`).
pub fn lod_levels(
    lines: u32,
    segments_per_patch: u32,
    distance: f32,
    lod: &LodParams,
) -> (u32, u32) {
    if !lod.enabled {
        return (lines, segments_per_patch);
    }
    let f = (lod.full_detail_distance / distance.max(1e-6)).clamp(lod.min_fraction, 1.0);
    let lines = (lines as f32 * f).ceil().max(1.0) as u32;
    let segments = (segments_per_patch as f32 * f).round().max(1.0) as u32;
    (lines, segments)
}

/// Everything that shapes the drawn strands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrandSettings {
    /// Follow strands in total; `None`: as many as the groom has.
    pub count: Option<u32>,
    /// Segments per follow strand: exactly, for tess and tess-lines (see
    /// `tess::patch_shape::PatchShape`); rounded to a whole number per guide segment for the
    /// compute-generated strands ([`StrandSettings::segments_per_guide_segment`]).
    pub segments: u32,
    /// How follow strands are made from the guides.
    pub interpolation: Interpolation,
    /// Fraction of strands that are multi-strand in `Mix`.
    pub mix_fraction: f32,
    /// The single-strand disc around each guide.
    pub follow: FollowParams,
    /// How ribbons look.
    pub ribbon: RibbonParams,
    /// Level of detail and culling.
    pub lod: LodParams,
}

impl Default for StrandSettings {
    fn default() -> Self {
        // The groom's own strands, 30 segments each (the thesis's segment count).
        StrandSettings {
            count: None,
            segments: 30,
            interpolation: Interpolation::Groom,
            mix_fraction: 0.5,
            follow: FollowParams::default(),
            ribbon: RibbonParams::default(),
            lod: LodParams::default(),
        }
    }
}

impl StrandSettings {
    /// Segments per guide segment of the compute-generated strands, for guides of `points`
    /// points.
    pub fn segments_per_guide_segment(&self, points: usize) -> u32 {
        let patches = points.saturating_sub(1).max(1) as f32;
        ((self.segments as f32 / patches).round() as u32).clamp(1, MAX_TESS_LEVEL)
    }

    /// Follow strands drawn for a groom of `input` strands.
    pub fn strand_count(&self, input: usize) -> u64 {
        self.count.map_or(input as u64, u64::from)
    }

    /// Strands drawn single-strand and multi-strand (the groom interpolation draws neither).
    pub fn split(&self, has_triangles: bool, input: usize) -> (u64, u64) {
        let total = self.strand_count(input);
        let multi = match (self.interpolation, has_triangles) {
            (Interpolation::Groom, _) => return (0, 0),
            (_, false) | (Interpolation::Single, _) => 0,
            (Interpolation::Multi, true) => total,
            (Interpolation::Mix, true) => {
                (total as f64 * self.mix_fraction.clamp(0.0, 1.0) as f64).round() as u64
            }
        };
        (total - multi, multi)
    }
}
