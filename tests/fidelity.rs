//! The tessellated technique against the brute-force render of its input, on the built-in
//! grooms and the real TressFX grooms: silhouettes, coverage and hair mass from several views
//! (`render::fidelity`). Also the up-axis detection on turned files.

mod common;

use common::*;
use glam::Vec3;
use vkhair::hair::generate::{GroomParams, HairStyle};
use vkhair::hair::import::{read_groom_with, ImportOptions};
use vkhair::hair::Groom;
use vkhair::metrics::fidelity::{measure_fidelity, FidelityReport, View, VIEWS};
use vkhair::render::{RenderSettings, Technique};
use vkhair::scene::{GuideSource, Scene};

/// Front, side and back: the views the targets are stated for.
fn views() -> Vec<View> {
    VIEWS.iter().filter(|v| v.name != "top").copied().collect()
}

fn settings() -> RenderSettings {
    RenderSettings {
        width: 320,
        height: 180,
        technique: Technique::Tess,
        ..RenderSettings::default()
    }
}

fn measure(ctx: &vkhair::gpu::Context, groom: Groom, s: &RenderSettings) -> FidelityReport {
    let scene = Scene::new(None, groom);
    let guides = scene.guides_from(&s.guides).unwrap();
    measure_fidelity(ctx, &scene, Some(&guides), s, &views())
        .unwrap()
        .0
}

fn assert_faithful(what: &str, report: &FidelityReport) {
    eprintln!("{what}:\n{report}");
    let w = report.worst();
    assert!(w.block_iou >= 0.95, "{what}: block IoU {}", w.block_iou);
    assert!(
        (0.9..=1.15).contains(&w.coverage_ratio),
        "{what}: coverage ratio {}",
        w.coverage_ratio
    );
}

fn builtin(style: HairStyle) -> Groom {
    let params = GroomParams {
        style,
        ..GroomParams::default()
    };
    vkhair::scene::default_scene_data(&params).1
}

#[test]
fn built_in_grooms_are_faithful_at_defaults_and_the_thesis_setup() {
    let ctx = context();
    for style in [HairStyle::Straight, HairStyle::Wavy, HairStyle::Curly] {
        let groom = builtin(style);
        assert_faithful(
            &format!("{style} defaults"),
            &measure(&ctx, groom.clone(), &settings()),
        );
        let mut thesis = settings();
        thesis.guides = GuideSource::Auto(Some(418));
        thesis.strands.count = Some(12_500);
        thesis.strands.segments = 30;
        assert_faithful(&format!("{style} thesis"), &measure(&ctx, groom, &thesis));
    }
    assert_validation_clean(&ctx);
}

#[test]
fn real_grooms_are_faithful_at_defaults() {
    let ctx = context();
    for name in [
        "ponytail_tressfx.hair",
        "testhair1_tressfx.hair",
        "bear_tressfx.hair",
        "ratboy_mohawk_tressfx.hair",
    ] {
        let Some(path) = tressfx(name) else {
            return;
        };
        let groom = read_groom_with(&path, &ImportOptions::automatic())
            .unwrap()
            .0;
        assert_faithful(name, &measure(&ctx, groom, &settings()));
    }
    assert_validation_clean(&ctx);
}

#[test]
fn the_compute_generated_and_line_techniques_are_faithful_on_real_grooms() {
    let ctx = context();
    for name in ["ponytail_tressfx.hair", "bear_tressfx.hair"] {
        let Some(path) = tressfx(name) else {
            return;
        };
        let groom = read_groom_with(&path, &ImportOptions::automatic())
            .unwrap()
            .0;
        for technique in [
            Technique::TessLines,
            Technique::Lines,
            Technique::Ribbons,
            Technique::Raster,
        ] {
            let s = RenderSettings {
                technique,
                ..settings()
            };
            let report = measure(&ctx, groom.clone(), &s);
            assert_faithful(&format!("{name} {technique}"), &report);
        }
    }
    assert_validation_clean(&ctx);
}

