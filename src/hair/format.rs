//! Cem Yuksel's `.hair` format (cyHairFile): a strict reader and a compact writer.
//!
//! Layout, all little endian: a 128-byte header, then the arrays flagged in `arrays`, in bit order.
//!
//! | bytes  | field                                                              |
//! |--------|--------------------------------------------------------------------|
//! | 0..4   | signature `b"HAIR"`                                                |
//! | 4..8   | `hair_count` u32 (strands)                                         |
//! | 8..12  | `point_count` u32 (points of all strands)                          |
//! | 12..16 | `arrays` u32 bitfield: segments 1, points 2, thickness 4, transparency 8, colors 16 |
//! | 16..20 | `d_segments` u32: segments per strand when the segments array is absent |
//! | 20..40 | `d_thickness`, `d_transparency`, `d_color` (3) as f32: defaults for absent arrays |
//! | 40..128| `info`: 88 bytes of NUL-padded text                               |
//!
//! Arrays: segments u16 per strand (a strand has segments + 1 points); points 3×f32, thickness
//! f32, transparency f32, colors 3×f32, each one entry per point.
//!
//! Reading is strict, since a `.hair` file whose counts disagree with its length is corrupt:
//! - every array size is computed with u64 arithmetic from the header counts and compared with the
//!   bytes actually there before anything is allocated, so no header can make us allocate more
//!   than the file holds; bytes after the last array are an error;
//! - the points array is required, at least one strand is required, every strand needs at least
//!   one segment (a single point cannot be drawn), and the strand sizes must add up to
//!   `point_count`; unknown `arrays` bits are rejected (their size would be unknown);
//! - every float (arrays and header defaults, used or not) must be finite, and thickness must be
//!   `>= 0`. Transparency and color outside [0, 1] are accepted: they are harmless (the renderer
//!   clamps) and some exporters write slightly HDR colors.
//!
//! `info` is read up to its first NUL, lossily as UTF-8. Written files carry at most 87 bytes of
//! it (cut at a char boundary) so a NUL always terminates it for C readers.

use std::path::{Path, PathBuf};

use glam::Vec3;

use super::groom::Groom;

/// Size of the header, bytes; the arrays start right after it.
pub const HEADER_SIZE: usize = 128;
/// The four bytes every `.hair` file starts with.
pub const SIGNATURE: [u8; 4] = *b"HAIR";
/// Size of the header's info field, bytes.
pub const INFO_SIZE: usize = 88;

/// `arrays` bit: a segments array (u16 per strand) is present.
pub const HAS_SEGMENTS: u32 = 1;
/// `arrays` bit: a points array (3×f32 per point) is present; required.
pub const HAS_POINTS: u32 = 2;
/// `arrays` bit: a thickness array (f32 per point) is present.
pub const HAS_THICKNESS: u32 = 4;
/// `arrays` bit: a transparency array (f32 per point) is present.
pub const HAS_TRANSPARENCY: u32 = 8;
/// `arrays` bit: a colors array (3×f32 per point) is present.
pub const HAS_COLORS: u32 = 16;
const KNOWN_ARRAYS: u32 = 31;

/// Path used in errors from [`HairFile::from_groom`], which has no file.
const MEMORY_PATH: &str = "<in-memory groom>";

