//! One `BasisCurves` prim as read from the layer, and its conversion to polylines.

use glam::Vec3;

use super::basis::{Basis, Blend, Shape, Wrap};
use crate::hair::import::{Imported, DEFAULT_COLOR};

/// One primvar as authored: values and `interpolation` metadata.
pub(super) struct Primvar<T> {
    pub(super) values: Vec<T>,
    pub(super) interpolation: Option<String>,
}

/// The attributes of one prim that vkhair reads; points already in world space.
#[derive(Default)]
pub(super) struct CurvesPrim {
    /// `BasisCurves </path>`, how errors name the prim.
    pub(super) name: String,
    pub(super) counts: Option<Vec<i64>>,
    pub(super) points: Option<Vec<Vec3>>,
    /// `points` is authored only as time samples.
    pub(super) animated_points: bool,
    /// Multiplies widths: the prim's world scale times the unit conversion, so thickness stays
    /// in proportion to the transformed points.
    pub(super) width_scale: f32,
    pub(super) widths: Option<Primvar<f32>>,
    pub(super) primvar_widths: Option<Primvar<f32>>,
    pub(super) colors: Option<Primvar<Vec3>>,
    pub(super) opacity: Option<Primvar<f32>>,
    /// (attribute, token) of `type`, `basis`, `wrap`.
    pub(super) tokens: Vec<(&'static str, String)>,
    /// `primvars:<name>:indices` arrays: (`primvars:<name>`, indices), applied at the end.
    pub(super) indices: Vec<(String, Vec<i64>)>,
}

impl CurvesPrim {
    /// Converts the prim to polylines appended to `out`; `Err` is the problem, naming the prim.
    pub(super) fn append_to(mut self, out: &mut Imported) -> Result<(), String> {
        let prim = self.name.clone();
        let shape = shape(&self.tokens).map_err(|problem| format!("{prim}: {problem}"))?;
        let (counts, points) = match (self.counts.take(), self.points.take()) {
            (Some(c), Some(pts)) => (c, pts),
            (None, None) if !self.animated_points => {
                log::warn!("{prim} has no curves; skipped");
                return Ok(());
            }
            (_, None) if self.animated_points => {
                return Err(format!(
                    "{prim}: points has only timeSamples; animated curves are not supported"
                ));
            }
            (c, _) => {
                let missing = if c.is_none() {
                    "curveVertexCounts"
                } else {
                    "points"
                };
                return Err(format!("{prim} has no {missing}"));
            }
        };
        let mut segments = Vec::with_capacity(counts.len());
        let mut total = 0u64;
        for (i, &n) in counts.iter().enumerate() {
            let bad = |problem: String| format!("{prim}: curveVertexCounts: curve {i} {problem}");
            let n =
                usize::try_from(n).map_err(|_| bad(format!("has a negative vertex count {n}")))?;
            let s = shape
                .segments(n)
                .map_err(|need| bad(format!("has {n} vertices; a {shape} curve needs {need}")))?;
            segments.push(s);
            total = total.saturating_add(n as u64);
        }
        if total != points.len() as u64 {
            return Err(format!(
                "{prim}: curveVertexCounts add up to {total} but points has {} entries",
                points.len()
            ));
        }
        if let Some(i) = points.iter().position(|p| !p.is_finite()) {
            return Err(format!("{prim}: points: point {i} is not finite"));
        }
        let curves = Curves {
            shape,
            counts: &counts,
            segments: &segments,
        };
        let indices = std::mem::take(&mut self.indices);
        let err = |name: &str, problem: String| format!("{prim}: {name}: {problem}");
        let widths = match (self.primvar_widths.take(), self.widths.take()) {
            (Some(w), _) => Some(("primvars:widths", w)),
            (None, Some(w)) => Some(("widths", w)),
            (None, None) => None,
        };
        let widths = widths
            .map(|(name, w)| curves.resolve(w, name, &indices).map_err(|e| err(name, e)))
            .transpose()?;
        let name = "primvars:displayColor";
        let colors = self
            .colors
            .take()
            .map(|c| curves.resolve(c, name, &indices));
        let colors = colors.transpose().map_err(|e| err(name, e))?;
        let name = "primvars:displayOpacity";
        let opacity = self
            .opacity
            .take()
            .map(|o| curves.resolve(o, name, &indices));
        let opacity = opacity.transpose().map_err(|e| err(name, e))?;
        if let Some(w) = &widths {
            if let Some(v) = w.values.iter().find(|v| !(**v >= 0.0 && v.is_finite())) {
                return Err(format!(
                    "{prim}: widths: negative or non-finite width {v} (widths are diameters)"
                ));
            }
        }
        for (name, values) in [(
            "primvars:displayOpacity",
            opacity.as_ref().map(|o| &o.values),
        )] {
            if values.is_some_and(|v| v.iter().any(|x| !x.is_finite())) {
                return Err(format!("{prim}: {name}: a value is not finite"));
            }
        }
        if colors
            .as_ref()
            .is_some_and(|c| c.values.iter().any(|c| !c.is_finite()))
        {
            return Err(format!(
                "{prim}: primvars:displayColor: a value is not finite"
            ));
        }
        if out.strand_offsets.is_empty() {
            out.strand_offsets.push(0);
        }
        let (mut start, mut varying_start) = (0usize, 0usize);
        let width_scale = self.width_scale;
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
                        .map(|w| curves.sample(w, &at, s, t).max(0.0) * width_scale),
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
            let end = u32::try_from(out.points.len())
                .map_err(|_| format!("{prim}: more than 2^32 - 1 points in the file"))?;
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
    ) -> Result<Resolved<T>, String> {
        let mut values = pv.values;
        if let Some((_, idx)) = indices.iter().rev().find(|(n, _)| n == name) {
            let lookup = |&i: &i64| usize::try_from(i).ok().and_then(|i| values.get(i).copied());
            let Some(expanded) = idx.iter().map(lookup).collect::<Option<Vec<T>>>() else {
                let len = values.len();
                return Err(format!(
                    "an entry of {name}:indices is out of range for {len} values"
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
                    return Err(format!("unknown interpolation {name:?}"));
                };
                if len != count {
                    let problem = format!("{len} values, but {name} interpolation needs {count}");
                    return Err(problem);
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
                    return Err(problem);
                }
            },
        };
        Ok(Resolved { values, interp })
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
fn shape(tokens: &[(&str, String)]) -> Result<Shape, String> {
    let get = |name: &str| {
        tokens
            .iter()
            .rev()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| v.as_str())
    };
    let bad = |name: &str, v: &str, known: &str| {
        Err(format!("unsupported {name} {v:?} (expected {known})"))
    };
    let cubic = match get("type") {
        None => true,
        Some("cubic") => true,
        Some("linear") => false,
        Some(other) => return bad("type", other, "linear or cubic"),
    };
    let basis = match get("basis") {
        _ if !cubic => Basis::Linear,
        None | Some("bezier") => Basis::Bezier,
        Some("bspline") => Basis::BSpline,
        Some("catmullRom") => Basis::CatmullRom,
        Some(other) => return bad("basis", other, "bezier, bspline or catmullRom"),
    };
    let wrap = match get("wrap") {
        None | Some("nonperiodic") => Wrap::NonPeriodic,
        Some("periodic") => Wrap::Periodic,
        Some("pinned") => Wrap::Pinned,
        Some(other) => return bad("wrap", other, "nonperiodic, periodic or pinned"),
    };
    Ok(Shape { basis, wrap })
}
