//! How faithfully a technique draws the groom it stands for: the input's brute-force render and
//! the technique's, hair only, flat white on the background, from the same cameras, compared as
//! silhouettes (pixel and block IoU), coverage and hair density (where the hair mass is).
//!
//! A pixel's *opacity* is recovered exactly from the linear color of white hair blended over
//! the known background: `(c − bg) / (1 − bg)`. A pixel is hair at opacity ≥ [`HAIR_OPACITY`];
//! an 8×8 block is hair when at least a quarter of its pixels are.

use crate::gpu::{Context, ImageUse};
use crate::hair::follow::GuideSet;
use crate::render::FrameState;
use crate::render::Renderer;
use crate::render::{RenderSettings, Result, ShadingModel, ShadowMode, Technique};
use crate::render::{RenderTargets, TargetFormats};
use crate::scene::camera::Camera;
use crate::scene::light::OrbitLight;
use crate::scene::Scene;
use glam::Vec3;
use std::fmt;

/// Opacity at which a pixel counts as hair.
pub const HAIR_OPACITY: f32 = 0.25;
/// Side of the blocks of the block IoU and of the density image, pixels.
pub const BLOCK: u32 = 8;
/// Fraction of a block's pixels that makes it a hair block.
pub const BLOCK_FILL: f32 = 0.25;

/// A named camera direction (from the groom's center toward the eye) and its image up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    /// `front`, `side`, `back` or `top`.
    pub name: &'static str,
    /// From the groom's center toward the eye.
    pub dir: Vec3,
    /// The image's up.
    pub up: Vec3,
}

/// Front (+z, slightly above, as the default camera), side (+x), back (−z) and top (+y).
pub const VIEWS: [View; 4] = [
    View {
        name: "front",
        dir: Vec3::new(0.0, 0.25, 1.0),
        up: Vec3::Y,
    },
    View {
        name: "side",
        dir: Vec3::new(1.0, 0.25, 0.0),
        up: Vec3::Y,
    },
    View {
        name: "back",
        dir: Vec3::new(0.0, 0.25, -1.0),
        up: Vec3::Y,
    },
    View {
        name: "top",
        dir: Vec3::new(0.0, 1.0, 0.0),
        up: Vec3::NEG_Z,
    },
];

/// The comparison of one view.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewMetrics {
    /// The view's name.
    pub view: &'static str,
    /// IoU of the hair pixels.
    pub pixel_iou: f32,
    /// IoU of the hair blocks.
    pub block_iou: f32,
    /// Hair pixels of the technique / hair pixels of the input.
    pub coverage_ratio: f32,
    /// Mean absolute difference of the block-mean opacity over blocks that are hair in either,
    /// relative to the input's mean block opacity there (0 = same hair mass everywhere).
    pub density_error: f32,
}

/// Every view of one technique against the input.
#[derive(Debug, Clone, PartialEq)]
pub struct FidelityReport {
    /// The technique compared with brute force.
    pub technique: Technique,
    /// One comparison per view, in the order asked.
    pub views: Vec<ViewMetrics>,
}

impl FidelityReport {
    /// The worst value of each figure over the views: (block IoU, pixel IoU, coverage ratio
    /// farthest from 1, density error).
    pub fn worst(&self) -> ViewMetrics {
        let mut w = ViewMetrics {
            view: "worst",
            pixel_iou: 1.0,
            block_iou: 1.0,
            coverage_ratio: 1.0,
            density_error: 0.0,
        };
        for v in &self.views {
            w.pixel_iou = w.pixel_iou.min(v.pixel_iou);
            w.block_iou = w.block_iou.min(v.block_iou);
            if (v.coverage_ratio.ln()).abs() > (w.coverage_ratio.ln()).abs() {
                w.coverage_ratio = v.coverage_ratio;
            }
            w.density_error = w.density_error.max(v.density_error);
        }
        w
    }
}

impl fmt::Display for FidelityReport {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        writeln!(
            f,
            "{:<8} {:>9} {:>9} {:>9} {:>9}   ({} against brute force)",
            "view", "block IoU", "pixel IoU", "coverage", "density", self.technique
        )?;
        for v in self.views.iter().chain(std::iter::once(&self.worst())) {
            writeln!(
                f,
                "{:<8} {:>9.3} {:>9.3} {:>9.3} {:>9.3}",
                v.view, v.block_iou, v.pixel_iou, v.coverage_ratio, v.density_error
            )?;
        }
        Ok(())
    }
}

/// The settings of a fidelity render: `settings` with flat white hair, no shadows and no MSAA
/// (the brute-force reference is drawn the same way), opaque (the silhouettes compared are the
/// strands the techniques draw, not their coverage).
pub fn fidelity_settings(settings: &RenderSettings) -> RenderSettings {
    RenderSettings {
        shading: ShadingModel::Flat,
        hair_color: Some(Vec3::ONE),
        samples: 1,
        transparency: crate::render::Transparency::Opaque,
        shadows: crate::render::ShadowSettings {
            mode: ShadowMode::None,
            ..settings.shadows
        },
        ..settings.clone()
    }
}

