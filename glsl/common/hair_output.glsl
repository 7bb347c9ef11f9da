// What a hair fragment shader writes: the straight-alpha color (opaque mode, alpha-blended in
// draw order); with HAIR_WBOIT defined the weighted blended OIT terms (McGuire & Bavoil 2013)
// into the accumulation target (rgb: sum of color alpha weight, a: revealage, the product of
// 1 - alpha, by the blend state BlendMode::WeightedOit) and the weight target (sum of alpha
// weight), which render::oit_pass composites over the head; with HAIR_KBUFFER a node of its
// pixel's linked list (common/kbuffer.glsl), which render::oit_pass resolves.
#ifndef HAIR_OUTPUT_GLSL
#define HAIR_OUTPUT_GLSL
#include "frame.glsl"

#ifdef HAIR_KBUFFER
#include "kbuffer.glsl"
#else
layout(location = 0) out vec4 out_color;
#endif
#ifdef HAIR_WBOIT
layout(location = 1) out float out_weight;
#endif
#ifdef HAIR_OIT
// The depth test against the head before shading, although the shaders may discard (no depth
// is written here, so discarding after the test changes nothing). The k-buffer needs it: its
// stores are side effects, which a late test would not undo for hidden fragments.
layout(early_fragment_tests) in;
#endif

// The depth weight: exp(-(depth - near) / free path), the light a ray keeps after that depth in
// hair of the groom's mean density (render::renderer sets frame.oit.zw), so the strands in front
// dominate as they do when composited in order; at most 1, so half floats hold the sums, and at
// least 1e-5. gl_FragCoord.w is 1 / clip w, the view depth along the camera axis.
float oit_weight(float alpha) {
    float depth = 1.0 / max(gl_FragCoord.w, 1e-12);
    return alpha * clamp(exp(-(depth - frame.oit.z) * frame.oit.w), 1e-5, 1.0);
}

void write_hair(vec3 rgb, float alpha) {
#if defined(HAIR_WBOIT)
    float w = oit_weight(alpha);
    out_color = vec4(rgb * w, alpha);
    out_weight = w;
#elif defined(HAIR_KBUFFER)
    kbuffer_insert(rgb, alpha);
#else
    out_color = vec4(rgb, alpha);
#endif
}

#endif
