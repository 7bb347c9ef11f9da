//! The `vkhair` command line: render, info, generate.

use anyhow::{bail, Context as _, Result};
use clap::{Args, Parser, Subcommand};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use vkhair::cli::{HairArgs, ImportArgs};
use vkhair::gpu::{Context, ContextOptions, DeviceSelector, PresentMode, Validation};
use vkhair::hair::generate::{GroomParams, HairStyle};
use vkhair::hair::import::GroomFormat;
use vkhair::render::{render_offscreen, RenderSettings, Technique};
use vkhair::scene;

#[derive(Parser)]
#[command(
    name = "vkhair",
    version,
    about = "Real-time strand hair rendering on Vulkan (tessellation + geometry shaders)"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Render one frame offscreen to a PNG.
    Render(RenderArgs),
    /// Print the detected format, counts, bounds, arrays and segment statistics of a groom.
    Info { file: PathBuf },
    /// Convert a groom (.hair, .tfx, .data, .usda) to .hair.
    Convert(ConvertArgs),
    /// Write the procedural default scene (head mesh + groom).
    Generate(GenerateArgs),
    /// Measure frame time: per-pass GPU timestamps, pipeline statistics, sweeps, CSV/JSON/SVG.
    Bench(BenchArgs),
    /// Open a window: fly camera, every mode live by key (F1 lists the keys).
    View(vkhair::viewer::ViewArgs),
    /// Pick guide strands and build the growth mesh (thesis chapters 4-5), automatically or
    /// from a user-made growth mesh.
    Prep(PrepArgs),
}

#[derive(Args)]
struct SceneArgs {
    /// Groom file (.hair, .tfx, .data, .usda). Default: the built-in scene.
    #[arg(long)]
    hair: Option<PathBuf>,
    #[command(flatten)]
    import: ImportArgs,
    /// Head mesh (.obj). Default: the built-in head with the built-in groom, none otherwise.
    #[arg(long)]
    head: Option<PathBuf>,
    /// Vulkan device: index or name substring (also VKHAIR_DEVICE).
    #[arg(long)]
    device: Option<String>,
    /// Load the Khronos validation layer (default: on in debug builds when installed).
    #[arg(long)]
    validation: bool,
}

#[derive(Args)]
struct RenderArgs {
    #[command(flatten)]
    scene: SceneArgs,
    #[arg(long, default_value_t = 1280)]
    width: u32,
    #[arg(long, default_value_t = 720)]
    height: u32,
    /// Scene time in seconds (drives the orbiting light).
    #[arg(long, default_value_t = 0.0)]
    time: f32,
    /// brute | brute-per-strand | guides | tess
    #[arg(long, default_value = "brute")]
    technique: Technique,
    #[command(flatten)]
    hair: HairArgs,
    /// MSAA samples (1 or 4).
    #[arg(long, default_value_t = 4, value_parser = parse_msaa)]
    msaa: u32,
    #[arg(long, default_value = "vkhair.png")]
    out: PathBuf,
}

#[derive(Args)]
struct ConvertArgs {
    /// Groom to read; the format is detected from the content, then the extension.
    input: PathBuf,
    /// .hair file to write.
    output: PathBuf,
    #[command(flatten)]
    import: ImportArgs,
}

#[derive(Args)]
struct GenerateArgs {
    /// straight | wavy | curly
    #[arg(long, default_value = "straight")]
    style: HairStyle,
    #[arg(long, default_value_t = 10_000)]
    strands: usize,
    /// Points per strand, root and tip included.
    #[arg(long, default_value_t = 16)]
    points: usize,
    #[arg(long, default_value_t = vkhair::hair::generate::DEFAULT_SEED)]
    seed: u64,
    /// Output folder for head.obj and default.hair.
    #[arg(long, default_value = "assets")]
    out_dir: PathBuf,
}

fn parse_msaa(s: &str) -> Result<u32, String> {
    match s {
        "1" => Ok(1),
        "4" => Ok(4),
        _ => Err(format!(
            "`{s}` is not 1 or 4 (the sample counts every Vulkan device supports)"
        )),
    }
}

