//! `vkhair bench`: offscreen, or in a window with `--window`.

use super::context;
use anyhow::{bail, Context as _, Result};
use clap::Args;
use std::path::PathBuf;
use vkhair::cli::{number, DeviceArgs, FrameArgs, GroomArgs, HairOptions};
use vkhair::gpu::PresentMode;
use vkhair::hair::generate::GroomParams;
use vkhair::render::Technique;
use vkhair::scene;

/// Measure frame time: per-pass GPU timestamps, pipeline statistics, sweeps, CSV/JSON/SVG.
#[derive(Args)]
#[command(next_help_heading = "Benchmark")]
#[command(mut_arg("msaa", |a| a.default_value("1").help(
    "MSAA samples (1 or 4); 1 here, as the thesis measured (on lavapipe 4x costs ~10x on hair \
     lines)"
)))]
#[command(args_conflicts_with_subcommands = true)]
pub(crate) struct BenchArgs {
    #[command(subcommand)]
    action: Option<BenchAction>,
    /// The fixed suite: the thesis scene, the TressFX ponytail and bear, a 100,000-strand
    /// groom; every technique (or --techniques); 1280x720 and 1920x1080. Writes suite.json with
    /// the machine (device, driver, OS, CPU, build, revision) into --out.
    #[arg(long, conflicts_with_all = ["sweep", "preset", "compare", "window"])]
    suite: bool,
    /// With --suite: only these grooms (thesis, ponytail, bear, 100k).
    #[arg(long, value_delimiter = ',', requires = "suite")]
    suite_grooms: Vec<String>,
    /// With --suite: the folder of the TressFX grooms.
    #[arg(long, default_value = "../shared/data/tressfx", requires = "suite")]
    shared: PathBuf,
    /// Techniques to measure, comma separated (default: all).
    #[arg(long, value_delimiter = ',')]
    techniques: Vec<Technique>,
    /// Measured frames per configuration.
    #[arg(long, default_value_t = 30, allow_negative_numbers = true, value_parser = number::count(1usize..=1_000_000, "frames"))]
    frames: usize,
    /// Unmeasured frames first.
    #[arg(long, default_value_t = 3, allow_negative_numbers = true, value_parser = number::count(0usize..=1_000_000, "frames"))]
    warmup: usize,
    /// strands=1000,5000 | segments=8,16,32 | detail=12500x30,100000x16 (strands x segments)
    /// | technique=brute,tess | resolution=640x360,1280x720 | shadows=none,pcf,vsm,dom
    /// | shading=flat,kajiya-kay,marschner | lod=off,on | transparency=opaque,wboit,kbuffer
    #[arg(long)]
    sweep: Option<String>,
    /// `thesis`: 10,000-strand groom, 418 guides, 12,500 follow strands x 30 segments,
    /// Marschner shading, PCF shadows, 1366x768.
    #[arg(long)]
    preset: Option<String>,
    /// Every technique in one run, frames interleaved, with ratios to brute force.
    #[arg(long)]
    compare: bool,
    /// Present every frame in a window (offscreen by default); CPU times then include
    /// acquire, blit and present.
    #[arg(long)]
    window: bool,
    /// With --window: immediate (the default, so vsync does not cap the frame rate), mailbox
    /// or fifo; falls back to fifo when unsupported.
    #[arg(long)]
    present_mode: Option<PresentMode>,
    /// Folder for the reports: CSV, JSON and SVG plots.
    #[arg(long, default_value = "bench-out")]
    out: PathBuf,
    #[command(flatten)]
    scene: GroomArgs,
    #[command(flatten)]
    device: DeviceArgs,
    #[command(flatten)]
    frame: FrameArgs,
    #[command(flatten)]
    hair: HairOptions,
}

/// `explicit(id)`: whether the option with clap id `id` was given on the command line (the
/// preset leaves those alone).
/// What `vkhair bench` does besides measuring.
#[derive(clap::Subcommand)]
enum BenchAction {
    /// Set `bench --suite` records side by side: each configuration's median GPU time in every
    /// record and its ratio to the first's, and a plot of the ratios.
    Compare(CompareArgs),
}

#[derive(Args)]
struct CompareArgs {
    /// suite.json files; the first is the yard stick.
    #[arg(required = true, num_args = 1..)]
    records: Vec<PathBuf>,
    /// The plot written (SVG).
    #[arg(long, default_value = "bench-compare.svg")]
    plot: PathBuf,
}

