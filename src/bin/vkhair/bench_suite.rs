//! `vkhair bench --suite`: the fixed suite (`vkhair::bench::suite`) on this machine, recorded
//! in `suite.json` with the machine it ran on, and the benchmark's usual CSV, JSON and SVG.

use super::context;
use anyhow::{bail, Context as _, Result};
use std::path::Path;
use vkhair::bench::{self, suite, BenchOptions};
use vkhair::cli::DeviceArgs;
use vkhair::hair::generate::GroomParams;
use vkhair::hair::import::ImportOptions;
use vkhair::render::Technique;
use vkhair::scene::{self, Scene};

/// What `vkhair bench --suite` was asked.
pub(crate) struct SuiteArgs<'a> {
    /// The suite's grooms to run (all when empty).
    pub grooms: &'a [String],
    /// The folder of the TressFX grooms.
    pub shared: &'a Path,
    /// The techniques (all when empty).
    pub techniques: &'a [Technique],
    /// Measured and warm-up frames per configuration, when given on the command line.
    pub frames: Option<usize>,
    pub warmup: Option<usize>,
    /// Where suite.json and the reports go.
    pub out: &'a Path,
    pub device: &'a DeviceArgs,
}

/// Runs the suite.
pub(crate) fn suite(args: &SuiteArgs) -> Result<()> {
    let (grooms, shared) = (args.grooms, args.shared);
    if let Some(g) = grooms.iter().find(|g| !suite::GROOMS.contains(&g.as_str())) {
        bail!(
            "--suite-grooms: no groom `{g}` (the suite's: {})",
            suite::GROOMS.join(", ")
        );
    }
    let wanted = |g: &str| grooms.is_empty() || grooms.iter().any(|x| x == g);
    let mut scenes = Vec::new();
    let mut chosen = Vec::new();
    let mut skipped = Vec::new();
    for name in suite::GROOMS.into_iter().filter(|g| wanted(g)) {
        match load(name, shared)? {
            Ok(scene) => {
                println!("suite groom {name}: {}", scene.describe());
                chosen.push((scenes.len(), name));
                scenes.push(scene);
            }
            Err(why) => {
                println!("suite groom {name}: skipped: {why}");
                skipped.push((name.to_string(), why));
            }
        }
    }
    let techniques = if args.techniques.is_empty() {
        Technique::ALL.to_vec()
    } else {
        args.techniques.to_vec()
    };
    let configs = suite::configs(&chosen, &techniques);
    // Sixty-odd configurations: fewer frames each than a single benchmark, unless asked.
    let options = BenchOptions {
        frames: args.frames.unwrap_or(5),
        warmup: args.warmup.unwrap_or(1),
        interleave: false,
    };
    let ctx = context(args.device)?;
    let mut progress = |done: usize, total: usize| {
        if done % 20 == 0 || done == total {
            eprintln!("bench --suite: {done}/{total} frames");
        }
    };
    let results = bench::run(&ctx, &scenes, &configs, &options, &mut progress)?;
    let report = bench::Report {
        device: ctx.info(),
        results: &results,
        command: std::env::args().collect::<Vec<_>>().join(" "),
        frames: options.frames,
        warmup: options.warmup,
        interleaved: false,
    };
    print!("{}", report.table());
    let record = suite::record(&report, suite::machine(ctx.info()), &skipped);
    std::fs::create_dir_all(args.out).with_context(|| args.out.display().to_string())?;
    let path = args.out.join("suite.json");
    let text = serde_json::to_string_pretty(&record)?;
    std::fs::write(&path, text).with_context(|| path.display().to_string())?;
    println!("wrote {}", path.display());
    for p in bench::write_reports(&report, args.out)
        .with_context(|| format!("{}: writing the reports failed", args.out.display()))?
    {
        println!("wrote {}", p.display());
    }
    let warnings = ctx.validation().count();
    if warnings > 0 {
        bail!("{warnings} validation message(s) (see the log above)");
    }
    Ok(())
}

/// The suite's groom `name`, or why it is left out (its files are missing).
fn load(name: &str, shared: &Path) -> Result<Result<Scene, String>> {
    let file = |f: &str| {
        let p = shared.join(f);
        if p.is_file() {
            Ok(p)
        } else {
            Err(format!("{} not found", p.display()))
        }
    };
    let options = ImportOptions::automatic();
    Ok(match name {
        "thesis" => Ok(scene::load_scene(None, None)?),
        "ponytail" => match (file("ponytail_tressfx.hair"), file("ponytail_head.obj")) {
            (Ok(hair), Ok(head)) => Ok(scene::load_scene_with(Some(&hair), Some(&head), &options)?),
            (Err(e), _) | (_, Err(e)) => Err(e),
        },
        "bear" => match file("bear_tressfx.hair") {
            Ok(hair) => Ok(scene::load_scene_with(Some(&hair), None, &options)?),
            Err(e) => Err(e),
        },
        _ => {
            let params = GroomParams {
                strands: 100_000,
                ..GroomParams::default()
            };
            let (shape, groom) = scene::default_scene_data(&params);
            Ok(Scene::new(Some(shape.mesh(scene::HEAD_RESOLUTION)), groom))
        }
    })
}
