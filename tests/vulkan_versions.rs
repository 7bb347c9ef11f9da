//! Vulkan 1.1 and 1.2 devices, faked by capping the real one (`ContextOptions::vulkan`,
//! `--vulkan`, `VKHAIR_VULKAN`): the device is used exactly as one of that version would be
//! (the validation layer holds vkhair to that `apiVersion`), so `--vulkan 1.1` runs the
//! render-pass and `vkCmdPipelineBarrier` paths of a GeForce 920M-class GPU and `1.2+khr` the
//! `VK_KHR_dynamic_rendering`/`VK_KHR_synchronization2` paths. Every technique and shadow mode
//! must render the same image as on the 1.3 path, validation (synchronization included) clean.

mod common;

use common::*;
use std::process::Command;
use vkhair::gpu::{Context, ContextOptions, DeviceSelector, ImageUse, Validation, Via, VulkanCap};
use vkhair::hair::generate::HairStyle;
use vkhair::render::{
    default_frame_state, render_offscreen, RenderSettings, RenderTargets, Renderer, ShadowMode,
    TargetFormats, Technique,
};
use vkhair::scene::Scene;

fn with_cap(cap: VulkanCap) -> Context {
    let options = ContextOptions {
        validation: Validation::Required,
        device: DeviceSelector::from_arg_or_env(None),
        vulkan: Some(cap),
        ..ContextOptions::default()
    };
    Context::new(&options).unwrap_or_else(|e| panic!("creating a Vulkan {cap} context: {e}"))
}

fn capped(cap: &str) -> Context {
    with_cap(VulkanCap::parse(cap).unwrap())
}

/// The uncapped context (whatever VKHAIR_VULKAN says) the capped ones are compared with;
/// `None` (the test skips) unless the device is Vulkan 1.3.
fn full() -> Option<Context> {
    let ctx = with_cap(VulkanCap::default());
    if ctx.info().vulkan != "1.3" {
        eprintln!(
            "skipping: the device is Vulkan {}, not 1.3",
            ctx.info().vulkan
        );
        return None;
    }
    Some(ctx)
}

fn settings(technique: Technique, mode: ShadowMode, samples: u32) -> RenderSettings {
    let mut s = RenderSettings {
        width: 96,
        height: 72,
        time: 1.0,
        technique,
        samples,
        guides: vkhair::scene::GuideSource::Auto(Some(30)),
        ..RenderSettings::default()
    };
    s.strands.count = Some(600);
    s.shadows.mode = mode;
    s.shadows.size = 64;
    s
}

fn scene() -> Scene {
    small_scene(HairStyle::Wavy, 300, 8)
}

/// `a` and `b` are the same image: identical, or within the golden tolerance.
fn assert_same(a: &image::RgbaImage, b: &image::RgbaImage, what: &str) {
    let (d, _) = diff_images(a, b);
    let tol = GOLDEN_TOLERANCE;
    assert!(
        d.mean <= tol.mean && d.p99 <= tol.p99,
        "{what}: the capped path rendered another image: {d:?}"
    );
    if d.max > 0 {
        eprintln!("{what}: not identical, within tolerance: {d:?}");
    }
}

#[test]
fn the_cap_picks_the_paths_of_a_device_of_that_version() {
    let Some(full) = full() else { return };
    assert_eq!(full.info().rendering, Via::Core);
    assert_eq!(full.info().synchronization, Via::Core);
    for cap in ["1.1", "1.2"] {
        let ctx = capped(cap);
        let info = ctx.info();
        assert_eq!(info.vulkan, cap);
        assert_eq!(
            info.api_version,
            full.info().api_version,
            "the device's own"
        );
        assert_eq!(info.rendering, Via::Fallback, "{cap}");
        assert_eq!(info.synchronization, Via::Fallback, "{cap}");
        assert_validation_clean(&ctx);
    }
    // Lavapipe has the KHR extensions; with +khr a 1.2 device uses them.
    let ctx = capped("1.2+khr");
    assert_eq!(ctx.info().rendering, Via::Extension);
    assert_eq!(ctx.info().synchronization, Via::Extension);
    assert_eq!(capped("1.3").info().rendering, Via::Core);
}

