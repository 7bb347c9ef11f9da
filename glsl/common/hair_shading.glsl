// Hair fiber shading: Kajiya-Kay with Scheuermann's shifted highlights, and Marschner's
// R / TT / TRT model with Karis's real-time azimuthal fits. Pure functions, no bindings.
// Mirrored in f64 by `src/render/shading.rs`; `tests/shading.rs` checks the two agree.
//
// Drop-in use (fragment shader; the caller owns the uniform block, the light and the shadow):
//
//     #include "hair_shading.glsl"
//     layout(set = 0, binding = N, std140) uniform HairShading { HairShadingParams shading; };
//     vec3 kk = kajiya_kay(shading, T, N, L, V, color, strand_shift);
//     vec3 m = marschner(shading, T, L, V, color);
//     // or, with a runtime switch (model = render::shading::ShadingModel::index()):
//     vec3 f = hair_shade(model, shading, T, N, L, V, color, strand_shift);
//     out_rgb = f * light_color * shadow + hair_ambient(shading, color);
//
// Arguments, all world space; none needs to be normalized:
//   T  hair tangent, root -> tip (sign matters for the Marschner shifts: sin(theta) = dot(w, T))
//   N  Kajiya-Kay shift direction: the ribbon normal or the strand bitangent
//   L  surface -> light, V  surface -> eye, color  linear fiber color (rgb in 0..1)
//   strand_shift  per-strand extra tangent shift (e.g. noise in -0.1..0.1), 0 if none
// Zero-length vectors get safe fallbacks, so the result is finite for T || L, T || V, L = -V,
// T = 0 and grazing angles. The result is a radiance factor: multiply by the light's color
// (radiance, or intensity / distance^2) and the shadowing. HAIR_SHADING_FLAT returns `color`
// unlit (skip the light for it). Marschner is a physical single-fiber albedo, much darker than
// Kajiya-Kay's unit diffuse away from its highlights: expect a brighter light (vkhair uses pi^2,
// ShadingModel::default_light_gain). Multiple scattering: marschner_scattered() in
// hair_scattering.glsl.
//
// Parameters (`render::shading::HairShadingParams`, std140/std430: six vec4, 96 bytes). Angles
// are in radians.
//   base_color  rgb: default fiber color (callers may pass a per-strand color instead); a: unused
//   lobes       x: alpha_R, longitudinal shift of R (cuticle tilt, -10..-5 deg; TT uses
//                  -alpha_R/2, TRT -3 alpha_R/2, Marschner 2003 table 1)
//               y: beta_R, longitudinal width of R (5..10 deg; TT beta_R/2, TRT 2 beta_R)
//               z: unused (Karis's azimuthal fits have a fixed width), keep 0
//               w: eta, index of refraction of the fiber (1.55)
//   weights     Marschner only. x: R, y: TT, z: TRT, w: diffuse / multiple-scattering albedo
//                  (the lobes alone scatter <= ~1.0 of the light a white fiber intercepts)
//   kajiya      x: primary tangent shift, y: secondary shift (Scheuermann 2004; along N),
//               z: primary exponent, w: secondary exponent
//   extra       x: ambient fraction for hair_ambient() (the thesis's 0.1), y: Kajiya-Kay diffuse
//                  weight, z: Kajiya-Kay primary highlight weight, w: secondary highlight weight
//   scatter     Marschner's multiple scattering (common/hair_scattering.glsl). x: 1 = dual
//                  scattering on, 0 = single scattering times the shadowing; y: d_f, z: d_b,
//                  Zinke's forward and backward density factors (0.7); w: unused
#ifndef HAIR_SHADING_GLSL
#define HAIR_SHADING_GLSL

struct HairShadingParams {
    vec4 base_color;
    vec4 lobes;
    vec4 weights;
    vec4 kajiya;
    vec4 extra;
    vec4 scatter;
};

#define HAIR_SHADING_FLAT 0
#define HAIR_SHADING_KAJIYA_KAY 1
#define HAIR_SHADING_MARSCHNER 2

const float HAIR_PI = 3.14159265358979;
// Squared length below which a vector counts as zero (|v| < 1e-6).
const float HAIR_MIN_LEN2 = 1e-12;
// Floor of cos(theta_d) (cos 89.4 deg): bounds 1 / cos^2 and the in-fiber path lengths.
const float HAIR_MIN_COS = 1e-2;

