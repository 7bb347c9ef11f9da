//! One `BasisCurves` prim as authored, and its conversion to polylines.

use glam::Vec3;

use super::basis::{Basis, Blend, Shape, Wrap};
use super::Parser;
use crate::hair::import::{ImportError, DEFAULT_COLOR};

/// One primvar as authored: values and `interpolation` metadata.
pub(super) struct Primvar<T> {
    pub(super) values: Vec<T>,
    pub(super) interpolation: Option<String>,
    pub(super) line: usize,
}

#[derive(Default)]
pub(super) struct CurvesPrim {
    pub(super) name: String,
    pub(super) line: usize,
    pub(super) counts: Option<(Vec<i64>, usize)>,
    pub(super) points: Option<(Vec<Vec3>, usize)>,
    pub(super) animated_points: Option<usize>,
    pub(super) widths: Option<Primvar<f32>>,
    pub(super) primvar_widths: Option<Primvar<f32>>,
    pub(super) colors: Option<Primvar<Vec3>>,
    pub(super) opacity: Option<Primvar<f32>>,
    /// (attribute, token, line) of `type`, `basis`, `wrap`.
    pub(super) tokens: Vec<(String, String, usize)>,
    /// `primvars:<name>:indices` arrays: (`primvars:<name>`, indices), applied at the end.
    pub(super) indices: Vec<(String, Vec<i64>)>,
}

impl Parser<'_> {
    /// Converts one prim to polylines and appends them to `out`.
    pub(super) fn finish(&mut self, mut p: CurvesPrim) -> Result<(), ImportError> {
        // Debug-quoted: a name may be a multi-line """string""", and an error is one line.
        let prim = format!("BasisCurves {:?}", p.name);
        let shape = shape(&p.tokens)
            .map_err(|(line, problem)| self.err(line, format!("{prim}: {problem}")))?;
        let (counts, points) = match (p.counts.take(), p.points.take()) {
            (Some(c), Some(pts)) => (c, pts),
            (None, None) if p.animated_points.is_none() => {
                log::warn!(
                    "{}:{}: {prim} has no curves; skipped",
                    self.path.display(),
                    p.line
                );
                return Ok(());
            }
            (_, None) if p.animated_points.is_some() => {
                let problem = format!(
                    "{prim}: points has only timeSamples; animated curves are not supported"
                );
                return Err(self.err(p.animated_points.unwrap_or(p.line), problem));
            }
            (c, _) => {
                let missing = if c.is_none() {
                    "curveVertexCounts"
                } else {
                    "points"
                };
                return Err(self.err(p.line, format!("{prim} has no {missing}")));
            }
        };
        let ((counts, counts_line), (points, points_line)) = (counts, points);
        let mut segments = Vec::with_capacity(counts.len());
        let mut total = 0u64;
        for (i, &n) in counts.iter().enumerate() {
            let bad =
                |problem: String| self.err(counts_line, format!("{prim}: curve {i} {problem}"));
            let n =
                usize::try_from(n).map_err(|_| bad(format!("has a negative vertex count {n}")))?;
            let s = shape
                .segments(n)
                .map_err(|need| bad(format!("has {n} vertices; a {shape} curve needs {need}")))?;
            segments.push(s);
            total = total.saturating_add(n as u64);
        }
        if total != points.len() as u64 {
            let problem = format!("{prim}: curveVertexCounts add up to {total} but points has {} entries (line {points_line})", points.len());
            return Err(self.err(counts_line, problem));
        }
        let curves = Curves {
            shape,
            counts: &counts,
            segments: &segments,
        };
        let indices = std::mem::take(&mut p.indices);
        let err = |name: &str, (line, problem): (usize, String)| ImportError::Usda {
            path: self.path.into(),
            line,
            problem: format!("{prim}: {name}: {problem}"),
        };
        let widths = match (p.primvar_widths.take(), p.widths.take()) {
            (Some(w), _) => Some(curves.resolve(w, "primvars:widths", &indices)),
            (None, Some(w)) => Some(curves.resolve(w, "widths", &indices)),
            (None, None) => None,
        };
        let widths = widths.transpose().map_err(|e| err("widths", e))?;
        let name = "primvars:displayColor";
        let colors = p.colors.take().map(|c| curves.resolve(c, name, &indices));
        let colors = colors.transpose().map_err(|e| err(name, e))?;
        let name = "primvars:displayOpacity";
        let opacity = p.opacity.take().map(|o| curves.resolve(o, name, &indices));
        let opacity = opacity.transpose().map_err(|e| err(name, e))?;
        if let Some(w) = &widths {
            if let Some(v) = w.values.iter().find(|v| **v < 0.0) {
                let problem = format!("{prim}: negative width {v} (widths are diameters)");
                return Err(self.err(w.line, problem));
            }
        }
        let out = &mut self.out;
        if out.strand_offsets.is_empty() {
            out.strand_offsets.push(0);
        }
        let (mut start, mut varying_start) = (0usize, 0usize);
        for (curve, (&n, &segs)) in counts.iter().zip(&segments).enumerate() {
            let n = n as usize;
            let at = Position {
                curve,
                start,
                n,
                varying_start,
                segments: segs,
            };
            for (s, t) in shape.samples(segs) {
                out.points.push(shape.eval(&points[start..start + n], s, t));
                out.thickness.push(
                    widths
                        .as_ref()
                        .map(|w| curves.sample(w, &at, s, t).max(0.0)),
                );
                out.colors.push(
                    colors
                        .as_ref()
                        .map_or(DEFAULT_COLOR, |c| curves.sample(c, &at, s, t)),
                );
                out.transparency.push(
                    opacity
                        .as_ref()
                        .map_or(0.0, |o| 1.0 - curves.sample(o, &at, s, t)),
                );
            }
            let end = u32::try_from(out.points.len()).map_err(|_| ImportError::Usda {
                path: self.path.into(),
                line: p.line,
                problem: format!("{prim}: more than 2^32 - 1 points in the file"),
            })?;
            out.strand_offsets.push(end);
            start += n;
            varying_start += shape.varying(segs);
        }
        Ok(())
    }
}

