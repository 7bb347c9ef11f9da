//! Multiple scattering for Marschner hair (`glsl/common/hair_scattering.glsl`, the CPU reference
//! `vkhair::render::shading::scattering`): GPU against CPU through the shading probe, the model's own
//! properties (single scattering when off, fewer fibers toward the light let more through, the
//! energy a white hair volume returns), and light-blond hair rendered through the app's path
//! staying light against Kajiya-Kay.

mod common;

use common::probe::{check, fiber_color_case, gpu, scattered_case};
use common::{assert_validation_clean, context, small_scene};
use glam::{DVec3, Vec3};
use std::f64::consts::{FRAC_PI_2, PI};
use vkhair::hair::generate::HairStyle;
use vkhair::render::shading::scattering::{back_scatter, marschner_scattered};
use vkhair::render::shading::{self, HairShadingParams};
use vkhair::render::{render_offscreen, RenderSettings, ShadingModel, ShadowMode, Technique};
use vkhair::scene::GuideSource;

const WHITE: DVec3 = DVec3::ONE;
const BLOND: DVec3 = DVec3::new(0.9, 0.75, 0.45);
const BROWN: DVec3 = DVec3::new(0.42, 0.26, 0.14);
const DARK: DVec3 = DVec3::new(0.02, 0.012, 0.008);

/// A fiber frame (T, U, W) tilted away from the axes.
fn fiber_frame() -> (DVec3, DVec3, DVec3) {
    let t = DVec3::new(0.3, 0.8, -0.52).normalize();
    let u = t.any_orthonormal_vector();
    (t, u, t.cross(u))
}

/// The direction at longitudinal angle `theta` (sin theta = w.T) and azimuth `phi`, radians.
fn dir((t, u, w): (DVec3, DVec3, DVec3), theta: f64, phi: f64) -> DVec3 {
    theta.sin() * t + theta.cos() * (phi.cos() * u + phi.sin() * w)
}

fn params(beta_deg: f64) -> HairShadingParams {
    let mut p = HairShadingParams::default();
    p.lobes.y = beta_deg.to_radians() as f32;
    p
}

#[test]
fn gpu_matches_cpu_with_hairs_toward_the_light() {
    // theta_i, theta_o in -80..80 deg (20 deg steps), phi in 0..180 (30 deg steps), fibers
    // toward the light 0, 1, 3, 8, 25 and direct fractions 1, 0.4, 0; four colors, three
    // roughnesses.
    let ps = [3.0, 7.5, 15.0].map(params);
    let frame = fiber_frame();
    let thetas: Vec<f64> = (-4..=4).map(|k| (20.0 * k as f64).to_radians()).collect();
    let mut cases = Vec::new();
    for (pi, _) in ps.iter().enumerate() {
        for &ti in &thetas {
            for &to in &thetas {
                for j in 0..=6 {
                    let l = dir(frame, ti, 0.3);
                    let v = dir(frame, to, 0.3 + PI * j as f64 / 6.0);
                    for (k, hairs) in [0.0, 1.0, 3.0, 8.0, 25.0].into_iter().enumerate() {
                        let color = [WHITE, BLOND, BROWN, DARK][(j + k + pi) % 4];
                        for direct in [1.0, 0.4, 0.0] {
                            let vectors = [frame.0, l, v, color];
                            cases.push(scattered_case(pi as u32, vectors, hairs, direct));
                        }
                    }
                }
            }
        }
    }
    let ctx = context();
    let results = gpu(&ctx, &ps, &cases);
    check("dual scattering grid", &ps, &cases, &results);
    assert_validation_clean(&ctx);
}

/// The volume color -> fiber color lookup (`HAIR_FIBER_COLOR`) on the GPU against
/// `volume_color::fiber_color`, for three roughnesses (three tables) over every channel value
/// 0..1 in steps of 1/255, including the table's ends.
#[test]
fn gpu_fiber_color_matches_cpu() {
    let ps = [3.0, 7.5, 15.0].map(params);
    let mut cases = Vec::new();
    for pi in 0..ps.len() as u32 {
        for k in 0..=255 {
            let c = k as f64 / 255.0;
            cases.push(fiber_color_case(
                pi,
                DVec3::new(c, 1.0 - c, (c * 7.0).fract()),
            ));
        }
    }
    let ctx = context();
    let results = gpu(&ctx, &ps, &cases);
    check("volume color lookup", &ps, &cases, &results);
    assert_validation_clean(&ctx);
}

