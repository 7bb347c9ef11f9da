#version 450
// The `embed_ash` example's own geometry: its flat color, a little darker toward the bottom so
// the box reads as a solid.

layout(push_constant) uniform Box {
    mat4 view_proj;
    vec4 color;
} box;

layout(location = 0) in vec3 world_pos;
layout(location = 0) out vec4 out_color;

void main() {
    vec3 n = normalize(cross(dFdx(world_pos), dFdy(world_pos)));
    float light = 0.55 + 0.45 * abs(n.y) + 0.25 * abs(n.z);
    out_color = vec4(box.color.rgb * light, 1.0);
}
