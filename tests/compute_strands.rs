//! The compute-generated techniques (`lines`, `ribbons`) and the geometry-shader-free
//! tessellation (`tess-lines`): generated positions against the CPU reference, pipeline
//! statistics, goldens, and how close each picture is to the tess technique's.

mod common;

use common::*;
use vkhair::gpu::PipelineStatistics;
use vkhair::hair::follow::GuideSet;
use vkhair::hair::follow_groom::groom_strand_point;
use vkhair::hair::generate::HairStyle;
use vkhair::render::compute_strands::strands::GeneratedStrands;
use vkhair::render::tess::layout::{tess_tables, PatchOutput, TessTables};
use vkhair::render::{
    render_offscreen, Interpolation, RenderSettings, ShadowMode, StrandSettings, Technique,
};
use vkhair::scene::{GuideSource, Scene};

fn scene_and_guides() -> (Scene, GuideSet) {
    let scene = small_scene(HairStyle::Wavy, 2000, 16);
    let guides = scene.guides(80).expect("prep");
    (scene, guides)
}

fn params(strands: u32, segments: u32) -> StrandSettings {
    StrandSettings {
        count: Some(strands),
        segments,
        ..StrandSettings::default()
    }
}

fn scene_size(scene: &Scene) -> f32 {
    let (lo, hi) = scene.bounds();
    (hi - lo).length()
}

#[test]
fn compute_generation_matches_the_cpu_reference() {
    let ctx = context();
    let (scene, guides) = scene_and_guides();
    // More strands than the input (densified) and a count that is not a multiple of the
    // workgroup: every strand and vertex must still be written once.
    for strands in [2000u32, 3001] {
        let p = params(strands, 30);
        let generated = GeneratedStrands::new(&ctx, &guides, &p, true, None).unwrap();
        let spp = p.segments_per_guide_segment(guides.points_per_guide);
        let per_strand = spp * (guides.points_per_guide as u32 - 1) + 1;
        assert_eq!(generated.strand_count, strands);
        assert_eq!(generated.vertices_per_strand, per_strand);
        ctx.submit_and_wait(|cmd| {
            generated.record(cmd);
            Ok(())
        })
        .unwrap();
        let vertices = generated.read_vertices().unwrap();
        let follow = guides.follow.resized(&guides, strands as usize).unwrap();
        let size = scene_size(&scene);
        let mut worst = 0.0f32;
        for (i, v) in vertices.iter().enumerate() {
            let (strand, k) = (i / per_strand as usize, i % per_strand as usize);
            let s = k as f32 / (per_strand - 1) as f32;
            let expected = groom_strand_point(&guides, &follow, strand, s);
            assert!(
                v.is_finite() && v.w > 0.0,
                "strand {strand} vertex {k}: {v}"
            );
            worst = worst.max(v.truncate().distance(expected) / size);
        }
        eprintln!("{strands} strands: worst GPU-CPU distance {worst:.2e} of the scene size");
        assert!(
            worst <= 1e-5,
            "generated positions differ from the CPU reference by {worst:.2e} of the scene size"
        );
    }
    assert_validation_clean(&ctx);
}

#[test]
fn compute_generation_refuses_the_thesis_interpolations() {
    let ctx = context();
    let (_, guides) = scene_and_guides();
    let p = StrandSettings {
        interpolation: Interpolation::Single,
        ..params(1000, 30)
    };
    let err = GeneratedStrands::new(&ctx, &guides, &p, false, None)
        .err()
        .expect("single-strand is drawn by tess only")
        .to_string();
    assert!(err.contains("--technique tess"), "{err}");
}

/// The thesis's shadows (PCF), so per-vertex shading and the light's pass are exercised.
fn settings(technique: Technique) -> RenderSettings {
    let mut s = RenderSettings {
        width: 256,
        height: 256,
        time: 1.5,
        technique,
        guides: GuideSource::Auto(Some(120)),
        strands: params(3000, 30),
        ..RenderSettings::default()
    };
    s.shadows.mode = ShadowMode::Pcf;
    s
}

