//! Golden-image comparison: the per-pixel difference between two frames of one size and the
//! tolerances a render test allows, as the project's own golden tests and `vkhair test` apply
//! them.

/// Per-pixel difference statistics. A pixel's difference is the largest of its four channel
/// differences, in 8-bit levels (0..=255).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImageDiff {
    /// The mean over all pixels.
    pub mean: f64,
    /// The 99th percentile (nearest rank below).
    pub p99: u8,
    /// The largest.
    pub max: u8,
}

impl ImageDiff {
    /// Whether the difference is within `tolerance` (both the mean and the 99th percentile).
    pub fn within(&self, tolerance: &Tolerance) -> bool {
        self.mean <= tolerance.mean && self.p99 <= tolerance.p99
    }
}

/// What a golden comparison allows: the mean per-pixel difference and its 99th percentile, in
/// 8-bit levels. The mean catches a frame that changed everywhere a little; the percentile one
/// that changed a lot in a small region (a strand moved, a highlight appeared).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// The largest mean allowed.
    pub mean: f64,
    /// The largest 99th percentile allowed.
    pub p99: u8,
}

/// The tolerance of vkhair's own goldens: lavapipe renders deterministically, so this absorbs
/// only differences between driver and LLVM versions.
pub const GOLDEN_TOLERANCE: Tolerance = Tolerance { mean: 1.0, p99: 24 };

/// Compares two frames of the same size: the statistics, and a picture of the difference (each
/// pixel's difference times four, grey on black, for looking at). `None` when the sizes
/// differ.
pub fn diff_images(
    a: &image::RgbaImage,
    b: &image::RgbaImage,
) -> Option<(ImageDiff, image::RgbaImage)> {
    if a.dimensions() != b.dimensions() || a.width() == 0 || a.height() == 0 {
        return None;
    }
    let mut per_pixel: Vec<u8> = Vec::with_capacity((a.width() * a.height()) as usize);
    let mut diff = image::RgbaImage::new(a.width(), a.height());
    for ((pa, pb), out) in a.pixels().zip(b.pixels()).zip(diff.pixels_mut()) {
        let d = (0..4).map(|c| pa[c].abs_diff(pb[c])).max().unwrap_or(0);
        per_pixel.push(d);
        let v = d.saturating_mul(4);
        *out = image::Rgba([v, v, v, 255]);
    }
    let mean = per_pixel.iter().map(|&d| d as f64).sum::<f64>() / per_pixel.len() as f64;
    per_pixel.sort_unstable();
    let p99 = per_pixel[(per_pixel.len() - 1) * 99 / 100];
    let max = per_pixel[per_pixel.len() - 1];
    Some((ImageDiff { mean, p99, max }, diff))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grey(w: u32, h: u32, v: impl Fn(u32, u32) -> u8) -> image::RgbaImage {
        image::RgbaImage::from_fn(w, h, |x, y| {
            let g = v(x, y);
            image::Rgba([g, g, g, 255])
        })
    }

    #[test]
    fn equal_frames_differ_by_nothing() {
        let a = grey(8, 8, |x, y| (x * 30 + y) as u8);
        let (d, picture) = diff_images(&a, &a).unwrap();
        assert_eq!((d.mean, d.p99, d.max), (0.0, 0, 0));
        assert!(picture.pixels().all(|p| p.0 == [0, 0, 0, 255]));
        assert!(d.within(&GOLDEN_TOLERANCE));
    }

    #[test]
    fn a_small_bright_change_fails_the_percentile_and_a_wide_faint_one_the_mean() {
        let a = grey(100, 100, |_, _| 100);
        // 2 % of the pixels 60 levels brighter: the mean is 1.2, the 99th percentile 60.
        let spot = grey(100, 100, |x, y| if y < 2 && x < 100 { 160 } else { 100 });
        let (d, picture) = diff_images(&a, &spot).unwrap();
        assert_eq!((d.p99, d.max), (60, 60));
        assert!((d.mean - 1.2).abs() < 1e-9);
        assert!(!d.within(&GOLDEN_TOLERANCE));
        assert_eq!(picture.get_pixel(0, 0).0, [240, 240, 240, 255]);
        // Every pixel 2 levels off: within the percentile, over the mean.
        let (d, _) = diff_images(&a, &grey(100, 100, |_, _| 102)).unwrap();
        assert_eq!((d.mean, d.p99), (2.0, 2));
        assert!(!d.within(&GOLDEN_TOLERANCE));
        // 0.5 % of the pixels changed a lot: under both bounds.
        let (d, _) = diff_images(
            &a,
            &grey(100, 100, |x, y| if y == 0 && x < 50 { 200 } else { 100 }),
        )
        .unwrap();
        assert_eq!(d.p99, 0);
        assert!(d.within(&GOLDEN_TOLERANCE));
    }

    #[test]
    fn frames_of_different_sizes_do_not_compare() {
        assert!(diff_images(&grey(4, 4, |_, _| 0), &grey(4, 5, |_, _| 0)).is_none());
        assert!(diff_images(&grey(0, 0, |_, _| 0), &grey(0, 0, |_, _| 0)).is_none());
    }
}