pub(crate) fn bench(args: &BenchArgs, explicit: &dyn Fn(&str) -> bool) -> Result<()> {
    use vkhair::bench::{self, BenchOptions, Sweep};
    if let Some(BenchAction::Compare(c)) = &args.action {
        return compare(c);
    }
    if args.suite {
        return super::bench_suite::suite(&super::bench_suite::SuiteArgs {
            grooms: &args.suite_grooms,
            shared: &args.shared,
            techniques: &args.techniques,
            frames: explicit("frames").then_some(args.frames),
            warmup: explicit("warmup").then_some(args.warmup),
            out: &args.out,
            device: &args.device,
        });
    }
    // The settings of the first technique; the plan sets each configuration's own.
    let mut base = args
        .hair
        .settings(&args.frame, Technique::Brute)
        .map_err(anyhow::Error::msg)?;
    match args.preset.as_deref() {
        None => {}
        Some("thesis") => {
            // The thesis's final setup (chapters 6-8): Marschner shading with PCF shadows.
            // Options given on the command line win over the preset.
            let preset = |id: &str| !explicit(id);
            if preset("width") {
                base.width = 1366;
            }
            if preset("height") {
                base.height = 768;
            }
            if preset("guides") && preset("growth_mesh") && preset("prep") {
                base.guides = vkhair::scene::GuideSource::Auto(Some(418));
            }
            if preset("strands") {
                base.strands.count = Some(12_500);
            }
            if preset("segments") {
                base.strands.segments = 30;
            }
            if preset("shading") {
                base.shading = vkhair::render::ShadingModel::Marschner;
            }
            if preset("hair_gain") {
                base.hair_light_gain = base.shading.default_light_gain();
            }
            if preset("shadows") {
                base.shadows.mode = vkhair::render::ShadowMode::Pcf;
            }
        }
        Some(p) => bail!("unknown preset `{p}` (expected: thesis)"),
    }
    base.validate()?;
    if args.present_mode.is_some() && !args.window {
        bail!("--present-mode applies to --window only (offscreen frames are not presented)");
    }
    let sweep = args
        .sweep
        .as_deref()
        .map(Sweep::parse)
        .transpose()
        .map_err(anyhow::Error::msg)?;
    let techniques = if args.techniques.is_empty() || args.compare {
        Technique::ALL.to_vec()
    } else {
        args.techniques.clone()
    };
    let base_scene = args.scene.load()?;
    // Each configuration's drawn strands are the table's `hair` column.
    println!("groom: {}", base_scene.describe());
    let builtin = args.scene.hair.is_none();
    let mut scenes = vec![base_scene];
    let configs = bench::plan(&base, &techniques, sweep.as_ref(), &mut |strands| {
        if !builtin {
            return 0;
        }
        let params = GroomParams {
            strands: strands as usize,
            ..GroomParams::default()
        };
        let (_, groom) = scene::default_scene_data(&params);
        scenes.push(scene::Scene::new(scenes[0].head.clone(), groom));
        scenes.len() - 1
    });
    let options = BenchOptions {
        frames: args.frames,
        warmup: args.warmup,
        interleave: args.compare,
    };
    let mut last = std::time::Instant::now();
    // A redrawn line on a terminal; whole lines in a log.
    let tty = std::io::IsTerminal::is_terminal(&std::io::stderr());
    let mut progress = |done: usize, total: usize| {
        if last.elapsed().as_secs_f32() > 2.0 || done == total {
            if tty {
                eprint!("\rbench: {done}/{total} frames");
                if done == total {
                    eprintln!();
                }
            } else {
                eprintln!("bench: {done}/{total} frames");
            }
            last = std::time::Instant::now();
        }
    };
    // (device, results, the present mode when windowed, validation messages)
    let (device, results, window, warnings) = if args.window {
        let run = vkhair::viewer::bench_window::run_windowed(
            &args.device.context_options(),
            &scenes,
            &configs,
            &options,
            args.present_mode.unwrap_or(PresentMode::Immediate),
            &mut progress,
        )?;
        (
            run.device,
            run.results,
            Some(run.present_mode),
            run.validation,
        )
    } else {
        let ctx = context(&args.device)?;
        let results = bench::run(&ctx, &scenes, &configs, &options, &mut progress)?;
        (ctx.info().clone(), results, None, ctx.validation().count())
    };
    let report = bench::Report {
        device: &device,
        results: &results,
        command: std::env::args().collect::<Vec<_>>().join(" "),
        frames: options.frames,
        warmup: options.warmup,
        interleaved: options.interleave,
    };
    let written = match window {
        Some(mode) => {
            print!("{}", report.table_windowed(&mode.to_string()));
            report.write_windowed(&args.out, &mode.to_string())
        }
        None => {
            print!("{}", report.table());
            bench::write_reports(&report, &args.out)
        }
    };
    for p in
        written.with_context(|| format!("{}: writing the reports failed", args.out.display()))?
    {
        println!("wrote {}", p.display());
    }
    if warnings > 0 {
        bail!("{warnings} validation message(s) (see the log above)");
    }
    Ok(())
}

fn compare(args: &CompareArgs) -> Result<()> {
    let runs = args
        .records
        .iter()
        .map(|p| {
            let bytes =
                vkhair::geometry::input::read(p).with_context(|| p.display().to_string())?;
            let v: serde_json::Value = serde_json::from_slice(&bytes)
                .with_context(|| format!("{}: not JSON", p.display()))?;
            Ok((p.display().to_string(), v))
        })
        .collect::<Result<Vec<_>>>()?;
    let (table, svg) = vkhair::bench::suite::compare(&runs).map_err(anyhow::Error::msg)?;
    print!("{table}");
    std::fs::write(&args.plot, svg).with_context(|| args.plot.display().to_string())?;
    println!("wrote {}", args.plot.display());
    Ok(())
}