/// Pipeline statistics of one frame of `technique` without the head and shadows, so every
/// counted primitive is hair.
fn hair_statistics(technique: Technique) -> Option<PipelineStatistics> {
    let ctx = statistics_context()?;
    let (mut scene, _) = scene_and_guides();
    scene.head = None;
    let mut s = settings(technique);
    s.shadows.mode = ShadowMode::None;
    let frame = render_offscreen(&ctx, &scene, &s).unwrap();
    assert_validation_clean(&ctx);
    frame.statistics
}

#[test]
fn generated_draws_take_every_segment_without_tessellation_or_geometry_shaders() {
    let (_, guides) = scene_and_guides();
    let spp = params(3000, 30).segments_per_guide_segment(guides.points_per_guide) as u64;
    let segments = spp * (guides.points_per_guide as u64 - 1);
    for (technique, primitives_per_segment) in [(Technique::Lines, 1), (Technique::Ribbons, 2)] {
        let Some(stats) = hair_statistics(technique) else {
            return;
        };
        assert_eq!(stats.tess_control_patches, 0, "{technique}");
        assert_eq!(stats.geometry_invocations, 0, "{technique}");
        // Line strips: a primitive per segment; ribbons: two triangles per segment.
        assert_eq!(
            stats.input_primitives,
            3000 * segments * primitives_per_segment,
            "{technique}"
        );
    }
}

#[test]
fn tess_lines_tessellates_like_tess_without_the_geometry_shader() {
    let (Some(lines), Some(ribbons)) = (
        hair_statistics(Technique::TessLines),
        hair_statistics(Technique::Tess),
    ) else {
        return;
    };
    // The same 3000 strands of 30 segments: tess-lines in one patch a strand (31 evaluations),
    // tess in patches short enough for the ribbons' geometry shader (PatchOutput::Ribbons).
    // As `settings` picks them.
    let guides = scene_and_guides().0.guides(120).expect("prep");
    let strands = 3000;
    let tables = |output| tess_tables(&guides, &params(strands, 30), output, u64::MAX).unwrap();
    let (lines_tables, ribbon_tables) = (tables(PatchOutput::Lines), tables(PatchOutput::Ribbons));
    assert_eq!(lines_tables.shape.patches(), 1);
    assert!(ribbon_tables.shape.patches() > 1);
    let patches = |t: &TessTables| {
        t.each()
            .iter()
            .map(|(_, t)| t.patches.len() as u64)
            .sum::<u64>()
    };
    assert_eq!(lines.tess_control_patches, patches(&lines_tables));
    assert_eq!(ribbons.tess_control_patches, patches(&ribbon_tables));
    assert_eq!(lines.tess_evaluation_invocations, strands as u64 * 31);
    let evaluations = ribbon_tables.groom.tes_vertices_total(&ribbon_tables.shape);
    assert_eq!(ribbons.tess_evaluation_invocations, evaluations);
    assert_eq!(ribbons.geometry_invocations, strands as u64 * 30);
    assert_eq!(lines.geometry_invocations, 0);
}

/// Mean absolute difference (0..255) over pixels where either image differs from the
/// background, and the share of those pixels covered by both.
fn hair_difference(a: &image::RgbaImage, b: &image::RgbaImage) -> (f64, f64) {
    let bg = a.get_pixel(0, 0).0;
    let (mut sum, mut n, mut both) = (0.0f64, 0u64, 0u64);
    for (p, q) in a.pixels().zip(b.pixels()) {
        let (hair_a, hair_b) = (p.0 != bg, q.0 != bg);
        if !(hair_a || hair_b) {
            continue;
        }
        n += 1;
        both += (hair_a && hair_b) as u64;
        sum += (0..3)
            .map(|c| (p.0[c] as f64 - q.0[c] as f64).abs())
            .sum::<f64>()
            / 3.0;
    }
    (sum / n.max(1) as f64, both as f64 / n.max(1) as f64)
}

