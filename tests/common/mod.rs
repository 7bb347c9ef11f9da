//! Shared test helpers: a validated Vulkan context, small scenes and golden-image comparison.
#![allow(dead_code)]

pub mod probe;
pub mod viewer;

use std::path::{Path, PathBuf};
use vkhair::gpu::{Context, ContextOptions, DeviceSelector, Validation};
use vkhair::hair::generate::{GroomParams, HairStyle};
use vkhair::scene::{self, Scene};

/// A context with the validation layer required, on the device `VKHAIR_DEVICE` names (tests run
/// on lavapipe in CI).
pub fn context() -> Context {
    let options = ContextOptions {
        validation: Validation::Required,
        device: DeviceSelector::from_arg_or_env(None),
        instance_extensions: Vec::new(),
        swapchain: false,
        mask: Default::default(),
        // VKHAIR_VULKAN caps it, so the whole suite can run on the 1.1 path too.
        vulkan: None,
    };
    Context::new(&options).unwrap_or_else(|e| panic!("creating the Vulkan context failed: {e}"))
}

/// A validated context for tests that read pipeline statistics; `None`, with the reason
/// printed, on a device without `pipelineStatisticsQuery`.
pub fn statistics_context() -> Option<Context> {
    let ctx = context();
    if ctx.info().pipeline_statistics {
        Some(ctx)
    } else {
        eprintln!("skipping: the device has no pipeline-statistics queries");
        None
    }
}

/// Panics with every message if the validation layer reported anything.
pub fn assert_validation_clean(ctx: &Context) {
    let messages = ctx.validation().messages();
    assert!(
        messages.is_empty(),
        "{} validation message(s):\n{}",
        messages.len(),
        messages.join("\n")
    );
}

/// The default head with a small generated groom (fast on lavapipe).
pub fn small_scene(style: HairStyle, strands: usize, points: usize) -> Scene {
    let params = GroomParams {
        style,
        strands,
        points_per_strand: points,
        ..GroomParams::default()
    };
    let (shape, groom) = scene::default_scene_data(&params);
    Scene::new(Some(shape.mesh(scene::HEAD_RESOLUTION)), groom)
}

pub fn manifest_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs the `vkhair` binary with `args`.
pub fn vkhair(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_vkhair"))
        .args(args)
        .output()
        .expect("running vkhair")
}

/// `target/<folder>/<name>`, the folder made: a test's scratch file.
pub fn scratch(folder: &str, name: &str) -> PathBuf {
    let dir = manifest_dir().join("target").join(folder);
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// `../shared/data/tressfx/<name>` when present; prints why a test skips otherwise.
pub fn tressfx(name: &str) -> Option<PathBuf> {
    let p = manifest_dir().join("../shared/data/tressfx").join(name);
    if p.exists() {
        Some(p)
    } else {
        eprintln!("skipping: {} not found (../shared is absent)", p.display());
        None
    }
}

pub use vkhair::metrics::image_diff::{ImageDiff, Tolerance, GOLDEN_TOLERANCE};

/// [`vkhair::metrics::image_diff::diff_images`] of two frames that must have one size.
pub fn diff_images(a: &image::RgbaImage, b: &image::RgbaImage) -> (ImageDiff, image::RgbaImage) {
    vkhair::metrics::image_diff::diff_images(a, b).expect("image sizes differ")
}

/// Compares `actual` with `tests/golden/<name>.png`. A missing golden fails unless
/// `VKHAIR_UPDATE_GOLDEN=1`, which (re)writes it. Actual and diff images go to
/// `target/golden/`.
pub fn check_golden(name: &str, actual: &image::RgbaImage, tol: &Tolerance) {
    let golden_path = manifest_dir()
        .join("tests/golden")
        .join(format!("{name}.png"));
    let out_dir = manifest_dir().join("target/golden");
    std::fs::create_dir_all(&out_dir).unwrap();
    let actual_path = out_dir.join(format!("{name}.actual.png"));
    actual.save(&actual_path).unwrap();
    if std::env::var("VKHAIR_UPDATE_GOLDEN").as_deref() == Ok("1") {
        actual.save(&golden_path).unwrap();
        eprintln!("updated {}", golden_path.display());
        return;
    }
    let golden = load_png(&golden_path).unwrap_or_else(|| {
        panic!(
            "golden image {} is missing; actual is at {}. Regenerate with VKHAIR_UPDATE_GOLDEN=1",
            golden_path.display(),
            actual_path.display()
        )
    });
    let (d, diff) = diff_images(actual, &golden);
    let diff_path = out_dir.join(format!("{name}.diff.png"));
    diff.save(&diff_path).unwrap();
    eprintln!("{name}: mean {:.3}, p99 {}, max {}", d.mean, d.p99, d.max);
    assert!(
        d.within(tol),
        "{name} differs from its golden: mean {:.3} (max {}), p99 {} (max {}); see {} and {}",
        d.mean,
        tol.mean,
        d.p99,
        tol.p99,
        actual_path.display(),
        diff_path.display()
    );
}

fn load_png(path: &Path) -> Option<image::RgbaImage> {
    Some(image::open(path).ok()?.to_rgba8())
}

/// Two frames of `settings` recorded into one command buffer, then a readback of the output:
/// frame 2's light pass overwrites maps frame 1's main pass sampled, and its main pass clears
/// targets frame 1 drew, so only barriers (not a fence) order them; the copy must wait for the
/// frame's writes. Returns the validation messages so far (synchronization validation
/// included).
pub fn two_frames_and_readback(
    ctx: &Context,
    scene: &Scene,
    guides: Option<&vkhair::hair::follow::GuideSet>,
    settings: &vkhair::render::RenderSettings,
    formats: vkhair::render::TargetFormats,
) -> Vec<String> {
    use vkhair::render::{default_frame_state, RenderTargets, Renderer};
    let what = format!("{} {}", settings.technique, settings.shadows.mode);
    let renderer = Renderer::new(ctx, formats, scene, guides, settings)
        .unwrap_or_else(|e| panic!("{what}: {e}"));
    let targets = RenderTargets::new(ctx, settings.width, settings.height, formats).unwrap();
    let state = default_frame_state(scene, settings);
    renderer.update(&state).unwrap();
    ctx.submit_and_wait(|cmd| {
        renderer.render_frame(cmd, &targets, &state);
        renderer.render_frame(cmd, &targets, &state);
        Ok(())
    })
    .unwrap();
    ctx.read_rgba8(targets.output(), vkhair::gpu::ImageUse::ColorAttachment)
        .unwrap();
    ctx.validation().messages()
}
