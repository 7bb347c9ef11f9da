//! Tokenizer for USD's text format (`.usda`), enough to walk any layer and read `BasisCurves`.
//!
//! Streaming, one token of lookahead: a layer of millions of points is never held as tokens.
//! Recognised: punctuation `( ) [ ] { } = , ; :`, strings (`"…"`, `'…'` and their triple-quoted
//! multi-line forms, backslash escapes), asset paths (`@…@`, `@@@…@@@`), prim/property paths
//! (`<…>`), numbers (`-1`, `2.5e-3`, also `inf`, `-inf`, `nan` as numbers), identifiers
//! (namespaced and dotted: `primvars:displayColor`, `points.timeSamples`) and `#` comments to the
//! end of the line (the `#usda 1.0` header line is one; `//` and `/* */` comments too). Anything
//! else is an error with its line.

use std::borrow::Cow;

#[derive(Debug, Clone, PartialEq)]
pub(super) enum Tok<'a> {
    Punct(u8),
    Ident(&'a str),
    Number(&'a str),
    /// Decoded text of a quoted string.
    Str(Cow<'a, str>),
    /// `@…@` asset path (without the `@`s).
    Asset(&'a str),
    /// `<…>` path (without the brackets).
    Path(&'a str),
}

impl Tok<'_> {
    /// How the token reads in an error message.
    pub(super) fn describe(&self) -> String {
        match self {
            Tok::Punct(c) => format!("`{}`", *c as char),
            Tok::Ident(s) => format!("`{s}`"),
            Tok::Number(s) => format!("number `{s}`"),
            Tok::Str(s) => format!("string {s:?}"),
            // Escaped like strings: asset paths and paths may span lines, and an error is one.
            Tok::Asset(s) => format!("asset path @{}@", s.escape_debug()),
            Tok::Path(s) => format!("path <{}>", s.escape_debug()),
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub(super) struct Token<'a> {
    pub tok: Tok<'a>,
    /// 1-based line of the token's first character.
    pub line: usize,
}

/// A lexing error: line and what is wrong.
pub(super) type LexError = (usize, String);

pub(super) struct Lexer<'a> {
    text: &'a str,
    pos: usize,
    line: usize,
    peeked: Option<Token<'a>>,
}

fn is_ident_start(c: u8) -> bool {
    c.is_ascii_alphabetic() || c == b'_'
}

fn is_ident(c: u8) -> bool {
    c.is_ascii_alphanumeric() || c == b'_' || c == b':' || c == b'.'
}

impl<'a> Lexer<'a> {
    pub(super) fn new(text: &'a str) -> Lexer<'a> {
        Lexer {
            text,
            pos: 0,
            line: 1,
            peeked: None,
        }
    }

    /// Line of the next token (or of the end of the text).
    pub(super) fn line(&mut self) -> usize {
        match self.peek() {
            Ok(Some(t)) => t.line,
            _ => self.line,
        }
    }

    pub(super) fn peek(&mut self) -> Result<Option<&Token<'a>>, LexError> {
        if self.peeked.is_none() {
            self.peeked = self.lex()?;
        }
        Ok(self.peeked.as_ref())
    }

    pub(super) fn next(&mut self) -> Result<Option<Token<'a>>, LexError> {
        match self.peeked.take() {
            Some(t) => Ok(Some(t)),
            None => self.lex(),
        }
    }

    fn bytes(&self) -> &'a [u8] {
        self.text.as_bytes()
    }

    /// Advances over `n` bytes, counting newlines.
    fn bump(&mut self, n: usize) {
        let end = (self.pos + n).min(self.text.len());
        let newlines = self.bytes()[self.pos..end].iter().filter(|&&b| b == b'\n');
        self.line += newlines.count();
        self.pos = end;
    }

    /// Consumes bytes while `f` holds, returns them.
    fn take_while(&mut self, f: impl Fn(u8) -> bool) -> &'a str {
        let start = self.pos;
        let n = self.bytes()[start..].iter().take_while(|&&b| f(b)).count();
        self.bump(n);
        // Every predicate used stops at ASCII bytes, so both ends are char boundaries.
        &self.text[start..self.pos]
    }

    fn lex(&mut self) -> Result<Option<Token<'a>>, LexError> {
        loop {
            self.take_while(|b| b.is_ascii_whitespace());
            match self.bytes().get(self.pos) {
                None => return Ok(None),
                Some(b'#') => {
                    self.take_while(|b| b != b'\n');
                }
                Some(b'/') if self.bytes()[self.pos..].starts_with(b"//") => {
                    self.take_while(|b| b != b'\n');
                }
                Some(b'/') if self.bytes()[self.pos..].starts_with(b"/*") => {
                    let line = self.line;
                    let Some(len) = self.text[self.pos + 2..].find("*/") else {
                        return Err((line, "unterminated /* comment starting here".into()));
                    };
                    self.bump(len + 4);
                }
                Some(_) => break,
            }
        }
        let line = self.line;
        let rest = &self.bytes()[self.pos..];
        let c = rest[0];
        let next = rest.get(1).copied().unwrap_or(0);
        let tok = match c {
            b'(' | b')' | b'[' | b']' | b'{' | b'}' | b'=' | b',' | b';' | b':' => {
                self.bump(1);
                Tok::Punct(c)
            }
            b'"' | b'\'' => Tok::Str(self.string(c)?),
            b'@' if rest.starts_with(b"@@@") => Tok::Asset(self.delimited(3, "@@@")?),
            b'@' => Tok::Asset(self.delimited(1, "@")?),
            b'<' => Tok::Path(self.delimited(1, ">")?),
            b'0'..=b'9' | b'.' => Tok::Number(self.number()),
            b'-' | b'+' if next.is_ascii_digit() || next == b'.' => Tok::Number(self.number()),
            b'-' | b'+' if is_ident_start(next) => {
                // `-inf`, `-nan`: a sign and a word, judged when the number is parsed.
                let start = self.pos;
                self.bump(1);
                self.take_while(is_ident);
                Tok::Number(&self.text[start..self.pos])
            }
            c if is_ident_start(c) => {
                let word = self.take_while(is_ident);
                match word {
                    "inf" | "nan" => Tok::Number(word),
                    _ => Tok::Ident(word),
                }
            }
            _ => {
                let ch = self.text[self.pos..].chars().next().unwrap_or('?');
                return Err((line, format!("unexpected character {ch:?}")));
            }
        };
        Ok(Some(Token { tok, line }))
    }

    /// Digits, `.`, exponent and signs after an exponent; validated by the caller's `parse`.
    fn number(&mut self) -> &'a str {
        let start = self.pos;
        let bytes = self.bytes();
        let mut end = start + 1;
        while let Some(&b) = bytes.get(end) {
            let after_e = matches!(bytes[end - 1], b'e' | b'E');
            if b.is_ascii_alphanumeric() || b == b'.' || (after_e && (b == b'-' || b == b'+')) {
                end += 1;
            } else {
                break;
            }
        }
        self.bump(end - start);
        &self.text[start..self.pos]
    }

    /// Text between the `open_len`-byte opening delimiter at the cursor and the next `close`.
    fn delimited(&mut self, open_len: usize, close: &str) -> Result<&'a str, LexError> {
        let line = self.line;
        let body_start = self.pos + open_len;
        let Some(len) = self.text[body_start..].find(close) else {
            return Err((
                line,
                format!("unterminated path or asset path (no closing {close})"),
            ));
        };
        let body = &self.text[body_start..body_start + len];
        self.bump(open_len + len + close.len());
        Ok(body)
    }

    /// A quoted string starting at the cursor: single or triple `quote`s, backslash escapes.
    fn string(&mut self, quote: u8) -> Result<Cow<'a, str>, LexError> {
        let line = self.line;
        let triple = self.bytes()[self.pos..].starts_with(&[quote; 3]);
        let q = if triple { 3 } else { 1 };
        let start = self.pos + q;
        let bytes = self.bytes();
        let mut i = start;
        let mut escaped = false;
        loop {
            let Some(&b) = bytes.get(i) else {
                return Err((line, "unterminated string starting here".into()));
            };
            if b == b'\\' {
                escaped = true;
                i += 2;
                continue;
            }
            if !triple && b == b'\n' {
                return Err((
                    line,
                    "newline in a string (use \"\"\" for multi-line text)".into(),
                ));
            }
            if b == quote && bytes[i..].starts_with(&[quote; 3][..q]) {
                break;
            }
            i += 1;
        }
        let raw = &self.text[start..i.min(self.text.len())];
        self.bump(i - self.pos + q);
        Ok(if escaped {
            Cow::Owned(unescape(raw))
        } else {
            Cow::Borrowed(raw)
        })
    }
}

