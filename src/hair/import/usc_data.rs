//! USC-HairSalon / Hair Photobooth `.data` strands (Hu et al.), little endian:
//!
//! ```text
//! i32 strand_count
//! strand_count times: i32 vertex_count, then vertex_count x (f32 x, f32 y, f32 z)
//! ```
//!
//! The data set marks scalp samples without hair as strands of one vertex (or none). A [`Groom`]
//! cannot hold strands that have no segment, so such strands are *skipped*: the imported groom
//! has fewer strands than the file says, and strand indices in errors are those of the file.
//! A file whose strands are all skipped is an error (nothing to draw). The strands must end
//! exactly at the end of the file. Only positions are stored.

use std::path::Path;

use glam::Vec3;

use super::{Groom, ImportError, Imported};

fn error(path: &Path, strand: Option<u64>, problem: String) -> ImportError {
    ImportError::UscData {
        path: path.into(),
        strand,
        problem,
    }
}

fn int(bytes: &[u8], at: u64) -> Option<i32> {
    let at = usize::try_from(at).ok()?;
    let b = bytes.get(at..at.checked_add(4)?)?;
    Some(i32::from_le_bytes([b[0], b[1], b[2], b[3]]))
}

/// Result of walking the strand headers without reading (or allocating for) any point.
struct Walk {
    strands: u64,
    /// Points of the strands that are kept (>= 2 vertices).
    kept_points: u64,
    kept_strands: u64,
}

/// Walks the strand headers; all arithmetic is on u64 values bounded by the file length.
fn walk(bytes: &[u8]) -> Result<Walk, (Option<u64>, String)> {
    let len = bytes.len() as u64;
    let Some(count) = int(bytes, 0) else {
        return Err((
            None,
            format!("file is {len} bytes, too short for the strand count"),
        ));
    };
    if count <= 0 {
        return Err((
            None,
            format!("strand count is {count}; expected at least 1"),
        ));
    }
    let strands = count as u64;
    // Every strand needs at least its 4-byte vertex count.
    let room = (len - 4) / 4;
    if strands > room {
        return Err((
            None,
            format!("strand count {strands} cannot fit in {len} bytes (at most {room} strands)"),
        ));
    }
    let (mut pos, mut kept_points, mut kept_strands) = (4u64, 0u64, 0u64);
    for s in 0..strands {
        let Some(n) = int(bytes, pos) else {
            return Err((Some(s), format!("truncated at byte {pos}: no vertex count")));
        };
        if n < 0 {
            return Err((Some(s), format!("vertex count is {n}")));
        }
        pos += 4;
        let need = n as u64 * 12;
        if need > len - pos {
            let have = len - pos;
            return Err((
                Some(s),
                format!(
                    "truncated at byte {pos}: {n} vertices need {need} bytes, the file has {have}"
                ),
            ));
        }
        pos += need;
        if n >= 2 {
            kept_points += n as u64;
            kept_strands += 1;
        }
    }
    if pos != len {
        return Err((
            None,
            format!(
                "{} unexpected trailing bytes after the last strand, which ends at byte {pos}",
                len - pos
            ),
        ));
    }
    Ok(Walk {
        strands,
        kept_points,
        kept_strands,
    })
}

/// True when the strand walk ends exactly at the end of `bytes` and keeps at least one strand.
pub(super) fn sniff(bytes: &[u8]) -> bool {
    walk(bytes).is_ok_and(|w| w.kept_strands > 0)
}

pub(super) fn parse(bytes: &[u8], path: &Path) -> Result<Imported, ImportError> {
    let w = walk(bytes).map_err(|(s, p)| error(path, s, p))?;
    if w.kept_strands == 0 {
        let problem = format!(
            "all {} strands have fewer than 2 vertices: nothing to draw",
            w.strands
        );
        return Err(error(path, None, problem));
    }
    if w.kept_points > u64::from(u32::MAX) {
        let problem = format!("{} points exceed 2^32 - 1", w.kept_points);
        return Err(error(path, None, problem));
    }
    // Bounded by the file length (walk checked every strand against it).
    let mut points = Vec::with_capacity(w.kept_points as usize);
    let mut offsets = Vec::with_capacity(w.kept_strands as usize + 1);
    offsets.push(0u32);
    let mut pos = 4usize;
    for s in 0..w.strands {
        let n = int(bytes, pos as u64).unwrap_or(0) as usize;
        pos += 4;
        let data = &bytes[pos..pos + 12 * n];
        pos += 12 * n;
        if n < 2 {
            continue;
        }
        for (j, v) in data.chunks_exact(12).enumerate() {
            let f = |o: usize| f32::from_le_bytes([v[o], v[o + 1], v[o + 2], v[o + 3]]);
            let p = Vec3::new(f(0), f(4), f(8));
            if !p.is_finite() {
                let problem = format!("point {j}: non-finite position {p}");
                return Err(error(path, Some(s), problem));
            }
            points.push(p);
        }
        // <= kept_points, checked above.
        offsets.push(points.len() as u32);
    }
    let skipped = w.strands - w.kept_strands;
    if skipped > 0 {
        log::info!(
            "{}: skipped {skipped} of {} strands with fewer than 2 vertices",
            path.display(),
            w.strands
        );
    }
    Ok(Imported::positions(points, offsets))
}

pub(super) fn encode(groom: &Groom, path: &Path) -> Result<Vec<u8>, ImportError> {
    let too_large = |what: &str| ImportError::Unencodable {
        path: path.into(),
        format: super::GroomFormat::UscData,
        reason: format!("{what} is more than 2^31 - 1"),
    };
    let count = i32::try_from(groom.strand_count()).map_err(|_| too_large("strand count"))?;
    let mut out = Vec::with_capacity(4 + 4 * groom.strand_count() + 12 * groom.points.len());
    out.extend_from_slice(&count.to_le_bytes());
    for i in 0..groom.strand_count() {
        let strand = groom.strand(i);
        let n = i32::try_from(strand.len())
            .map_err(|_| too_large(&format!("the vertex count of strand {i}")))?;
        out.extend_from_slice(&n.to_le_bytes());
        for c in strand.iter().flat_map(|p| p.to_array()) {
            out.extend_from_slice(&c.to_le_bytes());
        }
    }
    Ok(out)
}