/// Everything that can be wrong with a `.hair` file. Every message starts with the file path.
/// `strand` is a 0-based strand index; `point` is the point index within that strand and `index`
/// the point index in the whole file.
#[derive(thiserror::Error, Debug)]
pub enum HairError {
    /// The file could not be read or written.
    #[error("{}: cannot {op} file: {error}", .path.display())]
    Io {
        /// The `.hair` file.
        path: PathBuf,
        /// What was attempted: `"read"` or `"write"`.
        op: &'static str,
        /// The operating system's error.
        error: std::io::Error,
    },
    /// The file is shorter than the 128-byte header.
    #[error("{}: file is {len} bytes, too short for the {HEADER_SIZE}-byte header", .path.display())]
    TooShort {
        /// The `.hair` file.
        path: PathBuf,
        /// The file's length, bytes.
        len: usize,
    },
    /// The first four bytes are not `HAIR`.
    #[error("{}: bad signature \"{}\", expected \"HAIR\"", .path.display(), .found.escape_ascii())]
    BadSignature {
        /// The `.hair` file.
        path: PathBuf,
        /// The four bytes found instead.
        found: [u8; 4],
    },
    /// The `arrays` bitfield has bits beyond the five known arrays, whose sizes are unknown.
    #[error("{}: unknown bits {bits:#x} in the arrays field (known bits: {KNOWN_ARRAYS:#x})", .path.display())]
    UnknownArrays {
        /// The `.hair` file.
        path: PathBuf,
        /// The unknown bits alone.
        bits: u32,
    },
    /// The points array is flagged absent, so the file holds no geometry.
    #[error("{}: no points array (arrays bit 2 clear): the file holds no geometry", .path.display())]
    NoPoints {
        /// The `.hair` file.
        path: PathBuf,
    },
    /// The header (or groom) has no strands.
    #[error("{}: hair_count is 0: the file holds no strands", .path.display())]
    ZeroStrands {
        /// The `.hair` file, or `<in-memory groom>`.
        path: PathBuf,
    },
    /// A header default is non-finite, or `d_thickness` is negative.
    #[error("{}: header default {field} is {value}: {problem}", .path.display())]
    BadDefault {
        /// The `.hair` file.
        path: PathBuf,
        /// The header field, e.g. `"d_thickness"` or `"d_color.g"`.
        field: &'static str,
        /// The value stored there.
        value: f32,
        /// Which rule it breaks.
        problem: &'static str,
    },
    /// There is no segments array and `d_segments` is 0, so every strand would be one point.
    #[error("{}: no segments array and d_segments is 0: every strand would be a single point", .path.display())]
    ZeroDefaultSegments {
        /// The `.hair` file.
        path: PathBuf,
    },
    /// A strand in the segments array has 0 segments (a single point cannot be drawn).
    #[error("{}: strand {strand} has 0 segments (1 point); every strand needs at least one segment", .path.display())]
    ZeroSegmentStrand {
        /// The `.hair` file.
        path: PathBuf,
        /// The strand, 0-based.
        strand: u32,
    },
    /// The header's `point_count` disagrees with the points the strand sizes add up to.
    #[error("{}: header point_count is {point_count} but {basis} is {implied}{}", .path.display(),
        .strand.map(|s| format!(" (the points run out at strand {s})")).unwrap_or_default())]
    CountMismatch {
        /// The `.hair` file.
        path: PathBuf,
        /// The header's `point_count`.
        point_count: u64,
        /// The point count the strand sizes give.
        implied: u64,
        /// How `implied` was computed, in words, for the message.
        basis: String,
        /// The first strand that ends past `point_count`, if any does.
        strand: Option<u32>,
    },
    /// An array the header flags ends past the end of the file.
    #[error("{}: truncated {array} array at byte {offset}: needs {expected_bytes} bytes, file has {available} (strand {strand} onward missing)", .path.display())]
    Truncated {
        /// The `.hair` file.
        path: PathBuf,
        /// The array's name, e.g. `"points"`.
        array: &'static str,
        /// Byte offset in the file where the array starts.
        offset: u64,
        /// Bytes the array needs.
        expected_bytes: u64,
        /// Bytes left in the file from `offset`.
        available: u64,
        /// The first strand whose data is missing.
        strand: u32,
    },
    /// Bytes follow the last array.
    #[error("{}: {count} unexpected trailing bytes after the last array, which ends at byte {end}", .path.display())]
    TrailingBytes {
        /// The `.hair` file.
        path: PathBuf,
        /// Number of extra bytes.
        count: u64,
        /// Byte offset where the last array ends (and the extra bytes begin).
        end: u64,
    },
    /// A per-point value is NaN or infinite.
    #[error("{}: non-finite {array} value {value} at strand {strand}, point {point} (point {index} of the file)", .path.display())]
    NonFinite {
        /// The `.hair` file, or `<in-memory groom>`.
        path: PathBuf,
        /// The array's name, e.g. `"points"`.
        array: &'static str,
        /// The strand, 0-based.
        strand: u32,
        /// The point within the strand, 0 at the root.
        point: u64,
        /// The point within the whole file.
        index: u64,
        /// The offending value.
        value: f32,
    },
    /// A per-point thickness is negative.
    #[error("{}: negative thickness {value} at strand {strand}, point {point} (point {index} of the file)", .path.display())]
    NegativeThickness {
        /// The `.hair` file, or `<in-memory groom>`.
        path: PathBuf,
        /// The strand, 0-based.
        strand: u32,
        /// The point within the strand, 0 at the root.
        point: u64,
        /// The point within the whole file.
        index: u64,
        /// The offending thickness, scene units.
        value: f32,
    },
    /// An in-memory array has the wrong number of entries (one per strand or one per point).
    #[error("{}: {array} array has {len} entries, expected {expected}", .path.display())]
    ArrayLength {
        /// The `.hair` file, or `<in-memory groom>`.
        path: PathBuf,
        /// The array's name, e.g. `"thickness"`.
        array: &'static str,
        /// Entries it has.
        len: u64,
        /// Entries it should have (or, for points, the most the format allows).
        expected: u64,
    },
    /// Strands differ in length and one has more segments than the u16 segments array holds.
    #[error("{}: strand {strand} has {segments} segments; the segments array stores at most 65535", .path.display())]
    TooManySegments {
        /// The file being written, or `<in-memory groom>`.
        path: PathBuf,
        /// The strand, 0-based.
        strand: u32,
        /// Its segment count.
        segments: usize,
    },
    /// The groom to be written breaks the [`Groom`] invariants.
    #[error("{}: invalid groom: {reason}", .path.display())]
    InvalidGroom {
        /// The file being written, or `<in-memory groom>`.
        path: PathBuf,
        /// What [`Groom::validate`] reported.
        reason: String,
    },
}

