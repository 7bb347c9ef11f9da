//! Hair fiber shading models and their CPU reference.
//!
//! [`HairShadingParams`] mirrors the GLSL struct of `glsl/common/hair_shading.glsl`, and
//! [`kajiya_kay`] and [`marschner`] are the same math as the GLSL functions of those names, in
//! f64: `tests/shading.rs` runs the GLSL on the GPU and compares. The GLSL header documents the
//! parameters, the call and the choices (normalizations, absorption); the comments here only say
//! where the Rust differs (nowhere on purpose).
//!
//! References: Kajiya & Kay 1989, "Rendering fur with three dimensional textures"; Marschner et
//! al. 2003, "Light scattering from human hair fibers"; Scheuermann 2004, "Practical real-time
//! hair rendering and shading"; Karis 2016, "Physically Based Hair Shading in Unreal".

pub mod scattering;
pub mod volume_color;

use bytemuck::{Pod, Zeroable};
use glam::{DVec2, DVec3, Vec4};
use std::f64::consts::PI;

/// Mirrors `HairShadingParams` in `glsl/common/hair_shading.glsl`: six vec4, identical in
/// std140 and std430 (96 bytes). Angles in radians.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct HairShadingParams {
    /// rgb: linear fiber color; a: unused.
    pub base_color: Vec4,
    /// x: alpha_R (R lobe shift), y: beta_R (R lobe width), z: unused (0), w: eta.
    pub lobes: Vec4,
    /// Marschner only. x: R, y: TT, z: TRT, w: diffuse / multiple scattering (albedo).
    pub weights: Vec4,
    /// x: primary tangent shift, y: secondary shift, z: primary exponent, w: secondary.
    pub kajiya: Vec4,
    /// x: ambient fraction (`hair_ambient`), y: Kajiya-Kay diffuse weight, z: Kajiya-Kay
    /// primary highlight weight, w: Kajiya-Kay secondary (tinted) highlight weight.
    pub extra: Vec4,
    /// Marschner's multiple scattering ([`crate::render::shading::scattering`]). x: 1 = dual scattering, 0 =
    /// single scattering times the shadowing; y: d_f, z: d_b (Zinke's density factors).
    pub scatter: Vec4,
}

impl Default for HairShadingParams {
    /// Medium brown hair. Marschner: table 1 of Marschner 2003 (alpha_R = -7 deg, beta_R = 7.5
    /// deg), eta = 1.55, all three lobes, and a diffuse albedo of 0.05 so that a white fiber
    /// scatters at most ~1.02 of what it intercepts (raise it for a brighter body color at the
    /// cost of energy). Kajiya-Kay: Scheuermann-style highlights, the secondary shifted the other
    /// way and wider (exponents 80 and 20), full diffuse, highlights at 0.15 (white) and 0.25
    /// (tinted), so the white primary does not wash out strands standing off the scalp; ambient
    /// 0.1.
    fn default() -> Self {
        HairShadingParams {
            base_color: Vec4::new(0.42, 0.26, 0.14, 1.0),
            lobes: Vec4::new(-7f32.to_radians(), 7.5f32.to_radians(), 0.0, 1.55),
            weights: Vec4::new(1.0, 1.0, 1.0, 0.05),
            kajiya: Vec4::new(0.1, -0.15, 80.0, 20.0),
            extra: Vec4::new(0.1, 1.0, 0.15, 0.25),
            scatter: Vec4::new(1.0, 0.7, 0.7, 0.0),
        }
    }
}

/// How hair fragments are lit; `index()` is the GLSL `HAIR_SHADING_*` value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, clap::ValueEnum)]
pub enum ShadingModel {
    /// The fiber color, unlit.
    Flat,
    /// Kajiya-Kay on the strand tangent with Scheuermann's two shifted highlights.
    #[default]
    KajiyaKay,
    /// Marschner's R, TT and TRT lobes (Karis's azimuthal fits), with multiple scattering.
    Marschner,
}

impl ShadingModel {
    /// Every model, in the command line's order.
    pub const ALL: [ShadingModel; 3] = [
        ShadingModel::Flat,
        ShadingModel::KajiyaKay,
        ShadingModel::Marschner,
    ];