/// Resolves the escapes USD writes (`\n`, `\t`, `\\`, quotes); others keep the escaped char.
fn unescape(raw: &str) -> String {
    let mut out = String::with_capacity(raw.len());
    let mut chars = raw.chars();
    while let Some(c) = chars.next() {
        if c != '\\' {
            out.push(c);
            continue;
        }
        match chars.next() {
            Some('n') => out.push('\n'),
            Some('t') => out.push('\t'),
            Some('r') => out.push('\r'),
            Some(other) => out.push(other),
            None => {}
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn all(text: &str) -> Result<Vec<(Tok<'_>, usize)>, LexError> {
        let mut lexer = Lexer::new(text);
        let mut out = Vec::new();
        while let Some(t) = lexer.next()? {
            out.push((t.tok, t.line));
        }
        Ok(out)
    }

    #[test]
    fn tokens_and_lines() {
        let text = "#usda 1.0\n/* a\n */ // b\n( doc = \"\"\"a\nb\"\"\" )\ndef X \"n\" { # c\n float[] w = [-1, 2.5e-3, -inf] }\n";
        let toks = all(text).unwrap();
        let words: Vec<_> = toks.iter().map(|(t, l)| (t.describe(), *l)).collect();
        assert_eq!(words[0], ("`(`".into(), 4));
        assert_eq!(words[3], ("string \"a\\nb\"".into(), 4));
        assert_eq!(words[5], ("`def`".into(), 6));
        assert!(words.contains(&("number `2.5e-3`".into(), 7)));
        assert!(words.contains(&("number `-inf`".into(), 7)));
        assert_eq!(
            all("rel r = </a/b> @x.usd@ 'q\\'s'").unwrap()[3].0,
            Tok::Path("/a/b")
        );
        assert_eq!(
            all("'q\\'s'").unwrap()[0].0,
            Tok::Str(Cow::Owned("q's".into()))
        );
    }

    #[test]
    fn errors_carry_lines() {
        assert_eq!(all("a\nb\n$").unwrap_err().0, 3);
        assert_eq!(all("x\n\"open").unwrap_err().0, 2);
        assert_eq!(all("@unterminated").unwrap_err().0, 1);
        assert!(all("\"a\\").is_err());
        assert_eq!(all("a\n/* never closed").unwrap_err().0, 2);
    }
}
