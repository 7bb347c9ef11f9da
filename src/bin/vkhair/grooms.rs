//! Groom commands: `info`, `convert`, `generate` and `prep`.

use anyhow::{bail, Context as _, Result};
use clap::Args;
use std::path::{Path, PathBuf};
use vkhair::cli::{number, FollowArgs, ImportArgs};
use vkhair::hair::generate::{GroomParams, HairStyle};
use vkhair::hair::import::GroomFormat;
use vkhair::hair::tressfx;
use vkhair::scene;

#[derive(Args)]
pub(crate) struct ConvertArgs {
    /// Groom to read; the format is detected from the content, then the extension.
    input: PathBuf,
    /// File to write: .hair, or USD for Blender, Houdini and Maya (.usda or .usd text, .usdz
    /// package; y-up, centimetres, one linear BasisCurves prim). .usdc is read, not written.
    output: PathBuf,
    #[command(flatten)]
    import: ImportArgs,
}

#[derive(Args)]
pub(crate) struct GenerateArgs {
    /// Strand shape.
    #[arg(long, default_value = "straight", ignore_case = true)]
    style: HairStyle,
    #[arg(long, default_value_t = 10_000, allow_negative_numbers = true, value_parser = number::count(1usize..=1 << 24, "strands"))]
    strands: usize,
    /// Points per strand, root and tip included.
    #[arg(long, default_value_t = 16, allow_negative_numbers = true, value_parser = number::count(2usize..=4097, "points per strand"))]
    points: usize,
    #[arg(long, default_value_t = vkhair::hair::generate::DEFAULT_SEED)]
    seed: u64,
    /// Output folder for head.obj and default.hair.
    #[arg(long, default_value = "assets")]
    out_dir: PathBuf,
}

#[derive(Args)]
pub(crate) struct InfoArgs {
    /// Groom file (.hair, .tfx, .tfxproj, .data, .usda, .usdc, .usdz).
    file: PathBuf,
    #[command(flatten)]
    import: ImportArgs,
    #[command(flatten)]
    follow: FollowArgs,
}

/// What `render` and the other commands will do with the file: its up axis and thickness
/// (a guide format's width is TressFX's, printed with what is drawn).
fn import_decisions(file: &Path, import: &ImportArgs, guides: bool) -> Result<()> {
    use vkhair::hair::import::UpAxis;
    use vkhair::hair::orient;
    let raw = vkhair::hair::import::read_groom(file)?.0;
    match import.up {
        UpAxis::Auto => {
            let d = orient::detect_up(&raw);
            let chosen = if d.z_up { "z (converted to y-up)" } else { "y" };
            println!("up axis:      {chosen}, detected: {}", d.reason);
        }
        UpAxis::Y => println!("up axis:      y (--up y)"),
        UpAxis::Z => println!("up axis:      z, converted to y-up (--up z)"),
    }
    if guides {
        return Ok(());
    }
    let options = import.options();
    let groom = vkhair::hair::import::read_groom_with(
        file,
        &vkhair::hair::import::ImportOptions {
            thickness: None,
            fix_placeholder_thickness: false,
            ..options
        },
    )?
    .0;
    match (options.thickness, orient::placeholder_thickness(&groom)) {
        (Some(t), _) => println!("thickness:    {t} at every point (--thickness)"),
        (None, Some((_, why))) => println!("thickness:    {why}"),
        (None, None) => {
            let (lo, hi) = groom
                .thickness
                .iter()
                .fold((f32::INFINITY, 0.0f32), |(a, b), &t| (a.min(t), b.max(t)));
            println!("thickness:    the file's, {lo} to {hi}");
        }
    }
    Ok(())
}

pub(crate) fn info(args: &InfoArgs) -> Result<()> {
    let file = args.file.as_path();
    if tressfx::project::is_project(file) {
        return project_info(args);
    }
    let (groom, format) = vkhair::hair::import::read_groom_with(file, &args.import.options())?;
    if !format.holds_guides() && args.follow.request().is_set() {
        return Err(vkhair::scene::SceneError::NotGuides(file.into()).into());
    }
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
    if format.holds_guides() {
        let name = file.file_stem().unwrap_or_default().to_string_lossy();
        let options = args.import.options();
        let (drawn, t) = tressfx::expand(&groom, &name, &args.follow.request(), &options);
        println!("guides:       the strands are TressFX guide strands");
        print_drawn(&drawn, &t);
        return import_decisions(file, &args.import, true);
    }
    import_decisions(file, &args.import, false)
}

