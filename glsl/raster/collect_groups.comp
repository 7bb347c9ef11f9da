#version 450
// The raster technique's collection covers the rectangle the rasterizer's strands reached
// (raster/points.glsl): its workgroups, one per RASTER_COLLECT_TILE^2 pixels of it, none when
// nothing was plotted (the rectangle stays inverted). One invocation.
#include "points.glsl"

layout(local_size_x = 1) in;

void main() {
    if (covered_min.x > covered_max.x) {
        collect_groups = uvec4(0u, 1u, 1u, 0u);
        return;
    }
    uvec2 size = covered_max - covered_min + 1u;
    uvec2 groups = (size + RASTER_COLLECT_TILE - 1u) / RASTER_COLLECT_TILE;
    collect_groups = uvec4(groups, 1u, 0u);
}
