#version 450
// The k-buffer resolve (TressFX's, render::oit_pass): walks the pixel's list once, keeping the
// KBUFFER_K nearest fragments sorted by depth (insertion into a small array; a fragment pushed
// out of it, or farther than all it holds, joins the tail). The K nearest are blended exactly
// front to back; the tail, what shows through them, order-independently: its opacity is exact
// (1 - product of 1 - alpha, whatever the order) and its color the alpha-weighted mean, as
// WBOIT without depth weights. The result is straight-alpha blended over the head and
// background (BlendMode::Alpha), so the frame is C + T dst for the blended color C and the
// light T the hair lets through.
#include "../common/frame.glsl"
#include "../common/kbuffer.glsl"

layout(location = 0) out vec4 out_color;

vec4 node_color(uvec4 node) {
    vec2 b_alpha = unpackHalf2x16(node.y);
    return vec4(unpackHalf2x16(node.x), b_alpha);
}

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    uint n = imageLoad(kbuffer_heads, p).r;
    if (n == KBUFFER_END) {
        discard;  // no hair fragment here
    }
    // The K nearest: depth bits (non-negative floats order as their bits) and node index,
    // nearest first.
    uint depth[KBUFFER_K];
    uint index[KBUFFER_K];
    int kept = 0;
    vec3 tail_color = vec3(0.0);  // sum of color x alpha
    float tail_alpha = 0.0;       // sum of alpha
    float tail_light = 1.0;       // product of 1 - alpha
    // Every node is in one list at most, so a walk longer than the pool is a broken list.
    uint steps = uint(kbuffer_nodes.length());
    for (uint s = 0u; n != KBUFFER_END && s < steps; ++s) {
        uvec4 node = kbuffer_nodes[n];
        uint d = node.z;
        uint i = n;
        n = node.w;
        if (kept == KBUFFER_K && d >= depth[KBUFFER_K - 1]) {
            vec4 c = node_color(node);
            tail_color += c.rgb * c.a;
            tail_alpha += c.a;
            tail_light *= 1.0 - c.a;
            continue;
        }
        if (kept == KBUFFER_K) {
            // The farthest kept one joins the tail.
            vec4 c = node_color(kbuffer_nodes[index[KBUFFER_K - 1]]);
            tail_color += c.rgb * c.a;
            tail_alpha += c.a;
            tail_light *= 1.0 - c.a;
            kept -= 1;
        }
        int j = kept;
        while (j > 0 && depth[j - 1] > d) {
            depth[j] = depth[j - 1];
            index[j] = index[j - 1];
            j -= 1;
        }
        depth[j] = d;
        index[j] = i;
        kept += 1;
    }
    vec3 color = vec3(0.0);
    float light = 1.0;
    for (int j = 0; j < kept; ++j) {
        vec4 c = node_color(kbuffer_nodes[index[j]]);
        color += light * c.a * c.rgb;
        light *= 1.0 - c.a;
    }
    if (tail_alpha > 0.0) {
        color += light * (1.0 - tail_light) * tail_color / tail_alpha;
        light *= tail_light;
    }
    float alpha = 1.0 - light;
    if (alpha <= 0.0) {
        discard;
    }
    out_color = vec4(color / alpha, alpha);
}
