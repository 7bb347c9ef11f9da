//! Hair shading: `glsl/common/hair_shading.glsl` run on the Vulkan device through
//! `glsl/probes/shading.comp`, compared with the f64 CPU reference in
//! `vkhair::render::shading`, plus the models' own properties (lobe peaks, finiteness, energy,
//! Kajiya-Kay geometry).
//!
//! GPU vs CPU: per channel |gpu - cpu| <= 1e-3 * max(|cpu|, 1e-3), i.e. 0.1% relative with an
//! absolute floor of 1e-6 where the value is ~0. Both sides evaluate the same f32 inputs.

mod common;

use common::probe::{case, check, gpu, rel_err};
use common::{assert_validation_clean, context};
use glam::{DVec3, Vec4};
use std::f64::consts::{FRAC_PI_2, PI};
use vkhair::render::shading::{self, HairShadingParams, ShadingModel};
use ShadingModel::{KajiyaKay, Marschner};

fn argmax(values: impl Iterator<Item = f64>) -> usize {
    let best = values.enumerate().max_by(|a, b| a.1.total_cmp(&b.1));
    best.unwrap().0
}

/// Every ordered pair of `xs`.
fn pairs<T: Copy>(xs: &[T]) -> impl Iterator<Item = (T, T)> + '_ {
    let with = move |a: T| xs.iter().map(move |&b| (a, b));
    xs.iter().flat_map(move |&a| with(a))
}

type Frame = (DVec3, DVec3, DVec3);

/// A fiber frame (T, U, W) around `t`; the tests tilt it away from the axes so that no
/// component is trivially 0.
fn fiber_frame(t: DVec3) -> Frame {
    let t = t.normalize();
    let u = t.any_orthonormal_vector();
    (t, u, t.cross(u))
}

const TILTED: DVec3 = DVec3::new(0.3, 0.8, -0.52);
const TILTED2: DVec3 = DVec3::new(-0.9, 0.1, 0.42);

/// The direction at longitudinal angle `theta` (sin theta = w.T) and azimuth `phi`, radians.
fn dir((t, u, w): Frame, theta: f64, phi: f64) -> DVec3 {
    theta.sin() * t + theta.cos() * (phi.cos() * u + phi.sin() * w)
}

/// cos(theta) of `w`: the sine of its angle to the fiber.
fn cos_theta((t, _, _): Frame, w: DVec3) -> f64 {
    (w - w.dot(t) * t).length()
}

fn params_with(alpha_deg: f64, beta_deg: f64, weights: Vec4) -> HairShadingParams {
    let mut p = HairShadingParams::default();
    p.lobes.x = alpha_deg.to_radians() as f32;
    p.lobes.y = beta_deg.to_radians() as f32;
    p.weights = weights;
    p
}

const WHITE: DVec3 = DVec3::ONE;
const BROWN: DVec3 = DVec3::new(0.42, 0.26, 0.14);
const COLORS: [DVec3; 3] = [WHITE, BROWN, DVec3::new(0.02, 0.012, 0.008)];

#[test]
fn gpu_matches_cpu_on_the_angle_and_roughness_grid() {
    // theta_i, theta_o in -85..85 deg (17 deg steps), phi in 0..180 deg (22.5 deg steps),
    // beta_R 3, 7.5 and 15 deg, three colors, two fiber frames, both lit models.
    let weights = Vec4::new(1.0, 1.0, 1.0, 0.05);
    let params = [3.0, 7.5, 15.0].map(|beta| params_with(-7.0, beta, weights));
    let thetas: Vec<f64> = (-5..=5).map(|k| (17.0 * k as f64).to_radians()).collect();
    let mut cases = Vec::new();
    for frame in [fiber_frame(TILTED), fiber_frame(TILTED2)] {
        for pi in 0..params.len() {
            for (ti, to) in pairs(&thetas) {
                for j in 0..=8 {
                    let l = dir(frame, ti, 0.3);
                    let v = dir(frame, to, 0.3 + PI * j as f64 / 8.0);
                    let vectors = [frame.0, frame.1, l, v, COLORS[(j + pi) % 3]];
                    let shift = 0.05 * (j as f64 - 4.0) / 4.0;
                    cases.push(case(KajiyaKay, pi as u32, vectors, shift));
                    cases.push(case(Marschner, pi as u32, vectors, shift));
                }
            }
        }
    }
    let ctx = context();
    let results = gpu(&ctx, &params, &cases);
    check("grid", &params, &cases, &results);
    assert_validation_clean(&ctx);
}