#[test]
fn every_technique_and_shadow_mode_renders_on_vulkan_1_1_as_on_1_3() {
    let Some(full) = full() else { return };
    let old = capped("1.1");
    let scene = scene();
    for technique in Technique::ALL {
        for mode in ShadowMode::ALL {
            // MSAA 4 resolves in the render pass; 1 stores the color attachment itself.
            for samples in [4, 1] {
                let s = settings(technique, mode, samples);
                let what = format!("{technique}, {mode} shadows, {samples}x MSAA");
                let a = render_offscreen(&old, &scene, &s)
                    .unwrap_or_else(|e| panic!("{what} on Vulkan 1.1: {e}"));
                let b = render_offscreen(&full, &scene, &s).unwrap();
                assert_same(&a.image, &b.image, &what);
                // Not a blank frame rendered identically twice.
                let bg = b.image.get_pixel(0, 0).0;
                assert!(
                    b.image.pixels().filter(|p| p.0 != bg).count() > 200,
                    "{what}"
                );
            }
        }
    }
    assert_validation_clean(&old);
    assert_validation_clean(&full);
}

#[test]
fn the_khr_extension_paths_of_a_1_2_device_render_as_core_1_3() {
    let Some(full) = full() else { return };
    let khr = capped("1.2+khr");
    let scene = scene();
    for technique in Technique::ALL {
        for (mode, samples) in [(ShadowMode::Dom, 4), (ShadowMode::Vsm, 1)] {
            let s = settings(technique, mode, samples);
            let what = format!("{technique}, {mode} shadows, {samples}x MSAA");
            let a = render_offscreen(&khr, &scene, &s)
                .unwrap_or_else(|e| panic!("{what} on Vulkan 1.2+khr: {e}"));
            let b = render_offscreen(&full, &scene, &s).unwrap();
            assert_same(&a.image, &b.image, &what);
        }
    }
    assert_validation_clean(&khr);
}

/// The hazards a GPU would show between frames (see `tests/sync.rs`), on the render-pass and
/// `vkCmdPipelineBarrier` path: two frames in one command buffer, then a readback.
#[test]
fn the_vulkan_1_1_path_is_free_of_hazards_across_frames() {
    let ctx = capped("1.1");
    assert_eq!(ctx.info().synchronization, Via::Fallback);
    let scene = scene();
    for technique in Technique::ALL {
        let guides = technique.uses_guides().then(|| scene.guides(30).unwrap());
        for mode in ShadowMode::ALL {
            let s = settings(technique, mode, 4);
            let formats = TargetFormats::new(if ctx.info().msaa4 { 4 } else { 1 });
            let messages = two_frames_and_readback(&ctx, &scene, guides.as_ref(), &s, formats);
            assert!(
                messages.is_empty(),
                "{technique} with {mode} shadows on Vulkan 1.1: {}",
                messages.join("\n")
            );
        }
    }
}

/// The canary of `tests/sync.rs` on the 1.1 path: a discard that waits for nothing, racing the
/// main pass's sampling of a shadow map, must be reported, so the clean runs above mean
/// something for render passes and `vkCmdPipelineBarrier` too.
#[test]
fn on_the_vulkan_1_1_path_a_racing_discard_is_still_reported() {
    let ctx = capped("1.1");
    let scene = small_scene(HairStyle::Straight, 50, 4);
    let s = settings(Technique::Brute, ShadowMode::Pcf, 1);
    let formats = TargetFormats::new(1);
    let renderer = Renderer::new(&ctx, formats, &scene, None, &s).unwrap();
    let targets = RenderTargets::new(&ctx, s.width, s.height, formats).unwrap();
    let state = default_frame_state(&scene, &s);
    renderer.update(&state).unwrap();
    ctx.submit_and_wait(|cmd| {
        renderer.render_frame(cmd, &targets, &state);
        cmd.discard(
            renderer.shadow_maps().images()[0],
            ImageUse::Undefined,
            ImageUse::DepthAttachment,
        );
        Ok(())
    })
    .unwrap();
    let messages = ctx.validation().messages();
    assert!(
        messages
            .iter()
            .any(|m| m.contains("SYNC-HAZARD-WRITE-AFTER-READ")),
        "the racing discard went unreported: {messages:?}"
    );
}

