//! Shading once per pixel (`ShadingRate::Pixel`) on every hardware-rasterized technique: the
//! picture against the same frame shaded per fragment, which in the opaque mode shows the
//! nearest strand's fragment in each pixel as well, and a golden of each.

mod common;

use common::*;
use vkhair::hair::generate::HairStyle;
use vkhair::metrics::image_diff::Tolerance;
use vkhair::render::{
    render_offscreen, RenderSettings, ShadingModel, ShadingRate, ShadowMode, ShadowSettings,
    Technique,
};
use vkhair::scene::{GuideSource, Scene};

/// What per-pixel shading may change against per-fragment shading: the fiber's tangent and
/// color are stored quantized (16-bit octahedral, half floats) and its point is recovered from
/// its depth and offset, so a pixel may differ by a level. A different shading model, or the
/// shadows left out, is far outside it (checked below).
const PER_FRAGMENT: Tolerance = Tolerance { mean: 0.1, p99: 1 };

/// Every technique that draws through the fixed-function rasterizer: all but `raster`, which
/// shades once per covered pixel its own way.
fn hardware() -> Vec<Technique> {
    let techniques: Vec<Technique> = Technique::ALL
        .into_iter()
        .filter(|t| t.writes_fibers())
        .collect();
    assert_eq!(techniques.len(), Technique::ALL.len() - 1);
    assert!(!techniques.contains(&Technique::Raster));
    techniques
}

fn scene() -> Scene {
    small_scene(HairStyle::Wavy, 1500, 12)
}

/// Marschner under PCF shadows, one sample: the thesis scene's shading at a small size.
fn settings(technique: Technique, rate: ShadingRate) -> RenderSettings {
    RenderSettings {
        width: 200,
        height: 160,
        time: 1.5,
        technique,
        samples: 1,
        guides: GuideSource::Auto(Some(120)),
        shading: ShadingModel::Marschner,
        hair_light_gain: ShadingModel::Marschner.default_light_gain(),
        shading_rate: rate,
        shadows: ShadowSettings {
            mode: ShadowMode::Pcf,
            ..ShadowSettings::default()
        },
        ..RenderSettings::default()
    }
}

#[test]
fn every_hardware_technique_shaded_per_pixel_matches_per_fragment_and_its_golden() {
    let ctx = context();
    let scene = scene();
    for technique in hardware() {
        let mut s = settings(technique, ShadingRate::Pixel);
        s.strands.count = Some(2500);
        assert!(s.shades_per_pixel(ctx.info()), "{technique}");
        let pixel = render_offscreen(&ctx, &scene, &s).unwrap();
        s.shading_rate = ShadingRate::Fragment;
        let fragment = render_offscreen(&ctx, &scene, &s).unwrap();
        let (d, diff) = diff_images(&pixel.image, &fragment.image);
        eprintln!(
            "{technique} per pixel against per fragment: mean {:.3}, p99 {}, max {}",
            d.mean, d.p99, d.max
        );
        if !d.within(&PER_FRAGMENT) {
            let out = manifest_dir().join("target/golden");
            std::fs::create_dir_all(&out).unwrap();
            pixel
                .image
                .save(out.join(format!("pixel_{technique}.pixel.png")))
                .unwrap();
            fragment
                .image
                .save(out.join(format!("pixel_{technique}.fragment.png")))
                .unwrap();
            diff.save(out.join(format!("pixel_{technique}.diff.png")))
                .unwrap();
            panic!("{technique}: per-pixel shading differs from per-fragment: {d:?}");
        }
        // Hair is drawn: the frame is not the head alone.
        let covered = pixel
            .image
            .pixels()
            .filter(|p| p.0 != pixel.image.get_pixel(0, 0).0);
        assert!(covered.count() > 2000, "{technique} drew too little");
        if technique != Technique::BrutePerStrand {
            check_golden(
                &format!("pixel_{technique}"),
                &pixel.image,
                &GOLDEN_TOLERANCE,
            );
        }
    }
    assert_validation_clean(&ctx);
}

#[test]
fn the_comparison_tells_a_different_shading_apart() {
    // The bound above is not loose: the same frame shaded per pixel with Kajiya-Kay instead of
    // Marschner, or without its shadows, is far outside it.
    let ctx = context();
    let scene = scene();
    let reference = render_offscreen(
        &ctx,
        &scene,
        &settings(Technique::Tess, ShadingRate::Fragment),
    )
    .unwrap();
    let mut kajiya = settings(Technique::Tess, ShadingRate::Pixel);
    kajiya.shading = ShadingModel::KajiyaKay;
    kajiya.hair_light_gain = ShadingModel::KajiyaKay.default_light_gain();
    let mut unshadowed = settings(Technique::Tess, ShadingRate::Pixel);
    unshadowed.shadows.mode = ShadowMode::None;
    for (what, s) in [("Kajiya-Kay", kajiya), ("no shadows", unshadowed)] {
        let frame = render_offscreen(&ctx, &scene, &s).unwrap();
        let (d, _) = diff_images(&frame.image, &reference.image);
        eprintln!("{what} per pixel against Marschner per fragment: {d:?}");
        assert!(
            !d.within(&PER_FRAGMENT),
            "{what} passes as the same shading: {d:?}"
        );
    }
    assert_validation_clean(&ctx);
}

