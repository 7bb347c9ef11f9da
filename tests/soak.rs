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
//!
//! The counted frames run in a child process with glibc's mmap threshold fixed at 64 KiB
//! ([`TUNABLES`]). Why: lavapipe bins each render pass into 64-KiB blocks (65,552-byte
//! `malloc`s from its queue thread, seen with gdb on `mprotect`) and frees them when the pass is
//! drawn. With glibc's default, *dynamic* thresholds those blocks come from the thread's arena,
//! and the arena keeps what it once grew to: on Mesa 22.3 one frame (3,277 of the 10,000-frame
//! run, whatever the scene time) needs 13 blocks more than any before, and resident memory
//! steps up 1 MiB for good although all 13 are freed (flat for the 6,700 frames after). With a
//! fixed threshold, blocks of 64 KiB or more are mapped and unmapped with each use and small
//! ones still come from the heaps, so what stays resident is what is still allocated: the same
//! 4,000 frames grow by 0 bytes instead of 1,118,208. The cost is time: the frames run about
//! 2x slower (an mmap per block). Resident memory alone can miss a leak that reuses memory
//! freed earlier, so the bytes `malloc` has handed out (`gpu::heap_in_use`, every thread's,
//! the driver's included) must stay flat too: a leak of 1 KB a frame, injected once to check,
//! fails 2,000 frames on that count.

mod common;

use common::*;
use std::collections::{BTreeMap, BTreeSet};
use vkhair::gpu::{heap_in_use, Context, ContextOptions, ImageUse, Validation};
use vkhair::hair::generate::HairStyle;
use vkhair::render::{
    default_frame_state, RenderSettings, RenderTargets, Renderer, ShadowMode, ShadowSettings,
    TargetFormats, Technique,
};
use vkhair::scene::Scene;

/// See the module docs: resident memory then follows live allocations, not glibc's high-water
/// mark of freed driver blocks.
const TUNABLES: &str = "glibc.malloc.mmap_threshold=65536";
/// Set in the child process that counts the frames.
const CHILD: &str = "VKHAIR_SOAK_CHILD";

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

/// Resident bytes per mapping (`/proc/self/smaps`), keyed by address range and name.
fn smaps() -> BTreeMap<String, u64> {
    let text = std::fs::read_to_string("/proc/self/smaps").unwrap_or_default();
    let (mut out, mut key) = (BTreeMap::new(), String::new());
    for line in text.lines() {
        let fields: Vec<&str> = line.split_whitespace().collect();
        match fields.as_slice() {
            ["Rss:", kib, ..] => {
                out.insert(key.clone(), kib.parse::<u64>().unwrap_or(0) * 1024);
            }
            [range, _, _, _, _, rest @ ..] if !range.ends_with(':') => {
                key = format!("{range} {}", rest.first().unwrap_or(&"[anon]"));
            }
            _ => {}
        }
    }
    out
}

/// Mappings whose resident size changed by more than 16 KiB from `before` to `after` (where
/// a step comes from: a heap, a thread's arena, a library).
fn smaps_diff(before: &BTreeMap<String, u64>, after: &BTreeMap<String, u64>) -> String {
    let keys: BTreeSet<&String> = before.keys().chain(after.keys()).collect();
    let changed: Vec<String> = keys
        .into_iter()
        .filter_map(|k| {
            let (b, a) = (before.get(k).copied(), after.get(k).copied());
            (b.unwrap_or(0).abs_diff(a.unwrap_or(0)) > 16 << 10).then(|| {
                let show = |v: Option<u64>| v.map_or("none".into(), |v| v.to_string());
                format!("{k}: {} -> {}", show(b), show(a))
            })
        })
        .collect();
    changed.join("; ")
}

fn settings() -> RenderSettings {
    let mut settings = RenderSettings {
        width: 64,
        height: 48,
        technique: Technique::Tess,
        guides: vkhair::scene::GuideSource::Auto(Some(30)),
        ..RenderSettings::default()
    };
    settings.strands.count = Some(400);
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
    if cfg!(target_env = "gnu") && std::env::var_os(CHILD).is_none() {
        // glibc reads its tunables at start-up: count the frames in a child process.
        let tunables = match std::env::var("GLIBC_TUNABLES") {
            Ok(t) if !t.is_empty() => format!("{t}:{TUNABLES}"),
            _ => TUNABLES.to_string(),
        };
        let out = std::process::Command::new(std::env::current_exe().unwrap())
            .args(["--exact", "--nocapture", "--test-threads=1"])
            .arg("memory_stays_flat_over_many_frames_and_nothing_leaks")
            .env(CHILD, "1")
            .env("GLIBC_TUNABLES", &tunables)
            .output()
            .expect("running the soak child process");
        eprint!("{}", String::from_utf8_lossy(&out.stderr));
        assert!(
            out.status.success(),
            "the soak run (GLIBC_TUNABLES={tunables}) failed"
        );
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
    let (mut heap_after_warmup, mut heap_last) = (0, 0);
    let mut snapshot = smaps();
    let start = std::time::Instant::now();
    run(&ctx, &scene, frames, |frame| {
        let rss = rss_bytes().unwrap();
        heap_last = heap_in_use().unwrap_or(0);
        if frame + 1 == WARMUP {
            (after_warmup, heap_after_warmup) = (rss, heap_last);
        }
        if (frame + 1) % (frames / 10).max(1) == 0 {
            eprintln!(
                "soak: frame {}: resident {:.3} MB, malloc in use {:.3} MB",
                frame + 1,
                rss as f64 / 1e6,
                heap_last as f64 / 1e6
            );
        }
        // Steps say more than totals: when, and how much.
        if frame >= WARMUP && rss > last + (64 << 10) {
            let now = smaps();
            let grew = smaps_diff(&snapshot, &now);
            eprintln!(
                "soak: frame {}: resident +{} bytes: {grew}",
                frame + 1,
                rss - last
            );
            snapshot = now;
        } else if frame % 100 == 0 {
            snapshot = smaps();
        }
        peak = peak.max(rss);
        last = rss;
    });
    let growth = last.saturating_sub(after_warmup);
    let heap_growth = heap_last.saturating_sub(heap_after_warmup);
    eprintln!(
        "soak: {frames} frames in {:.1} s; resident {:.3} MB after {WARMUP} frames, {:.3} MB \
         at the last frame (peak {:.3} MB): growth {growth} bytes; malloc in use: growth \
         {heap_growth} bytes",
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
    // Resident memory misses a leak that fills memory freed earlier (1 KB a frame for 2,000
    // frames showed as 0.33 MB); the allocator's own count does not.
    assert!(
        heap_growth < MAX_GROWTH,
        "malloc'd memory grew by {heap_growth} bytes over {} frames after warm-up",
        frames - WARMUP
    );
}