/// A `.hair` file exactly as stored: absent arrays are `None` and their defaults apply.
///
/// `point_count` is `points.len()` and the `arrays` bitfield follows from which arrays are
/// present. [`HairFile::parse`] and [`HairFile::from_groom`] only return files that pass
/// [`HairFile::validate`]; for a hand-built file that does not, `to_bytes` and `to_groom` still
/// never panic, but their output is garbage in, garbage out.
#[derive(Debug, Clone, PartialEq)]
pub struct HairFile {
    /// Number of strands (the header's `hair_count`); at least 1 in a valid file.
    pub hair_count: u32,
    /// Segments per strand (points = segments + 1); `None`: every strand has `d_segments`.
    pub segments: Option<Vec<u16>>,
    /// All points of all strands, root first within each strand, in scene units.
    pub points: Vec<[f32; 3]>,
    /// Per-point fiber diameter, scene units.
    pub thickness: Option<Vec<f32>>,
    /// Per-point transparency, 0 = opaque.
    pub transparency: Option<Vec<f32>>,
    /// Per-point linear RGB.
    pub colors: Option<Vec<[f32; 3]>>,
    /// Segments of every strand when `segments` is `None`; ignored otherwise.
    pub d_segments: u32,
    /// Thickness of every point when `thickness` is `None`, scene units.
    pub d_thickness: f32,
    /// Transparency of every point when `transparency` is `None`.
    pub d_transparency: f32,
    /// Linear RGB of every point when `colors` is `None`.
    pub d_color: [f32; 3],
    /// Header text up to its first NUL.
    pub info: String,
}

/// How points map to strands, without allocating per strand when all strands are alike (then
/// `hair_count` may be large while the file is still being size-checked).
enum Strands {
    /// Every strand has this many points (>= 2).
    Uniform(u64),
    /// `offsets[i]..offsets[i + 1]` are the points of strand `i`; last entry is `point_count`.
    Listed(Vec<u32>),
}

impl Strands {
    /// (strand, point within strand) of point `index`.
    fn locate(&self, index: u64) -> (u32, u64) {
        match self {
            Strands::Uniform(n) => (u32::try_from(index / n).unwrap_or(u32::MAX), index % n),
            Strands::Listed(offsets) => {
                let s = offsets
                    .partition_point(|&o| u64::from(o) <= index)
                    .saturating_sub(1);
                let start = offsets.get(s).copied().unwrap_or(0);
                (
                    u32::try_from(s).unwrap_or(u32::MAX),
                    index.saturating_sub(start.into()),
                )
            }
        }
    }
}

