#version 450
// Evaluates the main pass's shadow lookup at given world points (tests of the shadow modes).
#include "shadows.glsl"

layout(local_size_x = 64) in;
layout(set = 1, binding = 0, std430) readonly buffer Points { vec4 points[]; };   // xyz, w: bias scale
layout(set = 1, binding = 1, std430) writeonly buffer Visibility { float visibility[]; };

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i < uint(points.length())) {
        visibility[i] = shadow_visibility(points[i].xyz, points[i].w);
    }
}
