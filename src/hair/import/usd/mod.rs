//! USD layers with `BasisCurves` prims, in all three containers: text `.usda`, binary
//! `.usdc` and `.usdz` packages, decoded by the `openusd` crate (pure Rust, MIT).
//!
//! Read from each defined `BasisCurves` prim (see `layer` for which prims count):
//! `curveVertexCounts`, `points`, `widths` (or `primvars:widths`; diameters, as the `.hair`
//! thickness), `primvars:displayColor`, `primvars:displayOpacity` (transparency = 1 -
//! opacity), each primvar with its `interpolation` metadata (`constant`, `uniform`, `varying`,
//! `vertex`; without it the count decides) and optional `:indices`; `type`, `basis` and `wrap`
//! with USD's fallbacks (`cubic`, `bezier`, `nonperiodic`). Cubic curves become polylines on the
//! curve (see `basis`). The prims' `xformOp`s are applied, then the layer's `metersPerUnit`
//! (points end up in centimetres, the default scene's unit) and `upAxis` (z-up becomes y-up).
//!
//! Files: `guard` (a pre-pass protecting the crate's text parser), `lex` (its tokenizer),
//! `sandbox` (binary layers decoded in a bounded child process), `quiet` (the crate's panics
//! caught without their message), `layer` (the prims of a decoded layer), `prim` (one prim to
//! polylines), `basis`, `write`.
//!
//! Not followed: references, payloads, sublayers and variant sets (only the root layer's own
//! opinions are read; a `.usdz` is read through its first layer), and time samples (a prim
//! whose `points` exist only as `timeSamples` is an error).

use std::io::{Cursor, Read};
use std::path::Path;

use openusd::sdf::{self, AbstractData};

mod basis;
mod guard;
mod layer;
mod lex;
mod prim;
mod quiet;
mod sandbox;
mod write;

pub use sandbox::UsdSandbox;

pub(super) use write::{encode_usda, encode_usdz, NO_USDC};

use super::{ImportError, Imported};

/// The three USD containers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Container {
    Usda,
    Usdc,
    Usdz,
}

impl Container {
    fn label(self) -> &'static str {
        match self {
            Container::Usda => "USD .usda",
            Container::Usdc => "USD .usdc",
            Container::Usdz => "USD .usdz",
        }
    }
}

fn usda_header(bytes: &[u8]) -> bool {
    bytes
        .strip_prefix(b"\xEF\xBB\xBF")
        .unwrap_or(bytes)
        .starts_with(b"#usda")
}

/// The container `bytes` are by content: the `#usda` header, the `PXR-USDC` magic, or a zip
/// archive whose first entry is a USD layer (the USDZ rule).
pub(super) fn sniff(bytes: &[u8]) -> Option<Container> {
    if usda_header(bytes) {
        return Some(Container::Usda);
    }
    if bytes.starts_with(openusd::usdc::MAGIC) {
        return Some(Container::Usdc);
    }
    // Zip local file header: signature, then the name length at 26 and the name at 30.
    if bytes.starts_with(b"PK\x03\x04") && bytes.len() >= 30 {
        let n = usize::from(u16::from_le_bytes([bytes[26], bytes[27]]));
        let name = bytes.get(30..30 + n)?;
        let name = String::from_utf8_lossy(name).to_ascii_lowercase();
        if [".usda", ".usdc", ".usd"].iter().any(|e| name.ends_with(e)) {
            return Some(Container::Usdz);
        }
    }
    None
}

fn error(path: &Path, container: Container, line: Option<usize>, problem: String) -> ImportError {
    // Messages from the crate may span lines (anyhow chains, source excerpts); ours are one.
    let problem = problem.split_whitespace().collect::<Vec<_>>().join(" ");
    ImportError::Usd {
        path: path.into(),
        format: container.label(),
        line,
        problem,
    }
}

/// Decodes `bytes`, a `container` file (`path` only labels errors): binary layers through the
/// installed [`UsdSandbox`] when there is one.
pub(super) fn parse(
    bytes: &[u8],
    path: &Path,
    container: Container,
) -> Result<Imported, ImportError> {
    match UsdSandbox::installed() {
        Some(sandbox) if container != Container::Usda => sandbox.decode(bytes, path, container),
        _ => parse_in_process(bytes, path, container),
    }
}

