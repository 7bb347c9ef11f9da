//! The `vkhair` command line: `render` and `view` here, `bench` and the groom commands (`info`,
//! `convert`, `generate`, `prep`) in their modules.

use anyhow::{bail, Context as _, Result};
use clap::{Args, CommandFactory, FromArgMatches, Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;
use vkhair::cli::{number, DeviceArgs, GroomArgs, RenderOptions};
use vkhair::geometry::input;

mod aa;
mod bench;
mod bench_suite;
mod devices;
mod fidelity;
mod grooms;
mod render_test;

use bench::BenchArgs;
use grooms::{ConvertArgs, GenerateArgs, PrepArgs};
use vkhair::gpu::Context;
use vkhair::hair::import::UsdSandbox;
use vkhair::render::render_offscreen;

#[derive(Parser)]
#[command(
    name = "vkhair",
    version,
    about = "Real-time strand hair rendering on Vulkan (tessellation + geometry shaders)"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// The largest input file read (grooms, meshes, manifests), MiB.
    #[arg(long, global = true, value_name = "MIB", default_value_t = input::DEFAULT_MAX_BYTES >> 20,
          value_parser = number::count(1u64..=1 << 30, "MiB"))]
    max_input_mib: u64,
}

#[derive(Subcommand)]
enum Command {
    /// Render one frame offscreen to a PNG.
    Render(RenderArgs),
    /// Print the detected format, counts, bounds, arrays and segment statistics of a groom.
    Info(grooms::InfoArgs),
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
    /// List the Vulkan devices: version, driver, and which techniques and shadow modes each
    /// can run (and, where not, the missing feature).
    Devices(devices::DevicesArgs),
    /// Compare a technique with the brute-force render of the groom from several views:
    /// silhouette IoU (pixels and 8x8 blocks), coverage and hair-density difference.
    Fidelity(fidelity::FidelityArgs),
    /// Anti-aliasing error of the transparency modes against a 4x-supersampled, 4x MSAA
    /// reference of the same frame (mean absolute RGB difference over hair pixels).
    AaError(aa::AaArgs),
    /// Render tests for your own grooms: render each case of a manifest, compare it with its
    /// golden image, write an HTML report and JUnit XML (exit 0 pass, 1 a case failed, 2 the
    /// run could not be made).
    Test(render_test::TestArgs),
}

/// Render one frame offscreen to a PNG.
#[derive(Args)]
#[command(next_help_heading = "Output")]
struct RenderArgs {
    /// The PNG written.
    #[arg(long, default_value = "vkhair.png", value_parser = vkhair::cli::parse_png_out)]
    out: PathBuf,
    #[command(flatten)]
    scene: GroomArgs,
    #[command(flatten)]
    device: DeviceArgs,
    #[command(flatten)]
    render: RenderOptions,
}

fn main() -> ExitCode {
    // Binary USD is decoded by a bounded child of this program (`UsdSandbox`): a hostile file
    // can end the child, never this process.
    UsdSandbox::serve_if_child();
    if let Some(sandbox) = UsdSandbox::this_program() {
        sandbox.install();
    }
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let parsed = Cli::command()
        .try_get_matches()
        .and_then(|m| Cli::from_arg_matches(&m).map(|cli| (cli, m)));
    let (cli, matches) = match parsed {
        Ok(x) => x,
        Err(e) if !e.use_stderr() => {
            // --help and --version
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            // Usage errors too are one line with exit status 1, with the values a choice takes;
            // `--help` shows the usage.
            let text = e.render().to_string();
            let mut lines = text.lines();
            let first = lines.next().unwrap_or("invalid arguments");
            match lines
                .map(str::trim)
                .find(|l| l.starts_with("[possible values:"))
            {
                Some(values) => eprintln!("{first} {values} (see --help)"),
                None => eprintln!("{first} (see --help)"),
            }
            return ExitCode::FAILURE;
        }
    };
    input::set_max_bytes(cli.max_input_mib << 20);
    if let Some(Command::Test(args)) = &cli.command {
        return render_test::run(args);
    }
    match run(cli, &matches) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn run(cli: Cli, matches: &clap::ArgMatches) -> Result<()> {
    // Whether option `id` of the subcommand was given on the command line.
    let explicit = |id: &str| {
        matches.subcommand().is_some_and(|(_, m)| {
            m.try_get_raw(id).is_ok_and(|v| v.is_some())
                && m.value_source(id) == Some(clap::parser::ValueSource::CommandLine)
        })
    };
    match cli.command {
        Some(Command::Render(args)) => render(&args),
        Some(Command::Info(args)) => grooms::info(&args),
        Some(Command::Convert(args)) => grooms::convert(&args),
        Some(Command::Generate(args)) => grooms::generate(&args),
        Some(Command::Bench(args)) => bench::bench(&args, &explicit),
        Some(Command::Fidelity(args)) => fidelity::fidelity(&args),
        Some(Command::Prep(args)) => grooms::prep(&args),
        Some(Command::View(args)) => view(&args),
        Some(Command::Devices(args)) => devices::devices(&args),
        Some(Command::AaError(args)) => aa::aa_error(&args),
        Some(Command::Test(_)) => unreachable!("`test` has its own exit statuses (main)"),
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
                    render(&vkhair::cli::defaults())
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

/// A context on the device `device` picks.
fn context(device: &DeviceArgs) -> Result<Context> {
    Ok(Context::new(&device.context_options())?)
}

fn render(args: &RenderArgs) -> Result<()> {
    let settings = args.render.settings().map_err(anyhow::Error::msg)?;
    settings.validate()?;
    let scene = args.scene.load()?;
    let ctx = context(&args.device)?;
    let frame = render_offscreen(&ctx, &scene, &settings)?;
    frame
        .image
        .save(&args.out)
        .with_context(|| format!("{}: writing the PNG failed", args.out.display()))?;
    let warnings = ctx.validation().count();
    println!(
        "{}: {}x{} {} shaded per {}, {} strands drawn (the groom: {}) on {}",
        args.out.display(),
        settings.width,
        settings.height,
        settings.technique,
        frame.shading_rate,
        frame.strands_drawn,
        scene.describe(),
        ctx.info().name
    );
    if let Some(light) = frame.light_hair {
        println!("light's hair: {light}");
    }
    if let Some(k) = frame.kbuffer {
        println!(
            "k-buffer: {} of {} nodes asked for, {} fragments dropped, {:.1} MiB",
            k.asked,
            k.capacity,
            k.dropped(),
            k.bytes as f64 / (1 << 20) as f64
        );
    }
    if warnings > 0 {
        bail!("{warnings} validation message(s) (see the log above)");
    }
    Ok(())
}
