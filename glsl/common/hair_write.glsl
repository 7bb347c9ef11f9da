// What a hair fragment shader does with its fiber, shared by every hardware-rasterized
// technique: shades it and writes the color in the transparency mode's way
// (common/hair_output.glsl), or, with HAIR_FIBER defined (per-pixel shading,
// render::pixel_shading), writes the fiber itself and its depth (common/fiber.glsl) for
// pixel_shading/resolve.frag to shade once per pixel.
#ifndef HAIR_WRITE_GLSL
#define HAIR_WRITE_GLSL

#ifdef HAIR_FIBER
#include "frame.glsl"
#include "fiber.glsl"

layout(location = 0) out uvec4 out_fiber;
layout(location = 1) out uvec2 out_fiber_point;

void write_shaded_hair(vec3 world_pos, vec3 tangent, vec3 color, uint seed, float alpha) {
    out_fiber = fiber_encode(tangent, color, alpha, seed);
    // Where the fiber's point is in the window: a line's fragment interpolates its point at
    // the line, not at the pixel's center.
    vec4 clip = frame.view_proj * vec4(world_pos, 1.0);
    vec2 window = (clip.xy / clip.w * 0.5 + 0.5) * frame.viewport.xy;
    out_fiber_point = fiber_point_encode(gl_FragCoord.z, window - gl_FragCoord.xy);
}
#else
#include "hair_fragment.glsl"
#include "hair_output.glsl"

void write_shaded_hair(vec3 world_pos, vec3 tangent, vec3 color, uint seed, float alpha) {
    write_hair(shade_hair_fragment(world_pos, tangent, color, seed), alpha);
}
#endif

#endif
