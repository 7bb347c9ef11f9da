// The raster technique's covered pixels (render::raster_pass): after hair/raster.comp, every
// pixel whose word holds a strand point is listed (raster_collect.comp), then each listed
// point is shaded once (raster_shade.comp), so the shading runs on full SIMD lanes: a
// fragment shader over the frame would run it for every 4x4 block that one strand crosses.
// Set 3 with the words (raster_words.glsl).
#ifndef RASTER_POINTS_GLSL
#define RASTER_POINTS_GLSL
#include "raster_words.glsl"

// The covered pixels' word indices, in no particular order; `covered_count` of them.
layout(set = 3, binding = 2, std430) buffer CoveredPixels { uint covered_pixels[]; };
// The count and the shading's VkDispatchIndirectCommand (x = workgroups of
// RASTER_POINTS_GROUP listed pixels, at most RASTER_POINTS_MAX_GROUPS; y = z = 1), cleared to
// (0, 0, 1, 1) before the collection.
layout(set = 3, binding = 3, std430) buffer CoveredCount {
    uint covered_count;
    uint shade_groups_x;
    uint shade_groups_y;
    uint shade_groups_z;
};

const uint RASTER_POINTS_GROUP = 64u;
// maxComputeWorkGroupCount[0]'s minimum; the shading strides over the rest.
const uint RASTER_POINTS_MAX_GROUPS = 65535u;

#endif
