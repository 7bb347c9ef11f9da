//! Writing a groom as USD: one linear `BasisCurves` prim `/Hair` with per-vertex widths and
//! displayColor, displayOpacity when some point is not opaque, in a y-up centimetre stage
//! (`metersPerUnit = 0.01`), which Blender, Houdini and Maya import at the right size.
//!
//! `.usdc` and `.usdz` are written by the `openusd` crate from one `sdf::Data` layer. `.usda` is
//! written here, because the crate's text writer prints `-0.0` as `0.0`; Rust's shortest
//! round-trip float form keeps every bit, so `.hair -> .usda -> .hair` is lossless for points,
//! thickness and colors (transparency goes through `1 - opacity`, exact for 0 and 1 only).

use std::fmt::Write as _;
use std::io::Cursor;

use glam::Vec3;
use openusd::gf;
use openusd::sdf::{self, SpecType, Specifier, Value, Variability};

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

/// The same layer as [`encode_usda`], as crate data.
fn layer(groom: &Groom) -> Result<sdf::Data, String> {
    let e = |e: anyhow::Error| format!("{e:#}");
    let mut data = sdf::Data::new();
    let root = data.create_spec(sdf::Path::abs_root(), SpecType::PseudoRoot);
    root.add("primChildren", Value::TokenVec(vec!["Hair".into()]));
    root.add("defaultPrim", Value::Token("Hair".into()));
    root.add("documentation", Value::String(DOC.into()));
    root.add("metersPerUnit", Value::Double(0.01));
    root.add("upAxis", Value::Token("Y".into()));
    let hair = sdf::path("/Hair").map_err(e)?;
    let v3 = |v: &[Vec3]| -> Vec<gf::Vec3f> {
        v.iter()
            .map(|p| gf::Vec3f {
                x: p.x,
                y: p.y,
                z: p.z,
            })
            .collect()
    };
    let counts = (0..groom.strand_count())
        .map(|i| i32::try_from(groom.segments(i) + 1).map_err(|_| "a strand has over 2^31 points"))
        .collect::<Result<Vec<i32>, _>>()?;
    let mut attrs: Vec<(&str, &str, Value, Option<&str>, bool)> = vec![
        ("type", "token", Value::Token("linear".into()), None, true),
        (
            "wrap",
            "token",
            Value::Token("nonperiodic".into()),
            None,
            true,
        ),
        (
            "curveVertexCounts",
            "int[]",
            Value::IntVec(counts),
            None,
            false,
        ),
        (
            "points",
            "point3f[]",
            Value::Vec3fVec(v3(&groom.points)),
            None,
            false,
        ),
        (
            "widths",
            "float[]",
            Value::FloatVec(groom.thickness.clone()),
            Some("vertex"),
            false,
        ),
        (
            "primvars:displayColor",
            "color3f[]",
            Value::Vec3fVec(v3(&groom.colors)),
            Some("vertex"),
            false,
        ),
    ];
    if groom.transparency.iter().any(|&t| t != 0.0) {
        let opacity = groom.transparency.iter().map(|t| 1.0 - t).collect();
        attrs.push((
            "primvars:displayOpacity",
            "float[]",
            Value::FloatVec(opacity),
            Some("vertex"),
            false,
        ));
    }
    let names = attrs.iter().map(|a| a.0.into()).collect();
    let prim = data.create_spec(hair.clone(), SpecType::Prim);
    prim.add("specifier", Value::Specifier(Specifier::Def));
    prim.add("typeName", Value::Token("BasisCurves".into()));
    prim.add("propertyChildren", Value::TokenVec(names));
    for (name, ty, value, interpolation, uniform) in attrs {
        let spec = data.create_spec(hair.append_property(name).map_err(e)?, SpecType::Attribute);
        spec.add("typeName", Value::Token(ty.into()));
        spec.add("default", value);
        if uniform {
            spec.add("variability", Value::Variability(Variability::Uniform));
        }
        if let Some(i) = interpolation {
            spec.add("interpolation", Value::Token(i.into()));
        }
    }
    Ok(data)
}

/// The groom as a binary `.usdc` layer.
pub(in crate::hair::import) fn encode_usdc(groom: &Groom) -> Result<Vec<u8>, String> {
    let data = layer(groom)?;
    let mut out = Cursor::new(Vec::new());
    openusd::usdc::CrateWriter::write(&data, &mut out).map_err(|e| format!("{e:#}"))?;
    Ok(out.into_inner())
}

/// The groom as a `.usdz` package holding one `.usdc` layer.
pub(in crate::hair::import) fn encode_usdz(groom: &Groom) -> Result<Vec<u8>, String> {
    let layer = encode_usdc(groom)?;
    let mut zip = openusd::usdz::ArchiveWriter::new(Cursor::new(Vec::new()));
    let e = |e: anyhow::Error| format!("{e:#}");
    zip.add_layer("hair.usdc", &layer).map_err(e)?;
    Ok(zip.finish().map_err(e)?.into_inner())
}