/// Renders `scene`'s hair (its head left out) with brute force and with `settings.technique`
/// from every view in `views`, and compares them. Returns the report and the image pairs
/// (input, technique) per view.
pub fn measure_fidelity(
    ctx: &Context,
    scene: &Scene,
    guides: Option<&GuideSet>,
    settings: &RenderSettings,
    views: &[View],
) -> Result<(FidelityReport, Vec<(image::RgbaImage, image::RgbaImage)>)> {
    let hair_only = Scene::new(None, scene.groom.clone());
    let technique = fidelity_settings(settings);
    let reference = RenderSettings {
        technique: Technique::Brute,
        ..technique.clone()
    };
    let formats = TargetFormats::new(1);
    let targets = RenderTargets::new(ctx, settings.width, settings.height, formats)?;
    let brute = Renderer::new(ctx, formats, &hair_only, None, &reference)?;
    let tech = Renderer::new(ctx, formats, &hair_only, guides, &technique)?;
    let (lo, hi) = hair_only.bounds();
    let aspect = settings.width as f32 / settings.height.max(1) as f32;
    let mut metrics = Vec::new();
    let mut images = Vec::new();
    for view in views {
        let state = FrameState {
            camera: Camera::frame_bounds_along(lo, hi, aspect, view.dir, view.up),
            light: OrbitLight::around((lo + hi) * 0.5, (hi - lo).length() * 0.5),
            time: settings.time,
            width: settings.width,
            height: settings.height,
            matrices: None,
        };
        let render = |r: &Renderer| -> Result<image::RgbaImage> {
            r.update(&state)?;
            ctx.submit_and_wait(|cmd| {
                r.render_frame(cmd, &targets, &state);
                Ok(())
            })?;
            Ok(ctx.read_rgba8(targets.output(), ImageUse::ColorAttachment)?)
        };
        let a = render(&brute)?;
        let b = render(&tech)?;
        metrics.push(compare(view.name, &a, &b));
        images.push((a, b));
    }
    Ok((
        FidelityReport {
            technique: settings.technique,
            views: metrics,
        },
        images,
    ))
}

/// An sRGB-encoded 8-bit channel as linear light in [0, 1].
pub(crate) fn srgb_to_linear(c: u8) -> f32 {
    let c = c as f32 / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Per-pixel hair opacity of a flat-white hair render over the renderer's background.
pub fn opacity(image: &image::RgbaImage) -> Vec<f32> {
    // The green channel: white hair, and the background's green is its middle value.
    let bg = crate::render::BACKGROUND[1];
    image
        .pixels()
        .map(|p| ((srgb_to_linear(p.0[1]) - bg) / (1.0 - bg)).clamp(0.0, 1.0))
        .collect()
}

/// Per-pixel coverage of any shaded frame: 1 where a pixel is not the renderer's background
/// (a channel more than [`SILHOUETTE_LEVELS`] 8-bit levels from it), else 0. For comparing the
/// silhouettes of two frames that are not flat-white renders ([`compare_opacities`]).
pub fn silhouette(image: &image::RgbaImage) -> Vec<f32> {
    let bg = crate::render::BACKGROUND.map(linear_to_srgb);
    image
        .pixels()
        .map(|p| {
            let far = (0..3).any(|c| p.0[c].abs_diff(bg[c]) > SILHOUETTE_LEVELS);
            if far {
                1.0
            } else {
                0.0
            }
        })
        .collect()
}

/// How far (8-bit levels, any channel) a pixel must be from the background to be covered.
pub const SILHOUETTE_LEVELS: u8 = 8;

fn linear_to_srgb(c: f32) -> u8 {
    let c = c.clamp(0.0, 1.0);
    let s = if c <= 0.003_130_8 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0).round() as u8
}

/// Compares the hair of `candidate` against `reference` (same size; see the module docs).
pub fn compare(
    view: &'static str,
    reference: &image::RgbaImage,
    candidate: &image::RgbaImage,
) -> ViewMetrics {
    assert_eq!(reference.dimensions(), candidate.dimensions());
    let (w, h) = reference.dimensions();
    compare_opacities(view, &opacity(reference), &opacity(candidate), w, h)
}

