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
    // Rigid: the upper 3x3 rotates normals as it rotates positions.
    world_pos = (frame.head_model * vec4(in_position, 1.0)).xyz;
    world_normal = mat3(frame.head_model) * in_normal;
    albedo = in_albedo;
    gl_Position = frame.view_proj * vec4(world_pos, 1.0);
}