vec3 safe_normalize(vec3 v, vec3 fallback) {
    float len2 = dot(v, v);
    return len2 > HAIR_MIN_LEN2 ? v * inversesqrt(len2) : fallback;
}

// A unit vector perpendicular to the unit vector n (Duff et al. 2017, "Building an Orthonormal
// Basis, Revisited"): the fallback for a zero-length tangent or a projection onto the normal
// plane that vanishes.
vec3 hair_perpendicular(vec3 n) {
    float s = n.z >= 0.0 ? 1.0 : -1.0;
    float a = -1.0 / (s + n.z);
    return vec3(1.0 + s * n.x * n.x * a, s * n.x * n.y * a, -s * n.x);
}

// Normalizes V, L and T with fallbacks: no eye -> +z, no light -> the eye, no tangent -> a
// tangent across the view (the fiber seen broadside).
void hair_frame(inout vec3 T, inout vec3 L, inout vec3 V) {
    V = safe_normalize(V, vec3(0.0, 0.0, 1.0));
    L = safe_normalize(L, V);
    T = safe_normalize(T, hair_perpendicular(V));
}

// |w - (w.T)T|: the sine of the angle between unit w and T, i.e. cos(theta) for sin(theta) =
// w.T. The projection keeps full precision near T || w, where sqrt(1 - dot^2) loses half the
// digits to cancellation.
float hair_sin_to(vec3 w, vec3 T) {
    return length(w - dot(w, T) * T);
}

vec3 hair_ambient(HairShadingParams p, vec3 color) {
    return p.extra.x * color;
}

// Kajiya & Kay 1989 diffuse, sin(T, L) (the fiber's foreshortening, not a surface-normal
// cosine), plus Scheuermann 2004's two highlights sin(T', H)^exponent with the tangent shifted
// along N: T' = normalize(T + shift N). The secondary highlight is tinted by the hair color.
vec3 kajiya_kay(HairShadingParams p, vec3 T, vec3 N_or_B, vec3 L, vec3 V, vec3 color,
                float strand_shift) {
    hair_frame(T, L, V);
    vec3 N = safe_normalize(N_or_B, hair_perpendicular(T));
    // L = -V has no half vector; H = T there (no unshifted highlight, no NaN).
    vec3 H = safe_normalize(L + V, T);
    vec3 t1 = safe_normalize(T + (p.kajiya.x + strand_shift) * N, T);
    vec3 t2 = safe_normalize(T + (p.kajiya.y + strand_shift) * N, T);
    // max(.., 1e-20): pow(0, e) is exp2(e * log2(0)), NaN for e = 0; negative exponents count
    // as 0 (they would turn the dark side into infinity).
    float spec1 = pow(max(hair_sin_to(H, t1), 1e-20), max(p.kajiya.z, 0.0));
    float spec2 = pow(max(hair_sin_to(H, t2), 1e-20), max(p.kajiya.w, 0.0));
    float diffuse = hair_sin_to(L, T);
    return p.extra.y * diffuse * color + p.extra.z * spec1 + p.extra.w * spec2 * color;
}

// Schlick's Fresnel with F0 from eta.
float hair_fresnel(float f0, float cos_theta) {
    float m = clamp(1.0 - cos_theta, 0.0, 1.0);
    float m2 = m * m;
    return f0 + (1.0 - f0) * m2 * m2 * m;
}

// Longitudinal lobe M_p: a Gaussian of width beta in theta_h - alpha (Marschner 2003), halved
// so that it has unit area over theta_o (d theta_h = d theta_o / 2). `h` = (cos, sin)(theta_h).
// theta_h - alpha comes from rotating h by -alpha before the atan, so that the angle keeps its
// relative precision near the peak (drivers' atan is only good to ~1e-5 relative; a difference
// of two such angles would not be, and a narrow lobe amplifies that error by x^2 / beta^2).
float hair_longitudinal(vec2 h, float alpha, float beta) {
    float ca = cos(alpha);
    float sa = sin(alpha);
    float x = atan(h.y * ca - h.x * sa, h.x * ca + h.y * sa);
    return exp(-0.5 * x * x / (beta * beta)) / (2.0 * sqrt(2.0 * HAIR_PI) * beta);
}

