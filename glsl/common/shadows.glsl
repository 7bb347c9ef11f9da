// Shadow lookups for the main pass: PCF and variance shadow maps over the head and hair depth,
// and deep opacity maps (Yuksel & Keyser 2008) for hair. Maps are made by render::shadow_pass.
// Lavapipe cannot filter depth formats, so PCF compares texels itself (explicit fetches or gathers).
#ifndef SHADOWS_GLSL
#define SHADOWS_GLSL
#include "frame.glsl"

layout(set = 0, binding = 1) uniform sampler2D shadow_head_depth;  // hardware depth, head only
layout(set = 0, binding = 2) uniform sampler2D shadow_hair_depth;  // hardware depth, hair only
layout(set = 0, binding = 3) uniform sampler2D shadow_moments;     // VSM: E[d], E[d^2], blurred
layout(set = 0, binding = 4) uniform sampler2D shadow_opacity;     // DOM: opacity at each layer end

// Hardware depth of the light's (Vulkan, [0, 1]) perspective projection to light-linear depth:
// 0 at the near plane, 1 at the far plane.
float light_linear(float z) {
    float n = frame.light_range.x, f = frame.light_range.y;
    float dist = n * f / max(f - z * (f - n), 1e-12);
    return (dist - n) / (f - n);
}

// The inverse of light_linear: the hardware depth at light-linear depth `linear`, or -1 (in
// front of every texel) at or before the eye. PCF compares a point's depth with each tap in
// hardware depth, so the conversion is done once per lookup, not once per tap: depth <=
// light_linear(z) + bias exactly when light_hardware(depth - bias) <= z (both are increasing).
float light_hardware(float linear) {
    float n = frame.light_range.x, f = frame.light_range.y;
    float dist = n + linear * (f - n);
    return dist <= 0.0 ? -1.0 : (f - n * f / dist) / (f - n);
}

// Light-map texel coordinates and light-linear depth of a world point; false outside the map's
// frustum sides. Points beyond the far plane are behind every occluder and clamp to it.
bool light_lookup(vec3 world, out vec2 uv, out float depth) {
    vec4 clip = frame.light_view_proj * vec4(world, 1.0);
    if (clip.w <= 0.0) {
        return false;
    }
    uv = clip.xy / clip.w * 0.5 + 0.5;
    float dist = dot(world - (frame.light_pos.xyz), frame.light_axis.xyz);
    depth = min((dist - frame.light_range.x) / (frame.light_range.y - frame.light_range.x), 1.0);
    return all(greaterThanEqual(uv, vec2(0.0))) && all(lessThanEqual(uv, vec2(1.0)));
}

// Fractions of PCF taps (a (2r+1)^2 texel square) where the point is in front of the head
// map + bias (x), of the hair map + bias (y), and of both (z). Both maps have the same size.
// Without `hair` (a constant at every call) the hair map is not read and y = z = x.
// The square is read 2x2 texels at a time by textureGather (clamp-to-edge sampler, as the
// clamped texel index of one tap at a time), ceil((2r+1)/2)^2 gathers per map instead of
// (2r+1)^2 fetches; the last row and column of gathers reach one texel past the square, which
// counts 0. The result is exactly that of the taps one by one.
vec3 pcf_taps(vec2 uv, float depth, float bias, bool hair) {
    ivec2 size = textureSize(shadow_head_depth, 0);
    vec2 texel = 1.0 / vec2(size);
    ivec2 center = ivec2(uv * vec2(size));
    int r = frame_pcf_radius();
    float reference = light_hardware(depth - bias);
    vec3 lit = vec3(0.0);
    for (int y = -r; y <= r; y += 2) {
        // Gather's components are the texels (x, y+1), (x+1, y+1), (x+1, y), (x, y) of the
        // 2x2 footprint whose lower corner is texel (x, y): sampled at the shared corner.
        float row_in = y + 1 <= r ? 1.0 : 0.0;
        for (int x = -r; x <= r; x += 2) {
            float col_in = x + 1 <= r ? 1.0 : 0.0;
            vec4 weight = vec4(row_in, row_in * col_in, col_in, 1.0);
            vec2 corner = vec2(center + ivec2(x + 1, y + 1)) * texel;
            vec4 in_head = step(vec4(reference), textureGather(shadow_head_depth, corner, 0));
            vec4 in_hair = hair ? step(vec4(reference), textureGather(shadow_hair_depth, corner, 0))
                                : vec4(1.0);
            lit += vec3(dot(in_head, weight), dot(in_hair, weight), dot(in_head * in_hair, weight));
        }
    }
    return lit / float((2 * r + 1) * (2 * r + 1));
}

// Fraction of PCF taps where the point is in front of the head map + bias (and of the hair
// map too with `also_hair`).
float pcf(vec2 uv, float depth, float bias, bool also_hair) {
    return pcf_taps(uv, depth, bias, also_hair).z;
}

// Chebyshev upper bound with light-bleeding reduction (Donnelly & Lauritzen 2006; Lauritzen 2007).
float vsm(vec2 uv, float depth, float bias) {
    vec2 m = texture(shadow_moments, uv).xy;
    float t = depth - bias;
    if (t <= m.x) {
        return 1.0;
    }
    float variance = max(m.y - m.x * m.x, frame.light_range.z);
    float d = t - m.x;
    float p = variance / (variance + d * d);
    float amount = frame.light_range.w;
    return clamp((p - amount) / (1.0 - amount), 0.0, 1.0);
}