fn main() -> ExitCode {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help and --version
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            // Usage errors too are one line with exit status 1; `--help` shows the usage.
            let text = e.render().to_string();
            eprintln!(
                "{} (see --help)",
                text.lines().next().unwrap_or("invalid arguments")
            );
            return ExitCode::FAILURE;
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Some(Command::Render(args)) => render(&args),
        Some(Command::Info { file }) => info(&file),
        Some(Command::Convert(args)) => convert(&args),
        Some(Command::Generate(args)) => generate(&args),
        Some(Command::Bench(args)) => bench(&args),
        Some(Command::Prep(args)) => prep(&args),
        Some(Command::View(args)) => view(&args),
        None => {
            // The README's main command: the viewer where a window can open, else the default
            // scene to a PNG.
            match vkhair::viewer::run(&vkhair::viewer::ViewArgs::default()) {
                Ok(summary) => {
                    println!("{summary}");
                    Ok(())
                }
                Err(vkhair::viewer::ViewerError::NoDisplay(why)) => {
                    log::info!("{why}");
                    render(&RenderArgs::parse_default())
                }
                Err(e) => Err(e.into()),
            }
        }
    }
}

fn view(args: &vkhair::viewer::ViewArgs) -> Result<()> {
    let summary = vkhair::viewer::run(args)?;
    println!("{summary}");
    Ok(())
}

impl RenderArgs {
    fn parse_default() -> RenderArgs {
        #[derive(Parser)]
        struct Wrapper {
            #[command(flatten)]
            args: RenderArgs,
        }
        Wrapper::parse_from(["vkhair"]).args
    }
}

fn context(scene: &SceneArgs) -> Result<Context> {
    Ok(Context::new(&context_options(scene))?)
}

/// The device and validation layer `--device` and `--validation` ask for.
fn context_options(scene: &SceneArgs) -> ContextOptions {
    let defaults = ContextOptions::default();
    ContextOptions {
        device: DeviceSelector::from_arg_or_env(scene.device.as_deref()),
        validation: if scene.validation {
            Validation::Required
        } else {
            defaults.validation
        },
        ..defaults
    }
}

fn render(args: &RenderArgs) -> Result<()> {
    let mut settings = RenderSettings {
        width: args.width,
        height: args.height,
        time: args.time,
        technique: args.technique,
        samples: args.msaa,
        ..RenderSettings::default()
    };
    args.hair.apply(&mut settings).map_err(anyhow::Error::msg)?;
    settings.validate()?;
    let options = args.scene.import.options();
    let scene = scene::load_scene_with(
        args.scene.hair.as_deref(),
        args.scene.head.as_deref(),
        &options,
    )?;
    let ctx = context(&args.scene)?;
    let frame = render_offscreen(&ctx, &scene, &settings)?;
    frame
        .image
        .save(&args.out)
        .with_context(|| format!("{}: writing the PNG failed", args.out.display()))?;
    let warnings = ctx.validation().count();
    println!(
        "{}: {}x{} {} ({} strands, {} points) on {}",
        args.out.display(),
        args.width,
        args.height,
        args.technique,
        scene.groom.strand_count(),
        scene.groom.point_count(),
        ctx.info().name
    );
    if warnings > 0 {
        bail!("{warnings} validation message(s) (see the log above)");
    }
    Ok(())
}

fn info(file: &Path) -> Result<()> {
    let (groom, format) = vkhair::hair::import::read_groom(file)?;
    // The stored arrays and the info text exist only in .hair files.
    let raw = match format {
        GroomFormat::Hair => Some(vkhair::hair::format::read_hair_file_raw(file)?),
        _ => None,
    };
    let s = groom.stats();
    println!("file:         {}", file.display());
    println!("format:       {format}");
    println!("strands:      {}", s.strand_count);
    println!("points:       {}", s.point_count);
    if let Some(raw) = &raw {
        let names = ["segments", "points", "thickness", "transparency", "colors"];
        let present: Vec<_> = names
            .iter()
            .enumerate()
            .filter(|(i, _)| raw.arrays() & (1 << i) != 0)
            .map(|(_, n)| *n)
            .collect();
        println!("arrays:       {}", present.join(", "));
    }
    println!(
        "segments:     min {} / mean {:.2} / max {}",
        s.min_segments, s.mean_segments, s.max_segments
    );
    println!("mean length:  {:.4}", s.mean_length);
    println!("bounds:       {:.4} .. {:.4}", s.bounds_min, s.bounds_max);
    println!("size:         {:.4}", s.bounds_max - s.bounds_min);
    if let Some(info) = raw.as_ref().map(|r| &r.info).filter(|i| !i.is_empty()) {
        println!("info:         {info}");
    }
    Ok(())
}