#[test]
fn the_ponytail_keeps_its_tail() {
    // The tail hangs below the head: the lowest fifth of the input's hair pixels in the side
    // view must be there in the technique's render too.
    let Some(path) = tressfx("ponytail_tressfx.hair") else {
        return;
    };
    let ctx = context();
    let groom = read_groom_with(&path, &ImportOptions::automatic())
        .unwrap()
        .0;
    let scene = Scene::new(None, groom);
    let s = settings();
    let guides = scene.guides_from(&s.guides).unwrap();
    let side = [VIEWS[1]];
    let (_, images) = measure_fidelity(&ctx, &scene, Some(&guides), &s, &side).unwrap();
    let (input, tess) = &images[0];
    let opacity = |img: &image::RgbaImage| vkhair::metrics::fidelity::opacity(img);
    let (a, b) = (opacity(input), opacity(tess));
    let rows: Vec<u32> = (0..s.height)
        .filter(|&y| (0..s.width).any(|x| a[(y * s.width + x) as usize] > 0.25))
        .collect();
    let (top, bottom) = (rows[0], *rows.last().unwrap());
    let tail_start = bottom - (bottom - top) / 5;
    let count = |o: &[f32]| {
        (tail_start * s.width..(bottom + 1) * s.width)
            .filter(|&i| o[i as usize] > 0.25)
            .count()
    };
    let (ca, cb) = (count(&a), count(&b));
    assert!(
        cb as f32 >= 0.9 * ca as f32,
        "tail: {cb} hair pixels against the input's {ca}"
    );
    assert_validation_clean(&ctx);
}

/// `groom` written as a z-up file: `(x, y, z) -> (x, -z, y)`, the inverse of the import's turn.
fn as_z_up(groom: &Groom) -> Groom {
    let mut g = groom.clone();
    for p in &mut g.points {
        *p = Vec3::new(p.x, -p.z, p.y);
    }
    g
}

#[test]
fn z_up_files_come_out_upright_without_a_flag() {
    let dir = manifest_dir().join("target/fidelity-tests");
    std::fs::create_dir_all(&dir).unwrap();
    let mut grooms = vec![("built-in".to_string(), builtin(HairStyle::Wavy))];
    if let Some(path) = tressfx("ponytail_tressfx.hair") {
        grooms.push((
            "ponytail".into(),
            read_groom_with(&path, &ImportOptions::default()).unwrap().0,
        ));
    }
    for (name, groom) in grooms {
        for (file_groom, turned) in [(groom.clone(), false), (as_z_up(&groom), true)] {
            let path = dir.join(format!("{name}-{turned}.hair"));
            vkhair::hair::write_hair_file(&path, &file_groom, "test").unwrap();
            let read = read_groom_with(&path, &ImportOptions::automatic())
                .unwrap()
                .0;
            let worst = read
                .points
                .iter()
                .zip(&groom.points)
                .map(|(a, b)| a.distance(*b))
                .fold(0.0f32, f32::max);
            assert!(
                worst < 1e-4,
                "{name} (z-up: {turned}) is not upright: {worst}"
            );
        }
    }
}

#[test]
fn grooms_too_small_for_a_growth_mesh_still_render_faithfully() {
    let ctx = context();
    // Two strands, and a row of strands with collinear roots: no growth mesh is possible.
    for (name, count) in [("two strands", 2usize), ("a row", 24)] {
        let mut groom = Groom::new();
        for i in 0..count {
            let x = i as f32 * 0.3;
            for k in 0..10 {
                let t = k as f32 * 0.5;
                groom
                    .points
                    .push(Vec3::new(x + 0.2 * t.sin(), -t, 0.3 * (t + x).cos()));
                groom.thickness.push(0.01);
                groom.transparency.push(0.0);
                groom.colors.push(Vec3::ONE);
            }
            groom.end_strand();
        }
        let report = measure(&ctx, groom, &settings());
        eprintln!("{name}:\n{report}");
        // A few pixel-wide lines fill an 8x8 block about a quarter: blocks are a coin toss
        // here, so pixels and coverage are what must match.
        let w = report.worst();
        assert!(w.pixel_iou >= 0.7, "{name}: pixel IoU {}", w.pixel_iou);
        assert!(
            (0.9..=1.15).contains(&w.coverage_ratio),
            "{name}: {}",
            w.coverage_ratio
        );
    }
    assert_validation_clean(&ctx);
}