/// [`compare`] over per-pixel opacities (`w` × `h`, row-major) already taken from the frames:
/// [`opacity`] of flat-white renders, or [`silhouette`] of shaded ones.
pub fn compare_opacities(view: &'static str, a: &[f32], b: &[f32], w: u32, h: u32) -> ViewMetrics {
    assert_eq!(a.len(), (w * h) as usize);
    assert_eq!(b.len(), a.len());
    let hair = |o: f32| o >= HAIR_OPACITY;
    let (mut inter, mut union, mut na, mut nb) = (0u64, 0u64, 0u64, 0u64);
    for (&x, &y) in a.iter().zip(b) {
        let (p, q) = (hair(x), hair(y));
        inter += (p && q) as u64;
        union += (p || q) as u64;
        na += p as u64;
        nb += q as u64;
    }
    let (bw, bh) = (w.div_ceil(BLOCK), h.div_ceil(BLOCK));
    let (mut binter, mut bunion) = (0u64, 0u64);
    let (mut diff, mut mass) = (0f64, 0f64);
    for by in 0..bh {
        for bx in 0..bw {
            let (mut ca, mut cb, mut sa, mut sb, mut n) = (0u32, 0u32, 0f64, 0f64, 0u32);
            for y in by * BLOCK..((by + 1) * BLOCK).min(h) {
                for x in bx * BLOCK..((bx + 1) * BLOCK).min(w) {
                    let i = (y * w + x) as usize;
                    ca += hair(a[i]) as u32;
                    cb += hair(b[i]) as u32;
                    sa += a[i] as f64;
                    sb += b[i] as f64;
                    n += 1;
                }
            }
            let fill = BLOCK_FILL * n as f32;
            let (p, q) = (ca as f32 >= fill, cb as f32 >= fill);
            binter += (p && q) as u64;
            bunion += (p || q) as u64;
            if p || q {
                diff += ((sa - sb) / n as f64).abs();
                mass += sa / n as f64;
            }
        }
    }
    let ratio = |x: u64, y: u64| if y == 0 { 1.0 } else { x as f32 / y as f32 };
    ViewMetrics {
        view,
        pixel_iou: ratio(inter, union),
        block_iou: ratio(binter, bunion),
        coverage_ratio: if na == 0 {
            if nb == 0 {
                1.0
            } else {
                f32::INFINITY
            }
        } else {
            nb as f32 / na as f32
        },
        density_error: if mass > 0.0 {
            (diff / mass) as f32
        } else {
            0.0
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_silhouette_is_what_is_not_background() {
        let bg = crate::render::BACKGROUND.map(linear_to_srgb);
        let frame = image::RgbaImage::from_fn(4, 1, |x, _| match x {
            0 => image::Rgba([bg[0], bg[1], bg[2], 255]),
            1 => image::Rgba([bg[0] + SILHOUETTE_LEVELS, bg[1], bg[2], 255]),
            2 => image::Rgba([bg[0], bg[1] + SILHOUETTE_LEVELS + 1, bg[2], 255]),
            _ => image::Rgba([200, 150, 90, 255]),
        });
        assert_eq!(silhouette(&frame), [0.0, 0.0, 1.0, 1.0]);
    }

    fn image(w: u32, h: u32, hair: impl Fn(u32, u32) -> bool) -> image::RgbaImage {
        let bg = (crate::render::BACKGROUND[1].powf(1.0 / 2.4) * 1.055 - 0.055) * 255.0;
        image::RgbaImage::from_fn(w, h, |x, y| {
            let v = if hair(x, y) { 255 } else { bg.round() as u8 };
            image::Rgba([v, v, v, 255])
        })
    }

    #[test]
    fn identical_images_are_perfect_and_disjoint_ones_are_not() {
        let a = image(64, 32, |x, _| x < 16);
        let m = compare("t", &a, &a);
        assert_eq!(
            (m.pixel_iou, m.block_iou, m.coverage_ratio),
            (1.0, 1.0, 1.0)
        );
        assert!(m.density_error < 1e-6);
        let b = image(64, 32, |x, _| x >= 48);
        let m = compare("t", &a, &b);
        assert_eq!((m.pixel_iou, m.block_iou), (0.0, 0.0));
        assert_eq!(m.coverage_ratio, 1.0);
        assert!((m.density_error - 2.0).abs() < 1e-3);
    }

    #[test]
    fn thinner_hair_lowers_pixel_iou_but_keeps_blocks() {
        // Every other column of the same region: half the pixels, the same blocks.
        let a = image(64, 64, |x, y| x < 32 && y < 32);
        let b = image(64, 64, |x, y| x < 32 && y < 32 && x % 2 == 0);
        let m = compare("t", &a, &b);
        assert!((m.pixel_iou - 0.5).abs() < 1e-6);
        assert_eq!(m.block_iou, 1.0);
        assert!((m.coverage_ratio - 0.5).abs() < 1e-6);
        assert!((m.density_error - 0.5).abs() < 1e-2);
        assert_eq!(
            opacity(&a)[0],
            1.0,
            "white over the background is opacity 1"
        );
        assert!(opacity(&a)[63] < 1e-2, "the background is opacity 0");
    }
}
