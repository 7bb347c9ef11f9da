//! USD written by Pixar's reference implementation (`tests/fixtures/usd/make_fixtures.py`,
//! `usd-core` from PyPI) loads in all three containers with its transforms, units and up axis
//! applied as Pixar computes them (`expected.json`); grooms written by vkhair as USD (`.usda`,
//! `.usdz`) read back losslessly, through the library and through `vkhair convert`.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use glam::{DVec3, Vec3};
use serde_json::Value;
use vkhair::hair::import::{
    read_groom, read_groom_with, write_groom, GroomFormat, ImportOptions, UpAxis,
};
use vkhair::hair::Groom;

fn fixtures() -> PathBuf {
    common::manifest_dir().join("tests/fixtures/usd")
}

fn expected() -> Value {
    let text = std::fs::read_to_string(fixtures().join("expected.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn f64s(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn vec3s(v: &Value) -> Vec<DVec3> {
    let all = v.as_array().unwrap();
    all.iter().map(|p| DVec3::from_slice(&f64s(p))).collect()
}

/// What vkhair must make of one reference prim: polyline points in scene space (world space
/// from Pixar, then centimetres and y-up), and per polyline point (thickness, color, opacity).
struct Want {
    points: Vec<DVec3>,
    thickness: Vec<f64>,
    colors: Vec<DVec3>,
    opacity: Vec<f64>,
    counts: Vec<usize>,
}

fn want(prim: &Value, cm_per_unit: f64, z_up: bool) -> Want {
    let to_scene = |p: DVec3| {
        let p = p * cm_per_unit;
        if z_up {
            DVec3::new(p.x, p.z, -p.y)
        } else {
            p
        }
    };
    let world: Vec<DVec3> = vec3s(&prim["world_points"])
        .into_iter()
        .map(to_scene)
        .collect();
    let widths = f64s(&prim["widths"]);
    let width_scale = prim["world_scale"].as_f64().unwrap() * cm_per_unit;
    let colors = vec3s(&prim["display_color"]);
    let opacity = match &prim["display_opacity"] {
        Value::Null => None,
        v => Some(f64s(v)),
    };
    let counts: Vec<usize> = f64s(&prim["counts"]).iter().map(|&c| c as usize).collect();
    let mut w = Want {
        points: vec![],
        thickness: vec![],
        colors: vec![],
        opacity: vec![],
        counts: vec![],
    };
    let mut start = 0;
    for (curve, &n) in counts.iter().enumerate() {
        let cv = &world[start..start + n];
        // Linear: the control vertices; a non-periodic uniform B-spline: its interior knots.
        let (pts, vertex): (Vec<DVec3>, Vec<usize>) = match prim["type"].as_str().unwrap() {
            "linear" => (cv.to_vec(), (start..start + n).collect()),
            _ => {
                assert_eq!(
                    prim["basis"], "bspline",
                    "the fixture has no other cubic basis"
                );
                let knots = (1..n - 1).map(|i| (cv[i - 1] + cv[i] * 4.0 + cv[i + 1]) / 6.0);
                (knots.collect(), vec![])
            }
        };
        let constant = |v: &[f64], i: usize| if v.len() == 1 { v[0] } else { v[i] };
        for (k, p) in pts.iter().enumerate() {
            w.points.push(*p);
            let vi = vertex.get(k).copied().unwrap_or(usize::MAX);
            let width = match prim["widths_interpolation"].as_str().unwrap() {
                "constant" => widths[0],
                "vertex" => widths[vi],
                other => panic!("fixture widths interpolation {other}"),
            };
            w.thickness.push(width * width_scale);
            w.colors.push(
                match prim["display_color_interpolation"].as_str().unwrap() {
                    "constant" => colors[0],
                    "uniform" => colors[curve],
                    other => panic!("fixture color interpolation {other}"),
                },
            );
            w.opacity
                .push(opacity.as_ref().map_or(1.0, |o| constant(o, vi)));
        }
        w.counts.push(pts.len());
        start += n;
    }
    w
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-5 * scale.max(1.0)
}

#[test]
fn reference_usd_loads_in_every_container() {
    let e = expected();
    let cm_per_unit = e["meters_per_unit"].as_f64().unwrap() / 0.01;
    let z_up = e["up_axis"] == "Z";
    assert!(
        z_up && cm_per_unit != 1.0,
        "the fixture tests units and axes"
    );
    let prims = e["prims"].as_array().unwrap();
    let wants: Vec<Want> = prims.iter().map(|p| want(p, cm_per_unit, z_up)).collect();
    for (name, format) in [
        ("groom.usda", GroomFormat::Usda),
        ("groom.usdc", GroomFormat::Usdc),
        ("groom.usdz", GroomFormat::Usdz),
    ] {
        let (g, got) = read_groom(&fixtures().join(name)).unwrap();
        assert_eq!(got, format, "{name}");
        let mut offsets = vec![0u32];
        for c in wants.iter().flat_map(|w| &w.counts) {
            offsets.push(offsets.last().unwrap() + *c as u32);
        }
        assert_eq!(g.strand_offsets, offsets, "{name}");
        let size = wants
            .iter()
            .flat_map(|w| &w.points)
            .fold(0.0f64, |m, p| m.max(p.abs().max_element()));
        let flat = |f: fn(&Want) -> Vec<f64>| wants.iter().flat_map(f).collect::<Vec<f64>>();
        let points: Vec<DVec3> = wants.iter().flat_map(|w| w.points.clone()).collect();
        for (i, (a, b)) in g.points.iter().zip(&points).enumerate() {
            let a = a.as_dvec3();
            assert!(
                (0..3).all(|k| close(a[k], b[k], size)),
                "{name}: point {i}: {a} != Pixar's {b}"
            );
        }
        let thickness = flat(|w| w.thickness.clone());
        for (i, (a, b)) in g.thickness.iter().zip(&thickness).enumerate() {
            assert!(
                close(f64::from(*a), *b, 1.0),
                "{name}: thickness {i}: {a} != {b}"
            );
        }
        let colors: Vec<DVec3> = wants.iter().flat_map(|w| w.colors.clone()).collect();
        for (a, b) in g.colors.iter().zip(&colors) {
            assert!(
                (a.as_dvec3() - *b).abs().max_element() < 1e-6,
                "{name}: {a} != {b}"
            );
        }
        let opacity = flat(|w| w.opacity.clone());
        for (a, b) in g.transparency.iter().zip(&opacity) {
            assert!(close(f64::from(*a), 1.0 - b, 1.0), "{name}: {a} != 1 - {b}");
        }
        // The stage declares its up axis, so the command line's auto detection keeps it.
        let (auto, _) =
            read_groom_with(&fixtures().join(name), &ImportOptions::automatic()).unwrap();
        assert_eq!(auto.points, g.points, "{name}");
    }
}

fn groom() -> Groom {
    let mut g = Groom::new();
    for (s, n) in [3usize, 5, 2].into_iter().enumerate() {
        for j in 0..n {
            let k = g.points.len() as f32;
            let z = if k == 0.0 { -0.0 } else { 0.37 * k - 3.1 };
            g.points
                .push(Vec3::new(s as f32 * 1.1, 10.0 + j as f32 * 0.7, z));
            g.thickness.push(0.01 + 0.003 * k);
            g.transparency.push(if j == n - 1 { 1.0 } else { 0.0 });
            g.colors.push(Vec3::new(0.3, 0.1 + 0.01 * k, 0.05));
        }
        g.end_strand();
    }
    g
}

fn bits(v: &[Vec3]) -> Vec<[u32; 3]> {
    v.iter().map(|p| p.to_array().map(f32::to_bits)).collect()
}

fn scratch(name: &str) -> PathBuf {
    let dir = common::manifest_dir()
        .join("target/import-usd-tests")
        .join(name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn vkhair(args: &[&Path]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_vkhair"))
        .args(args)
        .output()
        .expect("running vkhair");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{args:?}: {stderr}");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn hair_to_usd_to_hair_is_lossless() {
    let g = groom();
    let dir = scratch("round-trip");
    let hair = dir.join("in.hair");
    write_groom(&hair, &g, GroomFormat::Hair, "").unwrap();
    for ext in ["usda", "usd", "usdz"] {
        let usd = dir.join(format!("g.{ext}"));
        let back = dir.join(format!("back-{ext}.hair"));
        let up = Path::new("--up");
        let y = Path::new("y");
        let convert = Path::new("convert");
        let said = vkhair(&[convert, &hair, &usd, up, y]);
        assert!(said.contains("USD BasisCurves"), "{said}");
        vkhair(&[convert, &usd, &back, up, y]);
        let (h, format) = read_groom(&back).unwrap();
        assert_eq!(format, GroomFormat::Hair);
        assert_eq!(bits(&h.points), bits(&g.points), "{ext}");
        assert_eq!(h.strand_offsets, g.strand_offsets, "{ext}");
        assert_eq!(h.thickness, g.thickness, "{ext}");
        assert_eq!(h.colors, g.colors, "{ext}");
        assert_eq!(h.transparency, g.transparency, "{ext}");
        // `.usd` is written as text (USD reads either encoding by content).
        let (_, read_as) = read_groom(&usd).unwrap();
        let want = if ext == "usd" { "usda" } else { ext };
        assert_eq!(read_as.extension(), want);
    }
    let out = Command::new(env!("CARGO_BIN_EXE_vkhair"))
        .args([Path::new("convert"), &hair, &dir.join("g.usdc")])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("g.usdc: cannot write the groom as USD BasisCurves .usdc"),
        "{stderr}"
    );
}

#[test]
fn every_command_reads_reference_usd() {
    let dir = scratch("commands");
    for name in ["groom.usda", "groom.usdc", "groom.usdz"] {
        let path = fixtures().join(name);
        let text = vkhair(&[Path::new("info"), &path]);
        let ext = &name[6..];
        for want in [
            format!("format:       USD BasisCurves .{ext}"),
            "strands:      3".into(),
        ] {
            assert!(text.contains(&want), "{name}: {text}");
        }
        let prep = dir.join(format!("prep-{ext}"));
        let a = ["prep", "--guides", "3", "--out"].map(Path::new);
        let text = vkhair(&[a[0], &path, a[1], a[2], a[3], &prep]);
        assert!(text.contains("guides.hair"), "{text}");
        let (guides, _) = read_groom(&prep.join("guides.hair")).unwrap();
        assert_eq!(guides.strand_count(), 3, "{name}");
        // Offscreen on whatever Vulkan device the suite uses (lavapipe here).
        let png = dir.join(format!("{ext}.png"));
        let a = [
            "render",
            "--hair",
            "--width",
            "48",
            "--height",
            "32",
            "--validation",
            "--out",
        ]
        .map(Path::new);
        let text = vkhair(&[a[0], a[1], &path, a[2], a[3], a[4], a[5], a[6], a[7], &png]);
        assert!(text.contains("3 strands, 10 points"), "{name}: {text}");
        assert!(png.exists());
    }
    // Explicit flags still apply after the stage's own units and axis.
    let path = fixtures().join("groom.usdc");
    let (g, _) = read_groom(&path).unwrap();
    let options = ImportOptions {
        scale: 0.5,
        up: UpAxis::Z,
        ..ImportOptions::default()
    };
    let (h, _) = read_groom_with(&path, &options).unwrap();
    for (a, b) in g.points.iter().zip(&h.points) {
        assert_eq!(*b, Vec3::new(a.x, a.z, -a.y) * 0.5);
    }
}