/// Checks the strand structure against the point count; needs no point data.
fn layout(
    path: &Path,
    hair_count: u32,
    point_count: u64,
    segments: Option<&[u16]>,
    d_segments: u32,
) -> Result<Strands, HairError> {
    let Some(segments) = segments else {
        if d_segments == 0 {
            return Err(HairError::ZeroDefaultSegments { path: path.into() });
        }
        let points_per_strand = u64::from(d_segments) + 1;
        // (2^32 - 1) * 2^32 < 2^64: cannot overflow.
        let implied = u64::from(hair_count) * points_per_strand;
        if implied != point_count {
            let basis = format!("hair_count {hair_count} x (d_segments {d_segments} + 1)");
            let strand = None;
            return Err(HairError::CountMismatch {
                path: path.into(),
                point_count,
                implied,
                basis,
                strand,
            });
        }
        return Ok(Strands::Uniform(points_per_strand));
    };
    if segments.len() as u64 != u64::from(hair_count) {
        return Err(HairError::ArrayLength {
            path: path.into(),
            array: "segments",
            len: segments.len() as u64,
            expected: hair_count.into(),
        });
    }
    if let Some(i) = segments.iter().position(|&s| s == 0) {
        return Err(HairError::ZeroSegmentStrand {
            path: path.into(),
            strand: i as u32,
        });
    }
    let implied: u64 = segments.iter().map(|&s| u64::from(s) + 1).sum();
    if implied != point_count {
        let mut end = 0u64;
        let strand = segments.iter().position(|&s| {
            end += u64::from(s) + 1;
            end > point_count
        });
        let basis = format!("the sum of (segments + 1) over {hair_count} strands");
        let strand = strand.map(|s| s as u32);
        return Err(HairError::CountMismatch {
            path: path.into(),
            point_count,
            implied,
            basis,
            strand,
        });
    }
    // Every running sum is <= point_count, which came from (or fits) a u32.
    let mut offsets = Vec::with_capacity(segments.len() + 1);
    let mut end = 0u32;
    offsets.push(end);
    for &s in segments {
        end = end.saturating_add(u32::from(s) + 1);
        offsets.push(end);
    }
    Ok(Strands::Listed(offsets))
}

/// Cursor over the arrays after the header.
struct Reader<'a> {
    path: &'a Path,
    bytes: &'a [u8],
    pos: u64,
}

impl<'a> Reader<'a> {
    /// Splits the next `count * stride` bytes off, or reports the first strand that is missing;
    /// `strand_of` maps an element index of the array to its strand. Nothing is read (or
    /// allocated) unless the file really holds the whole array.
    fn take(
        &mut self,
        present: bool,
        array: &'static str,
        count: u64,
        stride: u64,
        strand_of: impl Fn(u64) -> u32,
    ) -> Result<Option<&'a [u8]>, HairError> {
        if !present {
            return Ok(None);
        }
        let available = self.bytes.len() as u64 - self.pos;
        let expected_bytes = count.saturating_mul(stride);
        if expected_bytes > available {
            return Err(HairError::Truncated {
                path: self.path.into(),
                array,
                offset: self.pos,
                expected_bytes,
                available,
                strand: strand_of(available / stride),
            });
        }
        // Both ends are <= bytes.len(), so they fit in usize.
        let out = &self.bytes[self.pos as usize..(self.pos + expected_bytes) as usize];
        self.pos += expected_bytes;
        Ok(Some(out))
    }
}

fn f32s(bytes: &[u8]) -> Vec<f32> {
    let word = |c: &[u8]| f32::from_le_bytes([c[0], c[1], c[2], c[3]]);
    bytes.chunks_exact(4).map(word).collect()
}

fn triples(bytes: &[u8]) -> Vec<[f32; 3]> {
    let word = |c: &[u8], o: usize| f32::from_le_bytes([c[o], c[o + 1], c[o + 2], c[o + 3]]);
    bytes
        .chunks_exact(12)
        .map(|c| [word(c, 0), word(c, 4), word(c, 8)])
        .collect()
}