/// Where one curve's values are in the prim's arrays.
struct Position {
    curve: usize,
    start: usize,
    n: usize,
    varying_start: usize,
    segments: usize,
}

#[derive(Clone, Copy, PartialEq)]
enum Interp {
    Constant,
    Uniform,
    Varying,
    Vertex,
}

/// A primvar with its interpolation resolved and indices applied.
struct Resolved<T> {
    values: Vec<T>,
    interp: Interp,
    line: usize,
}

struct Curves<'c> {
    shape: Shape,
    counts: &'c [i64],
    segments: &'c [usize],
}

impl Curves<'_> {
    /// The primvar `name` with its `:indices` (from `indices`) applied and its interpolation
    /// checked against the counts of this prim's curves.
    fn resolve<T: Blend>(
        &self,
        pv: Primvar<T>,
        name: &str,
        indices: &[(String, Vec<i64>)],
    ) -> Result<Resolved<T>, (usize, String)> {
        let line = pv.line;
        let mut values = pv.values;
        if let Some((_, idx)) = indices.iter().rev().find(|(n, _)| n == name) {
            let lookup = |&i: &i64| usize::try_from(i).ok().and_then(|i| values.get(i).copied());
            let Some(expanded) = idx.iter().map(lookup).collect::<Option<Vec<T>>>() else {
                let len = values.len();
                return Err((
                    line,
                    format!("an entry of {name}:indices is out of range for {len} values"),
                ));
            };
            values = expanded;
        }
        let vertex = self.counts.iter().map(|&n| n as usize).sum::<usize>();
        let varying = self
            .segments
            .iter()
            .map(|&s| self.shape.varying(s))
            .sum::<usize>();
        let curves = self.counts.len();
        // Without metadata the count decides, vertex first (USD's fallback for widths).
        let needs = [
            (Interp::Vertex, vertex, "vertex"),
            (Interp::Varying, varying, "varying"),
            (Interp::Uniform, curves, "uniform"),
            (Interp::Constant, 1, "constant"),
        ];
        let len = values.len();
        let interp = match pv.interpolation.as_deref() {
            Some(name) => {
                let name = if name == "faceVarying" {
                    "varying"
                } else {
                    name
                };
                let Some(&(interp, count, _)) = needs.iter().find(|(_, _, n)| *n == name) else {
                    return Err((line, format!("unknown interpolation {name:?}")));
                };
                if len != count {
                    let problem = format!("{len} values, but {name} interpolation needs {count}");
                    return Err((line, problem));
                }
                interp
            }
            None => match needs.iter().find(|(_, count, _)| *count == len) {
                Some(&(interp, _, _)) => interp,
                None => {
                    let problem = format!(
                        "{len} values: neither 1, one per curve ({curves}), one per segment end \
                         ({varying}) nor one per vertex ({vertex})"
                    );
                    return Err((line, problem));
                }
            },
        };
        Ok(Resolved {
            values,
            interp,
            line,
        })
    }

    fn sample<T: Blend>(&self, r: &Resolved<T>, at: &Position, s: usize, t: f32) -> T {
        match r.interp {
            Interp::Constant => r.values[0],
            Interp::Uniform => r.values[at.curve],
            Interp::Varying => {
                let len = self.shape.varying(at.segments);
                self.shape
                    .eval_varying(&r.values[at.varying_start..at.varying_start + len], s, t)
            }
            Interp::Vertex => self.shape.eval(&r.values[at.start..at.start + at.n], s, t),
        }
    }
}

/// The curve shape from `type`, `basis`, `wrap` (USD fallbacks: cubic, bezier, nonperiodic).
fn shape(tokens: &[(String, String, usize)]) -> Result<Shape, (usize, String)> {
    let get = |name: &str| {
        tokens
            .iter()
            .rev()
            .find(|(n, _, _)| n == name)
            .map(|(_, v, l)| (v.as_str(), *l))
    };
    let bad = |name: &str, (v, l): (&str, usize), known: &str| {
        Err((l, format!("unsupported {name} {v:?} (expected {known})")))
    };
    let cubic = match get("type") {
        None => true,
        Some(("cubic", _)) => true,
        Some(("linear", _)) => false,
        Some(other) => return bad("type", other, "linear or cubic"),
    };
    let basis = match get("basis") {
        _ if !cubic => Basis::Linear,
        None | Some(("bezier", _)) => Basis::Bezier,
        Some(("bspline", _)) => Basis::BSpline,
        Some(("catmullRom", _)) => Basis::CatmullRom,
        Some(other) => return bad("basis", other, "bezier, bspline or catmullRom"),
    };
    let wrap = match get("wrap") {
        None | Some(("nonperiodic", _)) => Wrap::NonPeriodic,
        Some(("periodic", _)) => Wrap::Periodic,
        Some(("pinned", _)) => Wrap::Pinned,
        Some(other) => return bad("wrap", other, "nonperiodic, periodic or pinned"),
    };
    Ok(Shape { basis, wrap })
}
