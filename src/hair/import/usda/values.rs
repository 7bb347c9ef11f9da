//! Token-level helpers of the `.usda` parser: lookahead, groups, metadata, value lists.

use glam::Vec3;

use super::lex::{Tok, Token};
use super::Parser;
use crate::hair::import::ImportError;

impl<'a> Parser<'a> {
    pub(super) fn peek(&mut self) -> Result<Option<&Token<'a>>, ImportError> {
        let path = self.path;
        self.lex
            .peek()
            .map_err(|(line, problem)| ImportError::Usda {
                path: path.into(),
                line,
                problem,
            })
    }

    pub(super) fn peek_is(&mut self, tok: Tok) -> Result<bool, ImportError> {
        Ok(self.peek()?.is_some_and(|t| t.tok == tok))
    }

    pub(super) fn next(
        &mut self,
        wanted: impl std::fmt::Display,
    ) -> Result<Token<'a>, ImportError> {
        match self.lex.next() {
            Ok(Some(t)) => Ok(t),
            Ok(None) => {
                let line = self.lex.line();
                Err(self.err(line, format!("unexpected end of file, expected {wanted}")))
            }
            Err((line, problem)) => Err(self.err(line, problem)),
        }
    }

    pub(super) fn expect(&mut self, c: u8) -> Result<usize, ImportError> {
        let t = self.next(format_args!("`{}`", c as char))?;
        if t.tok != Tok::Punct(c) {
            let problem = format!("expected `{}`, found {}", c as char, t.tok.describe());
            return Err(self.err(t.line, problem));
        }
        Ok(t.line)
    }

    /// Skips a bracketed group whose opener `open` was just read, checking the nesting.
    pub(super) fn skip_group(&mut self, open: Token<'a>) -> Result<(), ImportError> {
        let closer = |t: &Tok| match t {
            Tok::Punct(b'(') => Some(b')'),
            Tok::Punct(b'[') => Some(b']'),
            Tok::Punct(b'{') => Some(b'}'),
            _ => None,
        };
        let mut stack = vec![(closer(&open.tok).unwrap_or(b')'), open.line)];
        while let Some(&(want, from)) = stack.last() {
            let t = self.next(format_args!(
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
    pub(super) fn skip_value(&mut self) -> Result<(), ImportError> {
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
    pub(super) fn metadata(&mut self) -> Result<Vec<(String, String)>, ImportError> {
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

    /// `[a, b, …]` of numbers (trailing comma allowed), each through `parse`.
    pub(super) fn list<T>(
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
            let t = self.next(format_args!("`,` or `]` in the {what} list"))?;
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

    pub(super) fn number<T: std::str::FromStr>(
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

    pub(super) fn float(&mut self) -> Result<f32, ImportError> {
        let (v, text, line) = self.number::<f32>("a number")?;
        if !v.is_finite() {
            return Err(self.err(line, format!("non-finite value `{text}`")));
        }
        Ok(v)
    }

    pub(super) fn ints(&mut self) -> Result<Vec<i64>, ImportError> {
        self.list("integer", |p| Ok(p.number::<i64>("an integer")?.0))
    }

    /// A list of floats, or a single float (a constant value).
    pub(super) fn floats(&mut self) -> Result<Vec<f32>, ImportError> {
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

    pub(super) fn vec3s(&mut self) -> Result<Vec<Vec3>, ImportError> {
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

    pub(super) fn token(&mut self) -> Result<String, ImportError> {
        let t = self.next("a quoted token")?;
        match t.tok {
            Tok::Str(s) => Ok(s.into_owned()),
            tok => Err(self.err(
                t.line,
                format!("expected a quoted token, found {}", tok.describe()),
            )),
        }
    }
}