#[test]
fn each_new_path_matches_its_golden_and_stays_close_to_tess() {
    let ctx = context();
    let (scene, _) = scene_and_guides();
    let tess = render_offscreen(&ctx, &scene, &settings(Technique::Tess)).unwrap();
    // Ribbons from the vertex shader are the geometry shader's ribbons, but with the curve's
    // own tangent at each vertex (8-bit) rather than one chord per segment: the highlights
    // move slightly (measured mean 2.0 levels). Lines are one pixel
    // wide, as are the tess ribbons of these thin fibers.
    for (technique, max_mean, min_overlap) in [
        (Technique::Ribbons, 3.0, 0.99),
        (Technique::Lines, 4.0, 0.99),
        (Technique::TessLines, 4.0, 0.99),
    ] {
        // Shaded per fragment as tess is: this compares geometry (per-vertex shading has its
        // own test below); the golden is of the default, per-vertex picture.
        let mut s = settings(technique);
        s.shading_rate = vkhair::render::ShadingRate::Fragment;
        let per_fragment = render_offscreen(&ctx, &scene, &s).unwrap();
        let (mean, overlap) = hair_difference(&per_fragment.image, &tess.image);
        eprintln!("{technique} against tess: mean {mean:.2}, overlap {overlap:.3}");
        assert!(
            mean <= max_mean && overlap >= min_overlap,
            "{technique} drifted from the tess picture: mean {mean:.2}, overlap {overlap:.3}"
        );
        let frame = render_offscreen(&ctx, &scene, &settings(technique)).unwrap();
        check_golden(
            &format!("{technique}_wavy_groom"),
            &frame.image,
            &GOLDEN_TOLERANCE,
        );
    }
    assert_validation_clean(&ctx);
}

#[test]
fn the_lights_pass_draws_the_generated_strands_at_its_own_detail() {
    let ctx = context();
    let (scene, _) = scene_and_guides();
    for mode in [ShadowMode::Pcf, ShadowMode::Dom] {
        let mut full = settings(Technique::Ribbons);
        full.shadows.mode = mode;
        full.shadows.segments = 30;
        let mut sparse = full.clone();
        sparse.shadows.strands = Some(750);
        sparse.shadows.segments = 10;
        let a = render_offscreen(&ctx, &scene, &full).unwrap();
        let b = render_offscreen(&ctx, &scene, &sparse).unwrap();
        // A quarter of the strands, widened four times, a third of the segments: the same
        // shadowing to within a few levels, but not the same image (the setting is honoured).
        let (mean, _) = hair_difference(&a.image, &b.image);
        eprintln!("{mode}: light's pass at 1/4 strands, 1/3 segments: mean {mean:.2}");
        assert!(
            mean > 0.0 && mean <= 6.0,
            "{mode}: mean difference {mean:.2}"
        );
    }
    assert_validation_clean(&ctx);
}

#[test]
fn per_vertex_shading_gives_the_per_fragment_picture() {
    use vkhair::render::ShadingModel;
    let ctx = context();
    let (scene, _) = scene_and_guides();
    for model in [ShadingModel::KajiyaKay, ShadingModel::Marschner] {
        for technique in [Technique::Lines, Technique::Ribbons] {
            let mut s = settings(technique);
            s.shading = model;
            s.hair_light_gain = model.default_light_gain();
            let per_vertex = render_offscreen(&ctx, &scene, &s).unwrap();
            s.shading_rate = vkhair::render::ShadingRate::Fragment;
            let per_fragment = render_offscreen(&ctx, &scene, &s).unwrap();
            let (mean, overlap) = hair_difference(&per_vertex.image, &per_fragment.image);
            eprintln!("{technique} {model}: per vertex against per fragment: mean {mean:.2}, overlap {overlap:.3}");
            // Same coverage exactly; colors within a few levels (highlights interpolated
            // along segments a few pixels long).
            assert!(
                overlap >= 0.999 && mean <= 3.0,
                "{technique} {model}: mean {mean:.2}, overlap {overlap:.3}"
            );
        }
    }
    assert_validation_clean(&ctx);
}