fn convert(args: &ConvertArgs) -> Result<()> {
    let ext = args
        .output
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    if ["tfx", "data", "usda", "usd"].contains(&ext.as_str()) {
        bail!(
            "{}: convert writes .hair only (the output would be a .hair file named .{ext})",
            args.output.display()
        );
    }
    let (groom, format) =
        vkhair::hair::import::read_groom_with(&args.input, &args.import.options())?;
    let name = args
        .input
        .file_name()
        .map(|n| n.to_string_lossy())
        .unwrap_or_default();
    let info = format!("vkhair convert from {format}: {name}");
    vkhair::hair::write_hair_file(&args.output, &groom, &info)?;
    println!(
        "wrote {} ({} strands, {} points) from {} ({format})",
        args.output.display(),
        groom.strand_count(),
        groom.point_count(),
        args.input.display()
    );
    Ok(())
}

fn generate(args: &GenerateArgs) -> Result<()> {
    let params = GroomParams {
        style: args.style,
        strands: args.strands,
        points_per_strand: args.points,
        seed: args.seed,
        ..GroomParams::default()
    };
    if params.strands == 0 {
        bail!("--strands must be at least 1");
    }
    std::fs::create_dir_all(&args.out_dir)
        .with_context(|| format!("{}: cannot create folder", args.out_dir.display()))?;
    let (shape, groom) = scene::default_scene_data(&params);
    let head_path = args.out_dir.join(scene::DEFAULT_HEAD);
    let hair_path = args.out_dir.join(scene::DEFAULT_HAIR);
    shape.mesh(scene::HEAD_RESOLUTION).write_obj(&head_path)?;
    let info = format!(
        "vkhair generate --style {} --strands {} --points {} --seed {}",
        args.style, args.strands, args.points, args.seed
    );
    vkhair::hair::write_hair_file(&hair_path, &groom, &info)?;
    println!(
        "wrote {} and {} ({} strands x {} points)",
        head_path.display(),
        hair_path.display(),
        groom.strand_count(),
        args.points
    );
    Ok(())
}

#[derive(Args)]
struct BenchArgs {
    #[command(flatten)]
    scene: SceneArgs,
    #[command(flatten)]
    hair: HairArgs,
    #[arg(long, default_value_t = 1280)]
    width: u32,
    #[arg(long, default_value_t = 720)]
    height: u32,
    /// Light time of every frame, seconds.
    #[arg(long, default_value_t = 0.0)]
    time: f32,
    /// MSAA samples: 1 by default here (the thesis measured without MSAA; on lavapipe 4x
    /// costs ~10x on hair lines).
    #[arg(long, default_value_t = 1, value_parser = parse_msaa)]
    msaa: u32,
    /// Techniques to measure, comma separated (default: all).
    #[arg(long, value_delimiter = ',')]
    techniques: Vec<Technique>,
    /// Measured frames per configuration.
    #[arg(long, default_value_t = 30)]
    frames: usize,
    /// Unmeasured frames first.
    #[arg(long, default_value_t = 3)]
    warmup: usize,
    /// strands=1000,5000 | segments=8,16,32 | technique=brute,tess | resolution=640x360,1280x720
    /// | shadows=none,pcf,vsm,dom | shading=flat,kajiya-kay,marschner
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
    #[arg(long, value_parser = present_mode_parser())]
    present_mode: Option<PresentMode>,
    #[arg(long, default_value = "bench-out")]
    out: PathBuf,
}

/// The viewer's `--present-mode` values.
fn present_mode_parser() -> impl clap::builder::TypedValueParser<Value = PresentMode> {
    use clap::builder::TypedValueParser as _;
    clap::builder::PossibleValuesParser::new(PresentMode::ALL.map(|m| m.name()))
        .try_map(|s| s.parse::<PresentMode>())
}

