//! Tessellated hair against its CPU reference: captured evaluation-shader output, pipeline
//! statistics, roots on the growth mesh, and golden images of the guide and tess techniques.

mod common;

use vkhair::gpu::Context;
use vkhair::scene::GuideSource;

use common::*;
use glam::Vec3;
use vkhair::hair::follow::{multi_strand_point, single_strand_point, GuideSet, FAN_SIZE};
use vkhair::hair::follow_groom::groom_strand_point;
use vkhair::hair::generate::HairStyle;
use vkhair::render::probes::tess_capture::{capture_tess_vertices, CapturedVertex};
use vkhair::render::strands::FollowKind;
use vkhair::render::tess::budget::max_tes_vertices;
use vkhair::render::tess::layout::RIBBON_VERTICES_PER_PATCH;
use vkhair::render::tess::layout::{tess_tables, PatchOutput, TessTables};
use vkhair::render::{
    render_offscreen, Interpolation, RenderSettings, ShadowMode, ShadowSettings, StrandSettings,
    Technique,
};
use vkhair::scene::Scene;

fn scene_and_guides() -> (Scene, GuideSet) {
    let scene = small_scene(HairStyle::Wavy, 2000, 16);
    let guides = scene.guides(80).expect("prep");
    (scene, guides)
}

fn params(interpolation: Interpolation, strands: u32, segments: u32) -> StrandSettings {
    StrandSettings {
        count: Some(strands),
        segments,
        interpolation,
        ..StrandSettings::default()
    }
}

/// Scene size: the bounding-box diagonal.
fn scene_size(scene: &Scene) -> f32 {
    let (lo, hi) = scene.bounds();
    (hi - lo).length()
}

fn reference(
    guides: &GuideSet,
    tables: &TessTables,
    fans: &[[u32; FAN_SIZE + 1]],
    p: &StrandSettings,
    v: &CapturedVertex,
) -> Vec3 {
    match v.kind {
        FollowKind::Multi => multi_strand_point(guides, v.owner as usize, v.line, v.s),
        FollowKind::Single => single_strand_point(
            guides,
            &p.follow,
            &fans[v.owner as usize],
            v.owner as usize,
            v.line,
            v.s,
        ),
        FollowKind::Groom => {
            assert_eq!(tables.follow.owner(v.line as usize), v.owner as usize);
            groom_strand_point(guides, &tables.follow, v.line as usize, v.s)
        }
    }
}

/// Patches and isolines over every table.
fn totals(tables: &TessTables) -> (u64, u64) {
    tables.each().iter().fold((0, 0), |(p, l), (_, t)| {
        (p + t.patches.len() as u64, l + t.lines())
    })
}

fn check_against_reference(interpolation: Interpolation) {
    let ctx = context();
    for output in [PatchOutput::Lines, PatchOutput::Ribbons] {
        check_output_against_reference(&ctx, interpolation, output);
    }
    assert_validation_clean(&ctx);
}

