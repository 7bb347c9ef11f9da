//! Analytic strand coverage with order-independent transparency: the error of
//! weighted blended OIT against the supersampled reference (`vkhair::metrics::aa_error`) against
//! opaque hair at 1x and 4x MSAA, every technique drawn with WBOIT and with the k-buffer free of
//! validation and synchronization hazards across frames, on the Vulkan 1.1 render-pass path
//! too, and goldens of both (the k-buffer's exact order is in tests/kbuffer.rs).

mod common;

use common::*;
use vkhair::hair::generate::HairStyle;
use vkhair::metrics::aa_error::{AaReference, ReferenceWidth};
use vkhair::render::{
    render_offscreen, RenderSettings, ShadowMode, ShadowSettings, TargetFormats, Technique,
    Transparency,
};
use vkhair::scene::GuideSource;

fn settings(technique: Technique, transparency: Transparency, samples: u32) -> RenderSettings {
    let mut s = RenderSettings {
        width: 128,
        height: 128,
        time: 1.5,
        technique,
        samples,
        transparency,
        guides: GuideSource::Auto(Some(120)),
        ..RenderSettings::default()
    };
    s.strands.count = Some(3000);
    s.shadows.mode = ShadowMode::Pcf;
    s
}

/// The anti-aliasing metric on a small scene: tess, Kajiya-Kay, the error over hair pixels against the
/// same frame at 4x the size with 4x MSAA, box-filtered down. Against the reference whose
/// strands keep their true area (`ReferenceWidth::TrueArea`), WBOIT and the k-buffer at one
/// sample must be at most opaque hair's error at 4x MSAA. Against the reference (strands at least a
/// reference pixel wide, opaque: 4x the true width here) it is printed, not asserted: the
/// coverage modes draw the true width, which that reference does not have.
#[test]
fn oit_at_one_sample_is_as_close_to_the_reference_as_4x_msaa() {
    let ctx = context();
    let scene = small_scene(HairStyle::Straight, 2000, 16);
    let base = settings(Technique::Tess, Transparency::Opaque, 1);
    for width in [ReferenceWidth::TrueArea, ReferenceWidth::Drawn] {
        let reference = AaReference::new(&ctx, &scene, &base, width).unwrap();
        let measure = |t, samples| {
            reference
                .measure(&ctx, &scene, &settings(Technique::Tess, t, samples))
                .unwrap()
        };
        let opaque1 = measure(Transparency::Opaque, 1);
        let opaque4 = measure(Transparency::Opaque, 4);
        let wboit = measure(Transparency::Wboit, 1);
        let kbuffer = measure(Transparency::KBuffer, 1);
        eprintln!(
            "{width:?} reference, error over {} hair pixels: opaque 1x {:.4}, opaque 4x MSAA \
             {:.4}, wboit 1x {:.4}, kbuffer 1x {:.4}",
            opaque1.hair_pixels, opaque1.error, opaque4.error, wboit.error, kbuffer.error
        );
        assert!(opaque1.hair_pixels > 1000);
        if width == ReferenceWidth::TrueArea {
            for (name, e) in [("wboit", wboit), ("kbuffer", kbuffer)] {
                assert!(
                    e.error <= opaque4.error,
                    "{name} {:.4} > 4x MSAA {:.4}",
                    e.error,
                    opaque4.error
                );
            }
        }
    }
    assert_validation_clean(&ctx);
}

#[test]
fn every_technique_draws_each_oit_mode_without_hazards_across_frames() {
    let ctx = context();
    let scene = small_scene(HairStyle::Wavy, 150, 8);
    let oit = [Transparency::Wboit, Transparency::KBuffer];
    // Raster keeps one strand per pixel and refuses both (tests/compute_strands.rs).
    let techniques = Technique::ALL
        .into_iter()
        .filter(|&t| t != Technique::Raster);
    for (technique, transparency) in techniques.flat_map(|t| oit.map(|o| (t, o))) {
        let guides = technique.uses_guides().then(|| scene.guides(30).unwrap());
        for mode in [ShadowMode::None, ShadowMode::Dom] {
            let mut s = settings(technique, transparency, 1);
            (s.width, s.height, s.time) = (48, 40, 1.0);
            s.guides = GuideSource::Auto(Some(30));
            s.strands.count = Some(300);
            s.shadows = ShadowSettings {
                mode,
                size: 64,
                ..ShadowSettings::default()
            };
            let formats = s.target_formats(ctx.info());
            let messages = two_frames_and_readback(&ctx, &scene, guides.as_ref(), &s, formats);
            assert!(
                messages.is_empty(),
                "{technique} {transparency} with {mode} shadows: {}",
                messages.join("\n")
            );
        }
    }
}