fn bench(args: &BenchArgs) -> Result<()> {
    use vkhair::bench::{self, BenchOptions, Sweep};
    let mut base = RenderSettings {
        width: args.width,
        height: args.height,
        time: args.time,
        samples: args.msaa,
        ..RenderSettings::default()
    };
    args.hair.apply(&mut base).map_err(anyhow::Error::msg)?;
    match args.preset.as_deref() {
        None => {}
        Some("thesis") => {
            // The thesis's final setup (chapters 6-8): Marschner shading with PCF shadows.
            base.width = 1366;
            base.height = 768;
            base.guides = 418;
            base.tess.strands = 12_500;
            base.tess.segments = 30;
            base.shading = vkhair::render::ShadingModel::Marschner;
            base.hair_light_gain = base.shading.default_light_gain();
            base.shadows.mode = vkhair::render::ShadowMode::Pcf;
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
    let base_scene = scene::load_scene_with(
        args.scene.hair.as_deref(),
        args.scene.head.as_deref(),
        &args.scene.import.options(),
    )?;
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
        scenes.push(scene::Scene {
            head: scenes[0].head.clone(),
            groom,
        });
        scenes.len() - 1
    });
    let options = BenchOptions {
        frames: args.frames.max(1),
        warmup: args.warmup,
        interleave: args.compare,
    };
    let mut last = std::time::Instant::now();
    let mut progress = |done: usize, total: usize| {
        if last.elapsed().as_secs_f32() > 2.0 || done == total {
            eprint!("\rbench: {done}/{total} frames");
            last = std::time::Instant::now();
        }
    };
    // (device, results, the present mode when windowed, validation messages)
    let (device, results, window, warnings) = if args.window {
        let run = vkhair::viewer::bench_window::run_windowed(
            &context_options(&args.scene),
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
        let ctx = context(&args.scene)?;
        let results = bench::run(&ctx, &scenes, &configs, &options, &mut progress)?;
        (ctx.info().clone(), results, None, ctx.validation().count())
    };
    eprintln!();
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
            print!("{}", report.table_windowed(mode.name()));
            report.write_windowed(&args.out, mode.name())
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

#[derive(Args)]
struct PrepArgs {
    /// Groom to prepare.
    input: PathBuf,
    /// Guide strands to pick (ignored with --growth-mesh, whose vertices are the guides).
    #[arg(long, default_value_t = 418)]
    guides: usize,
    /// A hand-made growth mesh (.obj): each vertex takes the nearest unused strand.
    #[arg(long)]
    growth_mesh: Option<PathBuf>,
    /// Output folder for growth_mesh.obj, guides.hair and summary.txt.
    #[arg(long)]
    out: PathBuf,
}

fn prep(args: &PrepArgs) -> Result<()> {
    use vkhair::hair::prep;
    let groom = scene::load_scene(Some(&args.input), None)?.groom;
    let params = prep::PrepParams {
        guides: args.guides,
        ..Default::default()
    };
    let bar = std::cell::Cell::new(0usize);
    let tty = std::io::IsTerminal::is_terminal(&std::io::stderr());
    let progress = |f: f32| {
        if !tty {
            return;
        }
        // A 40-column progress bar on stderr, redrawn only when it grows.
        let filled = (f.clamp(0.0, 1.0) * 40.0) as usize;
        if filled > bar.get() {
            bar.set(filled);
            eprint!(
                "\rprep [{}{}] {:3.0}%",
                "#".repeat(filled),
                " ".repeat(40 - filled),
                f * 100.0
            );
        }
    };
    let prepared = match &args.growth_mesh {
        Some(mesh) => {
            let mesh = scene::mesh::Mesh::load_obj(mesh)?;
            prep::guides_from_mesh(&groom, &mesh, &params, Some(&progress))?
        }
        None => prep::prep(&groom, &params, Some(&progress))?,
    };
    if tty {
        eprintln!();
    }
    prep::write_outputs(&prepared, &args.out)?;
    print!("{}", prepared.summary);
    println!(
        "wrote {}/growth_mesh.obj, guides.hair, summary.txt",
        args.out.display()
    );
    Ok(())
}
