// Per-frame uniforms, mirrored by `render::frame::FrameUniforms` (std140; sizes tested in Rust).
#ifndef FRAME_GLSL
#define FRAME_GLSL
// HAIR_OIT: a hair fragment shader's order-independent variant (HAIR_WBOIT or HAIR_KBUFFER,
// defined by the including file): coverage as alpha, discard allowed, early depth tests.
#if defined(HAIR_WBOIT) || defined(HAIR_KBUFFER)
#define HAIR_OIT
#endif
#include "hair_shading.glsl"

layout(set = 0, binding = 0, std140) uniform Frame {
    mat4 view;
    mat4 proj;
    mat4 view_proj;
    vec4 camera_pos;   // xyz: world-space eye
    vec4 light_pos;    // xyz: world-space point light, w: intensity
    vec4 light_color;  // rgb: light color, a: ambient fraction
    vec4 viewport;     // width, height, 1/width, 1/height (pixels)
    vec4 time;         // x: seconds
    // Shadows (see common/shadows.glsl and render::shadow_pass).
    mat4 light_view_proj;
    vec4 shadow;       // x: mode (0 none, 1 PCF, 2 VSM, 3 DOM), y: PCF radius (texels), z: depth bias (light-linear units), w: 1 / map size
    vec4 light_axis;   // xyz: light view direction (unit), w: unused
    vec4 light_range;  // x: near, y: far (distance along light_axis), z: VSM minimum variance, w: VSM light-bleeding reduction
    vec4 dom_layers;   // ends of the 4 opacity layers behind the first hair depth, light-linear units
    vec4 dom_params;   // x: opacity added per hair fragment, y: extinction per unit opacity
    // Hair shading (common/hair_shading.glsl, render::shading).
    HairShadingParams hair_shading;
    vec4 hair_model;   // x: model (HAIR_SHADING_*), y: light gain on hair, z: per-strand highlight shift,
                       // w: 1 to use hair_shading.base_color instead of the groom's colors
    // Transparency (common/coverage.glsl, render::Transparency).
    vec4 oit;          // x: mode (0 opaque, 1 wboit, 2 kbuffer), y: 1 = analytic strand coverage as alpha,
                       // z: WBOIT near depth (scene units), w: 1 / hair free path (per unit)
    mat4 head_model;   // the head's rigid transform (simulation's head pose; identity at rest)
    // Multiple scattering's volume color -> ln(fiber color), 64 values at colors (k / 63)^2
    // (render::volume_color; HAIR_FIBER_COLOR in common/hair_scattering.glsl).
    vec4 hair_volume[16];
} frame;

// Specialization constants (render::targets::ShadingSpec): the shading model, whether
// Marschner scatters multiply, the shadow mode and the PCF radius, fixed when a main-pass
// pipeline is made; -1 (pipelines made without them) reads frame.hair_model.x,
// hair_shading.scatter.x, frame.shadow.x and frame.shadow.y instead. Why: a SIMD CPU driver
// runs a uniform branch's untaken side with every lane masked off, so each model and shadow
// mode compiled in costs every fragment or vertex (docs/performance.md).
layout(constant_id = 10) const int SPEC_HAIR_MODEL = -1;
layout(constant_id = 11) const int SPEC_HAIR_SCATTER = -1;
layout(constant_id = 12) const int SPEC_SHADOW_MODE = -1;
// The PCF radius in texels (frame.shadow.y): a constant trip count unrolls the taps.
layout(constant_id = 13) const int SPEC_PCF_RADIUS = -1;

int frame_hair_model() {
    return SPEC_HAIR_MODEL >= 0 ? SPEC_HAIR_MODEL : int(frame.hair_model.x);
}

bool frame_hair_scatter() {
    return SPEC_HAIR_SCATTER >= 0 ? SPEC_HAIR_SCATTER == 1 : frame.hair_shading.scatter.x >= 0.5;
}

int frame_shadow_mode() {
    return SPEC_SHADOW_MODE >= 0 ? SPEC_SHADOW_MODE : int(frame.shadow.x);
}

int frame_pcf_radius() {
    return SPEC_PCF_RADIUS >= 0 ? SPEC_PCF_RADIUS : int(frame.shadow.y);
}

#endif
