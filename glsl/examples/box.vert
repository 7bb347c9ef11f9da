#version 450
// The `embed_ash` example's own geometry: a mesh of positions, transformed by the application's
// view-projection matrix. Nothing of vkhair's is read here.

layout(push_constant) uniform Box {
    mat4 view_proj;
    vec4 color;  // linear RGB, alpha 1
} box;

layout(location = 0) in vec3 position;
layout(location = 0) out vec3 world_pos;

void main() {
    world_pos = position;
    gl_Position = box.view_proj * vec4(position, 1.0);
}
