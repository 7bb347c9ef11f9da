//! Degraded devices, faked by hiding features of the real one (`ContextOptions::mask`,
//! `VKHAIR_MASK_FEATURES`): techniques that need a missing feature fail with a message naming
//! it and what runs instead; the others render exactly as on the complete device.

mod common;

use common::*;
use std::process::Command;
use vkhair::gpu::{Context, ContextOptions, DeviceSelector, FeatureMask, QueryPool, Validation};
use vkhair::hair::generate::HairStyle;
use vkhair::render::tess::budget as tess_budget;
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
    s.strands.count = Some(300);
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
fn without_64_bit_atomics_raster_is_refused_and_lines_render() {
    let full = context();
    let ctx = masked(FeatureMask {
        int64_atomics: true,
        ..FeatureMask::default()
    });
    assert!(!ctx.info().int64_atomics);
    renders_as_on_the_full_device(&ctx, &full, Technique::Lines);
    refused(
        &ctx,
        Technique::Raster,
        "shaderBufferInt64Atomics",
        "`lines`",
    );
    assert_validation_clean(&ctx);
}

#[test]
fn with_the_smallest_texel_views_raster_reads_storage_buffers_and_renders_the_same() {
    let full = context();
    let ctx = masked(FeatureMask {
        large_texel_buffers: true,
        ..FeatureMask::default()
    });
    let min = vkhair::gpu::MemoryLimits::MIN_TEXEL_BUFFER_ELEMENTS;
    assert_eq!(ctx.info().memory.max_texel_buffer_elements, min);
    // More words than a minimal view covers, in the main pass (320 x 240) and the light's
    // depth map (512^2), so both fall back here and read texels on the full device.
    let mut s = settings(Technique::Raster);
    (s.width, s.height) = (320, 240);
    s.shadows.size = 512;
    assert!(u64::from(s.width * s.height) > min);
    assert!(full.info().memory.max_texel_buffer_elements >= 512 * 512);
    let groom = scene();
    let a = render_offscreen(&ctx, &groom, &s).unwrap();
    let b = render_offscreen(&full, &groom, &s).unwrap();
    assert!(
        a.image == b.image,
        "the storage-buffer reads rendered other pixels"
    );
    assert_validation_clean(&ctx);
}

