//! Helpers for tests that run the `vkhair` binary, most under Xvfb: one display at a time, a
//! small generated scene, the viewer's validation-clean exit, `vkhair render` of the same
//! frame and the comparison of the two.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::Mutex;
use vkhair::render::Technique;
use vkhair::viewer::ViewArgs;

/// True (with the reason printed) when `xvfb-run` is missing and a windowed test must skip.
pub fn skip_without_xvfb() -> bool {
    let missing = !on_path("xvfb-run");
    if missing {
        eprintln!("skipping: xvfb-run is not installed (apt-get install xvfb)");
    }
    missing
}

/// `xvfb-run -a` picks a free display, but two starting at once can pick the same one.
pub static XVFB: Mutex<()> = Mutex::new(());

pub fn vkhair() -> Command {
    Command::new(env!("CARGO_BIN_EXE_vkhair"))
}

pub fn on_path(program: &str) -> bool {
    std::env::var_os("PATH")
        .is_some_and(|p| std::env::split_paths(&p).any(|d| d.join(program).is_file()))
}

pub fn scratch(name: &str) -> PathBuf {
    let dir = super::manifest_dir().join("target/viewer-tests").join(name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

pub fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

pub fn check(out: &Output, what: &str) {
    assert!(
        out.status.success(),
        "{what} failed ({}):\n{}{}",
        out.status,
        text(&out.stdout),
        text(&out.stderr)
    );
}

/// A small groom on the default head, written by `vkhair generate`: (hair, head).
pub fn small_scene(dir: &Path) -> (String, String) {
    let scene = dir.join("scene");
    let out = vkhair()
        .args([
            "generate",
            "--strands",
            "1500",
            "--points",
            "12",
            "--out-dir",
        ])
        .arg(&scene)
        .output()
        .unwrap();
    check(&out, "vkhair generate");
    let s = |f: &str| scene.join(f).to_string_lossy().into_owned();
    (s("default.hair"), s("head.obj"))
}

/// Runs `vkhair view <args> --validation` under Xvfb and checks it exited 0 with nothing from
/// the validation layer or gpu-allocator (leaks) on stderr, including messages logged while
/// the device was destroyed, which the exit status cannot see.
pub fn view_under_xvfb(args: &[&str]) -> Output {
    let _one_at_a_time = XVFB.lock().unwrap_or_else(|e| e.into_inner());
    let out = Command::new("xvfb-run")
        .args([
            "-a",
            "-s",
            "-screen 0 1280x720x24",
            env!("CARGO_BIN_EXE_vkhair"),
            "view",
            "--validation",
        ])
        .args(args)
        .output()
        .expect("running xvfb-run");
    check_quiet(&out, "vkhair view");
    out
}

/// `check`, and nothing from the validation layer or gpu-allocator (leaks) on stderr: messages
/// logged while the device is destroyed do not reach the exit status.
pub fn check_quiet(out: &Output, what: &str) {
    check(out, what);
    let stderr = text(&out.stderr);
    for bad in ["validation", "leak", "panicked"] {
        assert!(
            !stderr.to_lowercase().contains(bad),
            "`{bad}` on stderr:\n{stderr}"
        );
    }
}

/// `vkhair render` of the same scene at the viewer's last scripted frame.
pub fn render(
    dir: &Path,
    scene: &(String, String),
    technique: Technique,
    (w, h): (u32, u32),
    time: f32,
) -> image::RgbaImage {
    let (w, h) = (w.to_string(), h.to_string());
    let args = [
        "--technique",
        &technique.to_string(),
        "--width",
        &w,
        "--height",
        &h,
    ];
    render_with(
        vkhair(),
        dir,
        scene,
        &format!("render-{technique}"),
        &args,
        time,
    )
}

/// `cmd` (`vkhair()`, perhaps with its environment changed) as `render --validation` of the
/// scene with `args` at scene time `time`, into `<dir>/<name>.png`: the frame it wrote.
pub fn render_with(
    mut cmd: Command,
    dir: &Path,
    scene: &(String, String),
    name: &str,
    args: &[&str],
    time: f32,
) -> image::RgbaImage {
    let out_png = dir.join(format!("{name}.png"));
    let out = cmd
        .args([
            "render",
            "--validation",
            "--hair",
            &scene.0,
            "--head",
            &scene.1,
        ])
        .args(args)
        // f32's Display round-trips, so the render sees the viewer's exact time.
        .args(["--time", &time.to_string()])
        .arg("--out")
        .arg(&out_png)
        .output()
        .unwrap();
    check(&out, &format!("vkhair render {}", args.join(" ")));
    image::open(&out_png).unwrap().to_rgba8()
}

pub fn assert_same_frame(shot: &Path, reference: &image::RgbaImage, what: &str) {
    let shot = image::open(shot)
        .unwrap_or_else(|e| panic!("{}: {e}", shot.display()))
        .to_rgba8();
    assert_eq!(
        shot.dimensions(),
        reference.dimensions(),
        "{what}: the screenshot has the wrong size"
    );
    let (d, _) = super::diff_images(&shot, reference);
    eprintln!("{what}: mean {:.3}, p99 {}, max {}", d.mean, d.p99, d.max);
    let tol = super::GOLDEN_TOLERANCE;
    assert!(
        d.mean <= tol.mean && d.p99 <= tol.p99,
        "{what}: the viewer's frame differs from `vkhair render`: {d:?}"
    );
}

/// The scene time the viewer gives scripted frame `index` when started at `start`.
pub fn script_time(start: f32, index: u32) -> f32 {
    let mut args = ViewArgs::default();
    args.render.frame.time = start;
    args.script_time(index)
}
