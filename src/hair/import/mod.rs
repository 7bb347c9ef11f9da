//! Groom import from formats other than `.hair`, and writers for them.
//!
//! | format | module | what is read |
//! |---|---|---|
//! | Yuksel `.hair` | [`crate::hair::format`] | everything |
//! | TressFX 3 / 4 `.tfx` | `tfx` | guide strand positions |
//! | USC-HairSalon `.data` | `usc_data` | strand positions; strands of < 2 vertices are skipped |
//! | USD `.usda`, `.usdc`, `.usdz` | `usd` (the `openusd` crate) | `BasisCurves`: points, widths, displayColor, displayOpacity; xformOps, metersPerUnit, upAxis applied |
//!
//! Every reader is strict in the way [`crate::hair::format`] is: counts are checked against the
//! bytes that are really there before anything is allocated (no header can make us allocate more
//! than the file could hold), every float must be finite, arithmetic on file values is checked,
//! and errors name the file, what is wrong and the strand (for USD, the prim, or the line of a
//! `.usda` syntax error).
//!
//! Attributes a file does not carry get the defaults of the generated groom
//! ([`DEFAULT_THICKNESS`], [`DEFAULT_COLOR`], opaque). [`ImportOptions`] (scale, up axis) apply
//! after reading; the default thickness is given in the *output* units, so it is not scaled.

mod tfx;
mod usc_data;
mod usd;

pub use usd::UsdSandbox;

use std::fmt;
use std::path::{Path, PathBuf};

use glam::Vec3;

use super::format::{HairError, HairFile};
use super::groom::Groom;

/// Fiber diameter given to points of files without thickness, output (scene) units: the root
/// thickness of the generated default groom (cm).
pub const DEFAULT_THICKNESS: f32 = 0.025;
/// Linear RGB given to points of files without colors: the generated default groom's brown.
pub const DEFAULT_COLOR: Vec3 = Vec3::new(0.26, 0.14, 0.07);

/// The groom file formats `read_groom` understands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum GroomFormat {
    /// Cem Yuksel's `.hair`.
    Hair,
    /// AMD TressFX 3 `.tfx`: float3 positions at the offset stored at header byte 144.
    Tfx3,
    /// AMD TressFX 4 `.tfx`: float4 positions at the offset stored at header byte 12.
    Tfx4,
    /// USC-HairSalon / Hair Photobooth `.data`.
    UscData,
    /// USD text layer with `BasisCurves` prims.
    Usda,
    /// USD binary ("crate") layer.
    Usdc,
    /// USD package: a zip whose first entry is the root layer.
    Usdz,
}

impl GroomFormat {
    /// Whether the format's strands are guide strands by convention (TressFX's `.tfx`: TressFX
    /// generates follow hairs around them).
    pub fn holds_guides(self) -> bool {
        matches!(self, GroomFormat::Tfx3 | GroomFormat::Tfx4)
    }

    /// Every format, in declaration order.
    pub const ALL: [GroomFormat; 7] = [
        GroomFormat::Hair,
        GroomFormat::Tfx3,
        GroomFormat::Tfx4,
        GroomFormat::UscData,
        GroomFormat::Usda,
        GroomFormat::Usdc,
        GroomFormat::Usdz,
    ];

    /// The usual file extension, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            GroomFormat::Hair => "hair",
            GroomFormat::Tfx3 | GroomFormat::Tfx4 => "tfx",
            GroomFormat::UscData => "data",
            GroomFormat::Usda => "usda",
            GroomFormat::Usdc => "usdc",
            GroomFormat::Usdz => "usdz",
        }
    }

    /// The format `vkhair convert` writes to a file named `path`, from its extension: `.hair`
    /// or USD (`.usd` is written as text, which USD reads by content; `.usdc` is refused by
    /// [`encode`]).
    pub fn for_output(path: &Path) -> Option<GroomFormat> {
        Some(match extension(path).as_str() {
            "hair" => GroomFormat::Hair,
            "usda" | "usd" => GroomFormat::Usda,
            "usdc" => GroomFormat::Usdc,
            "usdz" => GroomFormat::Usdz,
            _ => return None,
        })
    }
}

