//! How far a frame's hair is from a supersampled reference (the anti-aliasing metric): the same frame
//! rendered at [`SUPERSAMPLE`] times the width and height with 4x MSAA, opaque, and box-filtered
//! down (in linear light, as an MSAA resolve averages); the error is the mean absolute difference
//! of the sRGB-encoded RGB values (0..1) over the hair pixels.
//!
//! Two references: [`ReferenceWidth::Drawn`] is the issue's, the renderer's opaque rule at the
//! reference's resolution (every strand at least one reference pixel wide, opaque: a quarter of
//! a frame pixel, wider than most strands are); [`ReferenceWidth::TrueArea`] fades a widened
//! strand to its true width's area instead (`RibbonParams::min_opacity` = 0), the hair's real
//! coverage, which the coverage modes aim at.
//!
//! Hair pixels are those the reference's hair touches: the reference drawn twice more with the
//! hair flat in two different colors, box-filtered alike; a pixel where the two differ has hair
//! in it (any coverage above about 1/255 of a pixel).

use crate::gpu::Context;
use crate::metrics::fidelity::srgb_to_linear;
use crate::render::{render_offscreen, Result, ShadingModel, Transparency};
use crate::render::{RenderSettings, ShadowMode};
use crate::scene::Scene;
use glam::Vec3;

/// The reference's resolution factor per side (1024 x 1024 for a 256 x 256 frame).
pub const SUPERSAMPLE: u32 = 4;

/// How the reference draws strands thinner than its pixels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReferenceWidth {
    /// At least a reference pixel wide and opaque (the renderer's opaque rule).
    Drawn,
    /// Widened to a reference pixel but faded to the area of their true width.
    TrueArea,
}

/// The error of one frame and the size of the hair mask.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AaError {
    /// Mean absolute RGB difference (sRGB, 0..1) over the hair pixels.
    pub error: f64,
    /// Pixels the reference's hair covers (the error's denominator).
    pub hair_pixels: usize,
}

/// The supersampled reference of `settings`' frame and its hair mask, made once and compared
/// with any number of candidate frames of the same size.
pub struct AaReference {
    /// Linear RGB per pixel, box-filtered.
    pixels: Vec<[f32; 3]>,
    mask: Vec<bool>,
    /// The frame's width, pixels (the reference is `SUPERSAMPLE` times as large).
    pub width: u32,
    /// The frame's height, pixels.
    pub height: u32,
}

fn linear_to_srgb(c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.003_130_8 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// `image` box-filtered by `k` x `k` in linear light.
fn downsample(image: &image::RgbaImage, k: u32) -> Vec<[f32; 3]> {
    let (w, h) = (image.width() / k, image.height() / k);
    let mut out = Vec::with_capacity((w * h) as usize);
    for y in 0..h {
        for x in 0..w {
            let mut sum = [0.0f32; 3];
            for dy in 0..k {
                for dx in 0..k {
                    let p = image.get_pixel(x * k + dx, y * k + dy).0;
                    for c in 0..3 {
                        sum[c] += srgb_to_linear(p[c]);
                    }
                }
            }
            out.push(sum.map(|s| s / (k * k) as f32));
        }
    }
    out
}

impl AaReference {
    /// Renders the reference of `settings` (its size, camera, light, shading and shadows; at
    /// `SUPERSAMPLE` times the size, 4x MSAA, opaque, aliased lines, strands as `width` says)
    /// and the hair mask.
    pub fn new(
        ctx: &Context,
        scene: &Scene,
        settings: &RenderSettings,
        width: ReferenceWidth,
    ) -> Result<AaReference> {
        let mut reference = RenderSettings {
            width: settings.width * SUPERSAMPLE,
            height: settings.height * SUPERSAMPLE,
            samples: 4,
            transparency: Transparency::Opaque,
            smooth_lines: false,
            ..settings.clone()
        };
        if width == ReferenceWidth::TrueArea {
            reference.strands.ribbon.min_opacity = 0.0;
        }
        let shaded = render_offscreen(ctx, scene, &reference)?.image;
        let flat = |color: Vec3| {
            let s = RenderSettings {
                shading: ShadingModel::Flat,
                hair_color: Some(color),
                shadows: crate::render::ShadowSettings {
                    mode: ShadowMode::None,
                    ..reference.shadows
                },
                ..reference.clone()
            };
            render_offscreen(ctx, scene, &s).map(|f| downsample(&f.image, SUPERSAMPLE))
        };
        let a = flat(Vec3::new(1.0, 0.0, 1.0))?;
        let b = flat(Vec3::new(0.0, 1.0, 0.0))?;
        let mask = a
            .iter()
            .zip(&b)
            .map(|(p, q)| {
                (0..3).any(|c| (linear_to_srgb(p[c]) - linear_to_srgb(q[c])).abs() > 1.0 / 255.0)
            })
            .collect();
        Ok(AaReference {
            pixels: downsample(&shaded, SUPERSAMPLE),
            mask,
            width: settings.width,
            height: settings.height,
        })
    }

    /// The error of `image` (this reference's size) over the hair pixels.
    pub fn error(&self, image: &image::RgbaImage) -> AaError {
        assert_eq!((image.width(), image.height()), (self.width, self.height));
        let (mut sum, mut n) = (0.0f64, 0usize);
        for ((p, r), &hair) in image.pixels().zip(&self.pixels).zip(&self.mask) {
            if !hair {
                continue;
            }
            for (&byte, &linear) in p.0.iter().zip(r) {
                sum += (byte as f64 / 255.0 - linear_to_srgb(linear) as f64).abs();
            }
            n += 1;
        }
        AaError {
            error: sum / (3 * n.max(1)) as f64,
            hair_pixels: n,
        }
    }

    /// Renders `settings` (this reference's size) and measures it.
    pub fn measure(
        &self,
        ctx: &Context,
        scene: &Scene,
        settings: &RenderSettings,
    ) -> Result<AaError> {
        let frame = render_offscreen(ctx, scene, settings)?;
        Ok(self.error(&frame.image))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_round_trips_and_boxes_average_in_linear_light() {
        for c in [0u8, 1, 10, 128, 254, 255] {
            let back = (linear_to_srgb(srgb_to_linear(c)) * 255.0).round() as u8;
            assert_eq!(back, c);
        }
        let mut img = image::RgbaImage::new(2, 2);
        img.put_pixel(0, 0, image::Rgba([255, 255, 255, 255]));
        let d = downsample(&img, 2);
        assert_eq!(d.len(), 1);
        assert!((d[0][0] - 0.25).abs() < 1e-6);
    }
}
