//! `vkhair fidelity`: how faithfully a technique draws a groom, against brute force.

use super::context;
use anyhow::{bail, Context as _, Result};
use clap::Args;
use std::path::PathBuf;
use vkhair::cli::{DeviceArgs, ImportArgs, RenderOptions};
use vkhair::metrics::fidelity::{measure_fidelity, View, VIEWS};
use vkhair::scene;

/// Compare a technique with the brute-force render of the groom from several views.
#[derive(Args)]
#[command(next_help_heading = "Fidelity")]
#[command(mut_arg("width", |a| a.default_value("640")))]
#[command(mut_arg("height", |a| a.default_value("360")))]
pub(crate) struct FidelityArgs {
    /// Groom file (.hair, .tfx, .data, .usda, .usdc, .usdz). Default: the built-in groom.
    groom: Option<PathBuf>,
    /// Views, comma separated: front, side, back, top.
    #[arg(long, value_delimiter = ',', default_values_t = VIEWS.map(|v| v.name.to_string()))]
    views: Vec<String>,
    /// Folder for `<view>.png`: the input (left) and the technique (right) side by side.
    #[arg(long)]
    out: Option<PathBuf>,
    #[command(flatten)]
    import: ImportArgs,
    #[command(flatten)]
    device: DeviceArgs,
    #[command(flatten)]
    render: RenderOptions,
}

pub(crate) fn fidelity(args: &FidelityArgs) -> Result<()> {
    let views: Vec<View> = args
        .views
        .iter()
        .map(|name| {
            VIEWS
                .iter()
                .find(|v| v.name == name)
                .copied()
                .with_context(|| format!("unknown view `{name}` (expected front, side, back, top)"))
        })
        .collect::<Result<_>>()?;
    let settings = args.render.settings().map_err(anyhow::Error::msg)?;
    settings.validate()?;
    let scene = scene::load_scene_with(args.groom.as_deref(), None, &args.import.options())?;
    let ctx = context(&args.device)?;
    let guides = settings.guides_for(&scene)?;
    let (report, images) = measure_fidelity(&ctx, &scene, guides.as_ref(), &settings, &views)?;
    print!("{report}");
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("{}: cannot create folder", dir.display()))?;
        for (view, (a, b)) in views.iter().zip(&images) {
            let (w, h) = a.dimensions();
            let mut pair = image::RgbaImage::new(2 * w, h);
            image::imageops::replace(&mut pair, a, 0, 0);
            image::imageops::replace(&mut pair, b, w as i64, 0);
            let path = dir.join(format!("{}.png", view.name));
            pair.save(&path)
                .with_context(|| format!("{}: writing the PNG failed", path.display()))?;
        }
    }
    let warnings = ctx.validation().count();
    if warnings > 0 {
        bail!("{warnings} validation message(s) (see the log above)");
    }
    Ok(())
}