#[test]
fn with_the_smallest_texel_views_the_hair_set_is_read_from_storage_and_renders_the_same() {
    let full = context();
    let ctx = masked(FeatureMask {
        large_texel_buffers: true,
        ..FeatureMask::default()
    });
    // Every groom strand a follow strand: 5,000 x (16 + 2) offsets and 5,000 x 17 generated
    // vertices, more than a minimal texel view covers, so the masked device reads the hair
    // set's and the generated strands' storage buffers (SPEC_HAIR_TEXELS and
    // SPEC_STRAND_TEXELS false) and the full one their texel views.
    let groom = small_scene(HairStyle::Straight, 5000, 16);
    let min = vkhair::gpu::MemoryLimits::MIN_TEXEL_BUFFER_ELEMENTS as usize;
    assert!(groom.groom.strand_count() * 17 > min);
    for technique in Technique::ALL {
        if !technique.draws_follow_strands() {
            continue;
        }
        let mut s = settings(technique);
        s.strands.count = None;
        s.strands.segments = 16;
        let a = render_offscreen(&ctx, &groom, &s).unwrap();
        let b = render_offscreen(&full, &groom, &s).unwrap();
        assert!(
            a.image == b.image,
            "{technique}: the storage-buffer reads rendered other pixels"
        );
    }
    assert_validation_clean(&ctx);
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
    assert!(!ctx.info().smooth_lines && !ctx.info().pipeline_statistics);
    assert!(full.info().smooth_lines, "lavapipe has smoothLines");
    assert!(QueryPool::statistics(&ctx, 1).unwrap().is_none());
    for technique in Technique::ALL {
        renders_as_on_the_full_device(&ctx, &full, technique);
    }
    // `--smooth-lines` without smoothLines draws the aliased lines the full device draws
    // without it (and warns), where the full device draws other pixels with it.
    let groom = scene();
    let mut s = settings(Technique::Lines);
    s.samples = 1;
    let aliased = render_offscreen(&full, &groom, &s).unwrap().image;
    s.smooth_lines = true;
    let fallback = render_offscreen(&ctx, &groom, &s).unwrap().image;
    let smooth = render_offscreen(&full, &groom, &s).unwrap().image;
    assert!(
        fallback == aliased,
        "masked smooth lines are not the aliased ones"
    );
    assert!(smooth != aliased, "the full device drew no smooth lines");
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

/// `vkhair <args> --strands <strands>` on a small frame.
fn vkhair_strands(command: &str, strands: &str) -> std::process::Output {
    let out = common::manifest_dir().join("target/degraded-strands.png");
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_vkhair"));
    cmd.args([
        command,
        "--strands",
        strands,
        "--width",
        "32",
        "--height",
        "32",
    ]);
    if command == "render" {
        cmd.arg("--out").arg(out);
    } else {
        let dir = common::manifest_dir().join("target/degraded-bench");
        cmd.args([
            "--techniques",
            "tess",
            "--frames",
            "2",
            "--warmup",
            "0",
            "--out",
        ]);
        cmd.arg(dir);
    }
    cmd.output().expect("running vkhair")
}

#[test]
fn a_huge_strand_count_is_a_clear_error_before_anything_is_allocated() {
    // 50M follow strands: gigabytes of offsets, far past lavapipe's 128 MiB
    // maxStorageBufferRange (or, on a larger device, its heap or the host's memory). The check
    // runs on the plan, so this is fast: nothing of that size is made.
    for command in ["render", "bench"] {
        let start = std::time::Instant::now();
        let out = vkhair_strands(command, "50000000");
        let stderr = String::from_utf8_lossy(&out.stderr);
        eprintln!("{command}: {stderr}");
        assert_eq!(out.status.code(), Some(1), "{command}: {stderr}");
        let last = stderr.trim_end().lines().last().unwrap_or_default();
        assert!(
            last.starts_with("error: ") && last.contains("50000000 follow strands"),
            "{stderr}"
        );
        // Which resource, how much it needs, which limit, what fits.
        assert!(
            last.contains("needs")
                && last.contains("more than the")
                && last.contains("allows at most"),
            "{last}"
        );
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert!(
            start.elapsed().as_secs() < 60,
            "{command} took {:?}",
            start.elapsed()
        );
    }
}

#[test]
fn a_large_but_feasible_strand_count_passes_the_check_and_renders() {
    let ctx = context();
    let scene = scene();
    let mut s = settings(Technique::Tess);
    let guides = scene.guides_from(&s.guides).unwrap();
    // The limits come from the device: find the largest count its storage-buffer range allows
    // for the offsets (8 bytes a control point) and require 90% of it to pass, when the host
    // has the memory lavapipe needs for that many.
    let per_strand = (guides.points_per_guide as u64 + 2) * 8;
    let most = ctx.info().memory.max_storage_buffer_range / per_strand;
    s.strands.count = Some((most * 9 / 10).min(u32::MAX as u64) as u32);
    let result = tess_budget::check(&ctx, &guides, &s.strands);
    match (&result, tess_budget::host_available()) {
        (Err(e), Some(host)) if e.to_string().contains("host memory") => {
            eprintln!("skipping the large count: {host} bytes of host memory free: {e}")
        }
        _ => assert!(
            result.is_ok(),
            "{} strands: {result:?}",
            s.strands.count.unwrap()
        ),
    }
    // End to end, a count above the scene's own (150) that lavapipe draws in seconds.
    let out = vkhair_strands("render", "20000");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
