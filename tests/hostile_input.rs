//! What a hostile user can give the `vkhair` binary: files that crashed readers, devices and
//! FIFOs, and nonsense numbers. Each is a clear error of one line, quickly, never an abort, a
//! panic or unbounded work.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use common::vkhair;

fn scratch(name: &str) -> PathBuf {
    common::scratch("hostile-tests", name)
}

/// Exit status 1, one line on stderr naming `expect`, no panic text.
fn assert_one_line_error(out: &Output, expect: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "stderr: {stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    assert!(stderr.contains(expect), "`{stderr}` lacks `{expect}`");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

/// Every input a fuzzer or the mutation harness found crashing the binary USD reader
/// (`fuzz/regressions/usdc`, `usdz`): openusd aborted on allocation failures inside the
/// process. Decoded in the bounded child, each is a one-line error.
#[test]
fn crashing_usd_files_are_one_line_errors() {
    let dir = common::manifest_dir().join("fuzz/regressions");
    let mut replayed = 0;
    for target in ["usdc", "usdz"] {
        let Ok(files) = std::fs::read_dir(dir.join(target)) else {
            continue;
        };
        for file in files {
            let path = file.unwrap().path();
            let started = Instant::now();
            let out = vkhair(&["info", path.to_str().unwrap()]);
            assert_one_line_error(&out, "USD .usd");
            assert!(
                started.elapsed() < Duration::from_secs(20),
                "{}",
                path.display()
            );
            replayed += 1;
        }
    }
    assert!(replayed >= 2, "only {replayed} binary USD regressions");
}

/// The two reproducers of the aborts: one byte of the fixture changed.
#[test]
fn the_allocation_abort_reproducers_say_what_happened() {
    let fixture = common::manifest_dir().join("tests/fixtures/usd/groom.usdc");
    for (at, value) in [(1263, 0x10u8), (1837, 0x00)] {
        let mut bytes = std::fs::read(&fixture).unwrap();
        bytes[at - 1] = value;
        let path = scratch(&format!("byte{at}.usdc"));
        std::fs::write(&path, &bytes).unwrap();
        let out = vkhair(&["info", path.to_str().unwrap()]);
        assert_one_line_error(&out, "the USD reader (openusd) asked for");
    }
}

#[test]
fn inputs_must_be_regular_files_within_the_bound() {
    #[cfg(unix)]
    {
        assert_one_line_error(&vkhair(&["info", "/dev/zero"]), "not a regular file");
        assert_one_line_error(
            &vkhair(&["render", "--head", "/dev/zero"]),
            "not a regular file",
        );
        let fifo = scratch("groom.fifo");
        let _ = std::fs::remove_file(&fifo);
        let made = Command::new("mkfifo").arg(&fifo).status();
        if made.is_ok_and(|s| s.success()) {
            assert_one_line_error(&vkhair(&["info", fifo.to_str().unwrap()]), "a FIFO");
        }
    }
    let dir = scratch("");
    assert_one_line_error(&vkhair(&["info", dir.to_str().unwrap()]), "a folder");
    let big = scratch("big.hair");
    std::fs::write(&big, vec![0u8; 3 << 20]).unwrap();
    assert_one_line_error(
        &vkhair(&["info", big.to_str().unwrap(), "--max-input-mib", "2"]),
        "more than the input bound of 2 MiB (raise it with --max-input-mib)",
    );
    let missing = vkhair(&["info", "no-such-groom.hair"]);
    assert_one_line_error(&missing, "No such file");
    let stderr = String::from_utf8_lossy(&missing.stderr);
    assert_eq!(stderr.matches("os error").count(), 1, "{stderr}");
}

/// Every numeric flag is checked where it is parsed: finite, in range, the unit named.
#[test]
fn nonsense_numbers_are_refused_with_their_unit() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["render", "--thickness", "NaN"],
            "a finite number > 0 (scene units)",
        ),
        (&["render", "--thickness", "inf"], "(scene units)"),
        (&["render", "--thickness", "-1"], "(scene units)"),
        (&["render", "--thickness", "0"], "(scene units)"),
        (&["render", "--scale", "0"], "(scene units per file unit)"),
        (&["render", "--scale", "nan"], "(scene units per file unit)"),
        (&["render", "--scale", "-1"], "(scene units per file unit)"),
        (&["render", "--lobes", "nan", "1", "1"], "(a weight)"),
        (&["render", "--lobes", "1"], "three weights"),
        (&["render", "--hair-gain", "nan"], "(times the light)"),
        (&["render", "--hair-gain", "-5"], "(times the light)"),
        (&["render", "--time", "nan"], "a finite number (seconds)"),
        (&["render", "--time", "inf"], "(seconds)"),
        (&["render", "--shift", "nan"], "(degrees)"),
        (
            &["render", "--roughness", "0"],
            "a number > 0 and ≤ 90 (degrees)",
        ),
        (&["render", "--shadow-strands", "0"], "(follow strands)"),
        (
            &["render", "--width", "-5"],
            "a whole number from 1 to 16384 (pixels)",
        ),
        (&["view", "--time", "inf"], "(seconds)"),
        (&["bench", "--frames", "0"], "(frames)"),
        (&["generate", "--points", "0"], "(points per strand)"),
        (&["generate", "--points", "1"], "(points per strand)"),
    ];
    for (args, expect) in cases {
        assert_one_line_error(&vkhair(args), expect);
    }
}

/// Flags that cannot apply are errors, not silently ignored; work is bounded.
#[test]
fn flags_that_cannot_apply_and_unbounded_work_are_errors() {
    for flag in [&["--scale", "2"][..], &["--up", "z"]] {
        let args = [&["render"][..], flag].concat();
        assert_one_line_error(&vkhair(&args), "the built-in groom is in scene units");
    }
    let started = Instant::now();
    for time in ["1e9", "601"] {
        assert_one_line_error(
            &vkhair(&["render", "--simulate", "--time", time]),
            "at most 600 s",
        );
    }
    assert!(started.elapsed() < Duration::from_secs(20));
    // The output is checked before anything is rendered.
    let dir = scratch("");
    assert_one_line_error(
        &vkhair(&["render", "--out", dir.to_str().unwrap()]),
        "is a folder",
    );
    assert_one_line_error(&vkhair(&["render", "--out", "frame.jpg"]), "*.png");
    assert_one_line_error(
        &vkhair(&["render", "--out", "no/such/folder/frame.png"]),
        "no such folder",
    );
}

/// `--thickness` applies to the built-in groom as to a file.
#[test]
fn thickness_applies_to_the_built_in_groom() {
    let render = |extra: &[&str], name: &str| {
        let out = scratch(name);
        let o = out.to_str().unwrap();
        let mut args = vec!["render", "--width", "96", "--height", "64", "--out", o];
        args.extend_from_slice(extra);
        let run = vkhair(&args);
        assert!(
            run.status.success(),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
        image::open(Path::new(&out)).unwrap().to_rgba8()
    };
    let default = render(&[], "default-thickness.png");
    // Fibers about 1.5 pixels wide at this size: wider than the one-pixel minimum the
    // ribbons are drawn at, so the main pass's ribbons themselves widen.
    let thick = render(&["--thickness", "0.5"], "thick.png");
    let (diff, _) = common::diff_images(&default, &thick);
    // Ignored, the two frames were byte-identical; thicker ribbons cover more of the frame.
    assert!(
        diff.mean > 0.1 && diff.max > 32,
        "--thickness 0.5 changed nothing: {diff:?}"
    );
}
