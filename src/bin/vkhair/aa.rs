//! `vkhair aa-error`: the anti-aliasing metric of the transparency modes. The frame
//! (default: tess, Kajiya-Kay, 256 x 256) drawn opaque at 1x and 4x MSAA and with each coverage
//! mode at one sample, against the same frame at 4x the size with 4x MSAA, box-filtered down:
//! the mean absolute RGB difference over the hair pixels (`vkhair::metrics::aa_error`).

use super::context;
use anyhow::Result;
use clap::Args;
use vkhair::cli::{DeviceArgs, GroomArgs, RenderOptions};
use vkhair::metrics::aa_error::{AaReference, ReferenceWidth, SUPERSAMPLE};
use vkhair::render::{RenderSettings, Transparency};

/// Anti-aliasing error of the transparency modes against a supersampled reference.
#[derive(Args)]
#[command(mut_arg("width", |a| a.default_value("256")))]
#[command(mut_arg("height", |a| a.default_value("256")))]
pub struct AaArgs {
    #[command(flatten)]
    scene: GroomArgs,
    #[command(flatten)]
    device: DeviceArgs,
    #[command(flatten)]
    render: RenderOptions,
}

pub fn aa_error(args: &AaArgs) -> Result<()> {
    let base = args.render.settings().map_err(anyhow::Error::msg)?;
    base.validate()?;
    let scene = args.scene.load()?;
    let ctx = context(&args.device)?;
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