fn check_output_against_reference(
    ctx: &Context,
    interpolation: Interpolation,
    output: PatchOutput,
) {
    let (scene, guides) = scene_and_guides();
    // 3000 strands x 31 vertices = 93k evaluation vertices (lines: one patch per strand; more
    // for ribbons): more than one draw on lavapipe, so the split and the global patch id are
    // exercised.
    let p = params(interpolation, 3000, 30);
    let captured = capture_tess_vertices(ctx, &guides, &p, output).unwrap();
    let tables = tess_tables(&guides, &p, output, max_tes_vertices(ctx)).unwrap();
    let shape = tables.shape;
    assert_eq!(shape.strand_segments(), 30);
    let expected: u64 = tables
        .each()
        .iter()
        .map(|(_, t)| t.tes_vertices_total(&shape))
        .sum();
    assert_eq!(
        captured.len() as u64,
        expected,
        "every strand, patch and vertex once"
    );
    match output {
        PatchOutput::Lines => assert_eq!((captured.len(), shape.patches()), (3000 * 31, 1)),
        PatchOutput::Ribbons => {
            // Several patches a strand, each within the ribbon budget at the mean line count.
            let (patches, lines) = totals(&tables);
            let mean_lines = lines as f64 / patches as f64;
            let ribbon_vertices = 4.0 * shape.segments as f64 * mean_lines;
            assert!(
                shape.patches() > 1 && ribbon_vertices <= RIBBON_VERTICES_PER_PATCH as f64,
                "{shape:?} {mean_lines} {ribbon_vertices}"
            );
        }
    }
    if max_tes_vertices(ctx) < u64::MAX {
        let draws: usize = tables.each().iter().map(|(_, t)| t.draws.len()).sum();
        assert!(draws > 1, "the test must cover split draws");
    }
    let size = scene_size(&scene);
    let fans = guides.fans();
    let mut worst = 0.0f32;
    for v in &captured {
        let along =
            v.vertex as f32 * shape.span_at(v.segment) as f32 / shape.segments_at(v.segment) as f32;
        let expected_s = (v.segment as f32 + along) / (guides.points_per_guide - 1) as f32;
        // The tessellator steps along the patch in fixed point with 16 fraction bits (the D3D11
        // tessellator that Mesa implements): vertex k is off by up to k half-units, 2^-17 of
        // the patch each (measured here: 6.5 * 2^-16 of the curve at most, at 30 segments).
        let tolerance = (v.vertex as f32 * 2f32.powi(-17) * shape.span_at(v.segment) as f32
            / shape.curve as f32)
            .max(1e-6);
        assert!((v.s - expected_s).abs() <= tolerance, "{v:?}");
        let err = v
            .position
            .distance(reference(&guides, &tables, &fans, &p, v))
            / size;
        worst = worst.max(err);
        assert!(v.position.is_finite() && v.thickness.is_finite() && v.thickness >= 0.0);
        assert!((1.0 - p.follow.length_jitter..=1.0).contains(&v.keep));
    }
    eprintln!("{interpolation}, {output:?}: worst GPU-CPU distance {worst:.2e} of the scene size");
    assert!(
        worst <= 1e-4,
        "GPU positions differ from the CPU reference by {worst:.2e} of the scene size"
    );
}

#[test]
fn groom_strands_match_cpu_reference() {
    check_against_reference(Interpolation::Groom);
}

#[test]
fn single_strand_generation_matches_cpu_reference() {
    check_against_reference(Interpolation::Single);
}

#[test]
fn multi_strand_generation_matches_cpu_reference() {
    check_against_reference(Interpolation::Multi);
}

#[test]
fn mixed_generation_matches_cpu_reference_and_splits_strands() {
    check_against_reference(Interpolation::Mix);
    let (_, guides) = scene_and_guides();
    let p = StrandSettings {
        mix_fraction: 0.25,
        ..params(Interpolation::Mix, 4000, 30)
    };
    let t = tess_tables(&guides, &p, PatchOutput::Lines, u64::MAX).unwrap();
    assert_eq!((t.single.strands, t.multi.strands), (3000, 1000));
}

#[test]
fn strands_do_not_break_at_patch_boundaries() {
    let ctx = context();
    let (scene, guides) = scene_and_guides();
    // More than 64 segments: two patches per strand, of 8 and 7 guide segments.
    let p = params(Interpolation::Mix, 1500, 100);
    let captured = capture_tess_vertices(&ctx, &guides, &p, PatchOutput::Lines).unwrap();
    let shape = tess_tables(&guides, &p, PatchOutput::Lines, u64::MAX)
        .unwrap()
        .shape;
    assert_eq!((shape.patches(), shape.guide_segments), (2, 8));
    let key = |v: &CapturedVertex| (v.kind, v.owner, v.line, v.segment, v.vertex);
    let index: std::collections::HashMap<_, _> =
        captured.iter().map(|v| (key(v), v.position)).collect();
    let mut joints = 0;
    for v in captured.iter().filter(|v| {
        v.vertex == shape.segments_at(v.segment)
            && v.segment + shape.span_at(v.segment) < shape.curve
    }) {
        let next = index[&(
            v.kind,
            v.owner,
            v.line,
            v.segment + shape.span_at(v.segment),
            0,
        )];
        assert!(
            v.position.distance(next) <= 1e-5 * scene_size(&scene),
            "strand breaks at a patch boundary: {v:?} vs {next}"
        );
        joints += 1;
    }
    assert!(joints > 1000);
    assert_validation_clean(&ctx);
}

