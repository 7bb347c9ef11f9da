//! USD text layers (`.usda`): every `def BasisCurves` prim, concatenated in file order.
//!
//! Read from each `BasisCurves` prim: `curveVertexCounts`, `points`, `widths` (or
//! `primvars:widths`; diameters, as the `.hair` thickness), `primvars:displayColor`,
//! `primvars:displayOpacity` (transparency = 1 - opacity), each primvar with its `interpolation`
//! metadata (`constant`, `uniform`, `varying`, `vertex`; without it the count decides) and
//! optional `:indices`; `type`, `basis` and `wrap` with USD's fallbacks (`cubic`, `bezier`,
//! `nonperiodic`). Cubic curves become polylines on the curve (see `basis`).
//!
//! Files: `lex` (tokenizer), `values` (lookahead, groups, metadata, value lists), this module
//! (the grammar of layers, prims and properties), `prim` (a prim's data to polylines), `basis`.
//!
//! Not applied, by design: `xformOp`s and other prim transforms (points are taken in the prim's
//! own space), references and payloads, variant sets (skipped whole), time samples (a prim whose
//! `points` exist only as `timeSamples` is an error), and the layer's `upAxis` and
//! `metersPerUnit`, which are only logged: pass `--up z` / `--scale` instead.

use std::fmt::Write as _;
use std::path::Path;

use glam::Vec3;

mod basis;
mod lex;
mod prim;
mod values;

use lex::{Lexer, Tok, Token};
use prim::{CurvesPrim, Primvar};

use super::{Groom, ImportError, Imported};

/// Deepest prim nesting we follow; deeper files are rejected instead of exhausting the stack.
const MAX_DEPTH: usize = 128;

pub(super) fn has_header(bytes: &[u8]) -> bool {
    bytes
        .strip_prefix(b"\xEF\xBB\xBF")
        .unwrap_or(bytes)
        .starts_with(b"#usda")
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
            let t = self.next(format_args!(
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

/// The groom as one linear `BasisCurves` prim with per-vertex widths and displayColor, and
/// displayOpacity when some point is not opaque. Floats are written in Rust's shortest
/// round-trip form, so reading the text back gives the same points, widths and colors bit for
/// bit (transparency goes through `1 - opacity`, exact for 0 and 1 only).
pub(super) fn encode(groom: &Groom) -> String {
    let mut s = String::with_capacity(256 + groom.points.len() * 64);
    s.push_str("#usda 1.0\n(\n    doc = \"written by vkhair: widths are fiber diameters\"\n");
    s.push_str("    upAxis = \"Y\"\n)\n\ndef BasisCurves \"Hair\"\n{\n");
    s.push_str("    uniform token type = \"linear\"\n    uniform token wrap = \"nonperiodic\"\n");
    let counts = (0..groom.strand_count()).map(|i| groom.segments(i) + 1);
    list(&mut s, "int[] curveVertexCounts", counts, |s, n| {
        let _ = write!(s, "{n}");
    });
    s.push('\n');
    let v3 = |s: &mut String, v: &Vec3| {
        let _ = write!(s, "({:?}, {:?}, {:?})", v.x, v.y, v.z);
    };
    list(&mut s, "point3f[] points", groom.points.iter(), v3);
    s.push('\n');
    let vertex = " (\n        interpolation = \"vertex\"\n    )\n";
    let f1 = |s: &mut String, v: f32| {
        let _ = write!(s, "{v:?}");
    };
    list(
        &mut s,
        "float[] widths",
        groom.thickness.iter().copied(),
        f1,
    );
    s.push_str(vertex);
    list(
        &mut s,
        "color3f[] primvars:displayColor",
        groom.colors.iter(),
        v3,
    );
    s.push_str(vertex);
    if groom.transparency.iter().any(|&t| t != 0.0) {
        let opacity = groom.transparency.iter().map(|t| 1.0 - t);
        list(&mut s, "float[] primvars:displayOpacity", opacity, f1);
        s.push_str(vertex);
    }
    s.push_str("}\n");
    s
}

/// Appends `    decl = [a, b, …]`, each item written by `f`.
fn list<T>(s: &mut String, decl: &str, items: impl Iterator<Item = T>, f: impl Fn(&mut String, T)) {
    let _ = write!(s, "    {decl} = [");
    for (i, item) in items.enumerate() {
        if i > 0 {
            s.push_str(", ");
        }
        f(s, item);
    }
    s.push(']');
}
