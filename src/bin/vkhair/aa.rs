//! `vkhair aa-error`: issue 14's anti-aliasing metric for the transparency modes. The frame
//! (default: tess, Kajiya-Kay, 256 x 256) drawn opaque at 1x and 4x MSAA and with each coverage
//! mode at one sample, against the same frame at 4x the size with 4x MSAA, box-filtered down:
//! the mean absolute RGB difference over the hair pixels (`vkhair::metrics::aa_error`).

use super::{scene_and_context, SceneArgs};
use anyhow::Result;
use clap::Args;
use vkhair::cli::HairArgs;
use vkhair::metrics::aa_error::{AaReference, ReferenceWidth, SUPERSAMPLE};
use vkhair::render::{RenderSettings, Technique, Transparency};

#[derive(Args)]
pub struct AaArgs {
    #[command(flatten)]
    scene: SceneArgs,
    #[arg(long, default_value_t = 256)]
    width: u32,
    #[arg(long, default_value_t = 256)]
    height: u32,
    /// Scene time in seconds (drives the orbiting light).
    #[arg(long, default_value_t = 0.0)]
    time: f32,
    /// brute | brute-per-strand | guides | tess | tess-lines | lines | ribbons | raster
    #[arg(long, default_value = "tess")]
    technique: Technique,
    #[command(flatten)]
    hair: HairArgs,
}

pub fn aa_error(args: &AaArgs) -> Result<()> {
    let mut base = RenderSettings {
        width: args.width,
        height: args.height,
        time: args.time,
        technique: args.technique,
        ..RenderSettings::default()
    };
    args.hair.apply(&mut base).map_err(anyhow::Error::msg)?;
    base.validate()?;
    let (scene, ctx) = scene_and_context(&args.scene)?;
    for width in [ReferenceWidth::Drawn, ReferenceWidth::TrueArea] {
        let reference = AaReference::new(&ctx, &scene, &base, width)?;
        println!(
            "{} {}x{}, reference {}x{} 4x MSAA box-filtered, strands {}; mean absolute RGB \
             error over hair pixels:",
            base.technique,
            base.width,
            base.height,
            base.width * SUPERSAMPLE,
            base.height * SUPERSAMPLE,
            match width {
                ReferenceWidth::Drawn => "at least a reference pixel wide (the issue's)",
                ReferenceWidth::TrueArea => "faded to their true area",
            }
        );
        // (transparency, samples, smooth lines)
        let mut candidates = vec![
            (Transparency::Opaque, 1, false),
            (Transparency::Opaque, 4, false),
        ];
        let smooth = RenderSettings {
            samples: 1,
            smooth_lines: true,
            ..base.clone()
        };
        if smooth.smooth_lines_drawn(ctx.info()) {
            candidates.push((Transparency::Opaque, 1, true));
        }
        candidates.extend(
            Transparency::ALL
                .iter()
                .filter(|t| t.coverage())
                .map(|&t| (t, 1, false)),
        );
        for (transparency, samples, smooth_lines) in candidates {
            let s = RenderSettings {
                transparency,
                samples,
                smooth_lines,
                ..base.clone()
            };
            let e = reference.measure(&ctx, &scene, &s)?;
            let name = if smooth_lines {
                format!("{transparency}, smooth lines")
            } else {
                transparency.to_string()
            };
            println!(
                "  {name:<8} {samples}x: {:.4} ({} hair pixels)",
                e.error, e.hair_pixels
            );
        }
    }
    let warnings = ctx.validation().count();
    anyhow::ensure!(
        warnings == 0,
        "{warnings} validation message(s) (see the log above)"
    );
    Ok(())
}