/// One value per point: the array entry when present, else the default.
fn per_point<T: Copy>(array: Option<&[T]>, default: T, n: usize) -> Vec<T> {
    match array {
        Some(a) => (0..n)
            .map(|i| a.get(i).copied().unwrap_or(default))
            .collect(),
        None => vec![default; n],
    }
}

/// `(None, v)` when every value has the bits of the first one, `v`, else `(Some(values), v)`.
/// Comparing bits keeps -0.0 and 0.0 apart, so the round trip is exact.
fn compact<T: Copy, K: PartialEq>(
    values: &[T],
    fallback: T,
    bits: impl Fn(T) -> K,
) -> (Option<Vec<T>>, T) {
    let first = values.first().copied().unwrap_or(fallback);
    let uniform = values.iter().all(|&v| bits(v) == bits(first));
    (if uniform { None } else { Some(values.to_vec()) }, first)
}

impl HairFile {
    /// Point count, as written in the header.
    pub fn point_count(&self) -> usize {
        self.points.len()
    }

    /// The header's `arrays` bitfield.
    pub fn arrays(&self) -> u32 {
        let bit = |present: bool, b: u32| if present { b } else { 0 };
        HAS_POINTS
            | bit(self.segments.is_some(), HAS_SEGMENTS)
            | bit(self.thickness.is_some(), HAS_THICKNESS)
            | bit(self.transparency.is_some(), HAS_TRANSPARENCY)
            | bit(self.colors.is_some(), HAS_COLORS)
    }

    /// Decodes and validates a whole file; `path` only labels errors.
    pub fn parse(bytes: &[u8], path: &Path) -> Result<HairFile, HairError> {
        if bytes.len() < HEADER_SIZE {
            return Err(HairError::TooShort {
                path: path.into(),
                len: bytes.len(),
            });
        }
        let header = &bytes[..HEADER_SIZE];
        let word =
            |o: usize| u32::from_le_bytes([header[o], header[o + 1], header[o + 2], header[o + 3]]);
        let float = |o: usize| f32::from_bits(word(o));
        let found = [header[0], header[1], header[2], header[3]];
        if found != SIGNATURE {
            return Err(HairError::BadSignature {
                path: path.into(),
                found,
            });
        }
        let (hair_count, point_count, arrays, d_segments) = (word(4), word(8), word(12), word(16));
        if arrays & !KNOWN_ARRAYS != 0 {
            return Err(HairError::UnknownArrays {
                path: path.into(),
                bits: arrays & !KNOWN_ARRAYS,
            });
        }
        if arrays & HAS_POINTS == 0 {
            return Err(HairError::NoPoints { path: path.into() });
        }
        if hair_count == 0 {
            return Err(HairError::ZeroStrands { path: path.into() });
        }
        let info = &header[40..];
        let info = &info[..info.iter().position(|&b| b == 0).unwrap_or(INFO_SIZE)];
        let mut file = HairFile {
            hair_count,
            segments: None,
            points: Vec::new(),
            thickness: None,
            transparency: None,
            colors: None,
            d_segments,
            d_thickness: float(20),
            d_transparency: float(24),
            d_color: [float(28), float(32), float(36)],
            info: String::from_utf8_lossy(info).into_owned(),
        };
        file.check_defaults(path)?;

        let mut r = Reader {
            path,
            bytes,
            pos: HEADER_SIZE as u64,
        };
        let has = |bit: u32| arrays & bit != 0;
        let raw = r.take(has(HAS_SEGMENTS), "segments", hair_count.into(), 2, |s| {
            s as u32
        })?;
        let u16s = |raw: &[u8]| {
            raw.chunks_exact(2)
                .map(|c| u16::from_le_bytes([c[0], c[1]]))
                .collect()
        };
        file.segments = raw.map(u16s);
        let n = u64::from(point_count);
        let strands = layout(path, hair_count, n, file.segments.as_deref(), d_segments)?;
        let at = |p: u64| strands.locate(p).0;
        file.points = r
            .take(true, "points", n, 12, at)?
            .map(triples)
            .unwrap_or_default();
        file.thickness = r.take(has(HAS_THICKNESS), "thickness", n, 4, at)?.map(f32s);
        file.transparency = r
            .take(has(HAS_TRANSPARENCY), "transparency", n, 4, at)?
            .map(f32s);
        file.colors = r.take(has(HAS_COLORS), "colors", n, 12, at)?.map(triples);
        if r.pos < bytes.len() as u64 {
            let (count, end) = (bytes.len() as u64 - r.pos, r.pos);
            return Err(HairError::TrailingBytes {
                path: path.into(),
                count,
                end,
            });
        }
        file.check_values(path, &strands)?;
        Ok(file)
    }

