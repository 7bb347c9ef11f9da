//! The `vkhair` binary: exit codes and one-line errors.

mod common;

use std::path::PathBuf;
use std::process::Output;

use common::vkhair;

fn scratch(name: &str) -> PathBuf {
    common::scratch("cli-tests", name)
}

/// A failing command prints exactly one line on stderr, exits 1 and never panics.
fn assert_one_line_error(out: &Output, expect: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "stderr: {stderr}");
    assert_eq!(
        stderr.trim_end().lines().count(),
        1,
        "expected one line, got: {stderr}"
    );
    assert!(stderr.starts_with("error: "), "{stderr}");
    assert!(
        stderr.contains(expect),
        "`{stderr}` does not mention `{expect}`"
    );
    assert!(
        !stderr.contains("panicked") && !stderr.contains("backtrace"),
        "{stderr}"
    );
}

#[test]
fn truncated_hair_file_is_a_one_line_error() {
    let path = scratch("truncated.hair");
    let mut bytes = b"HAIR".to_vec();
    bytes.extend_from_slice(&100u32.to_le_bytes());
    bytes.extend_from_slice(&1600u32.to_le_bytes());
    bytes.resize(200, 0); // header says 1600 points; the file ends long before
    bytes[12] = 2; // points array present
    std::fs::write(&path, &bytes).unwrap();
    for cmd in [
        vec!["info", path.to_str().unwrap()],
        vec![
            "render",
            "--hair",
            path.to_str().unwrap(),
            "--out",
            scratch("truncated.png").to_str().unwrap(),
        ],
    ] {
        assert_one_line_error(&vkhair(&cmd), "truncated.hair");
    }
}

#[test]
fn garbage_and_missing_files_are_one_line_errors() {
    let garbage = scratch("garbage.hair");
    std::fs::write(&garbage, b"this is not a hair file at all, just some text that is long enough to fill a header of 128 bytes............................").unwrap();
    assert_one_line_error(
        &vkhair(&["info", garbage.to_str().unwrap()]),
        "garbage.hair",
    );
    assert_one_line_error(
        &vkhair(&["info", "/nonexistent/x.hair"]),
        "/nonexistent/x.hair",
    );
    let empty = scratch("empty.hair");
    std::fs::write(&empty, b"").unwrap();
    assert_one_line_error(&vkhair(&["info", empty.to_str().unwrap()]), "empty.hair");
}

