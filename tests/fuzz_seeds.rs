//! The fuzzers' starting corpus, `fuzz/seeds/<target>/`: small valid files of every format made
//! with the project's own writers, plus hand-written `.usda` curve bases and OBJ polygons the
//! writers never produce. The committed seeds must equal what this makes
//! (`VKHAIR_UPDATE_SEEDS=1` rewrites them) and every seed must load: a fuzzer starting from
//! files its reader rejects would explore error paths only.

mod common;

use std::collections::BTreeMap;
use std::path::Path;

use glam::Vec3;
use vkhair::geometry::mesh::Mesh;
use vkhair::hair::import::{decode, encode, GroomFormat, ImportOptions};
use vkhair::hair::Groom;

fn groom(lengths: &[usize]) -> Groom {
    let mut g = Groom::new();
    for (s, &n) in lengths.iter().enumerate() {
        for j in 0..n {
            let k = g.points.len() as f32;
            g.points.push(Vec3::new(s as f32, j as f32 * 0.5, 0.1 * k));
            g.thickness.push(0.02 + 0.001 * k);
            g.transparency.push(if j + 1 == n { 1.0 } else { 0.0 });
            g.colors.push(Vec3::new(0.1, 0.2, 0.3 + 0.01 * k));
        }
        g.end_strand();
    }
    g
}

const USDA: &[(&str, &str)] = &[
    (
        "bspline.usda",
        r#"#usda 1.0
def Xform "H" {
    def BasisCurves "C" {
        uniform token type = "cubic"
        uniform token basis = "bspline"
        uniform token wrap = "nonperiodic"
        int[] curveVertexCounts = [5, 4]
        point3f[] points = [(0, 0, 0), (0, 1, 0), (0, 2, 0), (0, 3, 0), (0, 4, 0),
            (1, 0, 0), (1, 6, 0), (1, 0, 0), (1, 6, 0)]
        float[] widths = [0.1, 0.1, 0.1, 0.1, 0.1, 0.2, 0.2, 0.2, 0.2] (interpolation = "vertex")
        color3f[] primvars:displayColor = [(0.5, 0.25, 0.1)] (interpolation = "constant")
        float[] primvars:displayOpacity = [0.5, 1] (interpolation = "uniform")
    }
}
"#,
    ),
    (
        "catmull.usda",
        r#"#usda 1.0
def BasisCurves "C" {
    uniform token type = "cubic"
    uniform token basis = "catmullRom"
    uniform token wrap = "pinned"
    int[] curveVertexCounts = [3]
    point3f[] points = [(0, 0, 0), (1, 2, 3), (4, 5, 6)]
    float[] widths = [0.5] (interpolation = "constant")
}
"#,
    ),
    (
        "bezier.usda",
        r#"#usda 1.0
def BasisCurves "C" {
    int[] curveVertexCounts = [4, 7]
    point3f[] points = [(0, 0, 0), (0, 3, 0), (3, 3, 0), (3, 0, 0),
        (0, 0, 1), (1, 1, 1), (2, 1, 1), (3, 0, 1), (4, -1, 1), (5, -1, 1), (6, 0, 1)]
    float[] widths = [1, 2, 1, 2, 3] (interpolation = "varying")
}
"#,
    ),
    (
        "linear.usda",
        r#"#usda 1.0
(
    upAxis = "Z"
    doc = """multi
line"""
)
def BasisCurves "L" (prepend apiSchemas = ["X"]) {
    uniform token type = "linear"
    uniform token wrap = "periodic"
    int[] curveVertexCounts = [2, 3]
    point3f[] points = [(0, 0, 0), (1e-3, 2.5, -3), (1, 1, 1), (2, 2, 2), (3, 3, 3)]
    rel material:binding = </M>
}
"#,
    ),
];

const OBJ: &[(&str, &str)] = &[
    ("quad.obj", "# quad\nmtllib x.mtl\no a\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nvt 0 0\nf 1/1/1 2/1/1 3/1/1 4/1/1\n"),
    ("two.obj", "o a\nv 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nf 1 2 3\no b\nv 0 0 1 1 1 1\nv 1 0 1 1 1 1\nv 0 1 1 1 1 1\nv 2 2 2 1 1 1\nf -1 -2 -3 -4\ng g\nusemtl m\ns 1\nvn 0 1 0\nf 4//1 5//1 6//1\n"),
];

