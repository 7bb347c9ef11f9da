//! Writing a groom as USD: one linear `BasisCurves` prim `/Hair` with per-vertex widths and
//! displayColor, displayOpacity when some point is not opaque, in a y-up centimetre stage
//! (`metersPerUnit = 0.01`), which Blender, Houdini and Maya import at the right size.
//!
//! The `.usda` text is written here, because the crate's text writer prints `-0.0` as `0.0`;
//! Rust's shortest round-trip float form keeps every bit, so `.hair -> .usda -> .hair` is
//! lossless for points, thickness and colors (transparency goes through `1 - opacity`, exact
//! for 0 and 1 only). A `.usdz` is that layer packaged by the crate; `.usdc` is not written
//! (see [`NO_USDC`]).

use std::fmt::Write as _;
use std::io::Cursor;

use glam::Vec3;

use crate::hair::groom::Groom;

const DOC: &str = "written by vkhair: widths are fiber diameters";

/// The groom as a `.usda` text layer.
pub(in crate::hair::import) fn encode_usda(groom: &Groom) -> String {
    let mut s = String::with_capacity(256 + groom.points.len() * 64);
    let _ = write!(
        s,
        "#usda 1.0\n(\n    defaultPrim = \"Hair\"\n    doc = \"{DOC}\"\n"
    );
    s.push_str("    metersPerUnit = 0.01\n    upAxis = \"Y\"\n)\n\ndef BasisCurves \"Hair\"\n{\n");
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
    let thickness = groom.thickness.iter().copied();
    list(&mut s, "float[] widths", thickness, f1);
    s.push_str(vertex);
    let colors = groom.colors.iter();
    list(&mut s, "color3f[] primvars:displayColor", colors, v3);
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

/// `.usdc` is not written: openusd 0.6's crate writer stores `primChildren` and `properties`
/// as `token[]` where Pixar's USD reads only a `TfTokenVector`, so Blender, Houdini and Maya
/// would open the file empty (fixed in openusd 0.8, which needs rustc 1.96).
pub(in crate::hair::import) const NO_USDC: &str = "writing binary USD needs openusd 0.8 (rustc \
    1.96): 0.6 writes files Pixar's USD opens empty; write .usda or .usdz instead";

/// The groom as a `.usdz` package holding the [`encode_usda`] layer (USDZ allows text layers).
pub(in crate::hair::import) fn encode_usdz(groom: &Groom) -> Result<Vec<u8>, String> {
    let layer = encode_usda(groom);
    let mut zip = openusd::usdz::ArchiveWriter::new(Cursor::new(Vec::new()));
    let e = |e: anyhow::Error| format!("{e:#}");
    zip.add_layer("hair.usda", layer.as_bytes()).map_err(e)?;
    Ok(zip.finish().map_err(e)?.into_inner())
}