/// Distance from `p` to triangle `abc`.
fn point_triangle_distance(p: Vec3, a: Vec3, b: Vec3, c: Vec3) -> f32 {
    let n = (b - a).cross(c - a).normalize();
    let q = p - n * (p - a).dot(n);
    let inside = [(a, b), (b, c), (c, a)]
        .iter()
        .all(|&(u, v)| (v - u).cross(q - u).dot(n) >= -1e-7);
    if inside {
        return (p - q).length();
    }
    let seg = |u: Vec3, v: Vec3| {
        let t = ((p - u).dot(v - u) / (v - u).length_squared()).clamp(0.0, 1.0);
        p.distance(u + (v - u) * t)
    };
    seg(a, b).min(seg(b, c)).min(seg(c, a))
}

#[test]
fn generated_roots_lie_on_the_growth_mesh() {
    let ctx = context();
    let (scene, guides) = scene_and_guides();
    let p = params(Interpolation::Mix, 1200, 15);
    let captured = capture_tess_vertices(&ctx, &guides, &p, PatchOutput::Ribbons).unwrap();
    let tris: Vec<[Vec3; 3]> = guides
        .triangles
        .iter()
        .map(|t| t.map(|g| guides.root(g as usize)))
        .collect();
    let size = scene_size(&scene);
    let mut roots = 0;
    for v in captured.iter().filter(|v| v.s == 0.0) {
        let d = tris
            .iter()
            .map(|t| point_triangle_distance(v.position, t[0], t[1], t[2]))
            .fold(f32::MAX, f32::min);
        assert!(
            d <= 1e-3 * size,
            "root {v:?} is {d} away from the growth mesh (limit {})",
            1e-3 * size
        );
        roots += 1;
    }
    assert_eq!(roots, 1200);
    assert_validation_clean(&ctx);
}

#[test]
fn pipeline_statistics_match_the_patch_layout() {
    let Some(ctx) = statistics_context() else {
        return;
    };
    let (scene, guides) = scene_and_guides();
    for interpolation in Interpolation::ALL {
        let settings = RenderSettings {
            width: 128,
            height: 128,
            technique: Technique::Tess,
            guides: GuideSource::Auto(Some(80)),
            strands: params(interpolation, 2000, 30),
            shadows: ShadowSettings {
                mode: ShadowMode::None,
                ..ShadowSettings::default()
            },
            ..RenderSettings::default()
        };
        let frame = render_offscreen(&ctx, &scene, &settings).unwrap();
        let stats = frame.statistics.unwrap();
        // The main pass's shaded ribbons.
        let tables = tess_tables(
            &guides,
            &settings.strands,
            PatchOutput::Ribbons,
            max_tes_vertices(&ctx),
        )
        .unwrap();
        let shape = tables.shape;
        let (patches, lines) = totals(&tables);
        let segments: u64 = tables.each().iter().map(|(_, t)| t.segments(&shape)).sum();
        // 30 segments a strand, over several patches.
        assert!(shape.patches() > 1);
        assert_eq!(segments, 30 * tables.strands(), "{interpolation}");
        assert_eq!(stats.tess_control_patches, patches, "{interpolation}");
        assert_eq!(
            stats.tess_evaluation_invocations,
            segments + lines,
            "{interpolation}"
        );
        assert_eq!(stats.geometry_invocations, segments, "{interpolation}");
        // Ribbons past a strand's jittered length are not emitted, the others are 2 triangles.
        assert!(stats.geometry_primitives <= 2 * segments && stats.geometry_primitives > segments);
    }
    assert_validation_clean(&ctx);
}