// Deep opacity map: opacity accumulated from the first hair depth, linearly interpolated
// between layer ends (monotonic in depth), turned into transmittance. Fibers are far thinner
// than a texel, so opacity is averaged (and the first depth taken) over the PCF footprint: a
// density estimate rather than a hit-or-miss per texel.
float dom_opacity(vec2 uv, float depth) {
    ivec2 size = textureSize(shadow_hair_depth, 0);
    ivec2 center = ivec2(uv * vec2(size));
    int r = frame_pcf_radius();
    float z0 = 1.0;
    vec4 o = vec4(0.0);
    for (int y = -r; y <= r; ++y) {
        for (int x = -r; x <= r; ++x) {
            ivec2 t = clamp(center + ivec2(x, y), ivec2(0), size - 1);
            z0 = min(z0, texelFetch(shadow_hair_depth, t, 0).r);
            o += texelFetch(shadow_opacity, t, 0);
        }
    }
    o /= float((2 * r + 1) * (2 * r + 1));
    // The nearest tap's depth, made light-linear once (light_linear is increasing).
    float rel = depth - light_linear(z0);
    if (rel <= 0.0) {
        return 0.0;
    }
    vec4 ends = frame.dom_layers;
    if (rel <= ends.x) {
        return o.x * rel / ends.x;
    } else if (rel <= ends.y) {
        return mix(o.x, o.y, (rel - ends.x) / (ends.y - ends.x));
    } else if (rel <= ends.z) {
        return mix(o.y, o.z, (rel - ends.y) / (ends.z - ends.y));
    } else if (rel <= ends.w) {
        return mix(o.z, o.w, (rel - ends.z) / (ends.w - ends.z));
    }
    return o.w;
}

float dom(vec2 uv, float depth) {
    return exp(-frame.dom_params.y * dom_opacity(uv, depth));
}

// Light visibility in [0, 1] of a world point. `bias_scale` multiplies the depth bias (slope
// scaling for surfaces, a constant for fibers).
float shadow_visibility(vec3 world, float bias_scale) {
    int mode = frame_shadow_mode();
    vec2 uv;
    float depth;
    if (mode == 0 || !light_lookup(world, uv, depth)) {
        return 1.0;
    }
    float bias = frame.shadow.z * bias_scale;
    if (mode == 1) {
        return pcf(uv, depth, bias, true);
    }
    if (mode == 2) {
        return vsm(uv, depth, bias);
    }
    // DOM: opaque occluders (the head) by PCF, hair as translucent attenuation.
    return pcf(uv, depth, bias, false) * dom(uv, depth);
}

// The light reaching a hair fiber, split the way multiple scattering needs it
// (common/hair_scattering.glsl): `occluder` the visibility past opaque occluders (the head, by
// PCF), `direct` the fraction of the light no hair blocks, `hairs` the number of fibers between
// the point and the light.
struct HairLight {
    float occluder;
    float direct;
    float hairs;
};

// Transmittance below which PCF and VSM visibility count as fully shadowed by hair.
const float HAIR_FULL_SHADOW = 0.01;

// Deep opacity maps count the fibers directly: each hair fragment adds dom_params.x opacity, so
// the opacity toward the light over dom_params.x is the number of fibers (averaged over the PCF
// footprint), and direct = exp(-dom_params.y opacity) as dom() gives. PCF and VSM only know a
// visibility; it is read as the same transmittance exp(-dom_params.y dom_params.x n) and
// inverted, n = -ln(max(direct, HAIR_FULL_SHADOW)) / (dom_params.x dom_params.y), so a fully
// shadowed point is behind ln(100) / (x y) fibers (9.2 at the defaults). PCF's `direct` is the
// hair depth map alone; VSM's moments hold head and hair together, so there the head also
// lowers `direct` (behind the head T_f - direct then carries light the head blocks, which the
// occluder term removes again).
HairLight hair_light_terms(vec3 world, float bias_scale) {
    HairLight h = HairLight(1.0, 1.0, 0.0);
    int mode = frame_shadow_mode();
    vec2 uv;
    float depth;
    if (mode == 0 || !light_lookup(world, uv, depth)) {
        return h;
    }
    float bias = frame.shadow.z * bias_scale;
    float per_fiber = max(frame.dom_params.x * frame.dom_params.y, 1e-6);
    if (mode == 1) {
        // One pass over the taps of both maps.
        vec3 lit = pcf_taps(uv, depth, bias, true);
        h.occluder = lit.x;
        h.direct = lit.y;
        h.hairs = -log(max(h.direct, HAIR_FULL_SHADOW)) / per_fiber;
        return h;
    }
    h.occluder = pcf(uv, depth, bias, false);
    if (mode == 3) {
        float opacity = dom_opacity(uv, depth);
        h.direct = exp(-frame.dom_params.y * opacity);
        h.hairs = opacity / max(frame.dom_params.x, 1e-6);
        return h;
    }
    h.direct = vsm(uv, depth, bias);
    h.hairs = -log(max(h.direct, HAIR_FULL_SHADOW)) / per_fiber;
    return h;
}

#endif
