//! Shadow modes: deep opacity maps attenuate monotonically with depth into the hair, hair
//! shadows the scalp, the lit face has no acne, and golden images per mode.

mod common;

use vkhair::scene::GuideSource;

use common::*;
use glam::Vec3;
use vkhair::hair::generate::HairStyle;
use vkhair::hair::Groom;
use vkhair::render::{
    default_frame_state, render_offscreen, Interpolation, RenderSettings, Renderer, ShadowMode,
    ShadowSettings, TargetFormats, Technique,
};
use vkhair::scene::Scene;

fn settings(mode: ShadowMode, technique: Technique) -> RenderSettings {
    let mut s = RenderSettings {
        width: 256,
        height: 256,
        time: 2.0,
        technique,
        guides: GuideSource::Auto(Some(120)),
        ..RenderSettings::default()
    };
    s.strands.count = Some(3000);
    s.shadows = ShadowSettings {
        mode,
        size: 512,
        ..ShadowSettings::default()
    };
    s
}

/// A 10 x 10 x 4 cm slab of straight strands along x: a controlled hair volume.
fn hair_slab() -> Scene {
    let mut g = Groom::new();
    for iy in 0..=40 {
        for iz in 0..=16 {
            for ix in 0..=10 {
                g.points.push(Vec3::new(
                    -5.0 + ix as f32,
                    -5.0 + 0.25 * iy as f32,
                    -2.0 + 0.25 * iz as f32,
                ));
                g.thickness.push(0.02);
                g.transparency.push(0.0);
                g.colors.push(Vec3::new(0.3, 0.2, 0.1));
            }
            g.end_strand();
        }
    }
    Scene::new(None, g)
}

fn renderer(ctx: &vkhair::gpu::Context, scene: &Scene, s: &RenderSettings) -> Renderer {
    let guides = s
        .technique
        .uses_guides()
        .then(|| scene.guides_from(&s.guides).unwrap());
    Renderer::new(ctx, TargetFormats::new(1), scene, guides.as_ref(), s).unwrap()
}

#[test]
fn deep_opacity_never_brightens_deeper_into_the_hair() {
    let ctx = context();
    let scene = hair_slab();
    let s = settings(ShadowMode::Dom, Technique::Brute);
    let r = renderer(&ctx, &scene, &s);
    let state = default_frame_state(&scene, &s);
    let light = state.light.position(state.time);
    // A ray from the light through (nearly) the slab's center, from 10 cm in front of it to 10 cm
    // behind. The small offset keeps the ray off shadow-map texel edges, where rounding could
    // move the lookup to the neighbouring texel.
    let target = Vec3::new(0.0123, 0.0371, 0.0057);
    let dir = (target - light).normalize();
    let points: Vec<(Vec3, f32)> = (0..=200)
        .map(|k| (target + dir * (-10.0 + 0.1 * k as f32), 2.0))
        .collect();
    let v = r.probe_shadows(&ctx, &state, &points).unwrap();
    assert!(
        (v[0] - 1.0).abs() < 1e-6,
        "in front of the hair the light is unattenuated: {}",
        v[0]
    );
    for k in 1..v.len() {
        assert!(
            v[k] <= v[k - 1] + 1e-5,
            "deeper point {k} is brighter: {} after {}",
            v[k],
            v[k - 1]
        );
    }
    let last = *v.last().unwrap();
    assert!(
        last < 0.5,
        "the far side of a 4 cm slab must be in shadow: {last}"
    );
    // Translucent, not binary: some points partly lit.
    assert!(
        v.iter().any(|&x| x > 0.1 && x < 0.9),
        "no partial attenuation: {v:?}"
    );
    assert_validation_clean(&ctx);
}

