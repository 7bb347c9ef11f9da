//! Groom import: every format round-trips, AMD's TressFX files match their `.hair` conversions,
//! malformed files give clear errors (never a panic), `.usda` curves are evaluated, options apply.
//! USD files written by Pixar's own library are checked in `import_usd.rs`.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use glam::Vec3;
use vkhair::hair::import::{
    decode, detect_format, encode, read_groom, GroomFormat, ImportError, ImportOptions, UpAxis,
    DEFAULT_COLOR, DEFAULT_THICKNESS,
};
use vkhair::hair::{read_hair_file, Groom};

/// `lens[i]` points for strand i, distinct values everywhere (including a -0.0).
fn groom(lens: &[usize]) -> Groom {
    let mut g = Groom::new();
    for (s, &n) in lens.iter().enumerate() {
        for j in 0..n {
            let k = g.points.len() as f32;
            let z = if k == 0.0 { -0.0 } else { 0.1 * k - 3.7 };
            g.points
                .push(Vec3::new(s as f32 * 1.25, j as f32 * 0.3 + 0.01 * k, z));
            g.thickness.push(0.02 + 0.001 * k);
            g.transparency.push(if j == n - 1 { 1.0 } else { 0.0 });
            g.colors.push(Vec3::new(0.1, 0.2 + 0.01 * k, 0.9));
        }
        g.end_strand();
    }
    g.validate().unwrap();
    g
}

fn enc(g: &Groom, f: GroomFormat) -> Vec<u8> {
    encode(g, f, "test", Path::new("mem")).unwrap()
}

fn dec(bytes: &[u8], name: &str) -> Result<Groom, ImportError> {
    let path = Path::new(name);
    let format = detect_format(path, bytes)?;
    decode(bytes, path, format, &ImportOptions::default())
}

fn err(bytes: &[u8], name: &str) -> String {
    match dec(bytes, name) {
        Ok(_) => panic!("{name}: expected an error"),
        Err(e) => {
            let text = e.to_string();
            assert!(
                text.starts_with(name),
                "`{text}` does not start with {name}"
            );
            text
        }
    }
}

fn assert_contains(text: &str, parts: &[&str]) {
    for p in parts {
        assert!(text.contains(p), "`{text}` does not mention `{p}`");
    }
}

/// Bits of the coordinates: exact comparison that keeps -0.0 apart.
fn bits(points: &[Vec3]) -> Vec<[u32; 3]> {
    points
        .iter()
        .map(|p| p.to_array().map(f32::to_bits))
        .collect()
}

#[test]
fn every_format_round_trips() {
    let ragged = groom(&[2, 5, 3, 7]);
    let uniform = groom(&[4, 4, 4]);
    let neutral = "groom.bin"; // detection by content alone
    let hair = dec(&enc(&ragged, GroomFormat::Hair), neutral).unwrap();
    assert_eq!(hair, ragged);
    for f in [GroomFormat::Tfx3, GroomFormat::Tfx4] {
        let bytes = enc(&uniform, f);
        assert_eq!(detect_format(Path::new(neutral), &bytes).unwrap(), f);
        let g = dec(&bytes, neutral).unwrap();
        assert_eq!(bits(&g.points), bits(&uniform.points), "{f}");
        assert_eq!(g.strand_offsets, uniform.strand_offsets);
        assert!(g.thickness.iter().all(|&t| t == DEFAULT_THICKNESS));
        assert!(g.colors.iter().all(|&c| c == DEFAULT_COLOR));
        assert!(g.transparency.iter().all(|&t| t == 0.0));
    }
    let e = encode(&ragged, GroomFormat::Tfx4, "", Path::new("out.tfx")).unwrap_err();
    assert_contains(
        &e.to_string(),
        &["out.tfx", "same point count", "strand 1 has 5"],
    );

    let bytes = enc(&ragged, GroomFormat::UscData);
    assert_eq!(
        detect_format(Path::new(neutral), &bytes).unwrap(),
        GroomFormat::UscData
    );
    let g = dec(&bytes, neutral).unwrap();
    assert_eq!(bits(&g.points), bits(&ragged.points));
    assert_eq!(g.strand_offsets, ragged.strand_offsets);

    let bytes = enc(&ragged, GroomFormat::Usda);
    assert_eq!(
        detect_format(Path::new(neutral), &bytes).unwrap(),
        GroomFormat::Usda
    );
    let g = dec(&bytes, neutral).unwrap();
    assert_eq!(bits(&g.points), bits(&ragged.points));
    assert_eq!(g.strand_offsets, ragged.strand_offsets);
    assert_eq!(g.thickness, ragged.thickness);
    assert_eq!(g.colors, ragged.colors);
    assert_eq!(g.transparency, ragged.transparency); // 0 and 1 are exact through 1 - opacity

    // Through files, with read_groom.
    let dir = scratch("round-trip");
    for f in GroomFormat::ALL {
        let g = if matches!(f, GroomFormat::Tfx3 | GroomFormat::Tfx4) {
            &uniform
        } else {
            &ragged
        };
        let path = dir.join(format!("g{f:?}.{}", f.extension()));
        if f == GroomFormat::Usdc {
            // Read only (see `encode`): the refusal is one line naming the file.
            let e = vkhair::hair::import::write_groom(&path, g, f, "info").unwrap_err();
            assert_contains(&e.to_string(), &["gUsdc.usdc: cannot write", "openusd 0.8"]);
            continue;
        }
        vkhair::hair::import::write_groom(&path, g, f, "info").unwrap();
        let (back, format) = read_groom(&path).unwrap();
        assert_eq!(format, f);
        assert_eq!(bits(&back.points), bits(&g.points));
    }
}