impl fmt::Display for GroomFormat {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(match self {
            GroomFormat::Hair => "Yuksel .hair",
            GroomFormat::Tfx3 => "TressFX 3 .tfx",
            GroomFormat::Tfx4 => "TressFX 4 .tfx",
            GroomFormat::UscData => "USC-HairSalon .data",
            GroomFormat::Usda => "USD BasisCurves .usda",
            GroomFormat::Usdc => "USD BasisCurves .usdc",
            GroomFormat::Usdz => "USD BasisCurves .usdz",
        })
    }
}

/// Which axis of the file points up. The renderer is y-up.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "renderer", derive(clap::ValueEnum))]
pub enum UpAxis {
    /// Detected from the strands (`hair::orient::detect_up`): y or z.
    Auto,
    /// The file is y-up, like the renderer: kept as written.
    #[default]
    Y,
    /// Converted to y-up by a rotation about x: `(x, y, z) -> (x, z, -y)`.
    Z,
}

impl fmt::Display for UpAxis {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(match self {
            UpAxis::Auto => "auto",
            UpAxis::Y => "y",
            UpAxis::Z => "z",
        })
    }
}

/// What is applied to a groom after reading it, in this order: the up-axis rotation, then the
/// scale (points and thickness, both lengths), then the thickness override or placeholder fix.
/// The default applies nothing (a bit-exact read).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImportOptions {
    /// Multiplies every point and thickness: file units -> scene units (e.g. 100 for metres to
    /// the default scene's centimetres). Must be finite and > 0.
    pub scale: f32,
    /// Which axis of the file is up; the groom is rotated to y-up before scaling.
    pub up: UpAxis,
    /// Fiber diameter of every point, scene units, replacing the file's.
    pub thickness: Option<f32>,
    /// Replace a uniform thickness implausible for the groom's size
    /// (`hair::orient::placeholder_thickness`).
    pub fix_placeholder_thickness: bool,
}

impl Default for ImportOptions {
    fn default() -> Self {
        ImportOptions {
            scale: 1.0,
            up: UpAxis::Y,
            thickness: None,
            fix_placeholder_thickness: false,
        }
    }
}

impl ImportOptions {
    /// What the command line applies by default: auto up axis, placeholder thickness fixed.
    pub fn automatic() -> ImportOptions {
        ImportOptions {
            scale: 1.0,
            up: UpAxis::Auto,
            thickness: None,
            fix_placeholder_thickness: true,
        }
    }
}