#[test]
fn hair_shadows_the_scalp_and_the_lit_face_has_no_acne() {
    let ctx = context();
    let scene = small_scene(HairStyle::Straight, 2000, 16);
    let head = scene.head.as_ref().unwrap();
    for mode in [
        ShadowMode::None,
        ShadowMode::Pcf,
        ShadowMode::Vsm,
        ShadowMode::Dom,
    ] {
        let s = settings(mode, Technique::Tess);
        let r = renderer(&ctx, &scene, &s);
        let state = default_frame_state(&scene, &s);
        let light = state.light.position(state.time);
        // Scalp: the groom's roots, where they face the light. Face: head vertices below the
        // hairline on the lit side, facing the light squarely.
        let roots: Vec<(Vec3, f32)> = (0..scene.groom.strand_count())
            .map(|i| scene.groom.strand(i)[0])
            .filter(|&p| {
                (light - p)
                    .normalize()
                    .dot((p - Vec3::new(0.0, 2.0, -1.0)).normalize())
                    > 0.3
            })
            .map(|p| (p, 2.0))
            .collect();
        let face: Vec<(Vec3, f32)> = head
            .positions
            .iter()
            .zip(&head.normals)
            .filter(|(p, n)| p.y < -3.0 && p.z > 2.0 && n.dot((light - **p).normalize()) > 0.6)
            .map(|(p, _)| (*p, 1.5))
            .collect();
        assert!(
            roots.len() > 100 && face.len() > 50,
            "{} roots, {} face points",
            roots.len(),
            face.len()
        );
        let scalp = r.probe_shadows(&ctx, &state, &roots).unwrap();
        let lit = r.probe_shadows(&ctx, &state, &face).unwrap();
        let mean = |v: &[f32]| v.iter().sum::<f32>() / v.len() as f32;
        let unshadowed = lit.iter().filter(|&&x| x > 0.95).count() as f32 / lit.len() as f32;
        eprintln!(
            "{mode}: scalp visibility {:.3}, lit face points unshadowed {:.3}",
            mean(&scalp),
            unshadowed
        );
        if mode == ShadowMode::None {
            assert!(scalp.iter().chain(&lit).all(|&x| x == 1.0));
        } else {
            assert!(
                mean(&scalp) < 0.9,
                "{mode}: the scalp under the hair is not darker: {}",
                mean(&scalp)
            );
            assert!(
                unshadowed > 0.9,
                "{mode}: shadow acne on the lit face: only {unshadowed} of the points are lit"
            );
        }
    }
    assert_validation_clean(&ctx);
}

#[test]
fn each_shadow_mode_matches_golden() {
    let ctx = context();
    let scene = small_scene(HairStyle::Wavy, 2000, 16);
    for mode in [ShadowMode::Pcf, ShadowMode::Vsm, ShadowMode::Dom] {
        let frame = render_offscreen(&ctx, &scene, &settings(mode, Technique::Tess)).unwrap();
        check_golden(&format!("shadows_{mode}"), &frame.image, &GOLDEN_TOLERANCE);
    }
    // Brute-force hair casts shadows too.
    let frame =
        render_offscreen(&ctx, &scene, &settings(ShadowMode::Pcf, Technique::Brute)).unwrap();
    check_golden("shadows_pcf_brute", &frame.image, &GOLDEN_TOLERANCE);
    assert_validation_clean(&ctx);
}

/// A 40 x 40 cm ground plane (y = 0) with a 4 cm cube standing on it, as the "head" mesh: an
/// opaque occluder whose shadow must touch its base (no peter-panning) and a lit plane that
/// must stay lit (no acne).
fn cube_on_ground() -> Scene {
    let mut m = vkhair::geometry::mesh::Mesh::default();
    let mut quad = |corners: [Vec3; 4], normal: Vec3| {
        let base = m.positions.len() as u32;
        m.positions.extend(corners);
        m.normals.extend([normal; 4]);
        m.indices
            .extend([base, base + 1, base + 2, base, base + 2, base + 3]);
    };
    let g = 20.0;
    quad(
        [
            Vec3::new(-g, 0.0, g),
            Vec3::new(g, 0.0, g),
            Vec3::new(g, 0.0, -g),
            Vec3::new(-g, 0.0, -g),
        ],
        Vec3::Y,
    );
    let (lo, hi) = (Vec3::new(-2.0, 0.0, -2.0), Vec3::new(2.0, 4.0, 2.0));
    let c =
        |x: usize, y: usize, z: usize| Vec3::new([lo.x, hi.x][x], [lo.y, hi.y][y], [lo.z, hi.z][z]);
    quad([c(0, 1, 1), c(1, 1, 1), c(1, 1, 0), c(0, 1, 0)], Vec3::Y);
    quad([c(0, 0, 1), c(1, 0, 1), c(1, 1, 1), c(0, 1, 1)], Vec3::Z);
    quad([c(1, 0, 0), c(0, 0, 0), c(0, 1, 0), c(1, 1, 0)], -Vec3::Z);
    quad([c(1, 0, 1), c(1, 0, 0), c(1, 1, 0), c(1, 1, 1)], Vec3::X);
    quad([c(0, 0, 0), c(0, 0, 1), c(0, 1, 1), c(0, 1, 0)], -Vec3::X);
    // A few strands far from the cube, so the scene has a groom.
    let points: Vec<Vec3> = (0..4)
        .map(|k| Vec3::new(15.0, 0.5 + k as f32, 15.0))
        .collect();
    let groom = Groom {
        thickness: vec![0.02; 4],
        transparency: vec![0.0; 4],
        colors: vec![Vec3::splat(0.3); 4],
        strand_offsets: vec![0, 4],
        points,
    };
    Scene::new(Some(m), groom)
}