#[test]
fn generate_info_and_render_round_trip() {
    let dir = scratch("generated");
    let out = vkhair(&[
        "generate",
        "--style",
        "wavy",
        "--strands",
        "300",
        "--points",
        "6",
        "--out-dir",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let hair = dir.join("default.hair");
    let info = vkhair(&["info", hair.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&info.stdout);
    assert!(info.status.success());
    assert!(text.contains("strands:      300"), "{text}");
    assert!(text.contains("points:       1800"), "{text}");
    assert!(text.contains("min 5 / mean 5.00 / max 5"), "{text}");

    let png = dir.join("frame.png");
    let head = dir.join("head.obj");
    let out = vkhair(&[
        "render",
        "--hair",
        hair.to_str().unwrap(),
        "--head",
        head.to_str().unwrap(),
        "--width",
        "96",
        "--height",
        "64",
        "--technique",
        "brute-per-strand",
        "--validation",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let img = image::open(&png).unwrap();
    assert_eq!((img.width(), img.height()), (96, 64));
}

#[test]
fn bad_arguments_are_rejected() {
    assert_one_line_error(
        &vkhair(&["render", "--technique", "raytraced"]),
        "invalid value 'raytraced' for '--technique <TECHNIQUE>' [possible values: brute, \
         brute-per-strand, guides, tess, tess-lines, lines, ribbons, raster]",
    );
    assert_one_line_error(&vkhair(&["render", "--msaa", "3"]), "not 1 or 4");
    assert_one_line_error(
        &vkhair(&["render", "--width", "0"]),
        "invalid value '0' for '--width <WIDTH>': a whole number from 1 to 16384 (pixels)",
    );
    assert!(vkhair(&["--help"]).status.success());
}

#[test]
fn prep_writes_growth_mesh_guides_and_summary() {
    let dir = scratch("prep");
    let groom = dir.join("groom");
    let out = vkhair(&[
        "generate",
        "--strands",
        "800",
        "--points",
        "8",
        "--out-dir",
        groom.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let hair = groom.join("default.hair");
    let auto = dir.join("auto");
    let out = vkhair(&[
        "prep",
        hair.to_str().unwrap(),
        "--guides",
        "60",
        "--out",
        auto.to_str().unwrap(),
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        text.contains("guides: 60 (requested 60) of 800 strands"),
        "{text}"
    );
    for f in ["growth_mesh.obj", "guides.hair", "summary.txt"] {
        assert!(auto.join(f).exists(), "{f} missing");
    }
    // The thesis workflow: the written growth mesh fed back as a user-made one.
    let user = dir.join("user");
    let mesh = auto.join("growth_mesh.obj");
    let out = vkhair(&[
        "prep",
        hair.to_str().unwrap(),
        "--growth-mesh",
        mesh.to_str().unwrap(),
        "--out",
        user.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let info = vkhair(&["info", user.join("guides.hair").to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&info.stdout).contains("strands:      60"));
    assert_one_line_error(
        &vkhair(&["prep", "/nonexistent.hair", "--out", dir.to_str().unwrap()]),
        "/nonexistent.hair",
    );
}

#[test]
fn explicit_options_win_over_the_preset_and_progress_is_whole_lines_in_a_log() {
    let out_dir = scratch("preset");
    let out = vkhair(&[
        "bench",
        "--preset",
        "thesis",
        "--shadows",
        "none",
        "--width",
        "64",
        "--height",
        "48",
        "--strands",
        "500",
        "--techniques",
        "tess",
        "--frames",
        "2",
        "--warmup",
        "0",
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("bench.json")).unwrap())
            .unwrap();
    let s = &json["results"][0]["settings"];
    // Given on the command line: kept; not given: the preset's.
    assert_eq!(s["shadows"].as_str(), Some("none"), "{s}");
    assert_eq!(
        (s["width"].as_u64(), s["height"].as_u64()),
        (Some(64), Some(48))
    );
    assert_eq!(s["strands"].as_u64(), Some(500));
    assert_eq!(s["shading"].as_str(), Some("marschner"));
    assert_eq!(s["segments"].as_u64(), Some(30));
    // stderr is a pipe here: every progress report is a line of its own.
    assert!(!stderr.contains('\r'), "{stderr:?}");
    let progress: Vec<&str> = stderr.lines().filter(|l| l.starts_with("bench:")).collect();
    assert!(!progress.is_empty(), "{stderr}");
    assert!(
        progress.iter().all(|l| l.ends_with("frames")),
        "{progress:?}"
    );
}

#[test]
fn info_says_which_way_is_up_and_what_the_thickness_is() {
    // The built-in groom written z-up with a placeholder thickness of 1 cm at every point.
    let mut groom = common::small_scene(vkhair::hair::generate::HairStyle::Straight, 300, 6).groom;
    for p in &mut groom.points {
        *p = glam::Vec3::new(p.x, -p.z, p.y);
    }
    groom.thickness.iter_mut().for_each(|t| *t = 1.0);
    let path = scratch("z_up.hair");
    vkhair::hair::write_hair_file(&path, &groom, "z-up").unwrap();
    let out = vkhair(&["info", path.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    assert!(
        text.contains("up axis:      z (converted to y-up), detected: roots cap toward +z"),
        "{text}"
    );
    assert!(text.contains("a placeholder, replaced by"), "{text}");
    let out = vkhair(&[
        "info",
        path.to_str().unwrap(),
        "--up",
        "y",
        "--thickness",
        "0.01",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("up axis:      y (--up y)"), "{text}");
    assert!(
        text.contains("thickness:    0.01 at every point (--thickness)"),
        "{text}"
    );
}