/// With `scatter.x = 0` the model is the single scattering times the direct fraction, exactly.
#[test]
fn off_is_single_scattering_times_the_direct_light() {
    let mut p = HairShadingParams::default();
    p.scatter.x = 0.0;
    let frame = fiber_frame();
    let (l, v) = (dir(frame, 0.4, 0.0), dir(frame, -0.2, 2.0));
    for direct in [1.0, 0.3] {
        let off = marschner_scattered(&p, frame.0, l, v, BLOND, 5.0, direct);
        let single = shading::marschner(&p, frame.0, l, v, BLOND) * direct;
        assert_eq!(off, single);
    }
}

/// Fully shadowed light (direct = 0) reaches a fiber only by forward scattering: the more fibers
/// toward the light, the less of it arrives, and none through 200; a light fiber lets more
/// through than a dark one. Unshadowed, the local back scattering makes the fiber brighter than
/// the single scattering alone, more so for a light fiber.
#[test]
fn forward_scattering_falls_with_the_hairs_toward_the_light() {
    let p = HairShadingParams::default();
    let frame = fiber_frame();
    let (l, v) = (dir(frame, 0.3, 0.0), dir(frame, -0.3, 0.5));
    let lum = |c: DVec3| c.dot(DVec3::new(0.2126, 0.7152, 0.0722));
    let at = |color, hairs| lum(marschner_scattered(&p, frame.0, l, v, color, hairs, 0.0));
    for color in [BLOND, BROWN] {
        let seq: Vec<f64> = [0.0, 1.0, 2.0, 4.0, 8.0, 16.0]
            .iter()
            .map(|&n| at(color, n))
            .collect();
        assert!(seq[0] > 0.0, "{color}: {seq:?}");
        assert!(seq.windows(2).all(|w| w[1] < w[0]), "{color}: {seq:?}");
        assert!(at(color, 200.0) < 1e-6 * seq[0], "{color}");
    }
    assert!(at(BLOND, 4.0) > 2.0 * at(BROWN, 4.0));
    for color in [BLOND, BROWN, DARK] {
        let lit = lum(marschner_scattered(&p, frame.0, l, v, color, 0.0, 1.0));
        let single = lum(shading::marschner(&p, frame.0, l, v, color));
        assert!(lit >= single, "{color}: {lit} < {single}");
    }
    let gain = |c| {
        lum(marschner_scattered(&p, frame.0, l, v, c, 0.0, 1.0))
            / lum(shading::marschner(&p, frame.0, l, v, c))
    };
    assert!(
        gain(BLOND) > gain(DARK),
        "{} vs {}",
        gain(BLOND),
        gain(DARK)
    );
}

/// Midpoints of a (theta, phi) grid over the sphere with their solid angles.
fn sphere(frame: (DVec3, DVec3, DVec3), n: usize) -> Vec<(DVec3, f64, f64)> {
    let (dt, dp) = (PI / n as f64, PI / n as f64);
    let mut out = Vec::new();
    for i in 0..n {
        let theta = -FRAC_PI_2 + (i as f64 + 0.5) * dt;
        for j in 0..2 * n {
            let phi = (j as f64 + 0.5) * dp;
            out.push((dir(frame, theta, phi), theta.cos() * dt * dp, phi));
        }
    }
    out
}

/// The energy a hair volume of white fibers returns: lit directly (direct = 1, no fibers toward
/// the light), the light leaving toward the light's side of the fiber (|phi| < pi / 2: what a
/// semi-infinite volume reflects) is at most 1.05 of what arrives, at every incident angle and
/// roughness; and the whole response, forward included, is at most the single scattering's
/// (<= 1.05, tests/shading.rs) plus d_b A_b.
#[test]
fn white_hair_volumes_do_not_create_energy() {
    let frame = fiber_frame();
    let samples = sphere(frame, 120);
    for beta in [3.0, 7.5, 15.0] {
        let p = params(beta);
        let mut line = format!("white, beta {beta}:");
        for th in [-80.0f64, -45.0, 0.0, 30.0, 60.0, 85.0] {
            let l = dir(frame, th.to_radians(), 0.0);
            let cos_i = th.to_radians().cos();
            let (mut back, mut total) = (0.0, 0.0);
            for &(v, dw, phi) in &samples {
                let f = marschner_scattered(&p, frame.0, l, v, WHITE, 0.0, 1.0).x / cos_i;
                let cos_o = (v - v.dot(frame.0) * frame.0).length();
                total += f * cos_o * dw;
                if phi.cos() > 0.0 {
                    back += f * cos_o * dw;
                }
            }
            let (b, _) = back_scatter(&p, cos_i, WHITE);
            let bound = 1.05 + p.scatter.z as f64 * b.big_a_b.x;
            line += &format!(
                " {th}: back {back:.3} total {total:.3} (A_b {:.3})",
                b.big_a_b.x
            );
            assert!(back <= 1.05, "beta {beta}, theta_i {th}: back {back}");
            assert!(
                total <= bound,
                "beta {beta}, theta_i {th}: {total} > {bound}"
            );
        }
        eprintln!("{line}");
    }
}