#[test]
fn shadows_touch_their_occluder_and_lit_ground_has_no_acne() {
    let ctx = context();
    let scene = cube_on_ground();
    for mode in [ShadowMode::Pcf, ShadowMode::Vsm, ShadowMode::Dom] {
        let s = settings(mode, Technique::Brute);
        let r = renderer(&ctx, &scene, &s);
        let state = default_frame_state(&scene, &s);
        let light = state.light.position(state.time);
        // Horizontal direction from the light toward the cube: the shadow falls that way.
        let away = Vec3::new(-light.x, 0.0, -light.z).normalize();
        let edge = |d: f32| {
            // The point where the ray from the cube's center, going away, leaves the base.
            let t = 2.0 / away.x.abs().max(away.z.abs());
            away * (t + d)
        };
        let near_shadow: Vec<(Vec3, f32)> = [0.1, 0.25, 0.5, 1.0]
            .iter()
            .map(|&d| (edge(d), 1.0))
            .collect();
        let lit_ground: Vec<(Vec3, f32)> =
            [1.0, 3.0, 6.0].iter().map(|&d| (-edge(d), 1.0)).collect();
        let shadowed = r.probe_shadows(&ctx, &state, &near_shadow).unwrap();
        let lit = r.probe_shadows(&ctx, &state, &lit_ground).unwrap();
        eprintln!("{mode}: next to the base {shadowed:?}, lit side {lit:?}");
        // PCF and the head term of DOM filter over a few texels: the first 1 mm may be soft.
        assert!(
            shadowed[1..].iter().all(|&v| v < 0.2),
            "{mode}: the shadow does not reach the cube's base (peter-panning): {shadowed:?}"
        );
        assert!(
            lit.iter().all(|&v| v > 0.95),
            "{mode}: shadow acne on the lit ground: {lit:?}"
        );
    }
    assert_validation_clean(&ctx);
}

/// Each technique says what draws its light's hair: itself, but the tessellated techniques
/// draw the groom interpolation's strands as `raster`'s light does (generated and rasterized
/// in compute), and otherwise lines where `tess`'s ribbons would be about a texel wide (deep
/// opacity maps keep the ribbons, whose width is their opacity); nothing without shadows.
#[test]
fn the_lights_hair_is_the_techniques_own_choice() {
    let ctx = context();
    let scene = small_scene(HairStyle::Straight, 600, 8);
    let guides = scene.guides(40).unwrap();
    let light_with = |technique: Technique, mode: ShadowMode, size: u32, interp: Interpolation| {
        let mut s = settings(mode, technique);
        s.shadows.size = size;
        s.strands.interpolation = interp;
        let formats = TargetFormats::new(1);
        let renderer = Renderer::new(&ctx, formats, &scene, Some(&guides), &s).unwrap();
        renderer.light_hair()
    };
    let light = |technique, mode, size| light_with(technique, mode, size, Interpolation::Groom);
    assert_eq!(light(Technique::Brute, ShadowMode::Pcf, 512), Some("brute"));
    assert_eq!(
        light(Technique::Raster, ShadowMode::Pcf, 512),
        Some("raster")
    );
    assert_eq!(light(Technique::Lines, ShadowMode::Vsm, 512), Some("lines"));
    for mode in [ShadowMode::Pcf, ShadowMode::Dom] {
        assert_eq!(light(Technique::TessLines, mode, 512), Some("raster"));
        assert_eq!(light(Technique::Tess, mode, 512), Some("raster"));
    }
    // Other interpolations are tessellated: the test groom's ribbons are about a texel of a
    // 512² map wide, several of a 4096² one.
    let single = |technique, mode, size| light_with(technique, mode, size, Interpolation::Single);
    assert_eq!(
        single(Technique::TessLines, ShadowMode::Dom, 512),
        Some("tess-lines")
    );
    assert_eq!(
        single(Technique::Tess, ShadowMode::Pcf, 512),
        Some("tess-lines")
    );
    assert_eq!(single(Technique::Tess, ShadowMode::Pcf, 4096), Some("tess"));
    assert_eq!(single(Technique::Tess, ShadowMode::Dom, 512), Some("tess"));
    assert_eq!(light(Technique::Tess, ShadowMode::None, 512), None);
    assert_validation_clean(&ctx);
}