// Marschner et al. 2003 with Karis 2016 ("Physically Based Hair Shading in Unreal") azimuthal
// terms. Returns f * cos(theta_i): the BCSDF f times the fiber's foreshortening, where
//   f = sum_p w_p M_p(theta_h) N_p(phi) A_p / max(cos^2 theta_d, cos^2 theta_i, cos^2 theta_o,
//       HAIR_MIN_COS^2) + weights.w * color / pi^2
// with sin(theta) = dot(w, T) for w = L (i) and V (o), theta_h = (theta_i + theta_o) / 2,
// theta_d = (theta_o - theta_i) / 2 and phi the azimuth between L and V around T.
// Normalization: M_p is a Gaussian in theta_h - alpha_p of width beta_p, halved to unit area
// over theta_o. Marschner divides by cos^2 theta_d, which cancels cos theta_i cos theta_o on the
// unshifted specular cone but creates up to 60% energy at grazing angles once the lobes are
// shifted. Dividing by the largest squared cosine is the same on that cone and keeps
// f cos^2 theta_o <= w M N A, so the albedo (integral of f cos(theta_o) over all V) is at most
// A_R + A_TT + A_TRT + weights.w (Karis's N_p integrate to <= ~1). f stays symmetric in L and V
// (reciprocal), which costs energy instead at negative theta_i (albedo ~0.3..1.0 by angle).
//   N_R = cos(phi/2) / 4, A_R = F(cos of half the angle between L and V)
//   N_TT = exp(-3.65 cos phi - 3.98), A_TT = (1 - F(cos theta_d sqrt(1 - h^2)))^2 T_TT, with
//       Karis's h = cos(phi/2) (1 + a (0.6 - 0.8 cos phi)), a = 1 / eta' (Bravais index)
//   N_TRT = exp(17 cos phi - 16.78), A_TRT = (1 - f)^2 f T_TRT, f = F(cos theta_d / 2)
//   F = Schlick with F0 = ((eta - 1) / (eta + 1))^2
// Absorption follows Karis: sigma_a = -ln(color) / 4 per fiber radius, the TT path is
// 2 cos(gamma_t) / cos(theta_d) radii and the TRT path 3.2 / cos(theta_d), so T_TT =
// color^(cos(gamma_t) / (2 cos theta_d)) and T_TRT = color^(0.8 / cos theta_d); colors are
// clamped to >= 1e-4 and cos(theta_d) to >= HAIR_MIN_COS first.
// The diffuse term stands for light scattered between fibers: a normalized Kajiya diffuse,
// weights.w * color * cos(theta_i) / pi^2 returned, of albedo weights.w * color.
// The angles of one (T, L, V) that the Marschner lobes depend on, after hair_frame().
struct HairAngles {
    float cos_i;         // cos(theta_i), 0 within 1e-6 of the fiber axis
    float cos_o;         // cos(theta_o)
    float cos_d;         // cos(theta_d)
    vec2 h;              // (cos, sin)(theta_h)
    float cos_phi;       // azimuth between L and V around T
    float cos_half_phi;  // cos(phi / 2)
    float cos_half_lv;   // cos of half the angle between L and V
};

HairAngles hair_angles(vec3 T, vec3 L, vec3 V) {
    HairAngles a;
    float sin_i = clamp(dot(L, T), -1.0, 1.0);
    float sin_o = clamp(dot(V, T), -1.0, 1.0);
    vec3 lp = L - sin_i * T;
    vec3 vp = V - sin_o * T;
    // Directions within 1e-6 of the fiber axis count as along it (the threshold of
    // safe_normalize): f32 cannot resolve them, and at L = T, V = -T the result would otherwise
    // be rounding noise times 1 / HAIR_MIN_COS^2.
    a.cos_i = dot(lp, lp) > HAIR_MIN_LEN2 ? length(lp) : 0.0;
    a.cos_o = dot(vp, vp) > HAIR_MIN_LEN2 ? length(vp) : 0.0;
    // (cos, sin)(theta_i) + (cos, sin)(theta_o) = 2 cos(theta_d) (cos, sin)(theta_h): no inverse
    // trigonometry and no cancellation, even at theta_d = 90 deg.
    vec2 hsum = vec2(a.cos_i + a.cos_o, sin_i + sin_o);
    float hlen = length(hsum);
    a.cos_d = min(0.5 * hlen, 1.0);
    a.h = hlen > 1e-6 ? hsum / hlen : vec2(1.0, 0.0);  // L = T, V = -T: theta_h = 0

    vec3 perp = hair_perpendicular(T);
    vec3 lpn = safe_normalize(lp, perp);
    vec3 vpn = safe_normalize(vp, perp);
    a.cos_phi = clamp(dot(lpn, vpn), -1.0, 1.0);
    a.cos_half_phi = min(0.5 * length(lpn + vpn), 1.0);
    a.cos_half_lv = min(0.5 * length(L + V), 1.0);
    return a;
}

