//! The windowed viewer (`vkhair view`) run as the binary under Xvfb: a scripted run with a
//! resize exits 0 without validation messages or leaks, and its last presented frame equals
//! `vkhair render` of the same settings, also with a simulated, nodding head. Without a
//! display it fails with one line.

mod common;

use common::viewer::*;
use std::path::Path;
use std::process::{Command, Output};
use vkhair::render::Technique;

#[test]
fn scripted_run_with_a_resize_matches_vkhair_render() {
    if skip_without_xvfb() {
        return;
    }
    let dir = scratch("resize");
    let scene = small_scene(&dir);
    let shot = dir.join("shot.png");
    let _ = std::fs::remove_file(&shot);
    let frames = 12;
    let out = view_under_xvfb(&[
        "--hair",
        &scene.0,
        "--head",
        &scene.1,
        "--width",
        "256",
        "--height",
        "256",
        "--time",
        "1.5",
        "--frames",
        &frames.to_string(),
        "--script-resize",
        "320x200@5",
        "--screenshot",
        shot.to_str().unwrap(),
        "--no-overlay",
    ]);
    let stdout = text(&out.stdout);
    assert!(
        stdout.contains(&format!("{frames} frames at 320x200")),
        "{stdout}"
    );
    // The viewer's defaults (tess, 4x MSAA, PCF) against `vkhair render`'s.
    let reference = render(
        &dir,
        &scene,
        Technique::Tess,
        (320, 200),
        script_time(1.5, frames - 1),
    );
    assert_same_frame(&shot, &reference, "tess after a resize");
}

