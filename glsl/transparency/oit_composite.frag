#version 450
// Weighted blended OIT composite (McGuire & Bavoil 2013; render::oit_pass): the weighted mean
// hair color sum(c a w) / sum(a w) over the head and background with opacity 1 - revealage
// (revealage = product of 1 - a, exact whatever the order), straight-alpha blended.
layout(set = 0, binding = 0) uniform sampler2D oit_accum;
layout(set = 0, binding = 1) uniform sampler2D oit_weight;

layout(location = 0) out vec4 out_color;

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec4 accum = texelFetch(oit_accum, p, 0);
    float revealage = accum.a;
    if (revealage >= 1.0) {
        discard;  // no hair fragment here
    }
    float weight = texelFetch(oit_weight, p, 0).r;
    out_color = vec4(accum.rgb / max(weight, 1e-6), 1.0 - revealage);
}
