// The lit color of a hair fragment, shared by every hair technique's fragment shader: the
// chosen shading model (common/hair_shading.glsl) under the point light, times the shadowing.
#ifndef HAIR_FRAGMENT_GLSL
#define HAIR_FRAGMENT_GLSL
#include "frame.glsl"
#include "shadows.glsl"
#include "hash.glsl"
#include "hair_scattering.glsl"

// Fibers are thin: a constant bias of two steps instead of a surface slope.
const float HAIR_SHADOW_BIAS_SCALE = 2.0;

vec3 shade_hair_fragment(vec3 world_pos, vec3 tangent, vec3 groom_color, uint seed) {
    int model = frame_hair_model();
    vec3 color = frame.hair_model.w > 0.5 ? frame.hair_shading.base_color.rgb : groom_color;
    if (model == HAIR_SHADING_FLAT) {
        return color;
    }
    vec3 l = frame.light_pos.xyz - world_pos;
    vec3 v = frame.camera_pos.xyz - world_pos;
    vec3 t = safe_normalize(tangent, vec3(0.0, -1.0, 0.0));
    // Kajiya-Kay shifts the tangent along the fiber's normal: the view direction made
    // perpendicular to the fiber (the ribbon faces the eye).
    vec3 vn = safe_normalize(v, vec3(0.0, 0.0, 1.0));
    vec3 n = safe_normalize(vn - dot(vn, t) * t, vec3(0.0, 0.0, 1.0));
    float shift = frame.hair_model.z * (unit_float(pcg_hash(seed ^ 0x5bd1e995u)) - 0.5);
    vec3 light = frame.light_color.rgb * frame.light_pos.w * frame.hair_model.y;
    vec3 ambient = hair_ambient(frame.hair_shading, color);
    if (model == HAIR_SHADING_MARSCHNER && frame_hair_scatter()) {
        // Multiple scattering takes the shadowing apart: hairs toward the light scatter
        // forward what they do not let through directly; the head blocks all of it.
        // `color` is the volume's: the fiber that scatters it (render::volume_color).
        HairLight h = hair_light_terms(world_pos, HAIR_SHADOW_BIAS_SCALE);
        ivec3 vi = hair_volume_index(color);
        vec3 fiber = HAIR_FIBER_COLOR(frame.hair_volume, color, vi);
        vec3 f = marschner_scattered(frame.hair_shading, t, l, v, fiber, h.hairs, h.direct);
        return f * light * h.occluder + ambient;
    }
    vec3 f = hair_shade(model, frame.hair_shading, t, n, l, v, color, shift);
    float visibility = shadow_visibility(world_pos, HAIR_SHADOW_BIAS_SCALE);
    return f * light * visibility + ambient;
}

#endif