/// Every combination of T in {T, 0, 1000 T}, L and V in {+-T, +-U, 0, 50 W, grazing at 89.9 and
/// -89.9 deg, +-A} (so T || L, T || V, L = V, L = -V, zero and unnormalized vectors) and N in
/// {U, 0, T}, for every model, with the default parameters on a brown and a white fiber.
/// Finite only (ill-conditioned in f32, so not compared): the same with extreme parameters (beta
/// = 0, clamped to 1e-3 rad; exponents 0 and -5; eta = 1; opposite unit shifts) on a black
/// fiber, with out-of-range ones (alpha_R = -86 deg, beta_R < 0, eta < 1) on a white one, and
/// with L and V also 0.01 and 0.001 deg from the axis, where f32 unit vectors resolve
/// cos(theta) only to ~1e-7 / 2e-4 and the TRT azimuthal lobe amplifies that 17 times.
#[test]
fn degenerate_cases_are_finite_and_match_on_the_gpu() {
    let extreme = HairShadingParams {
        lobes: Vec4::new(0.0, 0.0, 0.0, 1.0),
        kajiya: Vec4::new(-1.0, 1.0, 0.0, -5.0),
        ..HairShadingParams::default()
    };
    // Out of range: alpha_R = -86 deg, beta_R < 0, eta < 1.
    let wild = HairShadingParams {
        lobes: Vec4::new(-1.5, -1.0, 0.0, 0.5),
        ..extreme
    };
    let params = [HairShadingParams::default(), extreme, wild];
    let frame = fiber_frame(TILTED);
    let (t, u, w) = frame;
    let (z, a) = (DVec3::ZERO, dir(frame, 0.5, 0.7));
    let graze = |deg: f64, phi| dir(frame, deg.to_radians(), phi);
    let dirs = [
        t,
        -t,
        u,
        -u,
        z,
        a,
        -a,
        50.0 * w,
        graze(89.9, 0.0),
        graze(-89.9, 1.0),
    ];
    let near_axis = [graze(89.99, 0.0), graze(-89.999, 1.0), u, t, -t];
    let mut cases = Vec::new();
    let mut add = |pi: u32, color: DVec3, dirs: &[DVec3]| {
        for (l, v) in pairs(dirs) {
            for (tt, n) in [t, z, 1e3 * t].into_iter().zip([u, z, t]) {
                for model in ShadingModel::ALL {
                    cases.push(case(model, pi, [tt, n, l, v, color], 0.0));
                    cases.push(case(model, pi, [tt, u - n, l, v, color], 0.0));
                }
            }
        }
        cases.len()
    };
    add(0, BROWN, &dirs);
    let compared = add(0, WHITE, &dirs);
    add(1, DVec3::ZERO, &dirs);
    add(2, WHITE, &dirs);
    add(0, BROWN, &near_axis);
    let ctx = context();
    let results = gpu(&ctx, &params, &cases);
    let (checked, rest) = (cases.split_at(compared), results.split_at(compared));
    check("degenerate", &params, checked.0, rest.0);
    for (c, g) in checked.1.iter().zip(rest.1) {
        assert!(
            g.is_finite() && c.cpu(&params).is_finite(),
            "{c:?}: gpu {g}"
        );
    }
    assert_validation_clean(&ctx);
}

/// Each lobe alone, scanned over theta_h in 0.25 deg steps at theta_d = 0 with phi fixed (0 for
/// R and TRT, pi for TT), where every other factor of the lobe is constant: after dividing out
/// the foreshortening cos(theta_i), the maximum must sit at alpha_R, -alpha_R / 2 and
/// -3 alpha_R / 2 (on the CPU and on the GPU).
#[test]
fn lobe_peaks_sit_at_their_shifted_half_angles() {
    let step = 0.25f64;
    let frame = fiber_frame(TILTED2);
    let scan: Vec<f64> = (0..=240).map(|k| -30.0 + step * k as f64).collect();
    let (mut params, mut cases, mut expected) = (Vec::new(), Vec::new(), Vec::new());
    for (alpha, beta) in [(-5.0, 5.0), (-5.0, 10.0), (-10.0, 5.0), (-10.0, 10.0)] {
        for (lobe, shift, phi) in [(0, 1.0, 0.0), (1, -0.5, PI), (2, -1.5, 0.0)] {
            let mut weights = Vec4::ZERO;
            weights[lobe] = 1.0;
            params.push(params_with(alpha, beta, weights));
            expected.push((lobe, alpha, alpha * shift, cases.len()));
            for th in scan.iter().map(|th| th.to_radians()) {
                let (l, v) = (dir(frame, th, 0.0), dir(frame, th, phi));
                let pi = params.len() as u32 - 1;
                cases.push(case(Marschner, pi, [frame.0, frame.1, l, v, WHITE], 0.0));
            }
        }
    }
    let ctx = context();
    let results = gpu(&ctx, &params, &cases);
    check("lobe scans", &params, &cases, &results);
    for (lobe, alpha, want, start) in expected {
        let range = start..start + scan.len();
        let cpu: Vec<_> = range.clone().map(|k| cases[k].cpu(&params)).collect();
        for (on, values) in [("cpu", &cpu[..]), ("gpu", &results[range])] {
            let lobe_value = |k: usize| values[k].x / scan[k].to_radians().cos();
            let got = scan[argmax((0..scan.len()).map(lobe_value))];
            let msg = format!("{on}: lobe {lobe}, alpha_R {alpha}: peak at {got} deg, not {want}");
            assert!((got - want).abs() <= step, "{msg}");
        }
    }
    assert_validation_clean(&ctx);
}

