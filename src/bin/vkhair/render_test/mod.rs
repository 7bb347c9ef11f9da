//! `vkhair test MANIFEST`: render tests for a user's own grooms. Each case of the manifest is
//! rendered as `vkhair render` would render it and compared with its golden image; failing
//! cases leave their actual and difference images, and the run writes an HTML report and a
//! JUnit file. Exit status: 0 every case passed, 1 a case failed, 2 the run could not be made
//! (the manifest, a case's files or the device).

mod manifest;
mod report;

use clap::Args;
use manifest::{Case, Manifest};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;
use vkhair::cli::DeviceArgs;
use vkhair::gpu::Context;
use vkhair::metrics::fidelity::{compare_opacities, silhouette};
use vkhair::metrics::image_diff::{diff_images, ImageDiff};
use vkhair::render::render_offscreen;

/// Render each case of a manifest and compare it with its golden image.
#[derive(Args)]
#[command(next_help_heading = "Test")]
pub struct TestArgs {
    /// The manifest (TOML): `[defaults]` and `[[case]]` tables of `vkhair render`'s options
    /// by long name, `groom` for the groom (docs/render-tests.md).
    manifest: PathBuf,
    /// Where report.html, junit.xml and the failing cases' actual and diff images go.
    #[arg(long, default_value = "vkhair-test")]
    out: PathBuf,
    /// Write the goldens (every case, or those --case names) instead of comparing.
    #[arg(long)]
    update: bool,
    /// Only this case (repeatable).
    #[arg(long = "case", value_name = "NAME")]
    cases: Vec<String>,
    #[command(flatten)]
    device: DeviceArgs,
}

/// How one case ended.
pub enum Verdict {
    /// Within every bound.
    Pass,
    /// Its golden was written (`--update`).
    Updated,
    /// Why it failed.
    Fail(String),
}

/// One case's result, for the console, the report and the JUnit file.
pub struct Outcome {
    pub name: String,
    pub options: Vec<(String, String)>,
    pub verdict: Verdict,
    pub diff: Option<ImageDiff>,
    pub block_iou: Option<f32>,
    pub bounds: String,
    pub seconds: f64,
    /// PNG bytes: the golden (when there is one), the actual frame, the difference.
    pub golden: Option<Vec<u8>>,
    pub actual: Vec<u8>,
    pub difference: Option<Vec<u8>>,
}

/// Runs the command; the exit status as the module says.
pub fn run(args: &TestArgs) -> ExitCode {
    match test(args) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}

/// Whether every case passed; `Err` when the run could not be made.
fn test(args: &TestArgs) -> anyhow::Result<bool> {
    let manifest = Manifest::load(&args.manifest)?;
    if let Some(unknown) = args
        .cases
        .iter()
        .find(|n| !manifest.cases.iter().any(|c| &c.name == *n))
    {
        anyhow::bail!("{}: no case `{unknown}`", manifest.path.display());
    }
    let chosen: Vec<&Case> = manifest
        .cases
        .iter()
        .filter(|c| args.cases.is_empty() || args.cases.contains(&c.name))
        .collect();
    let ctx = Context::new(&args.device.context_options())?;
    std::fs::create_dir_all(&args.out)
        .map_err(|e| anyhow::anyhow!("{}: {e}", args.out.display()))?;
    if args.update {
        std::fs::create_dir_all(&manifest.goldens)
            .map_err(|e| anyhow::anyhow!("{}: {e}", manifest.goldens.display()))?;
    }
    let started = Instant::now();
    let mut outcomes = Vec::new();
    for case in chosen {
        let outcome = run_case(&ctx, &manifest, case, args)?;
        print_outcome(&outcome);
        outcomes.push(outcome);
    }
    let failed = outcomes
        .iter()
        .filter(|o| matches!(o.verdict, Verdict::Fail(_)))
        .count();
    let seconds = started.elapsed().as_secs_f64();
    let html = args.out.join("report.html");
    let junit = args.out.join("junit.xml");
    let write = |path: &Path, text: String| {
        std::fs::write(path, text).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))
    };
    write(&html, report::html(&manifest, &outcomes, &ctx.info().name))?;
    write(&junit, report::junit(&manifest, &outcomes, seconds))?;
    let tally = if args.update {
        format!("{} golden(s) written", outcomes.len() - failed)
    } else {
        format!("{} passed", outcomes.len() - failed)
    };
    println!(
        "{} case(s): {tally}, {failed} failed; {} and {}",
        outcomes.len(),
        html.display(),
        junit.display()
    );
    Ok(failed == 0)
}

