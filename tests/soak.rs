//! Soak: one renderer drawing frame after frame (the light moving, a readback now and then)
//! keeps the resident memory flat after warm-up and leaves gpu-allocator empty once dropped.
//! CI runs a few hundred frames; the 10,000-frame run is
//! `VKHAIR_SOAK_FRAMES=10000 cargo test --release --test soak -- --nocapture`.
//!
//! The frames are first drawn on a validated context (synchronization validation included, any
//! message fails), then counted for memory on one without validation: the Khronos layer's
//! synchronization validation (1.3.239) itself grows by about 5 KB per submission (measured
//! here: 4.9 MB over 1,000 frames with it, 65 KB with core validation only, 0 without), which
//! would hide what vkhair does.
//! One test in this binary: resident memory is per process, so nothing may run beside it.

mod common;

use common::*;
use vkhair::gpu::{Context, ContextOptions, ImageUse, Validation};
use vkhair::hair::generate::HairStyle;
use vkhair::render::{
    default_frame_state, RenderSettings, RenderTargets, Renderer, ShadowMode, ShadowSettings,
    TargetFormats, Technique,
};
use vkhair::scene::Scene;

/// Growth allowed between the end of warm-up and the last frame.
const MAX_GROWTH: u64 = 1 << 20;
const WARMUP: u32 = 50;
const VALIDATED_FRAMES: u32 = 60;

/// Resident set size of this process, bytes (Linux).
fn rss_bytes() -> Option<u64> {
    let statm = std::fs::read_to_string("/proc/self/statm").ok()?;
    let pages: u64 = statm.split_whitespace().nth(1)?.parse().ok()?;
    Some(pages * 4096)
}

fn settings() -> RenderSettings {
    let mut settings = RenderSettings {
        width: 64,
        height: 48,
        technique: Technique::Tess,
        guides: vkhair::scene::GuideSource::Auto(Some(30)),
        ..RenderSettings::default()
    };
    settings.tess.strands = Some(400);
    // VSM: the most passes per frame (depth, moments, two blurs, main).
    settings.shadows = ShadowSettings {
        mode: ShadowMode::Vsm,
        size: 64,
        ..ShadowSettings::default()
    };
    settings
}

/// Draws `frames` frames on `ctx`, calling `each(frame)` after each; then drops everything and
/// requires gpu-allocator to hold no allocation.
fn run(ctx: &Context, scene: &Scene, frames: u32, mut each: impl FnMut(u32)) {
    let settings = settings();
    let guides = scene.guides_from(&settings.guides).unwrap();
    let formats = TargetFormats::new(1);
    let renderer = Renderer::new(ctx, formats, scene, Some(&guides), &settings).unwrap();
    let targets = RenderTargets::new(ctx, settings.width, settings.height, formats).unwrap();
    let mut state = default_frame_state(scene, &settings);
    for frame in 0..frames {
        state.time = frame as f32 * 0.02;
        renderer.update(&state).unwrap();
        ctx.submit_and_wait(|cmd| {
            renderer.render_frame(cmd, &targets, &state);
            Ok(())
        })
        .unwrap();
        if frame % 50 == 49 {
            ctx.read_rgba8(targets.output(), ImageUse::ColorAttachment)
                .unwrap();
        }
        each(frame);
    }
    drop((renderer, targets));
    let (allocations, bytes, blocks) = ctx.allocator_report();
    eprintln!(
        "soak: gpu-allocator after dropping everything: {allocations} allocations, {bytes} bytes \
         ({blocks} bytes of empty blocks kept for reuse)"
    );
    assert_eq!(
        (allocations, bytes),
        (0, 0),
        "GPU memory still allocated at exit"
    );
}

#[test]
fn memory_stays_flat_over_many_frames_and_nothing_leaks() {
    let frames: u32 = std::env::var("VKHAIR_SOAK_FRAMES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(300)
        .max(WARMUP + 1);
    if rss_bytes().is_none() {
        eprintln!("skipping: /proc/self/statm is unavailable (not Linux)");
        return;
    }
    let scene = small_scene(HairStyle::Wavy, 200, 8);

    let validated = context();
    run(&validated, &scene, VALIDATED_FRAMES, |_| {});
    assert_validation_clean(&validated);
    drop(validated);

    let ctx = Context::new(&ContextOptions {
        validation: Validation::Off,
        ..ContextOptions::default()
    })
    .unwrap();
    let (mut after_warmup, mut peak, mut last) = (0, 0, 0);
    let start = std::time::Instant::now();
    run(&ctx, &scene, frames, |frame| {
        let rss = rss_bytes().unwrap();
        if frame + 1 == WARMUP {
            after_warmup = rss;
        }
        if (frame + 1) % (frames / 10).max(1) == 0 {
            eprintln!(
                "soak: frame {}: resident {:.3} MB",
                frame + 1,
                rss as f64 / 1e6
            );
        }
        // Steps say more than totals: when, and how much.
        if frame >= WARMUP && rss > last + (64 << 10) {
            eprintln!("soak: frame {}: resident +{} bytes", frame + 1, rss - last);
        }
        peak = peak.max(rss);
        last = rss;
    });
    let growth = last.saturating_sub(after_warmup);
    eprintln!(
        "soak: {frames} frames in {:.1} s; resident {:.3} MB after {WARMUP} frames, {:.3} MB \
         at the last frame (peak {:.3} MB): growth {growth} bytes",
        start.elapsed().as_secs_f64(),
        after_warmup as f64 / 1e6,
        last as f64 / 1e6,
        peak as f64 / 1e6,
    );
    assert!(
        growth < MAX_GROWTH,
        "resident memory grew by {growth} bytes over {} frames after warm-up",
        frames - WARMUP
    );
}
