//! `vkhair test`, as a technical artist's CI would run it: a manifest of three real TressFX
//! grooms passes after `--update`; the report and the JUnit file parse as XML and say what
//! happened; a changed groom and a changed option each fail only their case, with its actual
//! and diff images; the same manifest twice gives byte-identical frames; a malformed
//! manifest, a missing groom and an unknown key each exit 2 with one line.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn vkhair_test(manifest: &Path, extra: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_vkhair"))
        .arg("test")
        .arg(manifest)
        .args(["--validation"])
        .args(extra)
        .output()
        .expect("running vkhair test")
}

fn scratch(name: &str) -> PathBuf {
    let dir = common::manifest_dir()
        .join("target/render-test-command")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn text(out: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

/// The manifest of the three grooms: `testhair1` is a copy in `dir` (so it can change), the
/// others are read where they are.
fn manifest(dir: &Path, bear_shading: &str) -> PathBuf {
    let shared = |name: &str| common::tressfx(name).unwrap().display().to_string();
    let text = format!(
        r#"# Three real grooms, small frames.
[defaults]
width = 160
height = 120
shadows = "pcf"
shadow-size = 512

[[case]]
name = "ponytail"
groom = "{ponytail}"
head = "{head}"

[[case]]
name = "bear"
groom = "{bear}"
shading = "{bear_shading}"
min-block-iou = 0.95

[[case]]
name = "testhair1-lines"
groom = "testhair1.hair"
technique = "lines"
"#,
        ponytail = shared("ponytail_tressfx.hair"),
        head = shared("ponytail_head.obj"),
        bear = shared("bear_tressfx.hair"),
    );
    let path = dir.join("grooms.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn testcases(junit: &str) -> Vec<(String, Option<String>)> {
    let doc = roxmltree::Document::parse(junit).expect("junit.xml is XML");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "testsuites");
    root.descendants()
        .filter(|n| n.has_tag_name("testcase"))
        .map(|n| {
            let failure = n
                .children()
                .find(|c| c.has_tag_name("failure"))
                .map(|f| f.attribute("message").unwrap_or("").to_string());
            (n.attribute("name").unwrap().to_string(), failure)
        })
        .collect()
}

/// The report's sections: (case, class, number of inline PNGs).
fn report_sections(html: &str) -> Vec<(String, String, usize)> {
    // `<!DOCTYPE html>` is a DTD to an XML parser: allowed, the rest must be well-formed.
    let options = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..Default::default()
    };
    let doc =
        roxmltree::Document::parse_with_options(html, options).expect("report.html is well-formed");
    doc.descendants()
        .filter(|n| n.has_tag_name("section"))
        .map(|s| {
            let images = s
                .descendants()
                .filter(|n| n.has_tag_name("img"))
                .filter(|n| {
                    n.attribute("src")
                        .is_some_and(|src| src.starts_with("data:image/png;base64,"))
                })
                .count();
            (
                s.attribute("id").unwrap().to_string(),
                s.attribute("class").unwrap().to_string(),
                images,
            )
        })
        .collect()
}

#[test]
fn three_real_grooms_pass_and_a_change_fails_only_its_case() {
    let Some(testhair) = common::tressfx("testhair1_tressfx.hair") else {
        return;
    };
    let dir = scratch("grooms");
    std::fs::copy(&testhair, dir.join("testhair1.hair")).unwrap();
    let path = manifest(&dir, "marschner");

    let out = vkhair_test(
        &path,
        &["--update", "--out", dir.join("first").to_str().unwrap()],
    );
    eprintln!("{}", text(&out));
    assert_eq!(out.status.code(), Some(0), "--update: {}", text(&out));
    let goldens = dir.join("golden");
    let first: Vec<Vec<u8>> = ["ponytail", "bear", "testhair1-lines"]
        .iter()
        .map(|n| std::fs::read(goldens.join(format!("{n}.png"))).expect("golden written"))
        .collect();

    // The same manifest again: byte-identical frames, every case passes.
    let out = vkhair_test(
        &path,
        &["--update", "--out", dir.join("again").to_str().unwrap()],
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out));
    for (n, bytes) in ["ponytail", "bear", "testhair1-lines"].iter().zip(&first) {
        let again = std::fs::read(goldens.join(format!("{n}.png"))).unwrap();
        assert!(again == *bytes, "{n}: the second run's frame differs");
    }
    let pass = dir.join("pass");
    let out = vkhair_test(&path, &["--out", pass.to_str().unwrap()]);
    eprintln!("{}", text(&out));
    assert_eq!(out.status.code(), Some(0), "{}", text(&out));
    let junit = std::fs::read_to_string(pass.join("junit.xml")).unwrap();
    let cases = testcases(&junit);
    assert_eq!(
        cases,
        ["ponytail", "bear", "testhair1-lines"].map(|n| (n.to_string(), None))
    );
    let html = std::fs::read_to_string(pass.join("report.html")).unwrap();
    let sections = report_sections(&html);
    assert_eq!(sections.len(), 3);
    for (name, class, images) in &sections {
        assert_eq!(class, "pass", "{name}");
        assert_eq!(*images, 3, "{name}: golden, actual and diff inline");
    }
    assert!(
        !pass.join("bear.actual.png").exists(),
        "a passing case leaves no images"
    );

    // A changed groom (testhair1's strands a third shorter) and a changed option (the bear
    // shaded by Kajiya-Kay): only those cases fail, each with its actual and diff images.
    let mut groom = vkhair::hair::format::read_hair_file(&dir.join("testhair1.hair")).unwrap();
    for s in 0..groom.strand_count() {
        let range = groom.strand_range(s);
        let root = groom.points[range.start];
        for p in &mut groom.points[range] {
            *p = root + (*p - root) * 0.67;
        }
    }
    vkhair::hair::format::write_hair_file(&dir.join("testhair1.hair"), &groom, "shorter").unwrap();
    let path = manifest(&dir, "kajiya-kay");
    let fail = dir.join("fail");
    let out = vkhair_test(&path, &["--out", fail.to_str().unwrap()]);
    eprintln!("{}", text(&out));
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
    let cases = testcases(&std::fs::read_to_string(fail.join("junit.xml")).unwrap());
    let failed: Vec<&str> = cases
        .iter()
        .filter(|(_, f)| f.is_some())
        .map(|(n, _)| n.as_str())
        .collect();
    assert_eq!(failed, ["bear", "testhair1-lines"]);
    for (name, failure) in &cases {
        if let Some(message) = failure {
            assert!(
                message.contains("mean") || message.contains("p99"),
                "{name}: {message}"
            );
            for what in ["actual", "diff"] {
                let png = fail.join(format!("{name}.{what}.png"));
                assert!(png.exists(), "{} is written", png.display());
            }
        }
    }
    assert!(!fail.join("ponytail.actual.png").exists());
    let sections = report_sections(&std::fs::read_to_string(fail.join("report.html")).unwrap());
    let classes: Vec<&str> = sections.iter().map(|(_, c, _)| c.as_str()).collect();
    assert_eq!(classes, ["pass", "fail", "fail"]);
}

