//! AMD TressFX `.tfx` guide hair, in the TressFX 3 and TressFX 4 layouts. Little endian.
//!
//! Both layouts start with the same three fields, and every strand has the same vertex count:
//!
//! | bytes | field |
//! |---|---|
//! | 0..4 | `version` f32: 3.0 in TressFX 3 files, 4.0 in TressFX 4 files |
//! | 4..8 | `numHairStrands` u32 |
//! | 8..12 | `numVerticesPerStrand` u32 |
//!
//! TressFX 4 (`TressFXTFXFileHeader`, 160 bytes): `offsetVertexPosition` u32 at 12, then
//! `offsetStrandUV`, `offsetVertexUV`, `offsetStrandThickness`, `offsetVertexColor` (16..32, 0 when
//! absent) and `reserved[32]`. Positions are float4 per vertex: xyz and w = inverse mass (0 for the
//! pinned root vertices), which is not read.
//!
//! TressFX 3: `offsetVertexPosition` u32 at byte 144 and positions as float3. Bytes 12..144 hold
//! flags we do not need (AMD's files have all zeros except a 1 at byte 16 of `back.tfx`) and
//! 148..164 further offsets, 0 in every AMD file; AMD's files put the positions at byte 296.
//!
//! Only positions are read (AMD's sample files carry nothing else we could use: strand UVs only).
//! Bytes after the positions are allowed, since the other arrays may follow them. A strand is the
//! TressFX guide strand; follow hairs are generated at run time by TressFX and are not in the file.

use std::path::Path;

use glam::Vec3;

use super::{uniform_offsets, GroomFormat, ImportError, Imported};

const V3_OFFSET_FIELD: usize = 144;
const V4_OFFSET_FIELD: usize = 12;
/// Header size of the files [`encode`] writes, as AMD's tools write them.
const V3_HEADER: usize = 296;
const V4_HEADER: usize = 160;

/// The header fields that locate the positions.
struct Header {
    format: GroomFormat,
    strands: u32,
    per_strand: u32,
    /// Byte offset of the first position.
    offset: u64,
    /// Bytes per vertex: 12 (float3) or 16 (float4).
    stride: u64,
}