/// (target, file name) -> content.
fn seeds() -> BTreeMap<(&'static str, String), Vec<u8>> {
    let (ragged, uniform) = (groom(&[2, 4, 3]), groom(&[3, 3]));
    let enc = |g: &Groom, f| encode(g, f, "seed", Path::new("seed")).unwrap();
    let mut s = BTreeMap::new();
    let mut put = |t: &'static str, name: &str, bytes: Vec<u8>| {
        s.insert((t, name.to_string()), bytes);
    };
    put("hair", "ragged.hair", enc(&ragged, GroomFormat::Hair));
    put("hair", "uniform.hair", enc(&uniform, GroomFormat::Hair));
    put("tfx", "v3.tfx", enc(&uniform, GroomFormat::Tfx3));
    put("tfx", "v4.tfx", enc(&uniform, GroomFormat::Tfx4));
    put(
        "usc_data",
        "ragged.data",
        enc(&ragged, GroomFormat::UscData),
    );
    put("usda", "written.usda", enc(&ragged, GroomFormat::Usda));
    for (name, text) in USDA {
        put("usda", name, text.as_bytes().to_vec());
    }
    for (name, text) in OBJ {
        put("obj", name, text.as_bytes().to_vec());
    }
    // Binary USD is not written by vkhair: the seeds are the test fixtures, made by
    // tests/fixtures/usd/make_fixtures.py with Pixar's library.
    let fixtures = common::manifest_dir().join("tests/fixtures/usd");
    for (target, name) in [("usdc", "groom.usdc"), ("usdz", "groom.usdz")] {
        put(target, name, std::fs::read(fixtures.join(name)).unwrap());
    }
    s
}

#[test]
fn committed_fuzz_seeds_are_current_and_load() {
    let dir = common::manifest_dir().join("fuzz/seeds");
    let update = std::env::var("VKHAIR_UPDATE_SEEDS").as_deref() == Ok("1");
    for ((target, name), bytes) in seeds() {
        let path = dir.join(target).join(&name);
        if update {
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(&path, &bytes).unwrap();
        } else {
            let committed = std::fs::read(&path).unwrap_or_else(|e| {
                panic!("{}: {e}; VKHAIR_UPDATE_SEEDS=1 writes it", path.display())
            });
            assert!(
                committed == bytes,
                "{} is stale; VKHAIR_UPDATE_SEEDS=1 rewrites it",
                path.display()
            );
        }
        let label = Path::new(&name);
        let loaded = match target {
            "obj" => Mesh::parse_obj(&bytes, label)
                .map(|_| ())
                .map_err(|e| e.to_string()),
            _ => {
                let formats: &[GroomFormat] = match target {
                    "hair" => &[GroomFormat::Hair],
                    "tfx" if name.starts_with("v3") => &[GroomFormat::Tfx3],
                    "tfx" => &[GroomFormat::Tfx4],
                    "usc_data" => &[GroomFormat::UscData],
                    "usdc" => &[GroomFormat::Usdc],
                    "usdz" => &[GroomFormat::Usdz],
                    _ => &[GroomFormat::Usda],
                };
                formats
                    .iter()
                    .try_for_each(|&f| {
                        decode(&bytes, label, f, &ImportOptions::default()).map(|_| ())
                    })
                    .map_err(|e| e.to_string())
            }
        };
        if let Err(e) = loaded {
            panic!("seed {target}/{name} does not load: {e}");
        }
    }
}

/// Inputs the fuzzers once crashed on (`fuzz/regressions/<target>/`): each must now give an
/// error of one line, never a panic. Add a file here for every crash fixed. Binary USD
/// (`usdc`, `usdz`) is replayed through the `vkhair` binary, whose decoder child may abort
/// (`tests/hostile_input.rs`); in this process it would take the test down.
#[test]
fn fuzz_regressions_stay_fixed() {
    let dir = common::manifest_dir().join("fuzz/regressions");
    let mut replayed = 0;
    for target in std::fs::read_dir(&dir).unwrap() {
        let target = target.unwrap().path();
        if target.ends_with("usdc") || target.ends_with("usdz") {
            continue;
        }
        for file in std::fs::read_dir(&target).unwrap() {
            let path = file.unwrap().path();
            let bytes = std::fs::read(&path).unwrap();
            let message = match target.file_name().and_then(|n| n.to_str()) {
                Some("obj") => Mesh::parse_obj(&bytes, &path).err().map(|e| e.to_string()),
                _ => vkhair::hair::import::detect_format(&path, &bytes)
                    .and_then(|f| decode(&bytes, &path, f, &ImportOptions::default()))
                    .err()
                    .map(|e| e.to_string()),
            };
            let message = message.unwrap_or_else(|| panic!("{} loads", path.display()));
            assert!(!message.contains('\n'), "{}: {message:?}", path.display());
            replayed += 1;
        }
    }
    assert!(replayed >= 5, "only {replayed} regression inputs");
}