    /// Checks every invariant that [`HairFile::parse`] enforces, on an in-memory file.
    pub fn validate(&self, path: &Path) -> Result<(), HairError> {
        if self.hair_count == 0 {
            return Err(HairError::ZeroStrands { path: path.into() });
        }
        self.check_defaults(path)?;
        let n = self.points.len() as u64;
        if n > u64::from(u32::MAX) {
            let (len, expected) = (n, u32::MAX.into());
            return Err(HairError::ArrayLength {
                path: path.into(),
                array: "points",
                len,
                expected,
            });
        }
        let strands = layout(
            path,
            self.hair_count,
            n,
            self.segments.as_deref(),
            self.d_segments,
        )?;
        for (array, len) in [
            ("thickness", self.thickness.as_ref().map(Vec::len)),
            ("transparency", self.transparency.as_ref().map(Vec::len)),
            ("colors", self.colors.as_ref().map(Vec::len)),
        ] {
            match len {
                Some(len) if len as u64 != n => {
                    let len = len as u64;
                    return Err(HairError::ArrayLength {
                        path: path.into(),
                        array,
                        len,
                        expected: n,
                    });
                }
                _ => {}
            }
        }
        self.check_values(path, &strands)
    }

    fn check_defaults(&self, path: &Path) -> Result<(), HairError> {
        let [r, g, b] = self.d_color;
        let fields = [
            ("d_thickness", self.d_thickness),
            ("d_transparency", self.d_transparency),
            ("d_color.r", r),
            ("d_color.g", g),
            ("d_color.b", b),
        ];
        for (field, value) in fields {
            let problem = if !value.is_finite() {
                "header defaults must be finite"
            } else if field == "d_thickness" && value < 0.0 {
                "thickness must be >= 0"
            } else {
                continue;
            };
            return Err(HairError::BadDefault {
                path: path.into(),
                field,
                value,
                problem,
            });
        }
        Ok(())
    }

