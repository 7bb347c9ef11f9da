// Multiple scattering for Marschner hair: Zinke, Yuksel, Weber & Keyser 2008, "Dual scattering
// approximation for fast multiple scattering in hair". Pure functions, no bindings; mirrored in
// f64 by `src/render/scattering.rs` (`tests/shading.rs` checks the two agree).
//
// Light reaching a fiber inside the hair volume either arrives directly (the fraction `direct`
// of it that no hair blocks) or has been scattered forward through `hairs` fibers on its way
// from the light (the *global* term): each forward scattering keeps a_f of it and widens its
// longitudinal spread by beta_f^2, so T_f = d_f a_f^n and sigma_f^2 = n beta_f^2. Around the
// fiber, neighbours scatter light back (the *local* term): the geometric series of back and
// forward scatterings gives the back-scattered fraction A_b = A_1 + A_3 (Zinke's eqs.). Then
//   F = direct (f_s + d_b f_back) + max(T_f - direct, 0) d_f (f_s^G + pi d_b f_back^G)
// returned times cos(theta_i), where f_s is marschner()'s BCSDF, f_s^G the lobes widened by
// sigma_f^2 with the forward-averaged azimuthal a_f,p / pi, and f_back the back scattering.
//
// Choices that differ from the paper, where it leaves them open:
// - a_f, a_b (per lobe) and the attenuation-weighted lobe shifts alpha_f,b and widths beta_f,b
//   are not tables: they are integrated per call over phi by a 16-point midpoint rule on the
//   specular cone theta_o = -theta_i (so theta_d = theta_i), from the same A_p N_p as the single
//   scattering (hair_lobes), forward = |phi| > pi / 2. They depend on the fiber color, which is
//   per strand.
// - f_back is diffuse, A_b / pi^2 (a normalized Kajiya diffuse of albedo A_b, like
//   weights.w's term), not Zinke's lobe shifted by Delta_b and widened to sigma_b: his series for
//   Delta_b grows as alpha_f 2 / (1 - a_f^2), 30 to 55 deg for light fibers (a_f ~ 0.9), which
//   puts the lobe's center past theta_o = 90 deg, so the energy A_b that the term returns would
//   mostly leave the sphere (measured: a white fiber's back albedo 0.1 for A_b = 0.55). The
//   spread of the back-scattered light (sigma_b ~ 20 deg, plus sigma_f) is wide anyway; f_back^G
//   = f_back for the same reason.
// - a_f is clamped to <= HAIR_MAX_FORWARD: Zinke's series diverge at a_f = 1 (a white fiber
//   that only scatters forward).
// The caller passes `hairs` and `direct` from its shadow maps (common/shadows.glsl,
// hair_light_terms), the fiber color (the requested volume color through HAIR_FIBER_COLOR
// below) and applies opaque occluders (the head) itself.
#extension GL_EXT_control_flow_attributes : require
#ifndef HAIR_SCATTERING_GLSL
#define HAIR_SCATTERING_GLSL
#include "hair_shading.glsl"

const int HAIR_SCATTER_STEPS = 16;
const float HAIR_MAX_FORWARD = 0.95;

// The hair color as the volume's (render::volume_color, which documents the mapping): the
// fiber color whose dual-scattered volume back-scatters color c, from a table of 64 values of
// ln(fiber color) at c = (k / 63)^2 (four per vec4), interpolated linearly in sqrt(c). A
// macro, so that the table is read where it lives (frame.hair_volume, a probe's buffer): a
// function would take the array by value, which a CPU driver copies into per-lane memory for
// the indexed reads.
const int HAIR_VOLUME_ENTRIES = 64;
#define HAIR_VOLUME_LN(table, k) (table)[(k) >> 2][(k) & 3]
// The table interval of each channel of c.
vec3 hair_volume_position(vec3 c) {
    return sqrt(clamp(c, 0.0, 1.0)) * float(HAIR_VOLUME_ENTRIES - 1);
}
ivec3 hair_volume_index(vec3 c) {
    return min(ivec3(hair_volume_position(c)), ivec3(HAIR_VOLUME_ENTRIES - 2));
}
// exp of the ln values lo (at interval start i) and hi (at i + 1) interpolated at c.
vec3 hair_volume_mix(vec3 c, ivec3 i, vec3 lo, vec3 hi) {
    vec3 w = hair_volume_position(c) - vec3(i);
    return exp(lo + w * (hi - lo));
}
// `i` = hair_volume_index(c), computed once by the caller.
#define HAIR_FIBER_COLOR(table, c, i)                                                            \
    hair_volume_mix(c, i,                                                                        \
                    vec3(HAIR_VOLUME_LN(table, i.x), HAIR_VOLUME_LN(table, i.y),                 \
                         HAIR_VOLUME_LN(table, i.z)),                                            \
                    vec3(HAIR_VOLUME_LN(table, i.x + 1), HAIR_VOLUME_LN(table, i.y + 1),         \
                         HAIR_VOLUME_LN(table, i.z + 1)))

// Average forward (f_*) and backward (b_*) scattering of each lobe, A_p N_p integrated over the
// forward and backward half of phi, lobe weights applied.
struct HairAverages {
    vec3 f_r;
    vec3 f_tt;
    vec3 f_trt;
    vec3 b_r;
    vec3 b_tt;
    vec3 b_trt;
};

