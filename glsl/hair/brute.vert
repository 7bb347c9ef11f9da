#version 450
// Brute-force hair (thesis chapter 3): every strand point as a line-strip vertex, unlit, with the
// groom's per-point color and transparency.
#include "frame.glsl"

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec4 in_color;   // rgb: fiber color, a: opacity (1 - transparency)

layout(location = 0) out vec4 color;

void main() {
    color = in_color;
    gl_Position = frame.view_proj * vec4(in_position, 1.0);
}