/// Everything that can go wrong importing or exporting a groom. Every message starts with the
/// file path; `strand` is a 0-based strand index in the file, `line` a 1-based line number.
#[derive(thiserror::Error, Debug)]
pub enum ImportError {
    /// A `.hair` file (read, or written from the groom) failed its own checks.
    #[error(transparent)]
    Hair(#[from] HairError),
    /// The file could not be read or written.
    #[error("{}: cannot {op} file: {error}", .path.display())]
    Io {
        /// The groom file.
        path: PathBuf,
        /// What was attempted: `"read"` or `"write"`.
        op: &'static str,
        /// The operating system's error.
        error: std::io::Error,
    },
    /// Neither the file's contents nor its extension identify a supported format.
    #[error("{}: unknown groom format: {reason}", .path.display())]
    UnknownFormat {
        /// The groom file.
        path: PathBuf,
        /// What was looked at and why it did not match.
        reason: String,
    },
    /// A TressFX `.tfx` file is malformed.
    #[error("{}: TressFX .tfx: {}{problem}", .path.display(), at_strand(*.strand))]
    Tfx {
        /// The groom file.
        path: PathBuf,
        /// The strand the problem is in, when it is in one.
        strand: Option<u64>,
        /// What is wrong.
        problem: String,
    },
    /// A USC-HairSalon `.data` file is malformed.
    #[error("{}: USC-HairSalon .data: {}{problem}", .path.display(), at_strand(*.strand))]
    UscData {
        /// The groom file.
        path: PathBuf,
        /// The strand the problem is in, when it is in one.
        strand: Option<u64>,
        /// What is wrong.
        problem: String,
    },
    /// A USD layer or package is malformed or holds no usable `BasisCurves`.
    ///
    /// `format` is `USD .usda`, `USD .usdc` or `USD .usdz`; `line` is known for `.usda` syntax.
    #[error("{}{}: {format}: {problem}", .path.display(), .line.map(|l| format!(":{l}")).unwrap_or_default())]
    Usd {
        /// The groom file.
        path: PathBuf,
        /// Which USD container, as `USD .usda`, `USD .usdc` or `USD .usdz`.
        format: &'static str,
        /// 1-based line of a `.usda` syntax error.
        line: Option<usize>,
        /// What is wrong, naming the prim when the problem is in one.
        problem: String,
    },
    /// An [`ImportOptions`] value is out of range (scale or thickness not finite and > 0).
    #[error("{}: bad import option: {problem}", .path.display())]
    BadOption {
        /// The groom file the options were applied to.
        path: PathBuf,
        /// Which option and why.
        problem: String,
    },
    /// The groom read breaks the [`Groom`] invariants once options are applied (e.g. a scale
    /// that overflows the points).
    #[error("{}: invalid groom after import: {reason}", .path.display())]
    InvalidGroom {
        /// The groom file.
        path: PathBuf,
        /// The first violation found.
        reason: String,
    },
    /// The groom cannot be written in the requested format (an invalid or empty groom, or one
    /// the format cannot represent).
    #[error("{}: cannot write the groom as {format}: {reason}", .path.display())]
    Unencodable {
        /// The file being written.
        path: PathBuf,
        /// The requested format.
        format: GroomFormat,
        /// Why it cannot hold the groom.
        reason: String,
    },
}

fn at_strand(strand: Option<u64>) -> String {
    strand.map(|s| format!("strand {s}: ")).unwrap_or_default()
}

/// What a reader hands over, in file units, before [`ImportOptions`] and defaults.
///
/// Invariants as [`Groom`], with `thickness[i] == None` meaning "the file has no thickness for
/// this point" (filled with [`DEFAULT_THICKNESS`] after scaling).
#[derive(Debug, Default)]
struct Imported {
    points: Vec<Vec3>,
    strand_offsets: Vec<u32>,
    thickness: Vec<Option<f32>>,
    transparency: Vec<f32>,
    colors: Vec<Vec3>,
    /// The file states its up axis (USD `upAxis`) and the reader already made the groom
    /// y-up, so [`UpAxis::Auto`] does not guess.
    declared_up: bool,
}

impl Imported {
    /// Positions only, the other attributes defaulted; `strand_offsets` as in [`Groom`].
    fn positions(points: Vec<Vec3>, strand_offsets: Vec<u32>) -> Imported {
        let n = points.len();
        Imported {
            points,
            strand_offsets,
            thickness: vec![None; n],
            transparency: vec![0.0; n],
            colors: vec![DEFAULT_COLOR; n],
            declared_up: false,
        }
    }

    fn from_groom(g: Groom) -> Imported {
        Imported {
            points: g.points,
            strand_offsets: g.strand_offsets,
            thickness: g.thickness.into_iter().map(Some).collect(),
            transparency: g.transparency,
            colors: g.colors,
            declared_up: false,
        }
    }

