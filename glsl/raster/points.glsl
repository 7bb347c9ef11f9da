// The raster technique's covered pixels (render::raster_pass): after raster/rasterize.comp, every
// pixel whose word holds a strand point is listed (raster/collect.comp), then each listed
// point is shaded once (raster/shade.comp), so the shading runs on full SIMD lanes: a
// fragment shader over the frame would run it for every 4x4 block that one strand crosses.
// Set 3 with the words (raster/words.glsl; RASTER_WORDS_READONLY makes these read-only too).
#ifndef RASTER_POINTS_GLSL
#define RASTER_POINTS_GLSL
#include "words.glsl"

// The covered pixels' word indices, in no particular order; `covered_count` of them.
layout(set = 3, binding = 2, std430) RASTER_WORDS_ACCESS buffer CoveredPixels {
    uint covered_pixels[];
};
// The count, the shading's VkDispatchIndirectCommand (x = workgroups of RASTER_POINTS_GROUP
// listed pixels, at most RASTER_POINTS_MAX_GROUPS; y = z = 1), a rectangle of pixels
// (inclusive) that holds every covered one, as the rasterizer's strands reach (raster/rasterize.glsl; the
// collection and the resolve cover only it), and the collection's VkDispatchIndirectCommand
// over the rectangle (raster/collect_groups.comp; w unused). The first three are cleared to
// (0, 0, 1, 1), (~0, ~0), (0, 0) before the rasterization (render::raster_pass,
// COVERED_COUNT_BYTES).
layout(set = 3, binding = 3, std430) RASTER_WORDS_ACCESS buffer CoveredCount {
    uint covered_count;
    uint shade_groups_x;
    uint shade_groups_y;
    uint shade_groups_z;
    uvec2 covered_min;
    uvec2 covered_max;
    uvec4 collect_groups;
};

// The collection's workgroups: RASTER_COLLECT_TILE^2 pixels of the rectangle each.
const uint RASTER_COLLECT_TILE = 8u;

const uint RASTER_POINTS_GROUP = 64u;
// maxComputeWorkGroupCount[0]'s minimum; the shading strides over the rest.
const uint RASTER_POINTS_MAX_GROUPS = 65535u;

#endif