    /// Finite values everywhere, non-negative thickness. Array lengths must already be right.
    fn check_values(&self, path: &Path, strands: &Strands) -> Result<(), HairError> {
        let non_finite = |array: &'static str, index: usize, value: f32| {
            let (strand, point) = strands.locate(index as u64);
            let index = index as u64;
            HairError::NonFinite {
                path: path.into(),
                array,
                strand,
                point,
                index,
                value,
            }
        };
        let check3 = |array: &'static str, values: &[[f32; 3]]| {
            let mut all = values
                .iter()
                .enumerate()
                .flat_map(|(i, p)| p.iter().map(move |&v| (i, v)));
            match all.find(|(_, v)| !v.is_finite()) {
                Some((i, v)) => Err(non_finite(array, i, v)),
                None => Ok(()),
            }
        };
        let check1 = |array: &'static str, values: &[f32]| match values
            .iter()
            .position(|v| !v.is_finite())
        {
            Some(i) => Err(non_finite(array, i, values[i])),
            None => Ok(()),
        };
        check3("points", &self.points)?;
        if let Some(t) = &self.thickness {
            check1("thickness", t)?;
            if let Some(i) = t.iter().position(|&v| v < 0.0) {
                let (strand, point) = strands.locate(i as u64);
                let (index, value) = (i as u64, t[i]);
                return Err(HairError::NegativeThickness {
                    path: path.into(),
                    strand,
                    point,
                    index,
                    value,
                });
            }
        }
        if let Some(t) = &self.transparency {
            check1("transparency", t)?;
        }
        if let Some(c) = &self.colors {
            check3("colors", c)?;
        }
        Ok(())
    }

    /// Serializes the file as is (see [`HairFile::validate`] for what makes it well formed).
    pub fn to_bytes(&self) -> Vec<u8> {
        let n = self.points.len();
        let per_point = 12
            + 4 * (self.thickness.is_some() as usize + self.transparency.is_some() as usize)
            + 12 * self.colors.is_some() as usize;
        let seg_bytes = self.segments.as_ref().map_or(0, |s| 2 * s.len());
        let mut out = Vec::with_capacity(HEADER_SIZE + seg_bytes + n * per_point);
        out.extend_from_slice(&SIGNATURE);
        let point_count = u32::try_from(n).unwrap_or(u32::MAX);
        for w in [self.hair_count, point_count, self.arrays(), self.d_segments] {
            out.extend_from_slice(&w.to_le_bytes());
        }
        let [r, g, b] = self.d_color;
        for f in [self.d_thickness, self.d_transparency, r, g, b] {
            out.extend_from_slice(&f.to_le_bytes());
        }
        // At most INFO_SIZE - 1 bytes, cut at a char boundary, so a NUL always ends the text.
        let text = self.info.split('\0').next().unwrap_or("");
        let mut cut = text.len().min(INFO_SIZE - 1);
        while !text.is_char_boundary(cut) {
            cut -= 1;
        }
        out.extend_from_slice(&text.as_bytes()[..cut]);
        out.resize(HEADER_SIZE, 0);

        for s in self.segments.iter().flatten() {
            out.extend_from_slice(&s.to_le_bytes());
        }
        let none: &[f32] = &[];
        let thickness = self.thickness.as_deref().unwrap_or(none);
        let transparency = self.transparency.as_deref().unwrap_or(none);
        let colors = self.colors.as_deref().map_or(none, <[_]>::as_flattened);
        for arrays in [self.points.as_flattened(), thickness, transparency, colors] {
            for f in arrays {
                out.extend_from_slice(&f.to_le_bytes());
            }
        }
        out
    }

    /// The resolved groom: strand offsets from the segment counts, defaults filled in per point.
    pub fn to_groom(&self) -> Groom {
        let n = self.points.len();
        let n32 = u32::try_from(n).unwrap_or(u32::MAX);
        let mut strand_offsets = vec![0u32];
        let listed = self.segments.iter().flatten().map(|&s| u32::from(s));
        let uniform_count = if self.segments.is_none() {
            self.hair_count as usize
        } else {
            0
        };
        let uniform = std::iter::repeat(self.d_segments).take(uniform_count);
        let mut end = 0u32;
        for segments in listed.chain(uniform) {
            // Stopping at the last point keeps a hand-built file with absurd counts from
            // allocating without bound.
            if end >= n32 {
                break;
            }
            end = end.saturating_add(segments).saturating_add(1).min(n32);
            strand_offsets.push(end);
        }
        Groom {
            points: self.points.iter().map(|&p| Vec3::from_array(p)).collect(),
            strand_offsets,
            thickness: per_point(self.thickness.as_deref(), self.d_thickness, n),
            transparency: per_point(self.transparency.as_deref(), self.d_transparency, n),
            colors: per_point(self.colors.as_deref(), self.d_color, n)
                .into_iter()
                .map(Vec3::from_array)
                .collect(),
        }
    }

    /// The most compact file for `groom`: arrays whose values are all equal are stored as header
    /// defaults, and the segments array is omitted when all strands have the same length.
    /// Defaults of arrays that are present hold the array's first value (readers ignore them).
    pub fn from_groom(groom: &Groom, info: &str) -> Result<HairFile, HairError> {
        Self::from_groom_at(groom, info, Path::new(MEMORY_PATH))
    }

    fn from_groom_at(groom: &Groom, info: &str, path: &Path) -> Result<HairFile, HairError> {
        let invalid = |reason: String| HairError::InvalidGroom {
            path: path.into(),
            reason,
        };
        groom.validate().map_err(invalid)?;
        if groom.strand_count() == 0 {
            return Err(HairError::ZeroStrands { path: path.into() });
        }
        let hair_count = u32::try_from(groom.strand_count())
            .map_err(|_| invalid("more than 2^32 - 1 strands".into()))?;
        let counts: Vec<usize> = (0..groom.strand_count())
            .map(|i| groom.segments(i))
            .collect();
        // validate() guarantees >= 1 strand, each of >= 1 segment, and <= u32::MAX points.
        let first = counts.first().copied().unwrap_or(1);
        let d_segments = u32::try_from(first).unwrap_or(u32::MAX);
        // Uniform strands need no segments array, so they may even exceed 65535 segments.
        let segments = if counts.iter().all(|&c| c == first) {
            None
        } else {
            let stored = counts.iter().enumerate().map(|(i, &segments)| {
                u16::try_from(segments).map_err(|_| HairError::TooManySegments {
                    path: path.into(),
                    strand: i as u32,
                    segments,
                })
            });
            Some(stored.collect::<Result<Vec<u16>, _>>()?)
        };
        let (thickness, d_thickness) = compact(&groom.thickness, 1.0, f32::to_bits);
        let (transparency, d_transparency) = compact(&groom.transparency, 0.0, f32::to_bits);
        let colors: Vec<[f32; 3]> = groom.colors.iter().map(|c| c.to_array()).collect();
        let (colors, d_color) = compact(&colors, [1.0; 3], |c| c.map(f32::to_bits));
        let file = HairFile {
            hair_count,
            segments,
            points: groom.points.iter().map(|p| p.to_array()).collect(),
            thickness,
            transparency,
            colors,
            d_segments,
            d_thickness,
            d_transparency,
            d_color,
            info: info.to_owned(),
        };
        file.validate(path)?;
        Ok(file)
    }
}