/// Midpoints of a (theta, phi) grid over the sphere, with their solid angles cos(theta) dtheta
/// dphi.
fn sphere_samples(frame: Frame, n_theta: usize, n_phi: usize) -> Vec<(DVec3, f64)> {
    let (dt, dp) = (PI / n_theta as f64, 2.0 * PI / n_phi as f64);
    let mut out = Vec::with_capacity(n_theta * n_phi);
    for i in 0..n_theta {
        let theta = -FRAC_PI_2 + (i as f64 + 0.5) * dt;
        for j in 0..n_phi {
            out.push((
                dir(frame, theta, (j as f64 + 0.5) * dp),
                theta.cos() * dt * dp,
            ));
        }
    }
    out
}

/// The albedo of incident `l`: the integral over outgoing V of f(L, V) cos(theta_o) dV, where
/// f = marschner() / cos(theta_i) is the BCSDF; `values(k)` is marschner() for `samples[k]`.
fn albedo(frame: Frame, l: DVec3, samples: &[(DVec3, f64)], values: impl Fn(usize) -> f64) -> f64 {
    let cos_i = cos_theta(frame, l);
    let term = |(k, (v, dw)): (usize, &(DVec3, f64))| values(k) * cos_theta(frame, *v) * dw;
    samples.iter().enumerate().map(term).sum::<f64>() / cos_i
}

/// White (non-absorbing) fibers scatter at most what they intercept: the albedo is <= 1.05 for
/// incident angles from -89 to 89 deg, with the default parameters (diffuse weight included) and
/// with the three lobes alone over alpha_R and beta_R. The GPU agrees on all 64800 samples of
/// three incident directions, and on their integrals.
#[test]
fn white_fibers_do_not_create_energy() {
    let frame = fiber_frame(TILTED);
    let samples = sphere_samples(frame, 360, 180);
    let mut configs = vec![("default".to_string(), HairShadingParams::default())];
    for alpha in [-5.0, -10.0] {
        for beta in [3.0, 7.5, 15.0] {
            let p = params_with(alpha, beta, Vec4::new(1.0, 1.0, 1.0, 0.0));
            configs.push((format!("lobes only, alpha {alpha} beta {beta}"), p));
        }
    }
    for (name, p) in &configs {
        let mut line = format!("albedo, {name}:");
        for th in [-89.0f64, -80.0, -60.0, -30.0, 0.0, 30.0, 60.0, 80.0, 89.0] {
            let l = dir(frame, th.to_radians(), 0.4);
            let f = |k: usize| shading::marschner(p, frame.0, l, samples[k].0, WHITE).x;
            let e = albedo(frame, l, &samples, f);
            line += &format!(" {th}: {e:.3}");
            // <= 1.05, and (a sanity check) not nearly black.
            let sane = e <= 1.05 && (th.abs() > 60.0 || e >= 0.3);
            assert!(sane, "{name}: albedo {e:.4} at theta_i = {th} deg");
        }
        eprintln!("{line}");
    }

    let ctx = context();
    let params = [HairShadingParams::default()];
    for th in [-60.0f64, 30.0, 80.0] {
        let l = dir(frame, th.to_radians(), 0.4);
        let probe =
            |&(v, _): &(DVec3, f64)| case(Marschner, 0, [frame.0, frame.1, l, v, WHITE], 0.0);
        let cases: Vec<_> = samples.iter().map(probe).collect();
        let results = gpu(&ctx, &params, &cases);
        let what = format!("energy samples, theta_i {th}");
        check(&what, &params, &cases, &results);
        let on_gpu = albedo(frame, l, &samples, |k| results[k].x);
        let on_cpu = albedo(frame, l, &samples, |k| cases[k].cpu(&params).x);
        eprintln!("theta_i {th}: albedo gpu {on_gpu:.5}, cpu {on_cpu:.5}");
        assert!(
            (on_gpu - on_cpu).abs() <= 1e-4 * on_cpu,
            "albedo {on_gpu} vs {on_cpu}"
        );
    }
    assert_validation_clean(&ctx);
}