fn vkhair() -> Command {
    Command::new(env!("CARGO_BIN_EXE_vkhair"))
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// `vkhair render` of a small generated groom with `extra` options; the PNG.
fn cli_render(dir: &std::path::Path, name: &str, extra: &[&str]) -> image::RgbaImage {
    let png = dir.join(format!("{name}.png"));
    let out = vkhair()
        .args(["render", "--validation", "--width", "128", "--height", "96"])
        .args(["--strands", "800", "--time", "2", "--out"])
        .arg(&png)
        .args(["--hair", &dir.join("scene/default.hair").to_string_lossy()])
        .args(["--head", &dir.join("scene/head.obj").to_string_lossy()])
        .args(extra)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "vkhair render {extra:?}: {}",
        text(&out.stderr)
    );
    image::open(&png).unwrap().to_rgba8()
}

#[test]
fn vkhair_render_with_vulkan_1_1_matches_the_default_path() {
    let dir = manifest_dir().join("target/vulkan-versions");
    let out = vkhair()
        .args([
            "generate",
            "--strands",
            "1200",
            "--points",
            "10",
            "--out-dir",
        ])
        .arg(dir.join("scene"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out.stderr));
    for technique in Technique::ALL {
        let t = &technique.to_string();
        let shadows = ["--shadows", "dom", "--shadow-size", "128"];
        let base = [&["--technique", t][..], &shadows[..]].concat();
        let default = cli_render(&dir, &format!("{t}-default"), &base);
        let old = cli_render(
            &dir,
            &format!("{t}-1.1"),
            &[&base[..], &["--vulkan", "1.1"]].concat(),
        );
        assert_same(&old, &default, &format!("vkhair render --vulkan 1.1 ({t})"));
    }
    // VKHAIR_VULKAN does the same as --vulkan; a bad value is one line naming the choices.
    let out = vkhair()
        .env("VKHAIR_VULKAN", "1.0")
        .args(["render", "--width", "8", "--height", "8", "--out"])
        .arg(dir.join("never.png"))
        .output()
        .unwrap();
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("VKHAIR_VULKAN") && stderr.contains("1.1, 1.2 or 1.3"),
        "{stderr}"
    );
}

#[test]
fn vkhair_devices_says_what_each_device_runs_and_how() {
    let run = |args: &[&str], env: Option<&str>| {
        let mut c = vkhair();
        c.arg("devices").args(args);
        if let Some(v) = env {
            c.env("VKHAIR_VULKAN", v);
        }
        let out = c.output().unwrap();
        assert!(out.status.success(), "{}", text(&out.stderr));
        text(&out.stdout)
    };
    let ctx = context();
    let info = ctx.info();
    let plain = run(&[], None);
    eprintln!("{plain}");
    for expect in [
        format!("0: {}", info.name),
        format!("Vulkan {} reported", info.api_version),
        "techniques: brute: yes".to_string(),
        "shadows: none: yes".to_string(),
    ] {
        assert!(plain.contains(&expect), "`{expect}` not in:\n{plain}");
    }
    let old = run(&["--vulkan", "1.1"], None);
    for expect in [
        "used as 1.1 (--vulkan 1.1)",
        "rendering: render passes (no dynamic rendering)",
        "barriers: vkCmdPipelineBarrier (no synchronization2)",
    ] {
        assert!(old.contains(expect), "`{expect}` not in:\n{old}");
    }
    assert_eq!(run(&[], Some("1.1")), old, "VKHAIR_VULKAN=1.1");
    // A degraded device (VKHAIR_MASK_FEATURES) lists what it cannot run and why.
    let out = vkhair()
        .arg("devices")
        .env("VKHAIR_MASK_FEATURES", "tessellation")
        .output()
        .unwrap();
    let masked = text(&out.stdout);
    assert!(
        masked.contains("tess: no (lacks tessellationShader)") && masked.contains("guides: yes"),
        "{masked}"
    );
}
