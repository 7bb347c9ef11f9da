//! A pre-pass over `.usda` text before it reaches the `openusd` crate's parser.
//!
//! openusd 0.6.0 is the newest version that builds on the project's toolchain (0.7.0 and later
//! need rustc 1.96), and its text parser has two failure modes no user file may trigger:
//! - it recurses once per nesting level, so a few thousand nested `{`/`[`/`(` overflow the stack
//!   and abort the process (not a catchable panic);
//! - a tuple with fewer elements than its type (`(0, 1)` for a `point3f`) is filled from
//!   uninitialized memory (`parse_tuple`, fixed in 0.7.0), so the file loads with garbage.
//!
//! This pass tokenizes the whole text with the project's own lexer (`lex`), which also gives
//! line-accurate messages for lexical errors, and rejects: nesting deeper than [`MAX_DEPTH`],
//! unbalanced brackets, and, in the value of an attribute whose type has a fixed tuple size
//! (`float3`, `color3f[]`, `matrix4d`, `quatf`, ...), any tuple of another size.

use super::lex::{Lexer, Tok};

/// Deepest nesting of brackets accepted; far beyond what any real layer needs.
pub(super) const MAX_DEPTH: usize = 128;

/// `(line, problem)` of the first problem found.
pub(super) fn check(text: &str) -> Result<(), (usize, String)> {
    let mut lex = Lexer::new(text);
    // Open brackets: (byte, line, tuple arity required inside, elements seen).
    let mut open: Vec<(u8, usize, Option<usize>, usize)> = Vec::new();
    // The last two words, to learn the type of an attribute at its `=` (`type[] name =`).
    let (mut before, mut last): (Option<String>, Option<String>) = (None, None);
    // Tuple arity of the value being read, while inside it, and the nesting depth of its `=`.
    let mut value_arity: Option<usize> = None;
    let mut value_depth = 0;
    while let Some(t) = lex.next()? {
        match t.tok {
            Tok::Punct(c @ (b'(' | b'[' | b'{')) => {
                if open.len() >= MAX_DEPTH {
                    return Err((
                        t.line,
                        format!("brackets nested more than {MAX_DEPTH} deep"),
                    ));
                }
                if let Some(top) = open.last_mut() {
                    top.3 += 1;
                }
                let arity = if c == b'(' { value_arity } else { None };
                open.push((c, t.line, arity, 0));
            }
            Tok::Punct(c @ (b')' | b']' | b'}')) => {
                let want = match c {
                    b')' => b'(',
                    b']' => b'[',
                    _ => b'{',
                };
                let Some((o, line, arity, seen)) = open.pop() else {
                    return Err((t.line, format!("`{}` closes nothing", c as char)));
                };
                if o != want {
                    let problem = format!(
                        "expected `{}` to close the `{}` opened on line {line}, found `{}`",
                        closing(o),
                        o as char,
                        c as char
                    );
                    return Err((t.line, problem));
                }
                if let Some(n) = arity.filter(|&n| n != seen) {
                    let problem = format!("a tuple of {seen} elements where the type needs {n}");
                    return Err((t.line, problem));
                }
                if open.len() <= value_depth {
                    value_arity = None;
                }
            }
            Tok::Punct(b'=') => {
                // The type is the word before the name; in metadata (`interpolation = ...`)
                // that word is a property name, which has no arity.
                value_arity = before.as_deref().and_then(arity);
                value_depth = open.len();
            }
            Tok::Punct(b',') => {}
            Tok::Ident(w) => {
                if let Some(top) = open.last_mut() {
                    top.3 += 1;
                }
                before = last.replace(w.to_owned());
            }
            _ => {
                if let Some(top) = open.last_mut() {
                    top.3 += 1;
                }
            }
        }
    }
    match open.last() {
        Some(&(o, line, _, _)) => Err((
            lex.line(),
            format!(
                "unexpected end of file: `{}` opened on line {line} is not closed",
                o as char
            ),
        )),
        None => Ok(()),
    }
}

fn closing(open: u8) -> char {
    match open {
        b'(' => ')',
        b'[' => ']',
        _ => '}',
    }
}

/// Elements of every innermost tuple of a value of type `ty` (`float3`, `matrix4d`, ...), or
/// `None` for types without fixed tuples. Matrices are tuples of tuples, both of size N.
fn arity(ty: &str) -> Option<usize> {
    let base = ty.trim_end_matches("[]");
    if let Some(n) = base
        .strip_prefix("matrix")
        .and_then(|m| m.strip_suffix('d'))
    {
        return n.parse().ok();
    }
    if base.starts_with("quat") {
        return Some(4);
    }
    let sized = [
        "float", "double", "half", "int", "point", "color", "normal", "vector", "texCoord",
    ];
    let prefix = sized.iter().find(|p| base.starts_with(*p))?;
    base[prefix.len()..]
        .chars()
        .next()
        .and_then(|c| c.to_digit(10))
        .map(|n| n as usize)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tuples_must_fit_their_type_and_metadata_is_not_a_tuple() {
        let ok = "#usda 1.0\ndef X \"a\" {\n  color3f[] c = [(1, 2, 3)] (interpolation = \"uniform\")\n  \
                  matrix4d m = ((1, 0, 0, 0), (0, 1, 0, 0), (0, 0, 1, 0), (0, 0, 0, 1))\n  \
                  float2 f = (1, 2)\n  string s = \"(1, 2)\"\n}\n";
        assert_eq!(check(ok), Ok(()));
        let short = "#usda 1.0\ndef X \"a\" {\n  quatf q = (1, 0, 0)\n}\n";
        assert_eq!(check(short).unwrap_err().0, 3);
        let long = "#usda 1.0\ndef X \"a\" {\n  float2[] f = [(1, 2),\n (1, 2, 3)]\n}\n";
        assert_eq!(check(long).unwrap_err().0, 4);
        assert_eq!(arity("texCoord2f[]"), Some(2));
        assert_eq!(arity("token"), None);
    }
}
