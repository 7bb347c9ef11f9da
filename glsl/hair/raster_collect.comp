#version 450
// Lists the pixels the raster technique's strands cover (raster_points.glsl), one invocation
// per pixel, and counts the workgroups of the shading dispatch as it goes: the invocation that
// takes the first slot of a group adds the group.
#include "raster_points.glsl"

layout(local_size_x = 64) in;

layout(push_constant) uniform Pixels {
    uint pixel_count;
};

// The words as (low, high) texels, read where the view covers them (as raster.glsl's test
// before each atomic: a texel is one gather, a storage-buffer word a load per lane).
layout(set = 3, binding = 1) uniform usamplerBuffer visibility_texels;
layout(constant_id = 0) const bool TEXEL_READS = true;

bool covered(uint pixel) {
    if (TEXEL_READS) {
        return texelFetch(visibility_texels, int(pixel)).rg != uvec2(0xffffffffu);
    }
    return visibility[pixel] != RASTER_EMPTY_WORD;
}

void main() {
    uint pixel = gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * gl_NumWorkGroups.x * 64u;
    if (pixel >= pixel_count || !covered(pixel)) {
        return;
    }
    uint slot = atomicAdd(covered_count, 1u);
    covered_pixels[slot] = pixel;
    if (slot % RASTER_POINTS_GROUP == 0u && slot / RASTER_POINTS_GROUP < RASTER_POINTS_MAX_GROUPS) {
        atomicAdd(shade_groups_x, 1u);
    }
}