    /// Applies `options`, fills defaults and checks the result.
    fn finish(self, path: &Path, options: &ImportOptions) -> Result<Groom, ImportError> {
        let s = options.scale;
        if !(s.is_finite() && s > 0.0) {
            let problem = format!("scale {s} must be finite and > 0");
            return Err(ImportError::BadOption {
                path: path.into(),
                problem,
            });
        }
        if let Some(t) = options.thickness.filter(|t| !(t.is_finite() && *t > 0.0)) {
            let problem = format!("thickness {t} must be finite and > 0");
            return Err(ImportError::BadOption {
                path: path.into(),
                problem,
            });
        }
        let z_up = match options.up {
            UpAxis::Y => false,
            UpAxis::Z => true,
            UpAxis::Auto if self.declared_up => {
                log::info!("{}: up axis from the file's upAxis", path.display());
                false
            }
            UpAxis::Auto => {
                let detection = crate::hair::orient::detect_up(&Groom {
                    points: self.points.clone(),
                    strand_offsets: self.strand_offsets.clone(),
                    thickness: vec![0.0; self.points.len()],
                    transparency: vec![],
                    colors: vec![],
                });
                log::info!(
                    "{}: up axis {}: {}",
                    path.display(),
                    if detection.z_up { "z" } else { "y" },
                    detection.reason
                );
                detection.z_up
            }
        };
        let up = |p: Vec3| {
            if z_up {
                crate::hair::orient::z_up_to_y_up(p)
            } else {
                p
            }
        };
        // Multiplying by 1.0 is exact, so an import without options is bit-exact.
        let points = self.points.into_iter().map(|p| up(p) * s).collect();
        let thickness = self.thickness.into_iter();
        let thickness = thickness
            .map(|t| t.map_or(DEFAULT_THICKNESS, |t| t * s))
            .collect();
        let mut groom = Groom {
            points,
            strand_offsets: self.strand_offsets,
            thickness,
            transparency: self.transparency,
            colors: self.colors,
        };
        if let Some(t) = options.thickness {
            groom.thickness.iter_mut().for_each(|x| *x = t);
        } else if options.fix_placeholder_thickness {
            if let Some((t, why)) = crate::hair::orient::placeholder_thickness(&groom) {
                log::info!("{}: {why}", path.display());
                groom.thickness.iter_mut().for_each(|x| *x = t);
            }
        }
        // Readers uphold the invariants; what can still break them is a scale that overflows.
        groom
            .validate()
            .map_err(|reason| ImportError::InvalidGroom {
                path: path.into(),
                reason: format!("{reason} (scale {s})"),
            })?;
        // Cubic evaluation of values near f32::MAX can overflow too.
        let attributes = [
            (
                "thickness",
                groom.thickness.iter().position(|t| !t.is_finite()),
            ),
            (
                "transparency",
                groom.transparency.iter().position(|t| !t.is_finite()),
            ),
            ("color", groom.colors.iter().position(|c| !c.is_finite())),
        ];
        if let Some((name, Some(i))) = attributes.into_iter().find(|(_, i)| i.is_some()) {
            let reason = format!("{name} of point {i} is not finite (scale {s})");
            return Err(ImportError::InvalidGroom {
                path: path.into(),
                reason,
            });
        }
        Ok(groom)
    }
}

/// Strand offsets of `strands` strands of `per_strand` points each, if the total fits a u32.
fn uniform_offsets(strands: u64, per_strand: u64) -> Option<Vec<u32>> {
    let total = strands.checked_mul(per_strand)?;
    u32::try_from(total).ok()?;
    // Every entry is <= total, which fits.
    Some((0..=strands).map(|i| (i * per_strand) as u32).collect())
}

/// Lowercase extension of `path`, or "".
fn extension(path: &Path) -> String {
    path.extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase()
}

/// The format of `bytes` (the content of `path`): by content first (the `HAIR` signature, a
/// `#usda` header, the `PXR-USDC` magic, a zip whose first entry is a USD layer, a plausible
/// TressFX header, a USC `.data` strand walk that ends exactly at the end of the file), then by
/// extension (`.usd` holds either USD encoding: binary unless it starts with `#usda`).
pub fn detect_format(path: &Path, bytes: &[u8]) -> Result<GroomFormat, ImportError> {
    if bytes.starts_with(&crate::hair::format::SIGNATURE) {
        return Ok(GroomFormat::Hair);
    }
    match usd::sniff(bytes) {
        Some(usd::Container::Usda) => return Ok(GroomFormat::Usda),
        Some(usd::Container::Usdc) => return Ok(GroomFormat::Usdc),
        Some(usd::Container::Usdz) => return Ok(GroomFormat::Usdz),
        None => {}
    }
    if let Some(format) = tfx::sniff(bytes) {
        return Ok(format);
    }
    if usc_data::sniff(bytes) {
        return Ok(GroomFormat::UscData);
    }
    let unknown = |reason: String| ImportError::UnknownFormat {
        path: path.into(),
        reason,
    };
    let ext = extension(path);
    match ext.as_str() {
        "hair" => Ok(GroomFormat::Hair),
        "tfx" => tfx::layout_of(path, bytes),
        "data" => Ok(GroomFormat::UscData),
        "usda" => Ok(GroomFormat::Usda),
        "usdc" | "usd" => Ok(GroomFormat::Usdc),
        "usdz" => Ok(GroomFormat::Usdz),
        _ => Err(unknown(format!(
            "no known signature and extension `{ext}` is not one of hair, tfx, data, usda, \
             usdc, usd, usdz"
        ))),
    }
}

/// Decodes `bytes` as `format`; `path` only labels errors.
pub fn decode(
    bytes: &[u8],
    path: &Path,
    format: GroomFormat,
    options: &ImportOptions,
) -> Result<Groom, ImportError> {
    let imported = match format {
        GroomFormat::Hair => Imported::from_groom(HairFile::parse(bytes, path)?.to_groom()),
        GroomFormat::Tfx3 | GroomFormat::Tfx4 => tfx::parse(bytes, path, format)?,
        GroomFormat::UscData => usc_data::parse(bytes, path)?,
        GroomFormat::Usda => usd::parse(bytes, path, usd::Container::Usda)?,
        GroomFormat::Usdc => usd::parse(bytes, path, usd::Container::Usdc)?,
        GroomFormat::Usdz => usd::parse(bytes, path, usd::Container::Usdz)?,
    };
    imported.finish(path, options)
}

/// Reads a groom in any supported format with the default options.
pub fn read_groom(path: &Path) -> Result<(Groom, GroomFormat), ImportError> {
    read_groom_with(path, &ImportOptions::default())
}

/// Reads a groom in any supported format (see [`detect_format`]) and applies `options`.
pub fn read_groom_with(
    path: &Path,
    options: &ImportOptions,
) -> Result<(Groom, GroomFormat), ImportError> {
    let bytes = crate::geometry::input::read(path).map_err(|error| ImportError::Io {
        path: path.into(),
        op: "read",
        error,
    })?;
    let format = detect_format(path, &bytes)?;
    Ok((decode(&bytes, path, format, options)?, format))
}

/// Serializes `groom` as `format`. `.tfx` needs every strand to have the same point count;
/// `.usdc` is refused (see `usd::NO_USDC`);
/// `.hair` stores `info` in its header, the others ignore it. `path` only labels errors.
pub fn encode(
    groom: &Groom,
    format: GroomFormat,
    info: &str,
    path: &Path,
) -> Result<Vec<u8>, ImportError> {
    let invalid = groom.validate().err();
    let invalid = invalid.or_else(|| (groom.strand_count() == 0).then(|| "no strands".into()));
    if let Some(reason) = invalid {
        return Err(ImportError::Unencodable {
            path: path.into(),
            format,
            reason,
        });
    }
    let unencodable = |reason| ImportError::Unencodable {
        path: path.into(),
        format,
        reason,
    };
    match format {
        GroomFormat::Hair => Ok(HairFile::from_groom(groom, info)?.to_bytes()),
        GroomFormat::Tfx3 | GroomFormat::Tfx4 => tfx::encode(groom, format, path),
        GroomFormat::UscData => usc_data::encode(groom, path),
        GroomFormat::Usda => Ok(usd::encode_usda(groom).into_bytes()),
        GroomFormat::Usdc => Err(unencodable(usd::NO_USDC.into())),
        GroomFormat::Usdz => usd::encode_usdz(groom).map_err(unencodable),
    }
}

/// Writes `groom` to `path` as `format` (see [`encode`]).
pub fn write_groom(
    path: &Path,
    groom: &Groom,
    format: GroomFormat,
    info: &str,
) -> Result<(), ImportError> {
    let bytes = encode(groom, format, info, path)?;
    std::fs::write(path, bytes).map_err(|error| ImportError::Io {
        path: path.into(),
        op: "write",
        error,
    })
}
