#version 450
// Brute-force hair (thesis chapter 3): every strand point as a line-strip vertex with the
// groom's per-point color and transparency, and its tangent for shading.
#include "frame.glsl"

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec4 in_color;    // rgb: fiber color, a: opacity (1 - transparency)
layout(location = 2) in vec4 in_tangent;  // xyz: unit tangent toward the tip (snorm8)

layout(location = 0) out vec3 world_pos;
layout(location = 1) out vec3 tangent;
layout(location = 2) out vec4 color;
layout(location = 3) flat out uint seed;

void main() {
    world_pos = in_position;
    tangent = in_tangent.xyz;
    color = in_color;
    seed = uint(gl_VertexIndex);
    gl_Position = frame.view_proj * vec4(in_position, 1.0);
}