    /// `HAIR_SHADING_FLAT` (0), `HAIR_SHADING_KAJIYA_KAY` (1), `HAIR_SHADING_MARSCHNER` (2).
    pub fn index(self) -> u32 {
        self as u32
    }

    /// The default light gain on hair for this model. Kajiya-Kay's diffuse is `color x sin`
    /// with unit weight, an energy-normalized fiber diffuse of albedo 1 is `sin / pi^2`
    /// (Marschner's `weights.w` term), so Marschner gets pi^2: a white fiber diffuse then
    /// reads as bright as Kajiya-Kay's (the single and multiple scattering are normalized the
    /// same way).
    pub fn default_light_gain(self) -> f32 {
        match self {
            ShadingModel::Marschner => std::f32::consts::PI * std::f32::consts::PI,
            _ => 1.0,
        }
    }
}

display_as_value_name!(ShadingModel);

/// Squared length below which a vector counts as zero (GLSL `HAIR_MIN_LEN2`).
const MIN_LEN2: f64 = 1e-12;
/// Floor of cos(theta_d) (GLSL `HAIR_MIN_COS`).
const MIN_COS: f64 = 1e-2;

/// `v` normalized, or `fallback` (returned as is) when `|v| < 1e-6`.
pub fn safe_normalize(v: DVec3, fallback: DVec3) -> DVec3 {
    let len2 = v.dot(v);
    if len2 > MIN_LEN2 {
        v / len2.sqrt()
    } else {
        fallback
    }
}

/// A unit vector perpendicular to unit `n` (Duff et al. 2017).
fn perpendicular(n: DVec3) -> DVec3 {
    let s = if n.z >= 0.0 { 1.0 } else { -1.0 };
    let a = -1.0 / (s + n.z);
    DVec3::new(1.0 + s * n.x * n.x * a, s * n.x * n.y * a, -s * n.x)
}

pub(crate) fn frame(t: DVec3, l: DVec3, v: DVec3) -> (DVec3, DVec3, DVec3) {
    let v = safe_normalize(v, DVec3::Z);
    let l = safe_normalize(l, v);
    let t = safe_normalize(t, perpendicular(v));
    (t, l, v)
}

/// sin of the angle between unit `w` and `t` (= cos(theta) of `w`), by projection.
fn sin_to(w: DVec3, t: DVec3) -> f64 {
    (w - w.dot(t) * t).length()
}

fn rgb(v: Vec4) -> DVec3 {
    v.truncate().as_dvec3()
}

/// The ambient term the caller adds once per fragment (GLSL `hair_ambient`).
pub fn hair_ambient(p: &HairShadingParams, color: DVec3) -> DVec3 {
    p.extra.x as f64 * color
}

/// Kajiya & Kay 1989 diffuse plus Scheuermann 2004's two shifted highlights (GLSL `kajiya_kay`).
pub fn kajiya_kay(
    p: &HairShadingParams,
    t: DVec3,
    n_or_b: DVec3,
    l: DVec3,
    v: DVec3,
    color: DVec3,
    strand_shift: f64,
) -> DVec3 {
    let (t, l, v) = frame(t, l, v);
    let k = p.kajiya.as_dvec4();
    let w = p.extra.as_dvec4();
    let n = safe_normalize(n_or_b, perpendicular(t));
    let h = safe_normalize(l + v, t);
    let t1 = safe_normalize(t + (k.x + strand_shift) * n, t);
    let t2 = safe_normalize(t + (k.y + strand_shift) * n, t);
    let spec1 = sin_to(h, t1).max(1e-20).powf(k.z.max(0.0));
    let spec2 = sin_to(h, t2).max(1e-20).powf(k.w.max(0.0));
    let diffuse = sin_to(l, t);
    w.y * diffuse * color + DVec3::splat(w.z * spec1) + w.w * spec2 * color
}

fn fresnel(f0: f64, cos_theta: f64) -> f64 {
    let m = (1.0 - cos_theta).clamp(0.0, 1.0);
    f0 + (1.0 - f0) * m.powi(5)
}