#[test]
fn per_pixel_shading_applies_only_where_it_shows_the_same_hair() {
    let ctx = context();
    let info = ctx.info();
    let opaque = settings(Technique::Tess, ShadingRate::Pixel);
    assert!(opaque.shades_per_pixel(info));
    // Lines and ribbons then skip their per-vertex shading.
    assert!(!settings(Technique::Lines, ShadingRate::Pixel).shades_per_vertex(info));
    let elsewhere = [
        RenderSettings {
            samples: 4,
            ..opaque.clone()
        },
        RenderSettings {
            transparency: vkhair::render::Transparency::Wboit,
            ..opaque.clone()
        },
        RenderSettings {
            technique: Technique::Raster,
            ..opaque.clone()
        },
        RenderSettings {
            shading_rate: ShadingRate::Vertex,
            ..opaque.clone()
        },
    ];
    for s in elsewhere {
        assert!(!s.shades_per_pixel(info), "{s:?}");
    }
    // Where it does not apply, lines and ribbons shade per vertex as before.
    let msaa_lines = RenderSettings {
        samples: 4,
        ..settings(Technique::Lines, ShadingRate::Pixel)
    };
    assert!(msaa_lines.shades_per_vertex(info) || !info.msaa4);
}

#[test]
fn fibers_grow_with_the_frame() {
    // A renderer made for a small frame draws a larger one after `fit`, as the viewer does on
    // a resize, and the picture is the one a renderer made for that size draws.
    use vkhair::render::{default_frame_state, RenderTargets, Renderer};
    let ctx = context();
    let scene = scene();
    let small = settings(Technique::Brute, ShadingRate::Pixel);
    // The same aspect, so the same camera.
    let large = RenderSettings {
        width: 250,
        height: 200,
        ..small.clone()
    };
    let formats = small.target_formats(ctx.info());
    let guides = small.guides_for(&scene).unwrap();
    let mut renderer = Renderer::new(&ctx, formats, &scene, guides.as_ref(), &small).unwrap();
    renderer.fit(&ctx, large.width, large.height).unwrap();
    let targets = RenderTargets::new(&ctx, large.width, large.height, formats).unwrap();
    let state = default_frame_state(&scene, &large);
    renderer.update(&state).unwrap();
    ctx.submit_and_wait(|cmd| {
        renderer.render_frame(cmd, &targets, &state);
        Ok(())
    })
    .unwrap();
    let grown = ctx
        .read_rgba8(targets.output(), vkhair::gpu::ImageUse::ColorAttachment)
        .unwrap();
    let fresh = render_offscreen(&ctx, &scene, &large).unwrap();
    let (d, _) = diff_images(&grown, &fresh.image);
    assert_eq!(d.max, 0, "a grown renderer draws another picture: {d:?}");
    assert_validation_clean(&ctx);
}

#[test]
fn real_grooms_shaded_per_pixel_match_per_fragment() {
    // The AMD TressFX grooms (strands much denser than the test scene's), two light positions.
    let Some(bear) = tressfx("bear_tressfx.hair") else {
        return;
    };
    let Some(ponytail) = tressfx("ponytail_tressfx.hair") else {
        return;
    };
    let head = tressfx("ponytail_head.obj");
    let ctx = context();
    let scenes = [
        (
            "bear",
            vkhair::scene::load_scene(Some(&bear), None).unwrap(),
        ),
        (
            "ponytail",
            vkhair::scene::load_scene(Some(&ponytail), head.as_deref()).unwrap(),
        ),
    ];
    for (name, scene) in &scenes {
        for technique in [Technique::Brute, Technique::Tess, Technique::Lines] {
            for time in [1.5, 4.5] {
                let mut s = settings(technique, ShadingRate::Pixel);
                s.guides = GuideSource::default();
                s.time = time;
                let pixel = render_offscreen(&ctx, scene, &s).unwrap();
                s.shading_rate = ShadingRate::Fragment;
                let fragment = render_offscreen(&ctx, scene, &s).unwrap();
                let (d, _) = diff_images(&pixel.image, &fragment.image);
                eprintln!("{name} {technique} at {time} s: {d:?}");
                assert!(
                    d.within(&PER_FRAGMENT),
                    "{name} {technique} at {time} s: {d:?}"
                );
            }
        }
    }
    assert_validation_clean(&ctx);
}
