//! USD text layers (`.usda`): every `def BasisCurves` prim, concatenated in file order.
//!
//! Read from each `BasisCurves` prim: `curveVertexCounts`, `points`, `widths` (or
//! `primvars:widths`; diameters, as the `.hair` thickness), `primvars:displayColor`,
//! `primvars:displayOpacity` (transparency = 1 - opacity), each primvar with its `interpolation`
//! metadata (`constant`, `uniform`, `varying`, `vertex`; without it the count decides) and
//! optional `:indices`; `type`, `basis` and `wrap` with USD's fallbacks (`cubic`, `bezier`,
//! `nonperiodic`). Cubic curves become polylines on the curve (see `curves`).
//!
//! Not applied, by design: `xformOp`s and other prim transforms (points are taken in the prim's
//! own space), references and payloads, variant sets (skipped whole), time samples (a prim whose
//! `points` exist only as `timeSamples` is an error), and the layer's `upAxis` and
//! `metersPerUnit`, which are only logged: pass `--up z` / `--scale` instead.

use std::fmt::Write as _;
use std::path::Path;

use glam::Vec3;

use super::curves::{Basis, Blend, Shape, Wrap};
use super::usda_lex::{Lexer, Tok, Token};
use super::{Groom, ImportError, Imported};

/// Deepest prim nesting we follow; deeper files are rejected instead of exhausting the stack.
const MAX_DEPTH: usize = 128;

pub(super) fn has_header(bytes: &[u8]) -> bool {
    bytes
        .strip_prefix(b"\xEF\xBB\xBF")
        .unwrap_or(bytes)
        .starts_with(b"#usda")
}

/// One primvar as authored: values and `interpolation` metadata.
struct Primvar<T> {
    values: Vec<T>,
    interpolation: Option<String>,
    line: usize,
}

#[derive(Default)]
struct CurvesPrim {
    name: String,
    line: usize,
    counts: Option<(Vec<i64>, usize)>,
    points: Option<(Vec<Vec3>, usize)>,
    animated_points: Option<usize>,
    widths: Option<Primvar<f32>>,
    primvar_widths: Option<Primvar<f32>>,
    colors: Option<Primvar<Vec3>>,
    opacity: Option<Primvar<f32>>,
    /// (attribute, token, line) of `type`, `basis`, `wrap`.
    tokens: Vec<(String, String, usize)>,
    /// `primvars:<name>:indices` arrays: (`primvars:<name>`, indices), applied at the end.
    indices: Vec<(String, Vec<i64>)>,
}

struct Parser<'a> {
    lex: Lexer<'a>,
    path: &'a Path,
    out: Imported,
}

enum Value {
    Ints(Vec<i64>),
    Floats(Vec<f32>),
    Vec3s(Vec<Vec3>),
    Token(String),
}

impl<'a> Parser<'a> {
    fn err(&self, line: usize, problem: String) -> ImportError {
        ImportError::Usda {
            path: self.path.into(),
            line,
            problem,
        }
    }

