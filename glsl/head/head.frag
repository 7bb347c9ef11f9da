#version 450
// Blinn-Phong under the orbiting point light (thesis chapter 3), with a skin-like albedo, in
// the shadow of the hair and of the head itself.
#include "frame.glsl"
#include "shadows.glsl"

layout(push_constant) uniform HeadPush {
    vec4 specular;    // rgb: specular color, a: shininess exponent
} material;

layout(location = 0) in vec3 world_pos;
layout(location = 1) in vec3 world_normal;
layout(location = 2) in vec3 albedo;      // per vertex: skin, darker under the hair
layout(location = 0) out vec4 out_color;

void main() {
    vec3 n = normalize(world_normal);
    vec3 l = normalize(frame.light_pos.xyz - world_pos);
    vec3 v = normalize(frame.camera_pos.xyz - world_pos);
    vec3 h = normalize(l + v);
    float n_dot_l = dot(n, l);
    float diffuse = max(n_dot_l, 0.0);
    // No highlight on faces turned away from the light.
    float spec = diffuse > 0.0 ? pow(max(dot(n, h), 0.0), material.specular.a) : 0.0;
    // Slope-scaled bias: grazing surfaces need more (tan of the light angle, capped).
    float slope = clamp(sqrt(max(1.0 - n_dot_l * n_dot_l, 0.0)) / max(abs(n_dot_l), 1e-3), 0.0, 8.0);
    float visibility = n_dot_l > 0.0 ? shadow_visibility(world_pos, 1.0 + slope) : 1.0;
    vec3 light = frame.light_color.rgb * frame.light_pos.w * visibility;
    vec3 color = albedo * (frame.light_color.a * frame.light_color.rgb + diffuse * light)
               + material.specular.rgb * spec * light;
    out_color = vec4(color, 1.0);
}
