//! Offscreen rendering on the Vulkan device (lavapipe in CI) through the same path as
//! `vkhair render`, checked against golden images and against each other.

mod common;

use vkhair::scene::GuideSource;

use common::*;
use vkhair::hair::generate::HairStyle;
use vkhair::render::{render_offscreen, RenderSettings, ShadowMode, ShadowSettings, Technique};

fn settings(technique: Technique) -> RenderSettings {
    RenderSettings {
        width: 256,
        height: 256,
        time: 1.5,
        technique,
        samples: 4,
        shadows: ShadowSettings {
            mode: ShadowMode::None,
            ..ShadowSettings::default()
        },
        ..RenderSettings::default()
    }
}

#[test]
fn brute_single_draw_matches_golden() {
    let ctx = context();
    let scene = small_scene(HairStyle::Straight, 2000, 16);
    let frame = render_offscreen(&ctx, &scene, &settings(Technique::Brute)).unwrap();
    check_golden("brute_straight", &frame.image, &GOLDEN_TOLERANCE);
    assert_validation_clean(&ctx);
}

#[test]
fn per_strand_draws_give_the_same_image_as_one_draw() {
    // The two brute-force variants rasterize identical line strips; only the draw calls differ.
    let ctx = context();
    let scene = small_scene(HairStyle::Wavy, 1500, 12);
    let single = render_offscreen(&ctx, &scene, &settings(Technique::Brute)).unwrap();
    let per_strand = render_offscreen(&ctx, &scene, &settings(Technique::BrutePerStrand)).unwrap();
    let (d, _) = diff_images(&single.image, &per_strand.image);
    assert_eq!(d.max, 0, "per-strand and single-draw images differ: {d:?}");
    assert_validation_clean(&ctx);
}

#[test]
fn curly_groom_matches_golden_and_shows_hair_on_the_head() {
    let ctx = context();
    let scene = small_scene(HairStyle::Curly, 2000, 16);
    let frame = render_offscreen(&ctx, &scene, &settings(Technique::Brute)).unwrap();
    check_golden("brute_curly", &frame.image, &GOLDEN_TOLERANCE);
    // Independent of the golden: the frame is not empty, and hair-colored pixels exist.
    let bg = frame.image.get_pixel(0, 0).0;
    let covered = frame.image.pixels().filter(|p| p.0 != bg).count();
    assert!(
        covered > 256 * 256 / 10,
        "only {covered} pixels differ from the background"
    );
    assert_validation_clean(&ctx);
}

#[test]
fn the_light_orbits_with_time() {
    let ctx = context();
    let scene = small_scene(HairStyle::Straight, 200, 8);
    let mut s = settings(Technique::Brute);
    let a = render_offscreen(&ctx, &scene, &s).unwrap();
    let again = render_offscreen(&ctx, &scene, &s).unwrap();
    s.time += 6.0; // half an orbit
    let b = render_offscreen(&ctx, &scene, &s).unwrap();
    assert_eq!(
        diff_images(&a.image, &again.image).0.max,
        0,
        "a frame at a fixed time must be deterministic"
    );
    assert!(
        diff_images(&a.image, &b.image).0.mean > 1.0,
        "moving the light must change the head's shading"
    );
    assert_validation_clean(&ctx);
}

#[test]
fn single_sample_rendering_works() {
    let ctx = context();
    let scene = small_scene(HairStyle::Straight, 300, 8);
    let mut s = settings(Technique::Brute);
    s.samples = 1;
    s.width = 200;
    s.height = 120;
    let frame = render_offscreen(&ctx, &scene, &s).unwrap();
    assert_eq!(frame.image.dimensions(), (200, 120));
    assert_validation_clean(&ctx);
}

#[test]
fn real_ponytail_groom_renders_without_validation_messages() {
    let Some(hair) = tressfx("ponytail_tressfx.hair") else {
        return;
    };
    let head = tressfx("ponytail_head.obj");
    let ctx = context();
    let scene = vkhair::scene::load_scene(Some(&hair), head.as_deref()).unwrap();
    let frame = render_offscreen(&ctx, &scene, &settings(Technique::Brute)).unwrap();
    let bg = frame.image.get_pixel(0, 0).0;
    assert!(frame.image.pixels().filter(|p| p.0 != bg).count() > 2000);
    assert_validation_clean(&ctx);
}

#[test]
fn each_shading_model_matches_golden() {
    use vkhair::render::ShadingModel;
    let ctx = context();
    let scene = small_scene(HairStyle::Straight, 2000, 16);
    for model in ShadingModel::ALL {
        let mut s = settings(Technique::Tess);
        s.guides = GuideSource::Auto(Some(120));
        s.strands.count = Some(3000);
        s.shading = model;
        s.hair_light_gain = model.default_light_gain();
        let frame = render_offscreen(&ctx, &scene, &s).unwrap();
        check_golden(&format!("shading_{model}"), &frame.image, &GOLDEN_TOLERANCE);
    }
    assert_validation_clean(&ctx);
}

#[test]
fn hair_color_overrides_the_groom_colors() {
    let ctx = context();
    let scene = small_scene(HairStyle::Straight, 800, 8);
    let mut s = settings(Technique::Brute);
    s.width = 96;
    s.height = 96;
    let base = render_offscreen(&ctx, &scene, &s).unwrap();
    s.hair_color = Some(glam::Vec3::new(0.0, 0.6, 0.0));
    let green = render_offscreen(&ctx, &scene, &s).unwrap();
    // Pixels that changed are hair pixels, and they turned green.
    let changed: Vec<_> = base
        .image
        .pixels()
        .zip(green.image.pixels())
        .filter(|(a, b)| a != b)
        .map(|(_, b)| b.0)
        .collect();
    assert!(changed.len() > 200, "only {} pixels changed", changed.len());
    let greener = changed
        .iter()
        .filter(|p| p[1] > p[0] && p[1] > p[2])
        .count();
    assert!(
        greener * 10 > changed.len() * 9,
        "{greener} of {} changed pixels are green",
        changed.len()
    );
    assert_validation_clean(&ctx);
}
