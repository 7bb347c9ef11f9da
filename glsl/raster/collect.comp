#version 450
// Lists the pixels the raster technique's strands cover (raster/points.glsl), one invocation
// per pixel of the rectangle they reached (raster/collect_groups.comp sizes the dispatch: every
// covered pixel is inside it, so the rest of the frame is not read), and counts the workgroups
// of the shading dispatch as it goes: the invocation that takes the first slot of a group adds
// the group.
#include "frame.glsl"
#include "points.glsl"

layout(local_size_x = RASTER_COLLECT_TILE, local_size_y = RASTER_COLLECT_TILE) in;

void main() {
    uvec2 px = covered_min + gl_GlobalInvocationID.xy;
    if (any(greaterThan(px, covered_max))) {
        return;
    }
    uint pixel = px.y * uint(frame.viewport.x) + px.x;
    if (raster_word(pixel) == RASTER_EMPTY_WORD) {
        return;
    }
    uint slot = atomicAdd(covered_count, 1u);
    covered_pixels[slot] = pixel;
    if (slot % RASTER_POINTS_GROUP == 0u && slot / RASTER_POINTS_GROUP < RASTER_POINTS_MAX_GROUPS) {
        atomicAdd(shade_groups_x, 1u);
    }
}