// The lobes' attenuation times azimuthal distribution, A_p N_p (no longitudinal lobe, no lobe
// weight), at cos(theta_d) and azimuth phi: R is white (a float), TT and TRT are tinted.
struct HairLobes {
    float r;
    vec3 tt;
    vec3 trt;
};

// `ln_color` = log of the clamped fiber color (-4 sigma_a per radius), see marschner().
HairLobes hair_lobes(float eta, float cos_d, float cos_phi, float cos_half_phi, float cos_half_lv,
                     vec3 ln_color) {
    float f0 = (eta - 1.0) / (eta + 1.0);
    f0 *= f0;
    float inv_cos_d = 1.0 / max(cos_d, HAIR_MIN_COS);
    HairLobes l;
    // R: reflection at the cuticle.
    l.r = 0.25 * cos_half_phi * hair_fresnel(f0, cos_half_lv);
    // TT: transmission through the fiber. 1 / eta' = cos(theta_d) / sqrt(eta^2 - sin^2
    // theta_d); the floor only matters for eta = 1.
    float a = cos_d / sqrt(max(eta * eta - 1.0 + cos_d * cos_d, 1e-8));
    float hh = cos_half_phi * (1.0 + a * (0.6 - 0.8 * cos_phi));
    float f_tt = hair_fresnel(f0, cos_d * sqrt(max(1.0 - hh * hh, 0.0)));
    vec3 t_tt = exp(ln_color * (0.5 * sqrt(max(1.0 - hh * hh * a * a, 0.0)) * inv_cos_d));
    l.tt = exp(-3.65 * cos_phi - 3.98) * (1.0 - f_tt) * (1.0 - f_tt) * t_tt;
    // TRT: internal reflection, the tinted secondary highlight.
    float f_trt = hair_fresnel(f0, 0.5 * cos_d);
    vec3 t_trt = exp(ln_color * (0.8 * inv_cos_d));
    l.trt = exp(17.0 * cos_phi - 16.78) * (1.0 - f_trt) * (1.0 - f_trt) * f_trt * t_trt;
    return l;
}

// The denominator of the BCSDF (see marschner()).
float hair_norm(HairAngles a) {
    return max(max(a.cos_d * a.cos_d, HAIR_MIN_COS * HAIR_MIN_COS),
               max(a.cos_i * a.cos_i, a.cos_o * a.cos_o));
}

vec3 hair_ln_color(vec3 color) {
    return log(clamp(color, vec3(1e-4), vec3(1.0)));
}

// The single-scattering BCSDF f of marschner() (without the foreshortening cos(theta_i)).
vec3 marschner_bcsdf(HairShadingParams p, HairAngles a, vec3 color) {
    float eta = max(p.lobes.w, 1.0);
    float alpha = p.lobes.x;
    float beta = max(p.lobes.y, 1e-3);
    HairLobes l = hair_lobes(eta, a.cos_d, a.cos_phi, a.cos_half_phi, a.cos_half_lv,
                             hair_ln_color(color));
    float m_r = hair_longitudinal(a.h, alpha, beta);
    float m_tt = hair_longitudinal(a.h, -0.5 * alpha, 0.5 * beta);
    float m_trt = hair_longitudinal(a.h, -1.5 * alpha, 2.0 * beta);
    return (p.weights.x * m_r * l.r + p.weights.y * m_tt * l.tt + p.weights.z * m_trt * l.trt)
               / hair_norm(a)
           + p.weights.w * color / (HAIR_PI * HAIR_PI);
}

vec3 marschner(HairShadingParams p, vec3 T, vec3 L, vec3 V, vec3 color) {
    hair_frame(T, L, V);
    HairAngles a = hair_angles(T, L, V);
    return marschner_bcsdf(p, a, color) * a.cos_i;
}

// One entry point for a runtime model switch; flat is the unlit color.
vec3 hair_shade(int model, HairShadingParams p, vec3 T, vec3 N_or_B, vec3 L, vec3 V, vec3 color,
                float strand_shift) {
    if (model == HAIR_SHADING_KAJIYA_KAY) {
        return kajiya_kay(p, T, N_or_B, L, V, color, strand_shift);
    }
    if (model == HAIR_SHADING_MARSCHNER) {
        return marschner(p, T, L, V, color);
    }
    return color;
}

#endif