/// Unit-area-over-theta_o Gaussian in theta_h - alpha; `h` = (cos, sin)(theta_h).
pub(crate) fn longitudinal(h: DVec2, alpha: f64, beta: f64) -> f64 {
    let (sa, ca) = alpha.sin_cos();
    let x = (h.y * ca - h.x * sa).atan2(h.x * ca + h.y * sa);
    (-0.5 * x * x / (beta * beta)).exp() / (2.0 * (2.0 * PI).sqrt() * beta)
}

/// The angles the Marschner lobes depend on (GLSL `HairAngles`), of a normalized frame.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Angles {
    pub cos_i: f64,
    pub cos_o: f64,
    pub cos_d: f64,
    pub h: DVec2,
    pub cos_phi: f64,
    pub cos_half_phi: f64,
    pub cos_half_lv: f64,
}

/// GLSL `hair_angles`; `t`, `l`, `v` as [`frame`] returns them.
pub(crate) fn angles(t: DVec3, l: DVec3, v: DVec3) -> Angles {
    let sin_i = l.dot(t).clamp(-1.0, 1.0);
    let sin_o = v.dot(t).clamp(-1.0, 1.0);
    let lp = l - sin_i * t;
    let vp = v - sin_o * t;
    let axis_snap = |w: DVec3| if w.dot(w) > MIN_LEN2 { w.length() } else { 0.0 };
    let (cos_i, cos_o) = (axis_snap(lp), axis_snap(vp));
    let hsum = DVec2::new(cos_i + cos_o, sin_i + sin_o);
    let hlen = hsum.length();
    let perp = perpendicular(t);
    let lpn = safe_normalize(lp, perp);
    let vpn = safe_normalize(vp, perp);
    Angles {
        cos_i,
        cos_o,
        cos_d: (0.5 * hlen).min(1.0),
        h: if hlen > 1e-6 { hsum / hlen } else { DVec2::X },
        cos_phi: lpn.dot(vpn).clamp(-1.0, 1.0),
        cos_half_phi: (0.5 * (lpn + vpn).length()).min(1.0),
        cos_half_lv: (0.5 * (l + v).length()).min(1.0),
    }
}

/// A_p N_p of the three lobes (GLSL `HairLobes`): R white, TT and TRT tinted.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Lobes {
    pub r: f64,
    pub tt: DVec3,
    pub trt: DVec3,
}

/// GLSL `hair_lobes`.
pub(crate) fn lobes(
    eta: f64,
    cos_d: f64,
    cos_phi: f64,
    cos_half_phi: f64,
    cos_half_lv: f64,
    ln_color: DVec3,
) -> Lobes {
    let f0 = ((eta - 1.0) / (eta + 1.0)).powi(2);
    let inv_cos_d = 1.0 / cos_d.max(MIN_COS);
    let r = 0.25 * cos_half_phi * fresnel(f0, cos_half_lv);
    let a = cos_d / (eta * eta - 1.0 + cos_d * cos_d).max(1e-8).sqrt();
    let hh = cos_half_phi * (1.0 + a * (0.6 - 0.8 * cos_phi));
    let f_tt = fresnel(f0, cos_d * (1.0 - hh * hh).max(0.0).sqrt());
    let t_tt = (ln_color * (0.5 * (1.0 - hh * hh * a * a).max(0.0).sqrt() * inv_cos_d)).exp();
    let tt = (-3.65 * cos_phi - 3.98).exp() * (1.0 - f_tt).powi(2) * t_tt;
    let f_trt = fresnel(f0, 0.5 * cos_d);
    let t_trt = (ln_color * (0.8 * inv_cos_d)).exp();
    let trt = (17.0 * cos_phi - 16.78).exp() * (1.0 - f_trt).powi(2) * f_trt * t_trt;
    Lobes { r, tt, trt }
}

/// GLSL `hair_norm`: the BCSDF's denominator.
pub(crate) fn norm(a: &Angles) -> f64 {
    (a.cos_d * a.cos_d)
        .max(MIN_COS * MIN_COS)
        .max(a.cos_i * a.cos_i)
        .max(a.cos_o * a.cos_o)
}