/// Light-blond hair (`--hair-color 0.9 0.75 0.45`) under Marschner against Kajiya-Kay's mean
/// luminance over the hair pixels of the same frame (tess, PCF shadows, the default light
/// gains), rendered through `render_offscreen` (the path of `vkhair render`); the hair pixels
/// are those that change between the hair drawn flat in two colors. Marschner must keep at
/// least 0.75 of Kajiya-Kay's mean on the sRGB bytes (light hair stays light: the color is the
/// hair volume's, `render::shading::volume_color`), and multiple scattering must be at least
/// 1.2x as bright as single scattering (the measured ratios: `docs/image-quality.md`).
#[test]
fn light_blond_marschner_stays_light() {
    let ctx = context();
    let scene = small_scene(HairStyle::Straight, 2000, 16);
    let base = RenderSettings {
        width: 160,
        height: 160,
        time: 1.5,
        technique: Technique::Tess,
        samples: 1,
        guides: GuideSource::Auto(Some(120)),
        ..RenderSettings::default()
    };
    let render = |model: ShadingModel, color: Vec3, scatter: f32| {
        let mut s = base.clone();
        s.strands.count = Some(3000);
        s.shadows.mode = ShadowMode::Pcf;
        s.shading = model;
        s.hair_light_gain = model.default_light_gain();
        s.hair_color = Some(color);
        s.shading_params.scatter.x = scatter;
        render_offscreen(&ctx, &scene, &s).unwrap().image
    };
    let a = render(ShadingModel::Flat, Vec3::new(1.0, 0.0, 1.0), 1.0);
    let b = render(ShadingModel::Flat, Vec3::new(0.0, 1.0, 0.0), 1.0);
    let hair: Vec<bool> = a.pixels().zip(b.pixels()).map(|(x, y)| x != y).collect();
    let count = hair.iter().filter(|&&h| h).count();
    assert!(count > 1000, "only {count} hair pixels");
    let blond = Vec3::new(0.9, 0.75, 0.45);
    // Rec. 709 luminance of the image's sRGB-encoded bytes (`linear`: decoded first).
    let mean = |img: &image::RgbaImage, linear: bool| {
        let value = |c: u8| {
            let c = c as f64 / 255.0;
            match linear {
                false => c,
                true if c <= 0.04045 => c / 12.92,
                true => ((c + 0.055) / 1.055).powf(2.4),
            }
        };
        let lum = |p: &image::Rgba<u8>| {
            0.2126 * value(p.0[0]) + 0.7152 * value(p.0[1]) + 0.0722 * value(p.0[2])
        };
        let hair_pixels = img.pixels().zip(&hair).filter(|(_, &h)| h);
        hair_pixels.map(|(p, _)| lum(p)).sum::<f64>() / count as f64
    };
    let images = [
        render(ShadingModel::KajiyaKay, blond, 1.0),
        render(ShadingModel::Marschner, blond, 0.0),
        render(ShadingModel::Marschner, blond, 1.0),
    ];
    for linear in [false, true] {
        let [kk, single, dual] = [0, 1, 2].map(|k| mean(&images[k], linear));
        eprintln!(
            "mean hair luminance ({}): kajiya-kay {kk:.3}, marschner single {single:.3} \
             ({:.2}x), dual {dual:.3} ({:.2}x)",
            if linear { "linear" } else { "sRGB bytes" },
            single / kk,
            dual / kk
        );
        if !linear {
            assert!(
                dual >= 0.75 * kk,
                "dual scattering {dual:.3} < 0.75 x {kk:.3}"
            );
        }
        assert!(dual >= 1.2 * single, "dual {dual:.3} vs single {single:.3}");
    }
    assert_validation_clean(&ctx);
}