    fn peek(&mut self) -> Result<Option<&Token<'a>>, ImportError> {
        let path = self.path;
        self.lex
            .peek()
            .map_err(|(line, problem)| ImportError::Usda {
                path: path.into(),
                line,
                problem,
            })
    }

    fn peek_is(&mut self, tok: Tok) -> Result<bool, ImportError> {
        Ok(self.peek()?.is_some_and(|t| t.tok == tok))
    }

    fn next(&mut self, wanted: &str) -> Result<Token<'a>, ImportError> {
        match self.lex.next() {
            Ok(Some(t)) => Ok(t),
            Ok(None) => {
                let line = self.lex.line();
                Err(self.err(line, format!("unexpected end of file, expected {wanted}")))
            }
            Err((line, problem)) => Err(self.err(line, problem)),
        }
    }

    fn expect(&mut self, c: u8) -> Result<usize, ImportError> {
        let t = self.next(&format!("`{}`", c as char))?;
        if t.tok != Tok::Punct(c) {
            let problem = format!("expected `{}`, found {}", c as char, t.tok.describe());
            return Err(self.err(t.line, problem));
        }
        Ok(t.line)
    }

    /// Skips a bracketed group whose opener `open` was just read, checking the nesting.
    fn skip_group(&mut self, open: Token<'a>) -> Result<(), ImportError> {
        let closer = |t: &Tok| match t {
            Tok::Punct(b'(') => Some(b')'),
            Tok::Punct(b'[') => Some(b']'),
            Tok::Punct(b'{') => Some(b'}'),
            _ => None,
        };
        let mut stack = vec![(closer(&open.tok).unwrap_or(b')'), open.line)];
        while let Some(&(want, from)) = stack.last() {
            let t = self.next(&format!(
                "`{}` for the group opened on line {from}",
                want as char
            ))?;
            if let Some(c) = closer(&t.tok) {
                stack.push((c, t.line));
            } else if let Tok::Punct(c @ (b')' | b']' | b'}')) = t.tok {
                if c != want {
                    let problem = format!(
                        "expected `{}` to close the group opened on line {from}, found `{}`",
                        want as char, c as char
                    );
                    return Err(self.err(t.line, problem));
                }
                stack.pop();
            }
        }
        Ok(())
    }

    /// Skips one value: a token or a bracketed group.
    fn skip_value(&mut self) -> Result<(), ImportError> {
        let t = self.next("a value")?;
        match t.tok {
            Tok::Punct(b'(' | b'[' | b'{') => self.skip_group(t),
            Tok::Punct(_) => Err(self.err(
                t.line,
                format!("expected a value, found {}", t.tok.describe()),
            )),
            _ => Ok(()),
        }
    }

    /// A `( … )` metadata block (its `(` not yet read): the `key = "text"` / `key = number`
    /// entries at its top level; everything else is skipped.
    fn metadata(&mut self) -> Result<Vec<(String, String)>, ImportError> {
        self.expect(b'(')?;
        let mut entries = Vec::new();
        let mut key: Option<String> = None;
        loop {
            let t = self.next("`)` to end the metadata")?;
            match t.tok {
                Tok::Punct(b')') => return Ok(entries),
                Tok::Punct(b'(' | b'[' | b'{') => self.skip_group(t)?,
                Tok::Punct(b'=') => {
                    let v = self.next("a metadata value")?;
                    match (key.take(), v.tok) {
                        (Some(k), Tok::Str(s)) => entries.push((k, s.into_owned())),
                        (Some(k), Tok::Number(s) | Tok::Ident(s)) => entries.push((k, s.into())),
                        (_, tok @ Tok::Punct(b'(' | b'[' | b'{')) => {
                            self.skip_group(Token { tok, line: v.line })?
                        }
                        _ => {}
                    }
                }
                Tok::Ident(word) => key = Some(word.into()),
                _ => key = None,
            }
        }
    }

    fn layer(&mut self) -> Result<(), ImportError> {
        if self.peek_is(Tok::Punct(b'('))? {
            for (key, value) in self.metadata()? {
                if key == "upAxis" && value != "Y" {
                    log::warn!(
                        "{}: layer upAxis is {value:?}; not applied (use --up z)",
                        self.path.display()
                    );
                } else if key == "metersPerUnit" {
                    log::info!(
                        "{}: metersPerUnit = {value}; not applied (use --scale)",
                        self.path.display()
                    );
                }
            }
        }
        while let Some(t) = self.lex.next().map_err(|(l, p)| self.err(l, p))? {
            match t.tok {
                Tok::Ident("def" | "over" | "class") => self.prim(t, 0)?,
                Tok::Punct(b';') => {}
                tok => {
                    let problem = format!(
                        "expected a prim (def, over or class), found {}",
                        tok.describe()
                    );
                    return Err(self.err(t.line, problem));
                }
            }
        }
        Ok(())
    }

    /// A prim after its specifier `spec` (`def`, `over`, `class`).
    fn prim(&mut self, spec: Token<'a>, depth: usize) -> Result<(), ImportError> {
        if depth >= MAX_DEPTH {
            return Err(self.err(
                spec.line,
                format!("prims nested more than {MAX_DEPTH} deep"),
            ));
        }
        let mut t = self.next("a prim type or name")?;
        let mut type_name = "";
        if let Tok::Ident(word) = t.tok {
            type_name = word;
            t = self.next("a prim name")?;
        }
        let Tok::Str(name) = t.tok else {
            let problem = format!("expected a quoted prim name, found {}", t.tok.describe());
            return Err(self.err(t.line, problem));
        };
        if self.peek_is(Tok::Punct(b'('))? {
            self.metadata()?;
        }
        self.expect(b'{')?;
        let curves = spec.tok == Tok::Ident("def") && type_name == "BasisCurves";
        let mut prim = curves.then(|| CurvesPrim {
            name: name.into_owned(),
            line: spec.line,
            ..CurvesPrim::default()
        });
        loop {
            let t = self.next(&format!(
                "`}}` to close the prim opened on line {}",
                spec.line
            ))?;
            match t.tok {
                Tok::Punct(b'}') => break,
                Tok::Punct(b';') => {}
                Tok::Ident("def" | "over" | "class") => self.prim(t, depth + 1)?,
                Tok::Ident("reorder") => {
                    // `reorder nameChildren = [...]` / `reorder properties = [...]`.
                    self.next("nameChildren or properties")?;
                    self.expect(b'=')?;
                    self.skip_value()?;
                }
                Tok::Ident("variantSet") => {
                    self.next("a variant set name")?;
                    self.expect(b'=')?;
                    let open = self.expect(b'{')?;
                    self.skip_group(Token {
                        tok: Tok::Punct(b'{'),
                        line: open,
                    })?;
                }
                Tok::Ident(_) => self.property(t, prim.as_mut())?,
                tok => {
                    let problem =
                        format!("expected a property or a prim, found {}", tok.describe());
                    return Err(self.err(t.line, problem));
                }
            }
        }
        match prim {
            Some(p) => self.finish(p),
            None => Ok(()),
        }
    }

    /// A property whose first word `first` was read: `[qualifiers] type[[]] name [= value]
    /// [(metadata)]`. Values of the attributes a `BasisCurves` prim needs are kept in `prim`.
    fn property(
        &mut self,
        first: Token<'a>,
        prim: Option<&mut CurvesPrim>,
    ) -> Result<(), ImportError> {
        let qualifiers = [
            "custom", "uniform", "varying", "config", "prepend", "append", "add", "delete",
        ];
        let mut word = first;
        while matches!(word.tok, Tok::Ident(w) if qualifiers.contains(&w)) {
            word = self.next("a property type")?;
        }
        if !matches!(word.tok, Tok::Ident(_)) {
            let problem = format!("expected a property type, found {}", word.tok.describe());
            return Err(self.err(word.line, problem));
        }
        if self.peek_is(Tok::Punct(b'['))? {
            self.next("`[`")?;
            self.expect(b']')?;
        }
        let t = self.next("a property name")?;
        let Tok::Ident(name) = t.tok else {
            let problem = format!("expected a property name, found {}", t.tok.describe());
            return Err(self.err(t.line, problem));
        };
        let line = t.line;
        let mut value = None;
        if self.peek_is(Tok::Punct(b'='))? {
            self.next("`=`")?;
            value = match (&prim, name) {
                (Some(_), "curveVertexCounts") => Some(Value::Ints(self.ints()?)),
                (Some(_), n) if n.ends_with(":indices") && n.starts_with("primvars:") => {
                    Some(Value::Ints(self.ints()?))
                }
                (Some(_), "points" | "primvars:displayColor") => Some(Value::Vec3s(self.vec3s()?)),
                (Some(_), "widths" | "primvars:widths" | "primvars:displayOpacity") => {
                    Some(Value::Floats(self.floats()?))
                }
                (Some(_), "type" | "basis" | "wrap") => Some(Value::Token(self.token()?)),
                _ => {
                    self.skip_value()?;
                    None
                }
            };
        }
        let mut interpolation = None;
        if self.peek_is(Tok::Punct(b'('))? {
            let meta = self.metadata()?;
            interpolation = meta
                .into_iter()
                .find(|(k, _)| k == "interpolation")
                .map(|(_, v)| v);
        }
        let Some(prim) = prim else { return Ok(()) };
        let primvar = |values| Primvar {
            values,
            interpolation: interpolation.clone(),
            line,
        };
        let primvar3 = |values| Primvar {
            values,
            interpolation: interpolation.clone(),
            line,
        };
        match (name, value) {
            ("points.timeSamples", _) => prim.animated_points = Some(line),
            ("curveVertexCounts", Some(Value::Ints(v))) => prim.counts = Some((v, line)),
            ("points", Some(Value::Vec3s(v))) => prim.points = Some((v, line)),
            ("primvars:displayColor", Some(Value::Vec3s(v))) => prim.colors = Some(primvar3(v)),
            ("widths", Some(Value::Floats(v))) => prim.widths = Some(primvar(v)),
            ("primvars:widths", Some(Value::Floats(v))) => prim.primvar_widths = Some(primvar(v)),
            ("primvars:displayOpacity", Some(Value::Floats(v))) => prim.opacity = Some(primvar(v)),
            (n, Some(Value::Ints(v))) => {
                let base = n.trim_end_matches(":indices").to_owned();
                prim.indices.push((base, v));
            }
            (n, Some(Value::Token(v))) => prim.tokens.push((n.into(), v, line)),
            _ => {}
        }
        Ok(())
    }

    /// `[a, b, …]` of numbers (trailing comma allowed), each through `parse`.
    fn list<T>(
        &mut self,
        what: &str,
        mut item: impl FnMut(&mut Self) -> Result<T, ImportError>,
    ) -> Result<Vec<T>, ImportError> {
        if self.peek_is(Tok::Ident("None"))? {
            self.next("None")?;
            return Ok(Vec::new());
        }
        self.expect(b'[')?;
        let mut out = Vec::new();
        loop {
            if self.peek_is(Tok::Punct(b']'))? {
                self.next("`]`")?;
                return Ok(out);
            }
            out.push(item(self)?);
            let t = self.next(&format!("`,` or `]` in the {what} list"))?;
            match t.tok {
                Tok::Punct(b',') => {}
                Tok::Punct(b']') => return Ok(out),
                tok => {
                    let problem = format!(
                        "expected `,` or `]` in the {what} list, found {}",
                        tok.describe()
                    );
                    return Err(self.err(t.line, problem));
                }
            }
        }
    }

    fn number<T: std::str::FromStr>(
        &mut self,
        what: &str,
    ) -> Result<(T, &'a str, usize), ImportError> {
        let t = self.next(what)?;
        if let Tok::Number(s) = t.tok {
            if let Ok(v) = s.parse::<T>() {
                return Ok((v, s, t.line));
            }
        }
        Err(self.err(
            t.line,
            format!("expected {what}, found {}", t.tok.describe()),
        ))
    }

    fn float(&mut self) -> Result<f32, ImportError> {
        let (v, text, line) = self.number::<f32>("a number")?;
        if !v.is_finite() {
            return Err(self.err(line, format!("non-finite value `{text}`")));
        }
        Ok(v)
    }

    fn ints(&mut self) -> Result<Vec<i64>, ImportError> {
        self.list("integer", |p| Ok(p.number::<i64>("an integer")?.0))
    }

    /// A list of floats, or a single float (a constant value).
    fn floats(&mut self) -> Result<Vec<f32>, ImportError> {
        if matches!(
            self.peek()?,
            Some(Token {
                tok: Tok::Number(_),
                ..
            })
        ) {
            return Ok(vec![self.float()?]);
        }
        self.list("number", Self::float)
    }

    fn vec3s(&mut self) -> Result<Vec<Vec3>, ImportError> {
        self.list("(x, y, z)", |p| {
            p.expect(b'(')?;
            let x = p.float()?;
            p.expect(b',')?;
            let y = p.float()?;
            p.expect(b',')?;
            let z = p.float()?;
            p.expect(b')')?;
            Ok(Vec3::new(x, y, z))
        })
    }

    fn token(&mut self) -> Result<String, ImportError> {
        let t = self.next("a quoted token")?;
        match t.tok {
            Tok::Str(s) => Ok(s.into_owned()),
            tok => Err(self.err(
                t.line,
                format!("expected a quoted token, found {}", tok.describe()),
            )),
        }
    }

    /// Converts one prim to polylines and appends them to `out`.
    fn finish(&mut self, mut p: CurvesPrim) -> Result<(), ImportError> {
        let prim = format!("BasisCurves \"{}\"", p.name);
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
                        .map_or(super::DEFAULT_COLOR, |c| curves.sample(c, &at, s, t)),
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

pub(super) fn parse(bytes: &[u8], path: &Path) -> Result<Imported, ImportError> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let line = 1 + bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        ImportError::Usda {
            path: path.into(),
            line,
            problem: "the file is not UTF-8 text".into(),
        }
    })?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if !has_header(text.as_bytes()) {
        return Err(ImportError::Usda {
            path: path.into(),
            line: 1,
            problem: "missing the `#usda 1.0` header".into(),
        });
    }
    let mut parser = Parser {
        lex: Lexer::new(text),
        path,
        out: Imported::default(),
    };
    parser.layer()?;
    if parser.out.points.is_empty() {
        let line = parser.lex.line();
        return Err(parser.err(
            line,
            "no `def BasisCurves` prim with curves in the file".into(),
        ));
    }
    Ok(parser.out)
}