fn technique_settings(technique: Technique) -> RenderSettings {
    RenderSettings {
        width: 256,
        height: 256,
        time: 1.5,
        technique,
        guides: GuideSource::Auto(Some(120)),
        strands: params(Interpolation::Single, 3000, 30),
        shadows: ShadowSettings {
            mode: ShadowMode::None,
            ..ShadowSettings::default()
        },
        ..RenderSettings::default()
    }
}

#[test]
fn guide_ribbons_match_golden() {
    let ctx = context();
    let scene = small_scene(HairStyle::Straight, 2000, 16);
    let frame = render_offscreen(&ctx, &scene, &technique_settings(Technique::Guides)).unwrap();
    check_golden("guides_straight", &frame.image, &GOLDEN_TOLERANCE);
    assert_validation_clean(&ctx);
}

#[test]
fn tessellated_hair_matches_golden_for_each_interpolation() {
    let ctx = context();
    let scene = small_scene(HairStyle::Wavy, 2000, 16);
    for interpolation in Interpolation::ALL {
        let mut s = technique_settings(Technique::Tess);
        s.strands.interpolation = interpolation;
        let frame = render_offscreen(&ctx, &scene, &s).unwrap();
        check_golden(
            &format!("tess_wavy_{interpolation}"),
            &frame.image,
            &GOLDEN_TOLERANCE,
        );
    }
    assert_validation_clean(&ctx);
}

#[test]
fn ribbons_taper_from_root_to_tip() {
    let ctx = context();
    // Hair only, so coverage is the ribbons'.
    let scene = Scene {
        head: None,
        ..small_scene(HairStyle::Straight, 600, 8)
    };
    let mut s = technique_settings(Technique::Guides);
    s.width = 128;
    s.height = 128;
    s.guides = GuideSource::Auto(Some(60));
    // Ribbons several pixels wide, so the taper shows in coverage rather than in fading.
    s.strands.ribbon.width_scale = 150.0;
    let coverage = |taper: f32| {
        let mut s = s.clone();
        s.strands.ribbon.taper = taper;
        let img = render_offscreen(&ctx, &scene, &s).unwrap().image;
        let bg = img.get_pixel(0, 0).0;
        img.pixels()
            .map(|p| (0..3).map(|c| p[c].abs_diff(bg[c]) as u64).sum::<u64>())
            .sum::<u64>()
    };
    let (full, tapered) = (coverage(0.0), coverage(0.9));
    assert!(
        (tapered as f64) < 0.85 * full as f64,
        "taper 0.9 covers {tapered} against {full} without"
    );
    assert_validation_clean(&ctx);
}

