#version 450
// Control points of one tessellation patch, fetched from the guide buffer. Patch p covers
// segment `patches[p].y` of its owner; the global patch id comes from gl_VertexIndex (draws are
// split with a first vertex, and gl_PrimitiveID restarts with every draw).
#include "hair.glsl"

layout(push_constant) uniform Push {
    uint patch_vertices;   // 4: single-strand (one guide), 12: multi-strand (three guides)
} push;

layout(location = 0) out vec4 control;      // xyz: position, w: fiber diameter
layout(location = 1) flat out uint patch_id;

void main() {
    uint patch_index = uint(gl_VertexIndex) / push.patch_vertices;
    uint corner = uint(gl_VertexIndex) % push.patch_vertices;
    uvec4 p = patch_at(patch_index);
    uint guide = push.patch_vertices == 4u ? p.x : triangle_at(p.x)[corner / 4u];
    uint stride = hair.counts.x + 2u;
    control = control_point_at(guide * stride + p.y + corner % 4u);
    patch_id = patch_index;
}