fn scratch(name: &str) -> PathBuf {
    let dir = common::manifest_dir()
        .join("target/import-tests")
        .join(name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The groom of AMD's `.tfx` files, concatenated in order.
fn tfx_groom(names: &[&str]) -> Option<Groom> {
    let mut all: Option<Groom> = None;
    for name in names {
        let path = common::tressfx(&format!("original/{name}"))?;
        let (g, format) = read_groom(&path).unwrap();
        assert!(matches!(format, GroomFormat::Tfx3 | GroomFormat::Tfx4));
        match &mut all {
            None => all = Some(g),
            Some(a) => {
                let base = a.points.len() as u32;
                a.points.extend(g.points);
                let offsets = g.strand_offsets[1..].iter().map(|o| o + base);
                a.strand_offsets.extend(offsets);
            }
        }
    }
    all
}

fn assert_matches_hair(names: &[&str], hair: &str, strands: usize, per_strand: usize) {
    let Some(g) = tfx_groom(names) else { return };
    let Some(hair) = common::tressfx(hair) else {
        return;
    };
    let reference = read_hair_file(&hair).unwrap();
    assert_eq!(g.strand_count(), strands);
    assert_eq!(g.point_count(), strands * per_strand);
    assert_eq!(g.strand_offsets, reference.strand_offsets);
    // The .hair files were converted from these positions: bit for bit.
    assert_eq!(bits(&g.points), bits(&reference.points), "{names:?}");
}

#[test]
fn amd_ponytail_matches_its_hair_conversion() {
    let parts = ["front_top.tfx", "side.tfx", "back.tfx", "tail.tfx"];
    assert_matches_hair(&parts, "ponytail_tressfx.hair", 4807, 16);
}

#[test]
fn amd_tfx_files_match_their_hair_conversions() {
    assert_matches_hair(&["TestHair1.tfx"], "testhair1_tressfx.hair", 10027, 4);
    assert_matches_hair(&["bear.tfx"], "bear_tressfx.hair", 48113, 4);
    assert_matches_hair(
        &["Ratboy_mohawk.tfx"],
        "ratboy_mohawk_tressfx.hair",
        2228,
        32,
    );
    if let Some(p) = common::tressfx("original/Ratboy_mohawk.tfx") {
        assert_eq!(read_groom(&p).unwrap().1, GroomFormat::Tfx4);
    }
}

/// A change to a file's bytes.
type Mutation = Box<dyn Fn(&mut Vec<u8>)>;

fn put(bytes: &mut [u8], at: usize, v: [u8; 4]) {
    bytes[at..at + 4].copy_from_slice(&v);
}

#[test]
fn malformed_tfx_files_are_clear_errors() {
    let g = groom(&[3, 3]);
    for (f, offset_field, stride) in [(GroomFormat::Tfx3, 144, 12), (GroomFormat::Tfx4, 12, 16)] {
        let good = enc(&g, f);
        let start = u32::from_le_bytes(good[offset_field..offset_field + 4].try_into().unwrap());
        let name = "bad.tfx";
        let cases: Vec<(Mutation, Vec<&str>)> = vec![
            (
                Box::new(|b| b.truncate(b.len() - 5)),
                vec!["need", "strand 1 onward missing"],
            ),
            (
                Box::new(|b| put(b, 4, 3u32.to_le_bytes())),
                vec!["3 strands", "strand 2 onward"],
            ),
            (
                Box::new(|b| put(b, 4, 0x7FFF_FFFFu32.to_le_bytes())),
                vec!["2147483647 strands"],
            ),
            (
                Box::new(|b| put(b, 8, 0x7FFF_FFFFu32.to_le_bytes())),
                vec!["2147483647 vertices"],
            ),
            (
                Box::new(|b| put(b, 4, u32::MAX.to_le_bytes())),
                vec!["4294967295 strands"],
            ),
            (
                Box::new(|b| put(b, 4, 0u32.to_le_bytes())),
                vec!["numHairStrands is 0"],
            ),
            (
                Box::new(|b| put(b, 8, 1u32.to_le_bytes())),
                vec!["numVerticesPerStrand is 1"],
            ),
            (
                Box::new(move |b| put(b, offset_field, 4u32.to_le_bytes())),
                vec!["points into the header"],
            ),
            (
                Box::new(|b| put(b, 0, 7.5f32.to_le_bytes())),
                vec!["version field is 7.5"],
            ),
            (
                Box::new(move |b| put(b, start as usize + stride + 4, f32::NAN.to_le_bytes())),
                vec!["strand 0", "point 1", "non-finite", "NaN"],
            ),
            (
                Box::new(move |b| put(b, start as usize + 4 * stride, f32::INFINITY.to_le_bytes())),
                vec!["strand 1", "point 1", "non-finite"],
            ),
            (Box::new(|b| b.truncate(3)), vec!["too short"]),
        ];
        for (i, (mutate, expect)) in cases.iter().enumerate() {
            let mut bytes = good.clone();
            mutate(&mut bytes);
            let text = err(&bytes, name);
            assert_contains(&text, expect);
            assert!(text.contains("TressFX"), "case {i} of {f}: {text}");
        }
    }
    let mut bytes = enc(&g, GroomFormat::Tfx4);
    put(&mut bytes, 16, 1_000_000u32.to_le_bytes());
    assert_contains(
        &err(&bytes, "uv.tfx"),
        &["offsetStrandUV 1000000", "beyond the end"],
    );
    // Bytes after the positions (other TressFX arrays) are allowed.
    let mut bytes = enc(&g, GroomFormat::Tfx3);
    bytes.extend_from_slice(&[0; 24]);
    assert_eq!(dec(&bytes, "extra.tfx").unwrap().point_count(), 6);
}

/// A `.data` file: strands of the given vertex counts, coordinates from a counter.
fn usc(counts: &[i32]) -> Vec<u8> {
    let mut b = (counts.len() as i32).to_le_bytes().to_vec();
    let mut k = 0.0f32;
    for &n in counts {
        b.extend_from_slice(&n.to_le_bytes());
        for _ in 0..n.max(0) * 3 {
            b.extend_from_slice(&k.to_le_bytes());
            k += 0.5;
        }
    }
    b
}

#[test]
fn usc_data_skips_strands_without_segments() {
    let g = dec(&usc(&[1, 3, 0, 2, 1]), "scalp.data").unwrap();
    assert_eq!(g.strand_count(), 2);
    assert_eq!(g.strand_offsets, [0, 3, 5]);
    // Strand 1 of the file starts after strand 0's single vertex (3 floats).
    assert_eq!(g.points[0], Vec3::new(1.5, 2.0, 2.5));
}

#[test]
fn malformed_usc_data_files_are_clear_errors() {
    let name = "bad.data";
    let mut nan = usc(&[2, 2]);
    put(&mut nan, 4 + 4 + 24 + 4 + 12 + 8, f32::NAN.to_le_bytes());
    let mut negative_vertices = usc(&[2, 2]);
    put(&mut negative_vertices, 4 + 28, (-4i32).to_le_bytes());
    let mut absurd = usc(&[2]);
    put(&mut absurd, 0, 0x7FFF_FFFFi32.to_le_bytes());
    let mut absurd_vertices = usc(&[2]);
    put(&mut absurd_vertices, 4, 0x7FFF_FFFFi32.to_le_bytes());
    let mut trailing = usc(&[2, 3]);
    trailing.extend_from_slice(&[1, 2, 3]);
    let mut short = usc(&[2, 3]);
    short.truncate(short.len() - 1);
    let cases: Vec<(Vec<u8>, Vec<&str>)> = vec![
        (nan, vec!["strand 1", "point 1", "non-finite", "NaN"]),
        (negative_vertices, vec!["strand 1", "vertex count is -4"]),
        (absurd, vec!["strand count 2147483647 cannot fit"]),
        (
            absurd_vertices,
            vec!["strand 0", "truncated", "2147483647 vertices"],
        ),
        (usc(&[]), vec!["strand count is 0"]),
        ((-3i32).to_le_bytes().to_vec(), vec!["strand count is -3"]),
        (trailing, vec!["3 unexpected trailing bytes"]),
        (short, vec!["strand 1", "truncated"]),
        (
            usc(&[1, 0, 1]),
            vec!["all 3 strands have fewer than 2 vertices"],
        ),
        (vec![1, 0], vec!["too short"]),
    ];
    for (bytes, expect) in cases {
        let text = err(&bytes, name);
        assert_contains(&text, &expect);
        assert!(text.contains("USC-HairSalon .data"), "{text}");
    }
}

#[test]
fn every_truncated_binary_file_is_an_error() {
    let ragged = groom(&[2, 4, 3]);
    let uniform = groom(&[3, 3, 3]);
    let files = [
        (enc(&uniform, GroomFormat::Tfx3), "t.tfx"),
        (enc(&uniform, GroomFormat::Tfx4), "t.tfx"),
        (enc(&ragged, GroomFormat::UscData), "t.data"),
        (enc(&ragged, GroomFormat::Hair), "t.hair"),
        (enc(&ragged, GroomFormat::Usdz), "t.usdz"),
        // Binary USD as Pixar's library writes it (vkhair writes none, see `encode`).
        (usd_fixture("groom.usdc"), "t.usdc"),
        (usd_fixture("groom.usdz"), "t.usdz"),
    ];
    for (bytes, name) in &files {
        assert!(dec(bytes, name).is_ok());
        for len in 0..bytes.len() {
            for n in [*name, "t.bin"] {
                assert!(dec(&bytes[..len], n).is_err(), "{n}: prefix of {len} bytes");
            }
        }
    }
    // Text: every prefix either loads or fails, never panics; cut before the end it fails.
    let text = enc(&ragged, GroomFormat::Usda);
    let end = text.iter().rposition(|&b| b == b'}').unwrap();
    for len in 0..text.len() {
        let r = dec(&text[..len], "t.usda");
        assert!(len > end || r.is_err(), "prefix of {len} bytes loaded");
    }
}

fn usd_fixture(name: &str) -> Vec<u8> {
    std::fs::read(common::manifest_dir().join("tests/fixtures/usd").join(name)).unwrap()
}

/// A `.usda` layer with one BasisCurves prim whose body is `body`.
fn usda(body: &str) -> Vec<u8> {
    format!("#usda 1.0\n\ndef BasisCurves \"C\"\n{{\n{body}\n}}\n").into_bytes()
}

#[test]
fn blender_style_usda_loads() {
    let text = r#"#usda 1.0
(
    defaultPrim = "Hair"
    doc = """Blender v4.2 # not a comment"""
    metersPerUnit = 1
    upAxis = "Y"
)

def Xform "Hair" (
    kind = "component"
)
{
    matrix4d xformOp:transform = ( (1, 0, 0, 0), (0, 1, 0, 0), (0, 0, 1, 0), (0, 0, 0, 1) )
    uniform token[] xformOpOrder = ["xformOp:transform"]

    def BasisCurves "Curves" (
        prepend apiSchemas = ["MaterialBindingAPI"]
    )
    {
        uniform token type = "cubic"
        uniform token basis = "bspline"
        uniform token wrap = "nonperiodic"
        int[] curveVertexCounts = [5, 4]  # two curves
        float3[] extent = [(0, 0, 0), (1, 4, 0)]
        point3f[] points = [(0, 0, 0), (0, 1, 0), (0, 2, 0), (0, 3, 0), (0, 4, 0),
            (1, 0, 0), (1, 6, 0), (1, 0, 0), (1, 6, 0)]
        float[] widths = [0.1, 0.1, 0.1, 0.1, 0.1, 0.2, 0.2, 0.2, 0.2] (
            interpolation = "vertex"
        )
        rel material:binding = </Hair/Materials/HairMat>
        texCoord2f[] primvars:surface_uv = [(0.5, 0.5), (0.25, 0.25)] (
            interpolation = "uniform"
        )
    }
}
"#;
    let g = dec(text.as_bytes(), "blender.usda").unwrap();
    // Non-periodic B-splines of 5 and 4 vertices: the knots, 3 and 2 points.
    assert_eq!(g.strand_offsets, [0, 3, 5]);
    // Knots (P[i-1] + 4 P[i] + P[i+1]) / 6: y = 1, 2, 3 on the straight first curve; (0 + 24 + 0)
    // / 6 = 4 and (6 + 0 + 6) / 6 = 2 on the zigzag second one; metres (metersPerUnit = 1)
    // become centimetres.
    let expect = [(0.0, 1.0), (0.0, 2.0), (0.0, 3.0), (1.0, 4.0), (1.0, 2.0)];
    for (p, (x, y)) in g.points.iter().zip(expect) {
        assert!(
            (*p - Vec3::new(x, y, 0.0) * 100.0).length() < 1e-4,
            "{:?}",
            g.points
        );
    }
    assert!(g.thickness[..3].iter().all(|&t| (t - 10.0).abs() < 1e-5));
    assert!(g.thickness[3..].iter().all(|&t| (t - 20.0).abs() < 1e-5));
    assert!(g.colors.iter().all(|&c| c == DEFAULT_COLOR));
}

#[test]
fn usda_curve_types_and_interpolations() {
    // Catmull-Rom pinned: the polyline is the control vertices.
    let g = dec(
        &usda(
            r#"uniform token type = "cubic"
        uniform token basis = "catmullRom"
        uniform token wrap = "pinned"
        int[] curveVertexCounts = [3]
        point3f[] points = [(0, 0, 0), (1, 2, 3), (4, 5, 6)]
        float[] widths = [0.5] (interpolation = "constant")"#,
        ),
        "cr.usda",
    )
    .unwrap();
    assert_eq!(
        g.points,
        [
            Vec3::ZERO,
            Vec3::new(1.0, 2.0, 3.0),
            Vec3::new(4.0, 5.0, 6.0)
        ]
    );
    assert_eq!(g.thickness, [0.5; 3]);

    // Bezier (the USD fallback basis): on-curve vertices kept, 1/3 and 2/3 sampled.
    let g = dec(
        &usda(
            r#"int[] curveVertexCounts = [4]
        point3f[] points = [(0, 0, 0), (0, 3, 0), (3, 3, 0), (3, 0, 0)]
        float[] widths = [1, 2] (interpolation = "varying")"#,
        ),
        "bez.usda",
    )
    .unwrap();
    assert_eq!(g.point_count(), 4);
    assert_eq!(
        (g.points[0], g.points[3]),
        (Vec3::ZERO, Vec3::new(3.0, 0.0, 0.0))
    );
    // B(1/3) = (8 P0 + 12 P1 + 6 P2 + P3) / 27 = (0.7778, 2, 0).
    assert!(
        (g.points[1] - Vec3::new(21.0 / 27.0, 2.0, 0.0)).length() < 1e-5,
        "{:?}",
        g.points
    );
    assert!(
        (g.thickness[1] - 4.0 / 3.0).abs() < 1e-6,
        "{:?}",
        g.thickness
    );

    // Linear, uniform widths (inferred from the count), indexed displayColor, two prims.
    let text = r#"#usda 1.0
def BasisCurves "A" {
    uniform token type = "linear"
    int[] curveVertexCounts = [2, 3]
    point3f[] points = [(0, 0, 0), (0, 1, 0), (1, 0, 0), (1, 1, 0), (1, 2, 0)]
    float[] widths = [0.25, 0.5]
    color3f[] primvars:displayColor = [(1, 0, 0), (0, 1, 0)] (interpolation = "uniform")
    int[] primvars:displayColor:indices = [1, 0]
}
def Scope "Other" { def BasisCurves "B" {
    uniform token type = "linear"; uniform token wrap = "periodic"
    int[] curveVertexCounts = [3]
    point3f[] points = [(5, 0, 0), (6, 0, 0), (5, 1, 0)]
} }
"#;
    let g = dec(text.as_bytes(), "two.usda").unwrap();
    assert_eq!(g.strand_offsets, [0, 2, 5, 9]);
    assert_eq!(g.thickness[..5], [0.25, 0.25, 0.5, 0.5, 0.5]);
    assert_eq!(g.thickness[5], DEFAULT_THICKNESS);
    assert_eq!(g.colors[0], Vec3::new(0.0, 1.0, 0.0));
    assert_eq!(g.colors[2], Vec3::new(1.0, 0.0, 0.0));
    assert_eq!(g.points[8], Vec3::new(5.0, 0.0, 0.0)); // the periodic curve closes
}

#[test]
fn malformed_usda_reports_the_line() {
    let counts = "int[] curveVertexCounts = [2]";
    let points = "point3f[] points = [(0, 0, 0), (0, 1, 0)]";
    let linear = "uniform token type = \"linear\"";
    // (body, line of the error in the file (the body starts on line 5) where the text itself is
    // wrong, None where the values are (the prim is named instead), expected words)
    let cases: Vec<(String, Option<usize>, Vec<&str>)> = vec![
        (format!("{linear}\n{counts}\n$"), Some(7), vec!["unexpected character '$'"]),
        (format!("{linear}\n{counts}\npoint3f[] points = [(0, 0, 0), (0, nan, 0)]"), None, vec!["BasisCurves </C>: points: point 1 is not finite"]),
        (format!("{linear}\n{counts}\npoint3f[] points = [(0, 0, 0), (0, 1.2.3, 0)]"), Some(7), vec!["cannot parse"]),
        (format!("{linear}\n{counts}\npoint3f[] points = [(0, 0, 0), (0, 1)]"), Some(7), vec!["a tuple of 2 elements where the type needs 3"]),
        (format!("{linear}\n{counts}\nfloat3 x = (0, 1)\n{points}"), Some(7), vec!["a tuple of 2 elements where the type needs 3"]),
        (format!("{linear}\n{counts}\nmatrix4d m = ((1, 0, 0, 0), (0, 1, 0, 0), (0, 0, 1, 0))\n{points}"), Some(7), vec!["a tuple of 3 elements where the type needs 4"]),
        (format!("{linear}\nint[] curveVertexCounts = [3]\n{points}"), None, vec!["add up to 3 but points has 2"]),
        (format!("{linear}\nint[] curveVertexCounts = [-2, 4]\n{points}"), None, vec!["curve 0", "negative vertex count -2"]),
        (format!("{linear}\nint[] curveVertexCounts = [2147483647]\n{points}"), None, vec!["add up to 2147483647"]),
        (format!("{linear}\nint[] curveVertexCounts = [1, 1]\n{points}"), None, vec!["curve 0 has 1 vertices", "needs at least 2"]),
        (format!("uniform token basis = \"hermite\"\n{counts}\n{points}"), None, vec!["unsupported basis \"hermite\""]),
        (format!("{counts}\n{points}"), None, vec!["curve 0 has 2 vertices", "cubic bezier nonperiodic", "3k + 1"]),
        (format!("{linear}\n{counts}\n{points}\nfloat[] widths = [1, 2, 3]"), None, vec!["widths: 3 values: neither"]),
        (format!("{linear}\n{counts}\n{points}\nfloat[] widths = [1] (interpolation = \"vertex\")"), None, vec!["1 values, but vertex interpolation needs 2"]),
        (format!("{linear}\n{counts}\n{points}\nfloat[] widths = [-1, 1]"), None, vec!["negative or non-finite width -1"]),
        (format!("{linear}\n{counts}\npoint3f[] points.timeSamples = {{ 0: [(0, 0, 0), (0, 1, 0)] }}"), None, vec!["only timeSamples"]),
        (format!("{linear}\n{points}"), None, vec!["BasisCurves </C> has no curveVertexCounts"]),
        (format!("{linear}\nstring s = \"open\n"), Some(6), vec!["newline in a string"]),
        (format!("{linear}\nfloat[] x = [1, (2]\n"), Some(6), vec!["expected `)`", "opened on line 6", "found `]`"]),
        (format!("{linear}\n{counts}\nint[] curveVertexCounts = [2.5]"), Some(7), vec!["cannot parse", "2.5"]),
        // The crate's parser reports the token it last accepted, here the line before the `=`.
        (format!("{linear}\n= 3"), Some(5), vec!["cannot parse", "attribute type expected"]),
        (format!("{linear}\n{counts}\n{points}\ndouble3 xformOp:translate = (1, 2, 3)\nuniform token[] xformOpOrder = [\"xformOp:translate\", \"xformOp:scale\"]"), None, vec!["C.xformOp:scale: xformOpOrder names no authored value"]),
    ];
    for (body, line, expect) in &cases {
        let text = err(&usda(body), "bad.usda");
        let at = line.map(|l| format!(":{l}")).unwrap_or_default();
        assert!(
            text.starts_with(&format!("bad.usda{at}: USD .usda: ")),
            "line {line:?}: {text}"
        );
        assert_eq!(text.lines().count(), 1, "{text}");
        assert_contains(&text, expect);
    }
    let unclosed = b"#usda 1.0\ndef Xform \"X\" {\n  def BasisCurves \"C\" {\n";
    assert_contains(
        &err(unclosed, "open.usda"),
        &["open.usda:4:", "unexpected end of file", "line 3"],
    );
    assert_contains(
        &err(b"def Xform \"X\" {}", "nohead.usda"),
        &["nohead.usda:1:", "#usda 1.0"],
    );
    assert_contains(
        &err(b"#usda 1.0\ndef Xform \"X\" {}\n", "empty.usda"),
        &["no `def BasisCurves`"],
    );
    assert_contains(
        &err(b"#usda 1.0\n\n\xff", "bin.usda"),
        &["bin.usda:3:", "not UTF-8"],
    );
    // Deep enough to overflow the stack of a recursive parser if the guard let it through.
    for repeat in [200, 100_000] {
        let deep = format!("#usda 1.0\n{}", "def X \"a\" {\n".repeat(repeat));
        assert_contains(
            &err(deep.as_bytes(), "deep.usda"),
            &["deep.usda:130:", "nested more than 128 deep"],
        );
        let deep = format!(
            "#usda 1.0\ndef X \"a\" {{ float[] x = {} }}\n",
            "[".repeat(repeat)
        );
        assert_contains(
            &err(deep.as_bytes(), "deep.usda"),
            &["nested more than 128 deep"],
        );
    }
}

#[test]
fn detection_by_content_then_extension() {
    let tfx = enc(&groom(&[2, 2]), GroomFormat::Tfx3);
    assert_eq!(
        detect_format(Path::new("x.data"), &tfx).unwrap(),
        GroomFormat::Tfx3
    );
    let e = detect_format(Path::new("x.obj"), b"v 1 2 3\n")
        .unwrap_err()
        .to_string();
    assert_contains(&e, &["x.obj: unknown groom format", "`obj`"]);
    // Binary USD by its magic whatever the name; `.usd` without it is binary too, as USD
    // writes it, unless the text header says otherwise.
    let crate_magic = b"PXR-USDC\0\0\0\0";
    for name in ["x.usd", "x.bin", "x.usda"] {
        assert_eq!(
            detect_format(Path::new(name), crate_magic).unwrap(),
            GroomFormat::Usdc
        );
    }
    assert_eq!(
        detect_format(Path::new("x.usd"), b"").unwrap(),
        GroomFormat::Usdc
    );
    assert_eq!(
        detect_format(Path::new("x.usd"), b"#usda 1.0\n").unwrap(),
        GroomFormat::Usda
    );
    assert_contains(&err(crate_magic, "x.usd"), &["x.usd: USD .usdc: "]);
    assert_contains(&err(b"PK\x03\x04", "x.usdz"), &["x.usdz: USD .usdz: "]);
    assert_contains(
        &err(b"", "empty.tfx"),
        &["empty.tfx: TressFX .tfx", "too short"],
    );
    assert_contains(&err(b"", "empty.data"), &["too short"]);
    assert_contains(
        &err(b"", "empty.hair"),
        &["too short for the 128-byte header"],
    );
    assert_contains(&err(b"HAIR", "short.tfx"), &["too short"]);
}

#[test]
fn up_axis_and_scale_apply_after_reading() {
    let g = groom(&[3, 3]);
    for f in [
        GroomFormat::Hair,
        GroomFormat::Tfx4,
        GroomFormat::UscData,
        GroomFormat::Usda,
        GroomFormat::Usdz,
    ] {
        let bytes = enc(&g, f);
        let options = ImportOptions {
            scale: 2.0,
            up: UpAxis::Z,
            ..ImportOptions::default()
        };
        let h = decode(&bytes, Path::new("z"), f, &options).unwrap();
        for (a, b) in g.points.iter().zip(&h.points) {
            assert_eq!(*b, Vec3::new(a.x, a.z, -a.y) * 2.0, "{f}");
        }
        // Thickness from the file is a length and scales; the default is in scene units.
        let expect: Vec<f32> = match f {
            GroomFormat::Tfx4 | GroomFormat::UscData => vec![DEFAULT_THICKNESS; 6],
            _ => g.thickness.iter().map(|t| t * 2.0).collect(),
        };
        assert_eq!(h.thickness, expect, "{f}");
    }
    let bytes = enc(&g, GroomFormat::Hair);
    for scale in [0.0, -1.0, f32::NAN, f32::INFINITY] {
        let options = ImportOptions {
            scale,
            up: UpAxis::Y,
            ..ImportOptions::default()
        };
        let e = decode(&bytes, Path::new("s.hair"), GroomFormat::Hair, &options).unwrap_err();
        assert_contains(&e.to_string(), &["s.hair: bad import option: scale"]);
    }
    let options = ImportOptions {
        scale: 1e38,
        up: UpAxis::Y,
        ..ImportOptions::default()
    };
    let e = decode(&bytes, Path::new("big.hair"), GroomFormat::Hair, &options).unwrap_err();
    assert_contains(
        &e.to_string(),
        &["big.hair: invalid groom after import", "not finite"],
    );
    assert_eq!(clap::ValueEnum::from_str("Z", true), Ok(UpAxis::Z));
    assert!(<UpAxis as clap::ValueEnum>::from_str("x", true).is_err());
}

fn vkhair(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_vkhair"))
        .args(args)
        .output()
        .expect("running vkhair")
}

#[test]
fn cli_convert_and_info_on_tfx() {
    let data = common::manifest_dir().join("../shared/data/tressfx");
    if !data.exists() {
        eprintln!(
            "skipping: {} not found (../shared is absent)",
            data.display()
        );
        return;
    }
    let tail = data.join("original/tail.tfx");
    let out = scratch("cli").join("tail.hair");
    let _ = std::fs::remove_file(&out);
    let (tail_s, out_s) = (tail.to_str().unwrap(), out.to_str().unwrap());
    let run = vkhair(&["convert", tail_s, out_s, "--scale", "0.01", "--up", "z"]);
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert_eq!(stdout.lines().count(), 1, "{stdout}");
    assert_contains(
        &stdout,
        &["tail.hair", "255 strands", "4080 points", "TressFX 3 .tfx"],
    );
    let (converted, format) = read_groom(&out).unwrap();
    assert_eq!(format, GroomFormat::Hair);
    let (original, _) = read_groom(&tail).unwrap();
    for (a, b) in original.points.iter().zip(&converted.points) {
        assert_eq!(*b, Vec3::new(a.x, a.z, -a.y) * 0.01);
    }

    let info = vkhair(&["info", tail_s]);
    let text = String::from_utf8_lossy(&info.stdout);
    assert!(
        info.status.success(),
        "{}",
        String::from_utf8_lossy(&info.stderr)
    );
    assert_contains(
        &text,
        &[
            "format:       TressFX 3 .tfx",
            "strands:      255",
            "points:       4080",
            "bounds:",
        ],
    );
    let info = vkhair(&["info", out_s]);
    assert_contains(
        &String::from_utf8_lossy(&info.stdout),
        &[
            "format:       Yuksel .hair",
            "vkhair convert from TressFX 3 .tfx: tail.tfx",
        ],
    );

    let bad = vkhair(&["convert", "/nonexistent/a.tfx", out_s]);
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert_eq!(bad.status.code(), Some(1));
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    assert_contains(&stderr, &["error: /nonexistent/a.tfx: cannot read file"]);
    let wrong = vkhair(&["convert", tail_s, "/tmp/x.tfx"]);
    assert_contains(
        &String::from_utf8_lossy(&wrong.stderr),
        &["/tmp/x.tfx: convert writes .hair, .usda, .usd"],
    );
}

#[test]
fn corrupted_bytes_never_panic() {
    let ragged = groom(&[2, 4, 3]);
    let uniform = groom(&[3, 3]);
    let files = [
        (enc(&uniform, GroomFormat::Tfx3), "c.tfx"),
        (enc(&uniform, GroomFormat::Tfx4), "c.tfx"),
        (enc(&ragged, GroomFormat::UscData), "c.data"),
        (enc(&ragged, GroomFormat::Usda), "c.usda"),
        // Not .usdc/.usdz: openusd 0.6's binary reader allocates whatever count a corrupted
        // file states before reading it, and an allocation beyond memory aborts the process
        // (fixed in openusd 0.8, which needs a newer rustc). Truncated ones are tested above.
    ];
    // Bytes that matter to the readers: counts, float specials, usda syntax.
    let values = [
        0x00, 0x01, 0x7F, 0x80, 0xFF, b'(', b')', b'[', b']', b'"', b'#', b'\n', b'-',
    ];
    let mut state = 0x2545_F491_4F6C_DD1Du64;
    for (bytes, name) in &files {
        for _ in 0..3000 {
            // xorshift: a deterministic spread of positions and values.
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let mut b = bytes.clone();
            let at = (state % b.len() as u64) as usize;
            b[at] = values[(state >> 32) as usize % values.len()];
            let _ = dec(&b, name);
        }
    }
}