/// The groom as one linear `BasisCurves` prim with per-vertex widths, displayColor and
/// displayOpacity. Floats are written in Rust's shortest round-trip form, so reading the text
/// back gives the same points, widths and colors bit for bit.
pub(super) fn encode(groom: &Groom) -> String {
    let mut s = String::with_capacity(64 + groom.points.len() * 64);
    s.push_str("#usda 1.0\n(\n    doc = \"written by vkhair: fiber diameters as widths\"\n    upAxis = \"Y\"\n)\n\n");
    s.push_str("def BasisCurves \"Hair\"\n{\n    uniform token type = \"linear\"\n    uniform token wrap = \"nonperiodic\"\n");
    let counts: Vec<String> = (0..groom.strand_count())
        .map(|i| (groom.segments(i) + 1).to_string())
        .collect();
    let _ = writeln!(s, "    int[] curveVertexCounts = [{}]", counts.join(", "));
    let v3 = |v: &Vec3| format!("({:?}, {:?}, {:?})", v.x, v.y, v.z);
    let vertex = "(\n        interpolation = \"vertex\"\n    )";
    let list = |items: Vec<String>| items.join(", ");
    let _ = writeln!(
        s,
        "    point3f[] points = [{}]",
        list(groom.points.iter().map(v3).collect())
    );
    let _ = writeln!(
        s,
        "    float[] widths = [{}] {vertex}",
        list(groom.thickness.iter().map(|t| format!("{t:?}")).collect())
    );
    let _ = writeln!(
        s,
        "    color3f[] primvars:displayColor = [{}] {vertex}",
        list(groom.colors.iter().map(v3).collect())
    );
    let opacity = groom
        .transparency
        .iter()
        .map(|t| format!("{:?}", 1.0 - t))
        .collect();
    let _ = writeln!(
        s,
        "    float[] primvars:displayOpacity = [{}] {vertex}",
        list(opacity)
    );
    s.push_str("}\n");
    s
}
