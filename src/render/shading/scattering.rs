//! Multiple scattering for Marschner hair, the CPU reference of
//! `glsl/common/hair_scattering.glsl`: Zinke et al. 2008's dual scattering approximation (the
//! GLSL header documents the model and where it departs from the paper). Same math in f64;
//! `tests/shading.rs` runs the GLSL and compares.
//!
//! Reference: Zinke, Yuksel, Weber & Keyser 2008, "Dual scattering approximation for fast
//! multiple scattering in hair".

use crate::render::shading::{
    angles, frame, ln_color, lobes, longitudinal, marschner, marschner_bcsdf,
};
use crate::render::shading::{norm, Angles, HairShadingParams};
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

/// Midpoints of the phi integration over (0, pi) (GLSL `HAIR_SCATTER_STEPS`).
const STEPS: usize = 16;
/// Upper clamp of a_f (GLSL `HAIR_MAX_FORWARD`): Zinke's series diverge at 1.
const MAX_FORWARD: f64 = 0.95;
/// Floor of cos(theta_d) (GLSL `HAIR_MIN_COS`).
const MIN_COS: f64 = 1e-2;

/// Per lobe (R, TT, TRT), A_p N_p integrated over the forward and the backward half of phi
/// (GLSL `HairAverages`), lobe weights applied.
#[derive(Debug, Clone, Copy, Default)]
pub struct Averages {
    /// Forward scattering's averages per lobe (R, TT, TRT).
    pub forward: [DVec3; 3],
    /// Backward scattering's averages per lobe.
    pub backward: [DVec3; 3],
}

impl Averages {
    /// a_f (unclamped) and a_b.
    pub fn totals(&self) -> (DVec3, DVec3) {
        let sum = |x: &[DVec3; 3]| x[0] + x[1] + x[2];
        (sum(&self.forward), sum(&self.backward))
    }
}

/// GLSL `hair_averages`: the 16-point midpoint rule on the specular cone at cos(theta_i).
pub fn averages(p: &HairShadingParams, cos_i: f64, ln_c: DVec3) -> Averages {
    let eta = (p.lobes.w as f64).max(1.0);
    let w = p.weights.as_dvec4();
    let cos_d = cos_i.max(MIN_COS);
    let sin2 = 1.0 - cos_d * cos_d;
    let dphi = 2.0 * PI / STEPS as f64;
    let mut s = Averages::default();
    for k in 0..STEPS {
        let phi = (k as f64 + 0.5) * PI / STEPS as f64;
        let cos_phi = phi.cos();
        let lv = cos_d * cos_d * cos_phi - sin2;
        let cos_half_lv = (0.5 * (1.0 + lv)).max(0.0).sqrt().min(1.0);
        let l = lobes(eta, cos_d, cos_phi, (0.5 * phi).cos(), cos_half_lv, ln_c);
        let terms = [
            DVec3::splat(w.x * l.r * dphi),
            w.y * l.tt * dphi,
            w.z * l.trt * dphi,
        ];
        let half = if 2 * k < STEPS {
            &mut s.backward
        } else {
            &mut s.forward
        };
        for (acc, t) in half.iter_mut().zip(terms) {
            *acc += t;
        }
    }
    s
}

/// GLSL `hair_longitudinal3`.
fn longitudinal3(h: DVec2, shift: DVec3, variance: DVec3) -> DVec3 {
    let v = variance.max(DVec3::splat(1e-6));
    DVec3::new(
        longitudinal(h, shift.x, v.x.sqrt()),
        longitudinal(h, shift.y, v.y.sqrt()),
        longitudinal(h, shift.z, v.z.sqrt()),
    )
}

fn ratio(x: DVec3, y: DVec3) -> DVec3 {
    x / y.max(DVec3::splat(1e-8))
}

/// Zinke's local back scattering of a fiber: a_f (clamped), a_b, A_b = A_1 + A_3, and the
/// attenuation-weighted width beta_f of forward scattering.
#[derive(Debug, Clone, Copy)]
pub struct BackScatter {
    /// Average forward attenuation a_f (clamped below 1).
    pub a_f: DVec3,
    /// Average backward attenuation a_b.
    pub a_b: DVec3,
    /// Back-scattered albedo A_b = A_1 + A_3.
    pub big_a_b: DVec3,
    /// Attenuation-weighted longitudinal width of forward scattering.
    pub beta_f: DVec3,
}

