// Per-pixel shading's set 1 (render::pixel_shading): the fibers the hair's draw wrote
// (common/fiber.glsl) and their depth, the covered pixels pixel_shading/collect.comp lists, and
// the colors pixel_shading/shade.comp gives them, which pixel_shading/resolve.frag draws.
// PIXELS_READONLY: the including shader only reads the buffers (the resolve's stages).
#ifndef PIXELS_GLSL
#define PIXELS_GLSL
#include "fiber.glsl"

#ifdef PIXELS_READONLY
#define PIXELS_ACCESS readonly
#else
#define PIXELS_ACCESS
#endif

layout(set = 1, binding = 0) uniform usampler2D fibers;
// The fibers' points (common/fiber.glsl): window depth, 1.0 (the far plane) where no hair was
// drawn, and the offset from the pixel's center.
layout(set = 1, binding = 1) uniform usampler2D fiber_points;

// The covered pixels, (y << 16) | x, in no particular order; `covered_count` of them.
layout(set = 1, binding = 2, std430) PIXELS_ACCESS buffer CoveredPixels {
    uint covered_pixels[];
};
// The count; the shading's VkDispatchIndirectCommand (x = workgroups of PIXELS_GROUP listed
// pixels, at most PIXELS_MAX_GROUPS; y = z = 1); a rectangle of pixels (inclusive) that holds
// every covered one, which the resolve covers. Cleared to 0, (0, 1, 1), (~0, ~0) and (0, 0)
// before each frame's hair (render::pixel_shading).
layout(set = 1, binding = 3, std430) PIXELS_ACCESS buffer CoveredCount {
    uint covered_count;
    uint shade_groups_x;
    uint shade_groups_y;
    uint shade_groups_z;
    uvec2 covered_min;
    uvec2 covered_max;
};
// Each covered pixel's shaded color, row-major over the frame (frame.viewport.x wide): sRGB
// encoded rgb and the opacity in 8 bits each (packUnorm4x8; the target's own precision).
layout(set = 1, binding = 4, std430) PIXELS_ACCESS buffer ShadedPixels {
    uint shaded[];
};

// The collection's runs: pixels of a row one invocation lists (render::pixel_shading).
const uint PIXELS_RUN = 32u;
// Invocations of the collection's and the shading's workgroups.
const uint PIXELS_GROUP = 64u;
// maxComputeWorkGroupCount[0]'s minimum; the shading strides over the rest.
const uint PIXELS_MAX_GROUPS = 65535u;

bool fiber_covers(ivec2 px) {
    return uintBitsToFloat(texelFetch(fiber_points, px, 0).r) < 1.0;
}

#endif
