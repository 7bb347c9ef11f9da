#version 450
// Lists the pixels the raster technique's strands cover (raster_points.glsl), one invocation
// per pixel, and counts the workgroups of the shading dispatch as it goes: the invocation that
// takes the first slot of a group adds the group.
#include "raster_points.glsl"

layout(local_size_x = 64) in;

layout(push_constant) uniform Pixels {
    uint pixel_count;
};

void main() {
    uint pixel = gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * gl_NumWorkGroups.x * 64u;
    if (pixel >= pixel_count || raster_word(pixel) == RASTER_EMPTY_WORD) {
        return;
    }
    uint slot = atomicAdd(covered_count, 1u);
    covered_pixels[slot] = pixel;
    if (slot % RASTER_POINTS_GROUP == 0u && slot / RASTER_POINTS_GROUP < RASTER_POINTS_MAX_GROUPS) {
        atomicAdd(shade_groups_x, 1u);
    }
}
