//! Degraded devices, faked by hiding features of the real one (`ContextOptions::mask`,
//! `VKHAIR_MASK_FEATURES`): techniques that need a missing feature fail with a message naming
//! it and what runs instead; the others render exactly as on the complete device.

mod common;

use common::*;
use std::process::Command;
use vkhair::gpu::{Context, ContextOptions, DeviceSelector, FeatureMask, QueryPool, Validation};
use vkhair::hair::generate::HairStyle;
use vkhair::render::{render_offscreen, RenderSettings, ShadowMode, Technique};
use vkhair::scene::Scene;

fn masked(mask: FeatureMask) -> Context {
    let options = ContextOptions {
        validation: Validation::Required,
        device: DeviceSelector::from_arg_or_env(None),
        mask,
        ..ContextOptions::default()
    };
    Context::new(&options).unwrap_or_else(|e| panic!("creating the Vulkan context failed: {e}"))
}

fn settings(technique: Technique) -> RenderSettings {
    let mut s = RenderSettings {
        width: 48,
        height: 40,
        time: 1.0,
        technique,
        guides: vkhair::scene::GuideSource::Auto(Some(30)),
        ..RenderSettings::default()
    };
    s.tess.strands = Some(300);
    s.shadows.mode = ShadowMode::Pcf;
    s.shadows.size = 64;
    s
}

fn scene() -> Scene {
    small_scene(HairStyle::Straight, 150, 8)
}

/// Renders `technique` on `ctx` and on the unmasked device and requires the same pixels.
fn renders_as_on_the_full_device(ctx: &Context, full: &Context, technique: Technique) {
    let (scene, s) = (scene(), settings(technique));
    let a = render_offscreen(ctx, &scene, &s)
        .unwrap_or_else(|e| panic!("{technique} on the degraded device: {e}"));
    let b = render_offscreen(full, &scene, &s).unwrap();
    assert!(
        a.image == b.image,
        "{technique}: the degraded device rendered other pixels"
    );
}

fn refused(ctx: &Context, technique: Technique, feature: &str, alternative: &str) {
    let e = match render_offscreen(ctx, &scene(), &settings(technique)) {
        Ok(_) => panic!("{technique} ran without {feature}"),
        Err(e) => e.to_string(),
    };
    for part in [feature, alternative, &format!("`{technique}` technique")] {
        assert!(e.contains(part), "`{e}` does not mention `{part}`");
    }
    assert!(!e.contains('\n'), "{e}");
}

#[test]
fn without_tessellation_and_geometry_shaders_brute_force_still_renders() {
    let full = context();
    let ctx = masked(FeatureMask {
        tessellation: true,
        geometry: true,
        ..FeatureMask::default()
    });
    assert!(!ctx.info().tessellation && !ctx.info().geometry_shader);
    for technique in [Technique::Brute, Technique::BrutePerStrand] {
        renders_as_on_the_full_device(&ctx, &full, technique);
    }
    refused(
        &ctx,
        Technique::Guides,
        "geometryShader",
        "`--technique brute`",
    );
    refused(
        &ctx,
        Technique::Tess,
        "tessellationShader",
        "`--technique brute`",
    );
    assert_validation_clean(&ctx);
    assert_validation_clean(&full);
}

#[test]
fn without_tessellation_guides_still_render() {
    let full = context();
    let ctx = masked(FeatureMask {
        tessellation: true,
        ..FeatureMask::default()
    });
    assert!(!ctx.info().tessellation && ctx.info().geometry_shader == full.info().geometry_shader);
    renders_as_on_the_full_device(&ctx, &full, Technique::Guides);
    refused(&ctx, Technique::Tess, "tessellationShader", "`guides`");
    assert_validation_clean(&ctx);
}

#[test]
fn without_line_rasterization_or_statistics_every_technique_renders() {
    let full = context();
    let ctx = masked(FeatureMask {
        line_rasterization: true,
        pipeline_statistics: true,
        ..FeatureMask::default()
    });
    assert!(!ctx.info().line_rasterization && !ctx.info().pipeline_statistics);
    assert!(QueryPool::statistics(&ctx, 1).unwrap().is_none());
    for technique in Technique::ALL {
        renders_as_on_the_full_device(&ctx, &full, technique);
    }
    let frame = render_offscreen(&ctx, &scene(), &settings(Technique::Brute)).unwrap();
    assert!(frame.statistics.is_none());
    assert_validation_clean(&ctx);
}

fn vkhair_render(mask: &str, technique: &str) -> std::process::Output {
    let out = common::manifest_dir().join("target/degraded.png");
    Command::new(env!("CARGO_BIN_EXE_vkhair"))
        .env("VKHAIR_MASK_FEATURES", mask)
        .args(["render", "--validation", "--technique", technique])
        .args([
            "--strands",
            "300",
            "--width",
            "32",
            "--height",
            "32",
            "--out",
        ])
        .arg(out)
        .output()
        .expect("running vkhair")
}

#[test]
fn the_cli_names_the_missing_feature_and_runs_what_it_can() {
    let out = vkhair_render("tessellation", "tess");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    let last = stderr.trim_end().lines().last().unwrap_or_default();
    assert!(
        last.starts_with("error: ") && last.contains("lacks tessellationShader"),
        "{stderr}"
    );
    // The warning at start-up says what the device lacks and what that costs.
    assert!(
        stderr.contains("`tess` technique is unavailable"),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");

    let out = vkhair_render("tessellation,geometry", "brute");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );

    let out = vkhair_render("tesselation", "brute");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    assert!(stderr.contains("unknown feature `tesselation`"), "{stderr}");
}

#[test]
fn a_frame_too_large_for_the_device_is_a_clear_error() {
    let ctx = context();
    let mut s = settings(Technique::Brute);
    (s.width, s.height, s.samples) = (16384, 16384, 4);
    if !ctx.info().msaa4 {
        eprintln!("skipping: the device has no 4x MSAA");
        return;
    }
    let e = match render_offscreen(&ctx, &scene(), &s) {
        Ok(_) => {
            eprintln!("skipping: the device allows a 16384x16384 4x MSAA image");
            return;
        }
        Err(e) => e.to_string(),
    };
    eprintln!("{e}");
    assert!(
        (e.contains("more than") && e.contains("fewer MSAA samples")) || e.contains("memory"),
        "{e}"
    );
    assert!(!e.contains('\n'), "{e}");
    // Refused before vkCreateImage, so the layer has nothing to say.
    assert_validation_clean(&ctx);
}