HairAverages hair_averages(HairShadingParams p, float cos_i, vec3 ln_color) {
    float eta = max(p.lobes.w, 1.0);
    float cos_d = max(cos_i, HAIR_MIN_COS);
    float sin2 = 1.0 - cos_d * cos_d;
    // Both signs of phi: twice the step.
    float dphi = 2.0 * HAIR_PI / float(HAIR_SCATTER_STEPS);
    HairAverages s;
    s.f_r = vec3(0.0);
    s.f_tt = vec3(0.0);
    s.f_trt = vec3(0.0);
    s.b_r = vec3(0.0);
    s.b_tt = vec3(0.0);
    s.b_trt = vec3(0.0);
    // Unrolled, so phi and its cosines are constants: the backward half (phi < pi / 2) then
    // the forward half, each summed in increasing phi as the CPU reference does.
    [[unroll]] for (int k = 0; k < HAIR_SCATTER_STEPS; ++k) {
        float phi = (float(k) + 0.5) * HAIR_PI / float(HAIR_SCATTER_STEPS);
        float cos_phi = cos(phi);
        // On the specular cone L.V = cos^2(theta) cos(phi) - sin^2(theta).
        float lv = cos_d * cos_d * cos_phi - sin2;
        float cos_half_lv = min(sqrt(max(0.5 * (1.0 + lv), 0.0)), 1.0);
        HairLobes l = hair_lobes(eta, cos_d, cos_phi, cos(0.5 * phi), cos_half_lv, ln_color);
        vec3 r = vec3(p.weights.x * l.r * dphi);
        vec3 tt = p.weights.y * l.tt * dphi;
        vec3 trt = p.weights.z * l.trt * dphi;
        if (2 * k < HAIR_SCATTER_STEPS) {
            s.b_r += r;
            s.b_tt += tt;
            s.b_trt += trt;
        } else {
            s.f_r += r;
            s.f_tt += tt;
            s.f_trt += trt;
        }
    }
    return s;
}

// hair_longitudinal per channel: Gaussians of mean `shift` and variance `variance` (radians).
vec3 hair_longitudinal3(vec2 h, vec3 shift, vec3 variance) {
    vec3 v = max(variance, vec3(1e-6));
    return vec3(hair_longitudinal(h, shift.x, sqrt(v.x)), hair_longitudinal(h, shift.y, sqrt(v.y)),
                hair_longitudinal(h, shift.z, sqrt(v.z)));
}

// x / y with y floored at 1e-8 (a black or fully forward fiber).
vec3 hair_ratio(vec3 x, vec3 y) {
    return x / max(y, vec3(1e-8));
}

// Dual scattering (see the header): marschner() with the light that `hairs` fibers toward the
// light scatter forward and the neighbours scatter back. With p.scatter.x < 0.5 it is the single
// scattering times `direct`.
vec3 marschner_scattered(HairShadingParams p, vec3 T, vec3 L, vec3 V, vec3 color, float hairs,
                         float direct) {
    direct = clamp(direct, 0.0, 1.0);
    if (p.scatter.x < 0.5) {
        return direct * marschner(p, T, L, V, color);
    }
    hair_frame(T, L, V);
    HairAngles ang = hair_angles(T, L, V);
    vec3 ln_color = hair_ln_color(color);
    float alpha = p.lobes.x;
    float beta = max(p.lobes.y, 1e-3);
    float d_f = clamp(p.scatter.y, 0.0, 1.0);
    float d_b = clamp(p.scatter.z, 0.0, 1.0);
    // Lobe shifts and widths of R, TT, TRT (marschner()).
    vec3 shifts = vec3(alpha, -0.5 * alpha, -1.5 * alpha);
    vec3 widths = vec3(beta, 0.5 * beta, 2.0 * beta);

    HairAverages s = hair_averages(p, ang.cos_i, ln_color);
    vec3 fsum = s.f_r + s.f_tt + s.f_trt;
    vec3 a_f = min(fsum, vec3(HAIR_MAX_FORWARD));
    vec3 a_b = s.b_r + s.b_tt + s.b_trt;
    // The attenuation-weighted longitudinal width of forward scattering.
    vec3 beta_f = hair_ratio(s.f_r * widths.x + s.f_tt * widths.y + s.f_trt * widths.z, fsum);

    // Local back scattering (Zinke 2008, A_b = A_1 + A_3), diffuse (see the header).
    vec3 af2 = a_f * a_f;
    vec3 one = 1.0 - af2;
    vec3 big_a_b = a_b * af2 / one + a_b * a_b * a_b * af2 / (one * one * one);
    vec3 f_back = big_a_b / (HAIR_PI * HAIR_PI);

    // Global forward scattering through `hairs` fibers.
    float n = max(hairs, 0.0);
    vec3 t_f = d_f * exp(n * log(max(a_f, vec3(1e-4))));
    vec3 var_f = n * beta_f * beta_f;

    float inv_norm = 1.0 / hair_norm(ang);
    vec3 f_s_g = (hair_longitudinal3(ang.h, vec3(shifts.x), widths.x * widths.x + var_f) * s.f_r
                + hair_longitudinal3(ang.h, vec3(shifts.y), widths.y * widths.y + var_f) * s.f_tt
                + hair_longitudinal3(ang.h, vec3(shifts.z), widths.z * widths.z + var_f) * s.f_trt)
                * (inv_norm / HAIR_PI);
    vec3 f_s = marschner_bcsdf(p, ang, color);
    vec3 f = direct * (f_s + d_b * f_back)
           + max(t_f - direct, vec3(0.0)) * d_f * (f_s_g + HAIR_PI * d_b * f_back);
    return f * ang.cos_i;
}

#endif
