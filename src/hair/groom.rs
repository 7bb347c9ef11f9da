//! The resolved in-memory groom: every strand with per-point attributes filled in.

use glam::Vec3;

/// A groom: a set of strands (polylines from root to tip) with per-point attributes.
///
/// Invariants (checked by [`Groom::validate`]):
/// - `strand_offsets.len() == strand_count + 1`, `strand_offsets[0] == 0`, strictly increasing by
///   at least 2 (every strand has at least one segment), last entry `== points.len()`;
/// - `thickness`, `transparency` and `colors` have one entry per point;
/// - all values are finite.
///
/// Units are those of the source file (the default scene uses centimetres, y up).
#[derive(Debug, Clone, PartialEq)]
pub struct Groom {
    /// All points of all strands, root first within each strand.
    pub points: Vec<Vec3>,
    /// Strand `i` owns `points[strand_offsets[i]..strand_offsets[i + 1]]`.
    pub strand_offsets: Vec<u32>,
    /// Fiber diameter per point, in scene units (the `.hair` "thickness").
    pub thickness: Vec<f32>,
    /// Per-point transparency in [0, 1] (0 = opaque), as in the `.hair` format.
    pub transparency: Vec<f32>,
    /// Per-point linear RGB color in [0, 1].
    pub colors: Vec<Vec3>,
}

impl Default for Groom {
    fn default() -> Self {
        Groom::new()
    }
}

/// Summary figures of a groom, for `vkhair info` and tests.
#[derive(Debug, Clone, PartialEq)]
pub struct GroomStats {
    /// Number of strands.
    pub strand_count: usize,
    /// Number of points over all strands.
    pub point_count: usize,
    /// Minimum corner of the points' axis-aligned bounds (zero for an empty groom).
    pub bounds_min: Vec3,
    /// Maximum corner of the points' axis-aligned bounds (zero for an empty groom).
    pub bounds_max: Vec3,
    /// Fewest segments of any strand (0 for an empty groom).
    pub min_segments: usize,
    /// Most segments of any strand (0 for an empty groom).
    pub max_segments: usize,
    /// Mean segments per strand.
    pub mean_segments: f64,
    /// Mean strand length (sum of segment lengths), scene units.
    pub mean_length: f64,
}

impl Groom {
    /// A groom with no strands (`strand_offsets == [0]`), to fill point by point: push a
    /// strand's points and attributes, then call [`Groom::end_strand`].
    pub fn new() -> Groom {
        Groom {
            points: Vec::new(),
            strand_offsets: vec![0],
            thickness: Vec::new(),
            transparency: Vec::new(),
            colors: Vec::new(),
        }
    }

    /// Closes the strand made of the points pushed since the previous one.
    pub fn end_strand(&mut self) {
        self.strand_offsets.push(self.points.len() as u32);
    }

    /// Number of strands.
    pub fn strand_count(&self) -> usize {
        self.strand_offsets.len().saturating_sub(1)
    }

    /// Number of points over all strands.
    pub fn point_count(&self) -> usize {
        self.points.len()
    }

    /// Point index range of strand `i`.
    pub fn strand_range(&self, i: usize) -> std::ops::Range<usize> {
        self.strand_offsets[i] as usize..self.strand_offsets[i + 1] as usize
    }

    /// Points of strand `i`, root first.
    pub fn strand(&self, i: usize) -> &[Vec3] {
        &self.points[self.strand_range(i)]
    }

    /// Segment count of strand `i` (points - 1).
    pub fn segments(&self, i: usize) -> usize {
        self.strand_range(i).len() - 1
    }

    /// Axis-aligned bounds of all points; `None` for an empty groom.
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        let first = *self.points.first()?;
        Some(
            self.points
                .iter()
                .fold((first, first), |(lo, hi), &p| (lo.min(p), hi.max(p))),
        )
    }

    /// Checks the invariants documented on [`Groom`]; returns a description of the first violation.
    pub fn validate(&self) -> Result<(), String> {
        let n = self.points.len();
        if self.strand_offsets.first() != Some(&0) {
            return Err("strand offsets must start at 0".into());
        }
        if *self.strand_offsets.last().unwrap() as usize != n {
            return Err(format!(
                "strand offsets end at {} but there are {n} points",
                self.strand_offsets.last().unwrap()
            ));
        }
        for (i, w) in self.strand_offsets.windows(2).enumerate() {
            if w[1] < w[0] + 2 {
                return Err(format!("strand {i} has fewer than 2 points"));
            }
        }
        for (name, len) in [
            ("thickness", self.thickness.len()),
            ("transparency", self.transparency.len()),
            ("colors", self.colors.len()),
        ] {
            if len != n {
                return Err(format!("{name} has {len} entries for {n} points"));
            }
        }
        if let Some(i) = self.points.iter().position(|p| !p.is_finite()) {
            return Err(format!("point {i} is not finite"));
        }
        Ok(())
    }

    /// Counts, bounds and strand-length figures of the whole groom.
    pub fn stats(&self) -> GroomStats {
        let (bounds_min, bounds_max) = self.bounds().unwrap_or((Vec3::ZERO, Vec3::ZERO));
        let count = self.strand_count();
        let segs = (0..count).map(|i| self.segments(i));
        let total_len: f64 = (0..count)
            .map(|i| {
                self.strand(i)
                    .windows(2)
                    .map(|w| w[0].distance(w[1]) as f64)
                    .sum::<f64>()
            })
            .sum();
        GroomStats {
            strand_count: count,
            point_count: self.point_count(),
            bounds_min,
            bounds_max,
            min_segments: segs.clone().min().unwrap_or(0),
            max_segments: segs.clone().max().unwrap_or(0),
            mean_segments: if count > 0 {
                segs.sum::<usize>() as f64 / count as f64
            } else {
                0.0
            },
            mean_length: if count > 0 {
                total_len / count as f64
            } else {
                0.0
            },
        }
    }
}