/// The raster technique's rule (`glsl/raster/rasterize.comp`) on the CPU: which pixels of a
/// `width` x `height` frame the segments of `vertices` (strands of `per_strand` points) cover.
fn cpu_raster_mask(
    vertices: &[glam::Vec4],
    per_strand: usize,
    view_proj: glam::Mat4,
    width: u32,
    height: u32,
) -> Vec<bool> {
    use glam::{Vec2, Vec3, Vec4};
    let size = Vec2::new(width as f32, height as f32);
    let mut mask = vec![false; (width * height) as usize];
    let clip_to = |a: Vec4, b: Vec4, da: f32, db: f32| a.lerp(b, da / (da - db));
    for strand in vertices.chunks(per_strand) {
        for seg in strand.windows(2) {
            let (mut a, mut b) = (
                view_proj * seg[0].truncate().extend(1.0),
                view_proj * seg[1].truncate().extend(1.0),
            );
            let mut outside = false;
            for plane in [|c: Vec4| c.z, |c: Vec4| c.w - c.z] {
                let (da, db) = (plane(a), plane(b));
                outside |= da < 0.0 && db < 0.0;
                if da < 0.0 {
                    a = clip_to(a, b, da, db);
                } else if db < 0.0 {
                    b = clip_to(b, a, db, da);
                }
            }
            if outside {
                continue;
            }
            let window = |c: Vec4| {
                let xy = (Vec2::new(c.x, c.y) / c.w * 0.5 + 0.5) * size;
                Vec3::new(xy.x, xy.y, c.z / c.w)
            };
            let (wa, wb) = (window(a), window(b));
            let d = wb - wa;
            let major = if d.x.abs() >= d.y.abs() { 0 } else { 1 };
            let (from, to) = (wa[major], wb[major]);
            let len = to - from;
            if len.abs() < 1e-6 {
                continue;
            }
            let lo = ((from.min(to) - 0.5).ceil() as i32).max(0);
            let hi = ((from.max(to) - 0.5).ceil() as i32).min(size[major] as i32);
            for c in lo..hi {
                let t = (c as f32 + 0.5 - from) / len;
                let p = wa.truncate() * (1.0 - t) + wb.truncate() * t;
                let minor = p[1 - major].floor() as i32;
                if minor < 0 || minor >= size[1 - major] as i32 {
                    continue;
                }
                let (x, y) = if major == 0 { (c, minor) } else { (minor, c) };
                mask[(y as u32 * width + x as u32) as usize] = true;
            }
        }
    }
    mask
}