/// [`parse`] in this process: the crate's panics are caught and silenced, its aborts are not.
fn parse_in_process(
    bytes: &[u8],
    path: &Path,
    container: Container,
) -> Result<Imported, ImportError> {
    let (data, container) = match container {
        Container::Usdz => (usdz_root(bytes, path)?, Container::Usdz),
        c => (layer_data(bytes, path, c)?, c),
    };
    let fail = |problem: String| error(path, container, None, problem);
    // The binary reader decodes values lazily, inside the walk; openusd 0.6 still has panicking
    // paths for malformed crate files (`todo!` for old versions, unchecked indices), which
    // must become this file's error rather than take the command down.
    let walked = quiet::catch(std::panic::AssertUnwindSafe(|| {
        let walker = layer::Walker::new(data.as_ref())?;
        let mut out = Imported::default();
        walker.walk(&mut out)?;
        out.declared_up = walker.units.declared_up;
        Ok::<_, String>(out)
    }));
    let out = walked
        .map_err(|_| fail("the USD reader (openusd) failed on malformed data".into()))?
        .map_err(fail)?;
    if out.points.is_empty() {
        return Err(fail(
            "no `def BasisCurves` prim with curves in the file".into(),
        ));
    }
    Ok(out)
}

/// One layer, text or binary, decoded by the crate.
fn layer_data(
    bytes: &[u8],
    path: &Path,
    container: Container,
) -> Result<Box<dyn AbstractData>, ImportError> {
    let fail = |line, problem| error(path, container, line, problem);
    if container == Container::Usdc {
        // `true`: the crate validates its tables before anything indexes them.
        let open =
            quiet::catch(|| openusd::usdc::CrateData::open(Cursor::new(bytes.to_vec()), true));
        let data = open
            .map_err(|_| {
                fail(
                    None,
                    "the USD reader (openusd) failed on malformed data".into(),
                )
            })?
            .map_err(|e| fail(None, format!("{e:#}")))?;
        return Ok(Box::new(data));
    }
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let line = 1 + bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        fail(Some(line), "the file is not UTF-8 text".into())
    })?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if !usda_header(text.as_bytes()) {
        return Err(fail(Some(1), "missing the `#usda 1.0` header".into()));
    }
    guard::check(text).map_err(|(line, problem)| fail(Some(line), problem))?;
    let mut parser = openusd::usda::parser::Parser::new(text);
    let specs = parser.parse().map_err(|e| {
        let at = parser.last_error_highlight();
        let line = at.as_ref().map(|h| h.line);
        let near = at
            .map(|h| {
                let rest: String = h
                    .line_text
                    .chars()
                    .skip(h.column.saturating_sub(1))
                    .collect();
                format!(
                    " (at `{}`)",
                    rest.trim().chars().take(24).collect::<String>()
                )
            })
            .unwrap_or_default();
        fail(line, format!("cannot parse: {e:#}{near}"))
    })?;
    Ok(Box::new(sdf::Data::from_specs(specs)))
}

/// The first layer of a `.usdz` package, which the USDZ spec makes its root layer.
fn usdz_root(bytes: &[u8], path: &Path) -> Result<Box<dyn AbstractData>, ImportError> {
    let fail = |problem: String| error(path, Container::Usdz, None, problem);
    let mut zip = zip::ZipArchive::new(Cursor::new(bytes)).map_err(|e| fail(format!("{e}")))?;
    let mut entry = zip.by_index(0).map_err(|e| fail(format!("{e}")))?;
    let name = entry.name().to_owned();
    // USDZ stores entries uncompressed, so an entry is never larger than the package: a
    // compressed one could inflate without bound.
    if entry.compression() != zip::CompressionMethod::Stored {
        return Err(fail(format!(
            "{name} is compressed; USDZ entries are stored"
        )));
    }
    let mut layer = Vec::new();
    let limit = bytes.len() as u64;
    entry
        .by_ref()
        .take(limit)
        .read_to_end(&mut layer)
        .map_err(|e| fail(format!("{name}: {e}")))?;
    let container = match sniff(&layer) {
        Some(Container::Usdc) => Container::Usdc,
        Some(Container::Usda) => Container::Usda,
        _ => return Err(fail(format!("{name}, the first entry, is not a USD layer"))),
    };
    // Errors inside keep the package's path and say which entry.
    layer_data(&layer, path, container).map_err(|e| match e {
        ImportError::Usd {
            path,
            line,
            problem,
            ..
        } => ImportError::Usd {
            path,
            format: Container::Usdz.label(),
            line,
            problem: format!("{name}: {problem}"),
        },
        other => other,
    })
}