/// `info` of a TressFX project: its sections, what is drawn, its simulation settings.
fn project_info(args: &InfoArgs) -> Result<()> {
    let file = args.file.as_path();
    let (groom, t) = tressfx::load_project(file, &args.import.options(), &args.follow.request())?;
    println!("file:         {}", file.display());
    println!(
        "format:       TressFX project (.tfxproj), {} sections",
        t.sections.len()
    );
    for s in &t.sections {
        println!(
            "section:      {:<14} {:>6} guides, {:>2} follow hairs each (radius {:.4}, tip \
             separation {}): {} strands",
            s.name,
            s.guides,
            s.follow.per_guide,
            s.follow.radius,
            s.follow.tip_separation,
            s.strands()
        );
    }
    print_drawn(&groom, &t);
    println!(
        "simulation:   {} collision spheres, local shape iterations {}",
        t.collision_spheres.len(),
        t.local_iterations
            .map_or("(default)".to_string(), |i| i.to_string())
    );
    if let Some(line) = &t.unread {
        println!("not read:     {line}");
    }
    let s = groom.stats();
    println!("bounds:       {:.4} .. {:.4}", s.bounds_min, s.bounds_max);
    Ok(())
}

fn print_drawn(drawn: &vkhair::hair::Groom, t: &tressfx::TressFxGroom) {
    println!(
        "drawn:        {} strands, {} points: {} guide strands and TressFX's follow hairs{}",
        drawn.strand_count(),
        drawn.point_count(),
        t.guides(),
        match t.sections.as_slice() {
            [one] => format!(
                " ({} per guide, radius {:.4}, tip separation {})",
                one.follow.per_guide, one.follow.radius, one.follow.tip_separation
            ),
            _ => String::new(),
        }
    );
    println!("width:        {:.4e}: {}", t.fiber.0, t.fiber.1);
}

pub(crate) fn convert(args: &ConvertArgs) -> Result<()> {
    let Some(out_format) = GroomFormat::for_output(&args.output) else {
        bail!(
            "{}: convert writes .hair, .usda, .usd (text) or .usdz; the extension says which",
            args.output.display()
        );
    };
    let (groom, format) =
        vkhair::hair::import::read_groom_with(&args.input, &args.import.options())?;
    let name = args
        .input
        .file_name()
        .map(|n| n.to_string_lossy())
        .unwrap_or_default();
    let info = format!("vkhair convert from {format}: {name}");
    vkhair::hair::import::write_groom(&args.output, &groom, out_format, &info)?;
    println!(
        "wrote {} ({out_format}, {} strands, {} points) from {} ({format})",
        args.output.display(),
        groom.strand_count(),
        groom.point_count(),
        args.input.display()
    );
    Ok(())
}

pub(crate) fn generate(args: &GenerateArgs) -> Result<()> {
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
pub(crate) struct PrepArgs {
    /// Groom to prepare.
    input: PathBuf,
    #[command(flatten)]
    import: ImportArgs,
    /// Guide strands to pick (ignored with --growth-mesh, whose vertices are the guides).
    #[arg(long, default_value_t = 418, allow_negative_numbers = true, value_parser = number::count(3usize..=1 << 24, "guide strands"))]
    guides: usize,
    /// A hand-made growth mesh (.obj): each vertex takes the nearest unused strand.
    #[arg(long)]
    growth_mesh: Option<PathBuf>,
    /// Output folder for growth_mesh.obj, guides.hair and summary.txt.
    #[arg(long)]
    out: PathBuf,
}

pub(crate) fn prep(args: &PrepArgs) -> Result<()> {
    use vkhair::hair::prep;
    let groom = scene::load_scene_with(Some(&args.input), None, &args.import.options())?.groom;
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
            let mesh = vkhair::geometry::mesh::Mesh::load_obj(mesh)?;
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