/// Opaque targets for a WBOIT renderer are an error, not a panic while recording.
#[test]
fn mismatched_targets_are_an_error() {
    let ctx = context();
    let scene = small_scene(HairStyle::Straight, 100, 8);
    let s = settings(Technique::Brute, Transparency::Wboit, 1);
    let err = vkhair::render::Renderer::new(&ctx, TargetFormats::new(1), &scene, None, &s)
        .err()
        .expect("opaque targets for wboit");
    assert!(err.to_string().contains("wboit"), "{err}");
}

#[test]
fn oit_frames_match_goldens() {
    let ctx = context();
    let scene = small_scene(HairStyle::Wavy, 2000, 16);
    for transparency in [Transparency::Wboit, Transparency::KBuffer] {
        for technique in [Technique::Tess, Technique::Lines, Technique::Ribbons] {
            let s = settings(technique, transparency, 1);
            let frame = render_offscreen(&ctx, &scene, &s).unwrap();
            check_golden(
                &format!("{transparency}_{technique}"),
                &frame.image,
                &GOLDEN_TOLERANCE,
            );
        }
    }
    assert_validation_clean(&ctx);
}

/// `--smooth-lines` (VK_EXT_line_rasterization rectangular smooth lines, opaque, one sample):
/// on the techniques that draw line strips, closer to the supersampled reference than their
/// aliased lines at one sample; a golden; and the combinations it does not apply to refused.
#[test]
fn smooth_lines_are_closer_to_the_reference_than_aliased_lines() {
    let ctx = context();
    assert!(ctx.info().smooth_lines, "lavapipe has smoothLines");
    let scene = small_scene(HairStyle::Straight, 2000, 16);
    for technique in [Technique::Brute, Technique::Lines] {
        let base = settings(technique, Transparency::Opaque, 1);
        let reference = AaReference::new(&ctx, &scene, &base, ReferenceWidth::Drawn).unwrap();
        let smooth = RenderSettings {
            smooth_lines: true,
            ..base.clone()
        };
        assert!(smooth.smooth_lines_drawn(ctx.info()));
        let aliased = reference.measure(&ctx, &scene, &base).unwrap();
        let smoothed = reference.measure(&ctx, &scene, &smooth).unwrap();
        eprintln!(
            "{technique}: error over {} hair pixels, aliased 1x {:.4}, smooth 1x {:.4}",
            aliased.hair_pixels, aliased.error, smoothed.error
        );
        assert!(aliased.hair_pixels > 1000);
        assert!(
            smoothed.error < aliased.error,
            "{technique}: smooth lines {:.4} >= aliased {:.4}",
            smoothed.error,
            aliased.error
        );
    }
    let mut s = settings(Technique::Lines, Transparency::Opaque, 1);
    s.smooth_lines = true;
    let frame = render_offscreen(&ctx, &small_scene(HairStyle::Wavy, 2000, 16), &s).unwrap();
    check_golden("smooth_lines", &frame.image, &GOLDEN_TOLERANCE);
    // Ribbons, OIT and MSAA have their own coverage.
    for (technique, transparency, samples, word) in [
        (Technique::Ribbons, Transparency::Opaque, 1, "ribbons"),
        (Technique::Lines, Transparency::Wboit, 1, "wboit"),
        (Technique::Lines, Transparency::Opaque, 4, "--msaa 1"),
    ] {
        let mut s = settings(technique, transparency, samples);
        s.smooth_lines = true;
        let e = s
            .validate()
            .expect_err("a combination smooth lines do not apply to");
        assert!(e.to_string().contains(word), "{e}");
    }
    assert_validation_clean(&ctx);
}