/// Renders and judges one case. `Err` only for input that stops the run (a groom that does
/// not load).
fn run_case(
    ctx: &Context,
    manifest: &Manifest,
    case: &Case,
    args: &TestArgs,
) -> anyhow::Result<Outcome> {
    let started = Instant::now();
    let scene = case
        .groom
        .load()
        .map_err(|e| anyhow::anyhow!("{}: case `{}`: {e}", manifest.path.display(), case.name))?;
    let before = ctx.validation().count();
    let frame = render_offscreen(ctx, &scene, &case.settings)
        .map_err(|e| anyhow::anyhow!("case `{}`: {e}", case.name))?;
    let messages = ctx.validation().count() - before;
    let actual = png(&frame.image)?;
    let golden_path = manifest.golden(case);
    let mut outcome = Outcome {
        name: case.name.clone(),
        options: case.options.clone(),
        verdict: Verdict::Pass,
        diff: None,
        block_iou: None,
        bounds: bounds(case),
        seconds: 0.0,
        golden: None,
        actual,
        difference: None,
    };
    if args.update {
        std::fs::write(&golden_path, &outcome.actual)
            .map_err(|e| anyhow::anyhow!("{}: {e}", golden_path.display()))?;
        outcome.verdict = Verdict::Updated;
    } else {
        outcome.verdict = judge(case, &golden_path, &frame.image, &mut outcome, manifest)?;
    }
    if messages > 0 {
        outcome.verdict = Verdict::Fail(format!("{messages} validation message(s)"));
    }
    if let Verdict::Fail(_) = outcome.verdict {
        let file = |what: &str| args.out.join(format!("{}.{what}.png", case.name));
        std::fs::write(file("actual"), &outcome.actual)?;
        if let Some(d) = &outcome.difference {
            std::fs::write(file("diff"), d)?;
        }
    }
    outcome.seconds = started.elapsed().as_secs_f64();
    Ok(outcome)
}

/// The comparison with the golden at `path`.
fn judge(
    case: &Case,
    path: &Path,
    actual: &image::RgbaImage,
    outcome: &mut Outcome,
    manifest: &Manifest,
) -> anyhow::Result<Verdict> {
    let Ok(bytes) = std::fs::read(path) else {
        return Ok(Verdict::Fail(format!(
            "no golden at {}: write it with `vkhair test {} --update --case {}`",
            path.display(),
            manifest.path.display(),
            case.name
        )));
    };
    let golden = match image::load_from_memory(&bytes) {
        Ok(g) => g.to_rgba8(),
        Err(e) => return Ok(Verdict::Fail(format!("{}: {e}", path.display()))),
    };
    outcome.golden = Some(bytes);
    let Some((diff, picture)) = diff_images(actual, &golden) else {
        return Ok(Verdict::Fail(format!(
            "the frame is {}x{}, the golden {}x{}",
            actual.width(),
            actual.height(),
            golden.width(),
            golden.height()
        )));
    };
    outcome.diff = Some(diff);
    outcome.difference = Some(png(&picture)?);
    let mut why = Vec::new();
    if diff.mean > case.tolerance.mean {
        why.push(format!("mean {:.3} > {}", diff.mean, case.tolerance.mean));
    }
    if diff.p99 > case.tolerance.p99 {
        why.push(format!("p99 {} > {}", diff.p99, case.tolerance.p99));
    }
    if let Some(min) = case.min_block_iou {
        let (w, h) = actual.dimensions();
        let (a, b) = (silhouette(&golden), silhouette(actual));
        let iou = compare_opacities("silhouette", &a, &b, w, h).block_iou;
        outcome.block_iou = Some(iou);
        if iou < min {
            why.push(format!("block IoU {iou:.3} < {min}"));
        }
    }
    Ok(if why.is_empty() {
        Verdict::Pass
    } else {
        Verdict::Fail(why.join(", "))
    })
}

/// The case's bounds, as the report shows them.
fn bounds(case: &Case) -> String {
    let mut s = format!(
        "mean ≤ {}, p99 ≤ {}",
        case.tolerance.mean, case.tolerance.p99
    );
    if let Some(min) = case.min_block_iou {
        s += &format!(", block IoU ≥ {min}");
    }
    s
}

fn png(image: &image::RgbaImage) -> anyhow::Result<Vec<u8>> {
    let mut bytes = Vec::new();
    image.write_to(
        &mut std::io::Cursor::new(&mut bytes),
        image::ImageFormat::Png,
    )?;
    Ok(bytes)
}

fn print_outcome(o: &Outcome) {
    let figures = match (&o.diff, o.block_iou) {
        (Some(d), Some(iou)) => format!(
            "mean {:.3}, p99 {}, max {}, block IoU {iou:.3}",
            d.mean, d.p99, d.max
        ),
        (Some(d), None) => format!("mean {:.3}, p99 {}, max {}", d.mean, d.p99, d.max),
        _ => String::new(),
    };
    match &o.verdict {
        Verdict::Pass => println!("pass     {}: {figures} ({})", o.name, o.bounds),
        Verdict::Updated => println!("updated  {}: golden written", o.name),
        Verdict::Fail(why) => println!("FAIL     {}: {why}", o.name),
    }
}