fn word(bytes: &[u8], at: usize) -> Option<u32> {
    let b = bytes.get(at..at + 4)?;
    Some(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
}

fn error(path: &Path, strand: Option<u64>, problem: String) -> ImportError {
    ImportError::Tfx {
        path: path.into(),
        strand,
        problem,
    }
}

/// The layout the version field names: [3, 4) is TressFX 3, [4, 5) TressFX 4.
fn layout_from_version(bytes: &[u8]) -> Result<GroomFormat, String> {
    let Some(bits) = word(bytes, 0) else {
        let len = bytes.len();
        return Err(format!(
            "file is {len} bytes, too short for the version field"
        ));
    };
    let version = f32::from_bits(bits);
    if (3.0..4.0).contains(&version) {
        Ok(GroomFormat::Tfx3)
    } else if (4.0..5.0).contains(&version) {
        Ok(GroomFormat::Tfx4)
    } else {
        Err(format!(
            "version field is {version} (bits {bits:#010x}); expected 3.x or 4.x"
        ))
    }
}

/// Layout by version field alone, for files detected by extension.
pub(super) fn layout_of(path: &Path, bytes: &[u8]) -> Result<GroomFormat, ImportError> {
    layout_from_version(bytes).map_err(|p| error(path, None, p))
}

/// Checks the header of a file read as `format` against the file length; reads no positions.
fn header(bytes: &[u8], format: GroomFormat) -> Result<Header, String> {
    let (field, stride) = match format {
        GroomFormat::Tfx3 => (V3_OFFSET_FIELD, 12),
        _ => (V4_OFFSET_FIELD, 16),
    };
    let fields_end = field + 4;
    let len = bytes.len() as u64;
    let (Some(strands), Some(per_strand), Some(offset)) =
        (word(bytes, 4), word(bytes, 8), word(bytes, field))
    else {
        return Err(format!(
            "file is {len} bytes, too short for the {format} header (offsetVertexPosition is at byte {field})"
        ));
    };
    if strands == 0 {
        return Err("numHairStrands is 0: the file holds no strands".into());
    }
    if per_strand < 2 {
        return Err(format!(
            "numVerticesPerStrand is {per_strand}; every strand needs at least 2 vertices"
        ));
    }
    let offset = u64::from(offset);
    if offset < fields_end as u64 {
        return Err(format!(
            "offsetVertexPosition {offset} points into the header (which is at least {fields_end} bytes)"
        ));
    }
    if format == GroomFormat::Tfx4 {
        // The other arrays are not read, but an offset beyond the end means a corrupt file.
        let names = ["StrandUV", "VertexUV", "StrandThickness", "VertexColor"];
        for (i, name) in names.iter().enumerate() {
            let at = word(bytes, 16 + 4 * i).unwrap_or(0);
            if u64::from(at) > len {
                return Err(format!(
                    "offset{name} {at} lies beyond the end of the file ({len} bytes)"
                ));
            }
        }
    }
    // u32 * u32 fits a u64; times 16 may not.
    let vertices = u64::from(strands) * u64::from(per_strand);
    let available = len.saturating_sub(offset);
    let needed = vertices.checked_mul(stride);
    if needed.map_or(true, |n| n > available) {
        let per = u64::from(per_strand) * stride;
        let needed = needed.map_or("more than 2^64".into(), |n| n.to_string());
        return Err(format!(
            "positions at byte {offset} need {strands} strands x {per_strand} vertices x {stride} \
             bytes = {needed} bytes, the file has {available} (strand {} onward missing)",
            available / per
        ));
    }
    Ok(Header {
        format,
        strands,
        per_strand,
        offset,
        stride,
    })
}

/// `Some(layout)` when `bytes` have a TressFX version and a header consistent with the length.
pub(super) fn sniff(bytes: &[u8]) -> Option<GroomFormat> {
    let format = layout_from_version(bytes).ok()?;
    header(bytes, format).ok().map(|h| h.format)
}

pub(super) fn parse(
    bytes: &[u8],
    path: &Path,
    format: GroomFormat,
) -> Result<Imported, ImportError> {
    let h = header(bytes, format).map_err(|p| error(path, None, p))?;
    let per = u64::from(h.per_strand);
    let offsets = uniform_offsets(h.strands.into(), per).ok_or_else(|| {
        error(
            path,
            None,
            format!("{} x {} vertices exceed 2^32 - 1", h.strands, h.per_strand),
        )
    })?;
    // header() checked offset + vertices * stride <= len, so these fit a usize.
    let n = (u64::from(h.strands) * per) as usize;
    let start = h.offset as usize;
    let stride = h.stride as usize;
    let data = &bytes[start..start + n * stride];
    let mut points = Vec::with_capacity(n);
    for (i, v) in data.chunks_exact(stride).enumerate() {
        let f = |o: usize| f32::from_le_bytes([v[o], v[o + 1], v[o + 2], v[o + 3]]);
        let p = Vec3::new(f(0), f(4), f(8));
        if !p.is_finite() {
            let (strand, point) = (i as u64 / per, i as u64 % per);
            let problem = format!("point {point}: non-finite position {p}");
            return Err(error(path, Some(strand), problem));
        }
        points.push(p);
    }
    Ok(Imported::positions(points, offsets))
}

/// A `.tfx` file in `format`'s layout, as AMD's tools write it (header of 296 or 160 bytes,
/// positions right after it; TressFX 4 w is 0 for the two root vertices and 1 for the others).
pub(super) fn encode(
    groom: &super::Groom,
    format: GroomFormat,
    path: &Path,
) -> Result<Vec<u8>, ImportError> {
    let unencodable = |reason: String| ImportError::Unencodable {
        path: path.into(),
        format,
        reason,
    };
    let strands = groom.strand_count();
    let per = if strands > 0 {
        groom.segments(0) + 1
    } else {
        0
    };
    if let Some(i) = (0..strands).find(|&i| groom.segments(i) + 1 != per) {
        return Err(unencodable(format!(
            "TressFX needs the same point count in every strand; strand 0 has {per}, strand {i} has {}",
            groom.segments(i) + 1
        )));
    }
    let too_many = |_| unencodable("more than 2^32 - 1 strands".into());
    let strands32 = u32::try_from(strands).map_err(too_many)?;
    let (version, field, header, w) = match format {
        GroomFormat::Tfx3 => (3.0f32, V3_OFFSET_FIELD, V3_HEADER, false),
        _ => (4.0f32, V4_OFFSET_FIELD, V4_HEADER, true),
    };
    let mut out = vec![0u8; header];
    out[0..4].copy_from_slice(&version.to_le_bytes());
    out[4..8].copy_from_slice(&strands32.to_le_bytes());
    // `per` <= points <= u32::MAX (Groom invariant).
    out[8..12].copy_from_slice(&(per as u32).to_le_bytes());
    out[field..field + 4].copy_from_slice(&(header as u32).to_le_bytes());
    out.reserve(groom.points.len() * if w { 16 } else { 12 });
    for (i, p) in groom.points.iter().enumerate() {
        for c in p.to_array() {
            out.extend_from_slice(&c.to_le_bytes());
        }
        if w {
            let inverse_mass: f32 = if i % per < 2 { 0.0 } else { 1.0 };
            out.extend_from_slice(&inverse_mass.to_le_bytes());
        }
    }
    Ok(out)
}