/// Reads and validates a `.hair` file and resolves it into a [`Groom`].
pub fn read_hair_file(path: &Path) -> Result<Groom, HairError> {
    Ok(read_hair_file_raw(path)?.to_groom())
}

/// Reads and validates a `.hair` file, keeping its stored representation.
pub fn read_hair_file_raw(path: &Path) -> Result<HairFile, HairError> {
    let bytes = crate::geometry::input::read(path).map_err(|error| HairError::Io {
        path: path.into(),
        op: "read",
        error,
    })?;
    HairFile::parse(&bytes, path)
}

/// Writes `groom` in its most compact `.hair` form (see [`HairFile::from_groom`]).
pub fn write_hair_file(path: &Path, groom: &Groom, info: &str) -> Result<(), HairError> {
    let bytes = HairFile::from_groom_at(groom, info, path)?.to_bytes();
    std::fs::write(path, bytes).map_err(|error| HairError::Io {
        path: path.into(),
        op: "write",
        error,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locate_maps_file_points_to_strand_and_point() {
        let listed = Strands::Listed(vec![0, 2, 6, 9]);
        let got: Vec<_> = [0, 1, 2, 5, 6, 8].map(|i| listed.locate(i)).to_vec();
        assert_eq!(got, [(0, 0), (0, 1), (1, 0), (1, 3), (2, 0), (2, 2)]);
        let uniform = Strands::Uniform(4);
        assert_eq!(uniform.locate(7), (1, 3));
        assert_eq!(uniform.locate(u64::from(u32::MAX)), (1_073_741_823, 3));
    }

    #[test]
    fn layout_checks_counts_without_point_data() {
        let p = Path::new("t.hair");
        assert!(
            matches!(layout(p, 3, 9, Some(&[1, 3, 2]), 0), Ok(Strands::Listed(o)) if o == [0, 2, 6, 9])
        );
        assert!(matches!(layout(p, 2, 8, None, 3), Ok(Strands::Uniform(4))));
        let e = layout(p, 3, 9, Some(&[1, 3]), 0).err();
        assert!(matches!(
            e,
            Some(HairError::ArrayLength {
                len: 2,
                expected: 3,
                ..
            })
        ));
        let e = layout(p, u32::MAX, u64::from(u32::MAX), None, u32::MAX).err();
        assert!(matches!(
            e,
            Some(HairError::CountMismatch {
                implied: 18_446_744_069_414_584_320,
                ..
            })
        ));
    }

    #[test]
    fn compact_compares_bits() {
        assert_eq!(compact(&[0.5f32, 0.5], 1.0, f32::to_bits), (None, 0.5));
        assert_eq!(
            compact(&[0.0f32, -0.0], 1.0, f32::to_bits).0,
            Some(vec![0.0, -0.0])
        );
        assert_eq!(compact::<f32, u32>(&[], 1.0, f32::to_bits), (None, 1.0));
    }
}
