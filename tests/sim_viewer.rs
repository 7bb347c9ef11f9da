//! The viewer with a simulated, nodding head (issue 15), as the binary under Xvfb: its last
//! scripted frame is `vkhair render` of the same time, validation clean.

mod common;

use common::*;

fn on_path(program: &str) -> bool {
    std::env::var_os("PATH")
        .is_some_and(|p| std::env::split_paths(&p).any(|d| d.join(program).is_file()))
}

fn run_ok(cmd: &mut std::process::Command, what: &str) -> String {
    let out = cmd.output().unwrap_or_else(|e| panic!("{what}: {e}"));
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(
        out.status.success(),
        "{what} failed ({}):\n{}{stderr}",
        out.status,
        String::from_utf8_lossy(&out.stdout)
    );
    stderr
}

/// `vkhair view --motion nod` under Xvfb, scripted: its last frame is `vkhair render --motion
/// nod` at the same time (the same steps from rest, however the frames split them), and the
/// run is validation clean.
#[test]
fn the_viewer_with_a_nodding_head_matches_vkhair_render() {
    if !on_path("xvfb-run") {
        eprintln!("skipping: xvfb-run is not installed (apt-get install xvfb)");
        return;
    }
    let exe = env!("CARGO_BIN_EXE_vkhair");
    let dir = manifest_dir().join("target/sim-tests");
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("scene");
    run_ok(
        std::process::Command::new(exe)
            .args([
                "generate",
                "--strands",
                "1500",
                "--points",
                "12",
                "--out-dir",
            ])
            .arg(&scene),
        "vkhair generate",
    );
    let (hair, head) = (scene.join("default.hair"), scene.join("head.obj"));
    let common_args = |cmd: &mut std::process::Command| {
        cmd.arg("--hair")
            .arg(&hair)
            .arg("--head")
            .arg(&head)
            .args(["--technique", "tess", "--motion", "nod", "--validation"])
            .args(["--width", "160", "--height", "120"]);
    };
    let shot = dir.join("view-nod.png");
    let _ = std::fs::remove_file(&shot);
    let frames = 12u32;
    let mut view = std::process::Command::new("xvfb-run");
    view.args(["-a", "-s", "-screen 0 1280x720x24", exe, "view"]);
    common_args(&mut view);
    view.args([
        "--time",
        "0.5",
        "--frames",
        &frames.to_string(),
        "--no-overlay",
    ])
    .arg("--screenshot")
    .arg(&shot);
    let stderr = run_ok(&mut view, "vkhair view --motion nod");
    for bad in ["validation", "leak", "panicked"] {
        assert!(
            !stderr.to_lowercase().contains(bad),
            "`{bad}` on stderr:\n{stderr}"
        );
    }
    let time = vkhair::viewer::ViewArgs {
        time: 0.5,
        ..vkhair::viewer::ViewArgs::default()
    }
    .script_time(frames - 1);
    let reference = dir.join("render-nod.png");
    let mut render = std::process::Command::new(exe);
    render.arg("render");
    common_args(&mut render);
    render
        .args(["--time", &time.to_string(), "--out"])
        .arg(&reference);
    run_ok(&mut render, "vkhair render --motion nod");
    let a = image::open(&shot).unwrap().to_rgba8();
    let b = image::open(&reference).unwrap().to_rgba8();
    let (d, _) = diff_images(&a, &b);
    eprintln!(
        "viewer vs render at t = {time}: mean {:.3}, p99 {}",
        d.mean, d.p99
    );
    assert!(
        d.mean <= GOLDEN_TOLERANCE.mean && d.p99 <= GOLDEN_TOLERANCE.p99,
        "{d:?}"
    );
}