/// Exits 2 with one line on stderr that mentions `expect`.
fn assert_input_error(out: &Output, expect: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{}", text(out));
    assert_eq!(stderr.trim_end().lines().count(), 1, "one line: {stderr}");
    assert!(
        stderr.contains(expect),
        "`{stderr}` does not mention `{expect}`"
    );
}

#[test]
fn bad_manifests_exit_2_with_one_line_naming_the_file_case_and_key() {
    let dir = scratch("bad");
    let write = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let malformed = write("malformed.toml", "[[case]\nname = \"a\"\n");
    assert_input_error(&vkhair_test(&malformed, &[]), "malformed.toml: line 1");
    let missing = write(
        "missing.toml",
        "[[case]]\nname = \"a\"\ngroom = \"nope.hair\"\n",
    );
    assert_input_error(&vkhair_test(&missing, &[]), "case `a`: `groom`");
    let unknown = write("unknown.toml", "[[case]]\nname = \"a\"\ncolour = 3\n");
    assert_input_error(
        &vkhair_test(&unknown, &[]),
        "case `a`: unknown key `colour`",
    );
    let value = write(
        "value.toml",
        "[[case]]\nname = \"a\"\ntechnique = \"warp\"\n",
    );
    assert_input_error(&vkhair_test(&value, &[]), "case `a`: invalid value 'warp'");
    let negative = write("negative.toml", "[[case]]\nname = \"a\"\nwidth = -3\n");
    assert_input_error(&vkhair_test(&negative, &[]), "'-3' for '--width");
    let twice = write(
        "twice.toml",
        "[[case]]\nname = \"a\"\n[[case]]\nname = \"a\"\n",
    );
    assert_input_error(
        &vkhair_test(&twice, &[]),
        "case `a`: the name is used twice",
    );
    let top = write("top.toml", "golden = \"g\"\n[[case]]\nname = \"a\"\n");
    assert_input_error(&vkhair_test(&top, &[]), "unknown key `golden`");
    let case = write("case.toml", "[[case]]\nname = \"a\"\n");
    assert_input_error(&vkhair_test(&case, &["--case", "b"]), "no case `b`");
}

#[test]
fn a_case_without_a_golden_fails_and_says_how_to_make_it() {
    let dir = scratch("no-golden");
    let path = dir.join("builtin.toml");
    std::fs::write(
        &path,
        "[[case]]\nname = \"default\"\nwidth = 96\nheight = 72\ntechnique = \"guides\"\n",
    )
    .unwrap();
    let out_dir = dir.join("out");
    let out = vkhair_test(&path, &["--out", out_dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("no golden") && stdout.contains("--update --case default"),
        "{stdout}"
    );
    assert!(out_dir.join("default.actual.png").exists());
    let cases = testcases(&std::fs::read_to_string(out_dir.join("junit.xml")).unwrap());
    assert!(cases[0].1.as_deref().unwrap().contains("no golden"));
    // `--update --case` writes it; then the case passes.
    let out = vkhair_test(
        &path,
        &[
            "--update",
            "--case",
            "default",
            "--out",
            out_dir.to_str().unwrap(),
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out));
    let out = vkhair_test(&path, &["--out", out_dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out));
}
