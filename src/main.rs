//! The `vkhair` command line: render, info, generate.

use anyhow::{bail, Context as _, Result};
use clap::{Args, Parser, Subcommand};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use vkhair::gpu::{Context, ContextOptions, DeviceSelector, Validation};
use vkhair::hair::generate::{GroomParams, HairStyle};
use vkhair::render::{render_offscreen, RenderSettings, Technique};
use vkhair::scene;

#[derive(Parser)]
#[command(name = "vkhair", version, about = "Real-time strand hair rendering on Vulkan (tessellation + geometry shaders)")]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Render one frame offscreen to a PNG.
    Render(RenderArgs),
    /// Print counts, bounds, arrays and segment statistics of a groom.
    Info { file: PathBuf },
    /// Write the procedural default scene (head mesh + groom).
    Generate(GenerateArgs),
}

#[derive(Args)]
struct SceneArgs {
    /// Groom file (.hair). Default: the built-in scene.
    #[arg(long)]
    hair: Option<PathBuf>,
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
    /// brute | brute-per-strand
    #[arg(long, default_value = "brute")]
    technique: Technique,
    /// MSAA samples (1 or 4).
    #[arg(long, default_value_t = 4, value_parser = parse_msaa)]
    msaa: u32,
    #[arg(long, default_value = "vkhair.png")]
    out: PathBuf,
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
        _ => Err(format!("`{s}` is not 1 or 4 (the sample counts every Vulkan device supports)")),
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
            eprintln!("{} (see --help)", text.lines().next().unwrap_or("invalid arguments"));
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
        Some(Command::Generate(args)) => generate(&args),
        None => {
            // The README's main command: the default scene, to a PNG.
            let args = RenderArgs::parse_default();
            render(&args)
        }
    }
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
    let mut options = ContextOptions::default();
    options.device = DeviceSelector::from_arg_or_env(scene.device.as_deref());
    if scene.validation {
        options.validation = Validation::Required;
    }
    Ok(Context::new(&options)?)
}

fn render(args: &RenderArgs) -> Result<()> {
    let settings = RenderSettings {
        width: args.width,
        height: args.height,
        time: args.time,
        technique: args.technique,
        samples: args.msaa,
    };
    settings.validate()?;
    let scene = scene::load_scene(args.scene.hair.as_deref(), args.scene.head.as_deref())?;
    let ctx = context(&args.scene)?;
    let frame = render_offscreen(&ctx, &scene, &settings)?;
    frame.image.save(&args.out).with_context(|| format!("{}: writing the PNG failed", args.out.display()))?;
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
    let raw = vkhair::hair::format::read_hair_file_raw(file)?;
    let groom = raw.to_groom();
    let s = groom.stats();
    println!("file:         {}", file.display());
    println!("format:       Yuksel .hair");
    println!("strands:      {}", s.strand_count);
    println!("points:       {}", s.point_count);
    let names = ["segments", "points", "thickness", "transparency", "colors"];
    let present: Vec<_> = names.iter().enumerate().filter(|(i, _)| raw.arrays() & (1 << i) != 0).map(|(_, n)| *n).collect();
    println!("arrays:       {}", present.join(", "));
    println!("segments:     min {} / mean {:.2} / max {}", s.min_segments, s.mean_segments, s.max_segments);
    println!("mean length:  {:.4}", s.mean_length);
    println!("bounds:       {:.4} .. {:.4}", s.bounds_min, s.bounds_max);
    println!("size:         {:.4}", s.bounds_max - s.bounds_min);
    if !raw.info.is_empty() {
        println!("info:         {}", raw.info);
    }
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
    std::fs::create_dir_all(&args.out_dir).with_context(|| format!("{}: cannot create folder", args.out_dir.display()))?;
    let (shape, groom) = scene::default_scene_data(&params);
    let head_path = args.out_dir.join(scene::DEFAULT_HEAD);
    let hair_path = args.out_dir.join(scene::DEFAULT_HAIR);
    shape.mesh(scene::HEAD_RESOLUTION).write_obj(&head_path)?;
    let info = format!("vkhair generate --style {} --strands {} --points {} --seed {}", args.style, args.strands, args.points, args.seed);
    vkhair::hair::write_hair_file(&hair_path, &groom, &info)?;
    println!("wrote {} and {} ({} strands x {} points)", head_path.display(), hair_path.display(), groom.strand_count(), args.points);
    Ok(())
}