/// The raster technique (compute-rasterized lines): its pixels are those the same line rule
/// covers on the CPU from the CPU-checked generated strands; its picture is the lines
/// technique's within a few levels and matches its golden; the main pass draws two triangles
/// over a rectangle that holds the covered pixels, and no line.
#[test]
fn raster_covers_the_cpu_reference_pixels_and_draws_the_lines_picture() {
    use vkhair::render::ShadingModel;
    let ctx = context();
    let (mut scene, _) = scene_and_guides();
    let full_scene = scene.clone();
    scene.head = None;
    let mut s = settings(Technique::Raster);
    s.shadows.mode = ShadowMode::None;
    s.shading = ShadingModel::Flat;
    let frame = render_offscreen(&ctx, &scene, &s).unwrap();
    // The guides the render made (its settings' count, not scene_and_guides' 80).
    let guides = scene.guides_from(&s.guides).unwrap();
    let generated = GeneratedStrands::new(&ctx, &guides, &s.strands, true, None).unwrap();
    ctx.submit_and_wait(|cmd| {
        generated.record(cmd);
        Ok(())
    })
    .unwrap();
    let vertices = generated.read_vertices().unwrap();
    let per_strand = generated.vertices_per_strand as usize;
    let view_proj = frame.state.uniforms().view_proj;
    let expected = cpu_raster_mask(&vertices, per_strand, view_proj, s.width, s.height);
    let bg = frame.image.get_pixel(0, 0).0;
    let drawn: Vec<bool> = frame.image.pixels().map(|p| p.0 != bg).collect();
    let covered = expected.iter().filter(|&&e| e).count();
    let differing = drawn.iter().zip(&expected).filter(|(a, b)| a != b).count();
    eprintln!("raster: {covered} pixels covered on the CPU, {differing} differ on the GPU");
    // Measured: none differ. Only a pixel whose centre the GPU's and the CPU's rounding put
    // on either side of a line may (1 in 1,000 allowed for another driver's arithmetic).
    assert!(covered > 2000, "only {covered} hair pixels");
    assert!(
        differing * 1000 <= covered,
        "{differing} of {covered} pixels differ from the CPU rasterization"
    );

    // The thesis setup (head, PCF shadows) against the lines technique.
    let raster = render_offscreen(&ctx, &full_scene, &settings(Technique::Raster)).unwrap();
    let lines = render_offscreen(&ctx, &full_scene, &settings(Technique::Lines)).unwrap();
    let (mean, overlap) = hair_difference(&raster.image, &lines.image);
    eprintln!("raster against lines: mean {mean:.2}, overlap {overlap:.3}");
    // Raster shades once per pixel, at the point of the segment under it: nearer to lines
    // shaded per fragment than to lines shaded per vertex (a point taken at a segment's end
    // instead would be as near to the per-vertex picture).
    let per_fragment = RenderSettings {
        shading_rate: vkhair::render::ShadingRate::Fragment,
        ..settings(Technique::Lines)
    };
    let lines_fragment = render_offscreen(&ctx, &full_scene, &per_fragment).unwrap();
    let (mean_fragment, _) = hair_difference(&raster.image, &lines_fragment.image);
    eprintln!("raster against lines shaded per fragment: mean {mean_fragment:.2}");
    // Measured 4.67 against 4.98; shading at the segment's first vertex instead: 6.58
    // against 6.38.
    assert!(
        mean_fragment < mean && mean_fragment <= 5.5,
        "raster's per-pixel shading is not nearer to per-fragment lines ({mean_fragment:.2}) \
         than to per-vertex lines ({mean:.2})"
    );
    // Measured mean 4.98, overlap 0.969: the same hair, but lavapipe's line rule is not this
    // one (about 3 % of the hair pixels are covered by one only) and the lines blend in draw
    // order where raster keeps the nearest strand, so single pixels show another strand.
    // A flipped, shifted or depth-inverted picture is far outside this.
    assert!(
        mean <= 6.0 && overlap >= 0.95,
        "raster drifted from the lines picture: mean {mean:.2}, overlap {overlap:.3}"
    );
    check_golden("raster_wavy_groom", &raster.image, &GOLDEN_TOLERANCE);

    if let Some(stats) = hair_statistics(Technique::Raster) {
        assert_eq!(
            stats.input_primitives, 2,
            "two triangles over the covered rectangle"
        );
        assert_eq!(stats.tess_control_patches + stats.geometry_invocations, 0);
    }
    assert_validation_clean(&ctx);
}

#[test]
fn raster_refuses_order_independent_transparency() {
    let ctx = context();
    let (scene, _) = scene_and_guides();
    let mut s = settings(Technique::Raster);
    s.transparency = vkhair::render::Transparency::Wboit;
    let err = render_offscreen(&ctx, &scene, &s)
        .err()
        .expect("raster keeps one strand per pixel")
        .to_string();
    assert!(err.contains("opaque"), "{err}");
}