#[test]
fn distance_lod_follows_its_cpu_mirror_and_thins_far_hair() {
    use vkhair::render::strands::lod_levels;
    use vkhair::render::{default_frame_state, LodParams};
    let Some(ctx) = statistics_context() else {
        return;
    };
    let (scene, guides) = scene_and_guides();
    let mut s = RenderSettings {
        width: 128,
        height: 128,
        technique: Technique::Tess,
        guides: GuideSource::Auto(Some(80)),
        strands: params(Interpolation::Mix, 2000, 30),
        shadows: ShadowSettings {
            mode: ShadowMode::None,
            ..ShadowSettings::default()
        },
        ..RenderSettings::default()
    };
    s.camera_distance = 4.0;
    let far_full = render_offscreen(&ctx, &scene, &s)
        .unwrap()
        .statistics
        .unwrap();
    s.strands.lod = LodParams {
        enabled: true,
        ..LodParams::default()
    };
    let far_lod = render_offscreen(&ctx, &scene, &s)
        .unwrap()
        .statistics
        .unwrap();

    // Expected counts from the CPU mirror: full detail at the framed camera's distance.
    let (lo, hi) = scene.bounds();
    let framed = vkhair::scene::camera::Camera::frame_bounds(lo, hi, 1.0);
    let lod = LodParams {
        full_detail_distance: (framed.eye - framed.target).length(),
        ..s.strands.lod
    };
    let eye = default_frame_state(&scene, &s).camera.eye;
    let tables = tess_tables(
        &guides,
        &s.strands,
        PatchOutput::Ribbons,
        max_tes_vertices(&ctx),
    )
    .unwrap();
    let shape = tables.shape;
    let (mut tes, mut gs) = (0u64, 0u64);
    for (kind, table) in tables.each() {
        for p in &table.patches {
            let owner_guide = if kind == FollowKind::Multi {
                guides.triangles[p[0] as usize][0]
            } else {
                p[0]
            };
            let d = eye.distance(guides.root(owner_guide as usize));
            let (lines, segments) = lod_levels(p[3], shape.segments_at(p[1]), d, &lod);
            tes += lines as u64 * (segments as u64 + 1);
            gs += lines as u64 * segments as u64;
        }
    }
    assert_eq!(far_lod.tess_evaluation_invocations, tes);
    assert_eq!(far_lod.geometry_invocations, gs);
    assert_eq!(far_lod.tess_control_patches, far_full.tess_control_patches);
    assert!(
        tes * 4 < far_full.tess_evaluation_invocations,
        "at 4x the distance LOD must cut the work: {tes} vs {}",
        far_full.tess_evaluation_invocations
    );
    assert_validation_clean(&ctx);
}

#[test]
fn frustum_culling_drops_patches_out_of_view_only() {
    use vkhair::bench::FrameProbe;
    use vkhair::render::{default_frame_state, RenderTargets, Renderer, TargetFormats};
    let Some(ctx) = statistics_context() else {
        return;
    };
    let (scene, guides) = scene_and_guides();
    let mut s = RenderSettings {
        width: 96,
        height: 96,
        technique: Technique::Tess,
        guides: GuideSource::Auto(Some(80)),
        strands: params(Interpolation::Single, 1000, 15),
        shadows: ShadowSettings {
            mode: ShadowMode::None,
            ..ShadowSettings::default()
        },
        ..RenderSettings::default()
    };
    let stats = |s: &RenderSettings, look_away: bool| {
        let formats = TargetFormats::new(1);
        let renderer = Renderer::new(&ctx, formats, &scene, Some(&guides), s).unwrap();
        let targets = RenderTargets::new(&ctx, s.width, s.height, formats).unwrap();
        let mut state = default_frame_state(&scene, s);
        if look_away {
            let c = &mut state.camera;
            c.target = c.eye + (c.eye - c.target);
        }
        renderer.update(&state).unwrap();
        let probe = FrameProbe::new(&ctx).unwrap();
        ctx.submit_and_wait(|cmd| {
            probe.record(cmd, &renderer, &targets, &state);
            Ok(())
        })
        .unwrap();
        probe.sample(&ctx, 0.0).unwrap().statistics.unwrap()
    };
    let visible = stats(&s, false);
    let away = stats(&s, true);
    s.strands.lod.cull = false;
    let away_uncul = stats(&s, true);
    let visible_uncul = stats(&s, false);
    assert_eq!(
        visible.tess_evaluation_invocations, visible_uncul.tess_evaluation_invocations,
        "culling must keep every patch in view"
    );
    assert_eq!(away.tess_control_patches, away_uncul.tess_control_patches);
    assert_eq!(
        away.tess_evaluation_invocations, 0,
        "looking away, every patch is culled"
    );
    assert!(away_uncul.tess_evaluation_invocations > 0);
    assert_validation_clean(&ctx);
}