/// f(L, V) = f(V, L) for the BCSDF f = marschner() / cos(theta_i).
#[test]
fn marschner_is_reciprocal() {
    let p = HairShadingParams::default();
    let frame = fiber_frame(DVec3::Y);
    let angles = [-40.0f64, 25.0, 10.0, 12.0, 70.0, -65.0, -5.0, 80.0];
    for (k, (ti, to)) in pairs(&angles).enumerate() {
        let l = dir(frame, ti.to_radians(), 0.2);
        let v = dir(frame, to.to_radians(), 0.2 + 0.1 * k as f64);
        let f_lv = shading::marschner(&p, frame.0, l, v, p.color()) / cos_theta(frame, l);
        let f_vl = shading::marschner(&p, frame.0, v, l, p.color()) / cos_theta(frame, v);
        assert!(
            rel_err(f_lv, f_vl) < 1e-9,
            "f(L, V) = {f_lv} but f(V, L) = {f_vl}"
        );
    }
}

/// Scans the light over theta_i from -90 to 90 deg: the diffuse term alone is sin(T, L), 0 with
/// T || L and 1 (its maximum) with T perpendicular to L; the highlight alone peaks, at 1, where
/// T' is perpendicular to H, for T' = T and for a tangent shifted by a strand shift.
#[test]
fn kajiya_kay_diffuse_and_highlight_follow_the_tangent() {
    let frame = fiber_frame(TILTED2);
    let (t, n, _) = frame;
    // Diffuse alone, then the primary highlight alone with no shift of its own.
    let only = |extra| HairShadingParams {
        extra,
        ..HairShadingParams::default()
    };
    let mut params = [Vec4::new(0.0, 1.0, 0.0, 0.0), Vec4::new(0.0, 0.0, 1.0, 0.0)].map(only);
    params[1].kajiya.x = 0.0;
    let v = dir(frame, 20f64.to_radians(), 1.0);
    let light = |k: usize| dir(frame, (k as f64 - 90.0).to_radians(), 0.5);
    let shifts = [0.0, 0.3];
    let mut cases = Vec::new();
    for (pi, shift) in [(0, 0.0), (1, shifts[0]), (1, shifts[1])] {
        cases.extend((0..=180).map(|k| case(KajiyaKay, pi, [t, n, light(k), v, WHITE], shift)));
    }
    let ctx = context();
    let results = gpu(&ctx, &params, &cases);
    check("kajiya-kay scans", &params, &cases, &results);
    let x: Vec<f64> = results.iter().map(|r| r.x).collect();
    let (d, along, across) = (&x[..181], (x[0], x[180]), x[90]);
    assert!(
        along.0.abs() < 1e-6 && along.1.abs() < 1e-6,
        "diffuse at T || L: {along:?}"
    );
    assert!(
        (across - 1.0).abs() < 1e-6 && argmax(d.iter().copied()) == 90,
        "diffuse {across}"
    );
    let mut peaks = Vec::new();
    for (i, shift) in shifts.into_iter().enumerate() {
        let s = &x[181 * (i + 1)..][..181];
        let tp = (t + shift * n).normalize();
        let t_dot_h = |k: usize| tp.dot((light(k) + v).normalize()).abs();
        let peak = argmax(s.iter().copied());
        let closest = argmax((0..=180).map(|k| -t_dot_h(k)));
        assert_eq!(
            peak, closest,
            "shift {shift}: highlight peak vs T' perpendicular to H"
        );
        assert!(
            s[peak] <= 1.0 + 1e-6 && s[peak] > 0.99,
            "shift {shift}: peak {}",
            s[peak]
        );
        peaks.push(peak);
    }
    assert_ne!(
        peaks[0], peaks[1],
        "the strand shift must move the highlight"
    );
    assert_validation_clean(&ctx);
}