/// The back-scattering terms at cos(theta_i) for `color` (GLSL `marschner_scattered`'s first
/// half).
pub fn back_scatter(p: &HairShadingParams, cos_i: f64, color: DVec3) -> (BackScatter, Averages) {
    let beta = (p.lobes.y as f64).max(1e-3);
    let widths = [beta, 0.5 * beta, 2.0 * beta];
    let s = averages(p, cos_i, ln_color(color));
    let (fsum, a_b) = s.totals();
    let a_f = fsum.min(DVec3::splat(MAX_FORWARD));
    let f = &s.forward;
    let beta_f = ratio(f[0] * widths[0] + f[1] * widths[1] + f[2] * widths[2], fsum);
    let af2 = a_f * a_f;
    let one = 1.0 - af2;
    let big_a_b = a_b * af2 / one + a_b * a_b * a_b * af2 / (one * one * one);
    let b = BackScatter {
        a_f,
        a_b,
        big_a_b,
        beta_f,
    };
    (b, s)
}

/// GLSL `marschner_scattered`: dual scattering with `hairs` fibers toward the light and the
/// unblocked fraction `direct` of the light; single scattering times `direct` when
/// `p.scatter.x < 0.5`. Returns F cos(theta_i).
pub fn marschner_scattered(
    p: &HairShadingParams,
    t: DVec3,
    l: DVec3,
    v: DVec3,
    color: DVec3,
    hairs: f64,
    direct: f64,
) -> DVec3 {
    let direct = direct.clamp(0.0, 1.0);
    if p.scatter.x < 0.5 {
        return direct * marschner(p, t, l, v, color);
    }
    let (t, l, v) = frame(t, l, v);
    let ang: Angles = angles(t, l, v);
    let alpha = p.lobes.x as f64;
    let beta = (p.lobes.y as f64).max(1e-3);
    let d_f = (p.scatter.y as f64).clamp(0.0, 1.0);
    let d_b = (p.scatter.z as f64).clamp(0.0, 1.0);
    let shifts = [alpha, -0.5 * alpha, -1.5 * alpha];
    let widths = [beta, 0.5 * beta, 2.0 * beta];
    let (b, s) = back_scatter(p, ang.cos_i, color);
    let n = hairs.max(0.0);
    let t_f = d_f * (n * b.a_f.max(DVec3::splat(1e-4)).map(f64::ln)).exp();
    let var_f = n * b.beta_f * b.beta_f;
    let inv_norm = 1.0 / norm(&ang);
    let f_back = b.big_a_b / (PI * PI);
    let lobe_g = |k: usize| {
        longitudinal3(
            ang.h,
            DVec3::splat(shifts[k]),
            widths[k] * widths[k] + var_f,
        )
    };
    let f_s_g = (lobe_g(0) * s.forward[0] + lobe_g(1) * s.forward[1] + lobe_g(2) * s.forward[2])
        * (inv_norm / PI);
    let f_s = marschner_bcsdf(p, &ang, color);
    let f = direct * (f_s + d_b * f_back)
        + (t_f - DVec3::splat(direct)).max(DVec3::ZERO) * d_f * (f_s_g + PI * d_b * f_back);
    f * ang.cos_i
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Prints the averages of the default fiber and of the light-blond one (a sanity check that
    /// they are attenuations: in (0, 1), forward larger for a light fiber).
    #[test]
    fn averages_are_attenuations() {
        let p = HairShadingParams::default();
        for color in [DVec3::ONE, DVec3::new(0.9, 0.75, 0.45), p.color()] {
            for cos_i in [1.0, 0.7, 0.2] {
                let (b, _) = back_scatter(&p, cos_i, color);
                eprintln!(
                    "color {color} cos_i {cos_i}: a_f {} a_b {} A_b {}",
                    b.a_f, b.a_b, b.big_a_b
                );
                assert!(b.a_f.min_element() > 0.0 && b.a_f.max_element() <= MAX_FORWARD);
                assert!(b.a_b.min_element() > 0.0 && (b.a_f + b.a_b).max_element() < 1.1);
            }
        }
    }
}
