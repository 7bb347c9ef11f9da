#version 450
// VSM moments of the nearest occluder (head or hair): light-linear depth and its square.
#include "shadows.glsl"

layout(location = 0) out vec2 moments;

void main() {
    ivec2 t = ivec2(gl_FragCoord.xy);
    float d = min(light_linear(texelFetch(shadow_head_depth, t, 0).r), light_linear(texelFetch(shadow_hair_depth, t, 0).r));
    moments = vec2(d, d * d);
}
