//! The hair color as the color of the hair *volume* under multiple scattering, so that light
//! hair stays light: the fiber absorption is chosen so that the dual scattering model's back
//! scattering gives the requested color, as Chiang et al. 2016 ("A Practical and Controllable
//! Hair and Fur Model for Production Path Tracing", section 4.2) choose it for a path tracer.
//!
//! Why: Karis's absorption (`shading::ln_color`) makes `color` the tint of one pass through
//! one fiber, and multiple scattering compounds it: light-blond fibers (0.9, 0.75, 0.45) give a
//! volume that back-scatters (0.28, 0.18, 0.09), orange and dark, where Kajiya-Kay (whose
//! diffuse albedo is the color) shows the blond that was asked for.
//!
//! The mapping, per channel (they are independent): V(x) = a_b + d_b A_b at normal incidence
//! for a fiber of color x (Zinke's single and multiple back scattering, `scattering::
//! back_scatter`), from the black fiber's V_0 (x = 1e-4, the absorption's floor) to the white
//! fiber's V_1; the volume color c is the fiber whose V(x) = V_0 + c (V_1 - V_0). So white and
//! black are unchanged, and every color keeps its place between them. V increases with x, so
//! bisection inverts it. [`table`] holds ln x at c = (k / 63)^2, k = 0..63, for the current
//! shading parameters (the renderer uploads it with the frame, `frame.hair_volume`);
//! [`fiber_color`] interpolates it linearly in sqrt(c) (dense where ln x falls steeply toward
//! black: 1.9e-4 worst error in c, against 7e-3 for steps of c), as `HAIR_FIBER_COLOR` in
//! `glsl/common/hair_scattering.glsl` does. Only multiple scattering uses it: single
//! scattering keeps the per-fiber color (the thesis's model).

use crate::render::shading::scattering::back_scatter;
use crate::render::shading::HairShadingParams;
use glam::{DVec3, Vec4};

/// Values in the table (GLSL `HAIR_VOLUME_ENTRIES`), at volume colors (k / (ENTRIES - 1))^2.
pub const ENTRIES: usize = 64;
/// ln of the darkest fiber color (`shading::ln_color`'s floor of 1e-4).
const LN_BLACK: f64 = -9.210_340_371_976_184;

/// ln(fiber color) at volume colors (k / 63)^2, four per vec4 (std140 `vec4[16]`).
pub type VolumeTable = [Vec4; ENTRIES / 4];

/// V(x) of the module docs: what a fiber of color e^ln_x and its neighbours scatter back at
/// normal incidence, single plus Zinke's multiple back scattering weighted by d_b.
pub fn back_albedo(p: &HairShadingParams, ln_x: f64) -> f64 {
    let d_b = (p.scatter.z as f64).clamp(0.0, 1.0);
    let (b, _) = back_scatter(p, 1.0, DVec3::splat(ln_x.exp()));
    b.a_b.x + d_b * b.big_a_b.x
}

/// The table of the module docs for `p`. Without any tinted scattering (V_1 = V_0, e.g. TT and
/// TRT weighted 0) the color cannot be matched and the table is Karis's ln(c).
pub fn table(p: &HairShadingParams) -> VolumeTable {
    let (black, white) = (back_albedo(p, LN_BLACK), back_albedo(p, 0.0));
    let mut ln = [0.0f64; ENTRIES];
    for (k, value) in ln.iter_mut().enumerate() {
        let u = k as f64 / (ENTRIES - 1) as f64;
        let c = u * u;
        *value = if white - black <= 1e-9 {
            c.max(1e-4).ln()
        } else if k == 0 {
            LN_BLACK
        } else if k == ENTRIES - 1 {
            0.0
        } else {
            let target = black + c * (white - black);
            // 48 halvings of the 9.2 interval: below f32 precision.
            let (mut lo, mut hi) = (LN_BLACK, 0.0);
            for _ in 0..48 {
                let mid = 0.5 * (lo + hi);
                if back_albedo(p, mid) < target {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            0.5 * (lo + hi)
        };
    }
    std::array::from_fn(|i| {
        Vec4::new(
            ln[4 * i] as f32,
            ln[4 * i + 1] as f32,
            ln[4 * i + 2] as f32,
            ln[4 * i + 3] as f32,
        )
    })
}

/// ln(fiber color) entry `k` of the table.
fn entry(t: &VolumeTable, k: usize) -> f64 {
    t[k / 4][k % 4] as f64
}

/// GLSL `HAIR_FIBER_COLOR`: the fiber color whose volume has color `c` (clamped to 0..1), the
/// table's ln values interpolated linearly in sqrt(c).
pub fn fiber_color(t: &VolumeTable, c: DVec3) -> DVec3 {
    let channel = |c: f64| {
        let f = c.clamp(0.0, 1.0).sqrt() * (ENTRIES - 1) as f64;
        let i = (f as usize).min(ENTRIES - 2);
        let w = f - i as f64;
        (entry(t, i) + w * (entry(t, i + 1) - entry(t, i))).exp()
    };
    DVec3::new(channel(c.x), channel(c.y), channel(c.z))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table inverts the model: the fiber it gives back-scatters the asked-for share of the
    /// way from black to white (within the linear interpolation's error), it keeps black and
    /// white, and it grows with the color.
    #[test]
    fn the_table_inverts_the_back_scattering() {
        let p = HairShadingParams::default();
        let t = table(&p);
        let (black, white) = (back_albedo(&p, LN_BLACK), back_albedo(&p, 0.0));
        for k in 1..ENTRIES {
            assert!(entry(&t, k) > entry(&t, k - 1), "not increasing at {k}");
        }
        assert_eq!(fiber_color(&t, DVec3::ONE), DVec3::ONE);
        assert!((fiber_color(&t, DVec3::ZERO).x - 1e-4).abs() < 1e-8);
        let mut worst: f64 = 0.0;
        for i in 1..200 {
            let c = i as f64 / 200.0;
            let x = fiber_color(&t, DVec3::splat(c)).x;
            let v = (back_albedo(&p, x.ln()) - black) / (white - black);
            worst = worst.max((v - c).abs());
        }
        eprintln!("volume color error over 0..1: at most {worst:.2e} (of 1)");
        assert!(worst < 1e-3, "{worst}");
        // Light blond becomes a lighter fiber, and the volume's hue is kept.
        let blond = fiber_color(&t, DVec3::new(0.9, 0.75, 0.45));
        eprintln!("light-blond volume (0.9, 0.75, 0.45) <- fiber {blond:.4}");
        assert!(blond.x > 0.9 && blond.y > 0.75 && blond.z > 0.45);
    }

    #[test]
    fn the_table_is_a_std140_vec4_array() {
        assert_eq!(std::mem::size_of::<VolumeTable>(), 256);
    }
}
