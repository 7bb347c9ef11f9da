#version 450
// Blinn-Phong under the orbiting point light (thesis chapter 3), with a skin-like albedo.
#include "frame.glsl"

layout(push_constant) uniform HeadPush {
    vec4 albedo;      // rgb: diffuse color, a: unused
    vec4 specular;    // rgb: specular color, a: shininess exponent
} material;

layout(location = 0) in vec3 world_pos;
layout(location = 1) in vec3 world_normal;
layout(location = 0) out vec4 out_color;

void main() {
    vec3 n = normalize(world_normal);
    vec3 l = normalize(frame.light_pos.xyz - world_pos);
    vec3 v = normalize(frame.camera_pos.xyz - world_pos);
    vec3 h = normalize(l + v);
    float diffuse = max(dot(n, l), 0.0);
    // No highlight on faces turned away from the light.
    float spec = diffuse > 0.0 ? pow(max(dot(n, h), 0.0), material.specular.a) : 0.0;
    vec3 light = frame.light_color.rgb * frame.light_pos.w;
    vec3 color = material.albedo.rgb * (frame.light_color.a * frame.light_color.rgb + diffuse * light)
               + material.specular.rgb * spec * light;
    out_color = vec4(color, 1.0);
}