/// GLSL `hair_ln_color`: -4 sigma_a per fiber radius.
pub(crate) fn ln_color(color: DVec3) -> DVec3 {
    color.clamp(DVec3::splat(1e-4), DVec3::ONE).map(f64::ln)
}

/// GLSL `marschner_bcsdf`: the single-scattering BCSDF f.
pub(crate) fn marschner_bcsdf(p: &HairShadingParams, a: &Angles, color: DVec3) -> DVec3 {
    let lobes_p = p.lobes.as_dvec4();
    let w = p.weights.as_dvec4();
    let eta = lobes_p.w.max(1.0);
    let (alpha, beta) = (lobes_p.x, lobes_p.y.max(1e-3));
    let l = lobes(
        eta,
        a.cos_d,
        a.cos_phi,
        a.cos_half_phi,
        a.cos_half_lv,
        ln_color(color),
    );
    let m_r = longitudinal(a.h, alpha, beta);
    let m_tt = longitudinal(a.h, -0.5 * alpha, 0.5 * beta);
    let m_trt = longitudinal(a.h, -1.5 * alpha, 2.0 * beta);
    (DVec3::splat(w.x * m_r * l.r) + w.y * m_tt * l.tt + w.z * m_trt * l.trt) / norm(a)
        + w.w * color / (PI * PI)
}

/// Marschner et al. 2003 with Karis 2016's azimuthal terms: the BCSDF times cos(theta_i)
/// (GLSL `marschner`; see its comment for the exact model).
pub fn marschner(p: &HairShadingParams, t: DVec3, l: DVec3, v: DVec3, color: DVec3) -> DVec3 {
    let (t, l, v) = frame(t, l, v);
    let a = angles(t, l, v);
    marschner_bcsdf(p, &a, color) * a.cos_i
}

/// The GLSL `hair_shade` switch: flat returns `color`.
#[allow(clippy::too_many_arguments)]
pub fn shade(
    model: ShadingModel,
    p: &HairShadingParams,
    t: DVec3,
    n_or_b: DVec3,
    l: DVec3,
    v: DVec3,
    color: DVec3,
    strand_shift: f64,
) -> DVec3 {
    match model {
        ShadingModel::Flat => color,
        ShadingModel::KajiyaKay => kajiya_kay(p, t, n_or_b, l, v, color, strand_shift),
        ShadingModel::Marschner => marschner(p, t, l, v, color),
    }
}

impl HairShadingParams {
    /// The default color as f64 rgb (what the test harness and CPU callers pass as `color`).
    pub fn color(&self) -> DVec3 {
        rgb(self.base_color)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn params_are_six_vec4_like_the_glsl_struct() {
        assert_eq!(std::mem::size_of::<HairShadingParams>(), 96);
        assert_eq!(bytemuck::bytes_of(&HairShadingParams::default()).len(), 96);
        assert_eq!(std::mem::offset_of!(HairShadingParams, scatter), 80);
        assert_eq!(std::mem::offset_of!(HairShadingParams, kajiya), 48);
    }

    #[test]
    fn model_names_round_trip() {
        use clap::ValueEnum;
        assert_eq!(ShadingModel::ALL.as_slice(), ShadingModel::value_variants());
        for m in ShadingModel::ALL {
            assert_eq!(ShadingModel::from_str(&m.to_string(), false), Ok(m));
        }
        assert_eq!(ShadingModel::KajiyaKay.to_string(), "kajiya-kay");
        assert_eq!(ShadingModel::Marschner.index(), 2);
        assert!(ShadingModel::from_str("phong", false).is_err());
    }

    #[test]
    fn degenerate_inputs_stay_finite() {
        let p = HairShadingParams::default();
        let z = DVec3::ZERO;
        let (x, y) = (DVec3::X, DVec3::Y);
        for (t, l, v) in [
            (z, x, y),
            (x, x, y),
            (x, y, x),
            (x, x, -x),
            (x, y, -y),
            (z, z, z),
            (x, x, x),
        ] {
            let m = marschner(&p, t, l, v, p.color());
            let k = kajiya_kay(&p, t, z, l, v, p.color(), 0.0);
            assert!(m.is_finite() && k.is_finite(), "{t} {l} {v}: {m} {k}");
        }
    }
}
