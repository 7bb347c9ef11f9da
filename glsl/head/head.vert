#version 450
// Head mesh: world-space position, normal and albedo to the Blinn-Phong fragment shader.
#include "frame.glsl"

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec3 in_albedo;  // linear RGB

layout(location = 0) out vec3 world_pos;
layout(location = 1) out vec3 world_normal;
layout(location = 2) out vec3 albedo;

void main() {
    world_pos = in_position;
    world_normal = in_normal;
    albedo = in_albedo;
    gl_Position = frame.view_proj * vec4(in_position, 1.0);
}