#[test]
fn a_resize_and_minimize_storm_leaves_the_viewer_rendering_correctly() {
    if skip_without_xvfb() {
        return;
    }
    let dir = scratch("storm");
    let scene = small_scene(&dir);
    let shot = dir.join("shot.png");
    let _ = std::fs::remove_file(&shot);
    // 24 cycles: two of them at 1x1 (every 16th from the 8th), each size drawn before the
    // next; each cycle is a frame of VSM under synchronization validation, seconds on lavapipe
    // (100 cycles took 341 s of the suite).
    let (cycles, frames) = (24, 3);
    // VSM shadows: the most passes sharing images between frames; the synchronization
    // validation the context enables reports any hazard on stderr (and fails the run).
    let started = std::time::Instant::now();
    let out = view_under_xvfb(&[
        "--hair",
        &scene.0,
        "--head",
        &scene.1,
        "--shadows",
        "vsm",
        "--shadow-size",
        "128",
        "--width",
        "160",
        "--height",
        "120",
        "--msaa",
        "1",
        "--frames",
        &frames.to_string(),
        "--script-storm",
        &cycles.to_string(),
        "--screenshot",
        shot.to_str().unwrap(),
        "--no-overlay",
    ]);
    let stdout = text(&out.stdout);
    eprintln!("{} s: {stdout}", started.elapsed().as_secs());
    for expect in [
        format!("{frames} frames at 160x120"),
        format!("storm: {cycles} resizes ({cycles} reached), {cycles} minimize/restore cycles"),
    ] {
        assert!(stdout.contains(&expect), "`{expect}` not in {stdout}");
    }
    // Each resize and each restore makes a new swapchain (a minimized window has none).
    let swapchains: u32 = stdout
        .split(" swapchains")
        .next()
        .and_then(|s| s.rsplit(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no swapchain count in {stdout}"));
    assert!(
        swapchains > 2 * cycles,
        "{swapchains} swapchains for {cycles} cycles"
    );
    // After the storm the viewer still draws what `vkhair render` does.
    let args = ["--shadows", "vsm", "--shadow-size", "128", "--msaa", "1"];
    let size = ["--width", "160", "--height", "120"];
    let time = script_time(0.0, frames - 1);
    let reference = render_with(
        vkhair(),
        &dir,
        &scene,
        "render",
        &[&args[..], &size].concat(),
        time,
    );
    assert_same_frame(&shot, &reference, "brute with VSM after the storm");
}

#[test]
fn every_technique_in_the_viewer_matches_vkhair_render() {
    if skip_without_xvfb() {
        return;
    }
    let dir = scratch("techniques");
    let scene = small_scene(&dir);
    for technique in Technique::ALL {
        let shot = dir.join(format!("view-{technique}.png"));
        let _ = std::fs::remove_file(&shot);
        view_under_xvfb(&[
            "--hair",
            &scene.0,
            "--head",
            &scene.1,
            "--technique",
            &technique.to_string(),
            "--width",
            "160",
            "--height",
            "120",
            "--frames",
            "2",
            "--screenshot",
            shot.to_str().unwrap(),
            "--no-overlay",
        ]);
        let reference = render(&dir, &scene, technique, (160, 120), script_time(0.0, 1));
        assert_same_frame(&shot, &reference, &technique.to_string());
    }
}

/// `--budget-ms`: while the camera flies, frames drop to the ladder's cheapest rung when the
/// budget cannot be met; once it stops, the frame is full quality again, pixel for pixel the
/// frame of the same run without a budget. With the guides simulated, the rungs are resolution
/// only and share the still renderer's simulation, so the hair after the flight is the same.
#[test]
fn a_moving_camera_draws_cheaper_frames_and_the_still_frame_is_full_quality() {
    if skip_without_xvfb() {
        return;
    }
    let dir = scratch("budget");
    let scene = small_scene(&dir);
    let (fly, frames) = (4, 6);
    let run = |budget: &str, extra: &[&str], shot: &Path| {
        let _ = std::fs::remove_file(shot);
        let (fly, frames) = (fly.to_string(), frames.to_string());
        let mut args = vec![
            "--hair",
            &scene.0,
            "--head",
            &scene.1,
            "--technique",
            "tess",
            "--msaa",
            "1",
            "--width",
            "200",
            "--height",
            "150",
            "--frames",
            &frames,
            "--script-fly",
            &fly,
            "--budget-ms",
            budget,
            "--no-overlay",
            "--screenshot",
        ];
        args.push(shot.to_str().unwrap());
        args.extend_from_slice(extra);
        text(&view_under_xvfb(&args).stdout)
    };
    let still = vkhair::render::RenderSettings {
        technique: Technique::Tess,
        samples: 1,
        ..Default::default()
    };
    for (simulated, extra) in [(false, &[][..]), (true, &["--motion", "nod"][..])] {
        let what = if simulated { "simulated" } else { "static" };
        let budgeted = dir.join(format!("budget-{what}.png"));
        let stdout = run("1", extra, &budgeted);
        let rungs: Vec<usize> = stdout
            .split("rung per frame: ")
            .nth(1)
            .unwrap_or_else(|| panic!("no rungs in the summary: {stdout}"))
            .split_whitespace()
            .map(|r| r.parse().unwrap())
            .collect();
        assert_eq!(rungs.len(), frames, "{stdout}");
        let cheapest = vkhair::viewer::budget::ladder(&still, simulated).len() - 1;
        // No rung meets 1 ms: once the first frame is measured, flying frames take the
        // cheapest.
        let flying = &rungs[..fly];
        assert!(
            flying.iter().filter(|&&r| r == cheapest).count() >= fly - 2,
            "{what}: rungs {rungs:?}, cheapest {cheapest}"
        );
        assert!(
            rungs[fly..].iter().all(|&r| r == 0),
            "{what}: rungs {rungs:?}"
        );
        let unbudgeted = dir.join(format!("no-budget-{what}.png"));
        assert!(!run("0", extra, &unbudgeted).contains("rung per frame"));
        let reference = image::open(&unbudgeted).unwrap().to_rgba8();
        assert_same_frame(
            &budgeted,
            &reference,
            &format!("{what}: the still frame after flying"),
        );
    }
}

/// `vkhair view --motion nod`, scripted: its last frame is `vkhair render --motion
/// nod` at the same time (the same steps from rest, however the frames split them).
#[test]
fn the_viewer_with_a_nodding_head_matches_vkhair_render() {
    if skip_without_xvfb() {
        return;
    }
    let dir = scratch("nod");
    let scene = small_scene(&dir);
    let shot = dir.join("view-nod.png");
    let _ = std::fs::remove_file(&shot);
    let frames = 12u32;
    // The same settings for the viewer and the render.
    let settings = [
        "--technique",
        "tess",
        "--motion",
        "nod",
        "--width",
        "160",
        "--height",
        "120",
    ];
    let frames_arg = frames.to_string();
    view_under_xvfb(
        &[
            &["--hair", &scene.0, "--head", &scene.1][..],
            &settings,
            &["--time", "0.5", "--frames", &frames_arg, "--no-overlay"],
            &["--screenshot", shot.to_str().unwrap()],
        ]
        .concat(),
    );
    let time = script_time(0.5, frames - 1);
    let reference = render_with(vkhair(), &dir, &scene, "render-nod", &settings, time);
    assert_same_frame(&shot, &reference, &format!("nodding head at t = {time}"));
}

/// The viewer on the Vulkan 1.1 path (render passes, `vkCmdPipelineBarrier`: a GeForce
/// 920M's) presents what `vkhair render` renders on the default path, validation clean.
#[test]
fn the_viewer_on_vulkan_1_1_matches_vkhair_render_on_the_default_path() {
    if skip_without_xvfb() {
        return;
    }
    let dir = scratch("vulkan-1.1");
    let scene = small_scene(&dir);
    for (technique, shadows) in [(Technique::Tess, "vsm"), (Technique::Brute, "dom")] {
        let shot = dir.join(format!("view-{technique}.png"));
        let _ = std::fs::remove_file(&shot);
        view_under_xvfb(&[
            "--vulkan",
            "1.1",
            "--hair",
            &scene.0,
            "--head",
            &scene.1,
            "--technique",
            &technique.to_string(),
            "--shadows",
            shadows,
            "--width",
            "160",
            "--height",
            "120",
            "--frames",
            "2",
            "--screenshot",
            shot.to_str().unwrap(),
            "--no-overlay",
        ]);
        // The reference on the default path, whatever VKHAIR_VULKAN says.
        let mut default_path = vkhair();
        default_path.env_remove("VKHAIR_VULKAN");
        let args = ["--technique", &technique.to_string(), "--shadows", shadows];
        let size = ["--width", "160", "--height", "120"];
        let name = format!("render-{technique}");
        let time = script_time(0.0, 1);
        let reference = render_with(
            default_path,
            &dir,
            &scene,
            &name,
            &[&args[..], &size].concat(),
            time,
        );
        assert_same_frame(&shot, &reference, &format!("{technique} on Vulkan 1.1"));
    }
}

/// A failing command prints exactly one line on stderr and exits 1.
fn assert_one_line_error(out: &Output, expect: &str) {
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "stderr: {stderr}");
    assert_eq!(
        stderr.trim_end().lines().count(),
        1,
        "expected one line, got: {stderr}"
    );
    assert!(
        stderr.starts_with("error: ") && stderr.contains(expect),
        "{stderr}"
    );
}

#[test]
fn without_a_display_view_fails_with_one_line_pointing_to_render() {
    let out = vkhair()
        .args(["view", "--frames", "1"])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    assert_one_line_error(&out, "vkhair render");
    assert!(text(&out.stderr).contains("DISPLAY"));
}

#[test]
fn without_a_display_the_default_command_renders_a_png() {
    // The README's main command: no window possible, so the default scene goes to vkhair.png
    // in the current folder.
    let dir = scratch("default-command");
    let png = dir.join("vkhair.png");
    let _ = std::fs::remove_file(&png);
    let out = vkhair()
        .current_dir(&dir)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    check(&out, "vkhair (no arguments)");
    let img = image::open(&png).unwrap();
    assert_eq!((img.width(), img.height()), (1280, 720));
}

#[test]
fn bench_in_a_window_measures_every_frame_with_gpu_timestamps() {
    if skip_without_xvfb() {
        return;
    }
    let dir = scratch("bench-window");
    let scene = small_scene(&dir);
    let json_path = dir.join("bench.json");
    let _ = std::fs::remove_file(&json_path);
    let out = {
        let _one_at_a_time = XVFB.lock().unwrap_or_else(|e| e.into_inner());
        Command::new("xvfb-run")
            .args(["-a", "-s", "-screen 0 1280x720x24"])
            .arg(env!("CARGO_BIN_EXE_vkhair"))
            .args(["bench", "--window", "--frames", "3", "--warmup", "1"])
            .args([
                "--width",
                "160",
                "--height",
                "120",
                "--techniques",
                "brute,guides",
            ])
            .args(["--validation", "--hair", &scene.0, "--head", &scene.1])
            .arg("--out")
            .arg(&dir)
            .output()
            .expect("running xvfb-run")
    };
    check_quiet(&out, "vkhair bench --window");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json_path).unwrap()).unwrap();
    assert_eq!(json["window"], serde_json::json!(true), "{json}");
    assert!(json["present_mode"].is_string(), "{json}");
    let results = json["results"].as_array().unwrap();
    assert_eq!(results.len(), 2);
    for r in results {
        let frames = r["frames"].as_array().unwrap();
        assert_eq!(frames.len(), 3, "{}", r["label"]);
        for f in frames {
            let (gpu, cpu) = (f["gpu_ms"].as_f64().unwrap(), f["cpu_ms"].as_f64().unwrap());
            assert!(gpu > 0.0, "{}: gpu_ms {gpu}", r["label"]);
            // The CPU time spans the whole frame, presentation included.
            assert!(
                cpu >= gpu * 0.5,
                "{}: cpu_ms {cpu}, gpu_ms {gpu}",
                r["label"]
            );
        }
    }
}

#[test]
fn without_a_display_bench_in_a_window_fails_with_one_line() {
    let out = vkhair()
        .args(["bench", "--window", "--frames", "1", "--out"])
        .arg(scratch("bench-window-no-display"))
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    assert_one_line_error(&out, "no display");
}
