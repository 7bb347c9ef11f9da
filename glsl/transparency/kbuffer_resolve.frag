#version 450
// The k-buffer resolve (TressFX's, render::oit_pass): walks the pixel's list once, keeping the
// KBUFFER_K nearest fragments sorted by depth (insertion into a small array; a fragment pushed
// out of it, or farther than all it holds, joins the tail). The K nearest are blended exactly
// front to back; the tail, what shows through them, order-independently: its opacity is exact
// (1 - product of 1 - alpha, whatever the order) and its color the alpha-weighted mean, as
// WBOIT without depth weights. The result is straight-alpha blended over the head and
// background (BlendMode::Alpha), so the frame is C + T dst for the blended color C and the
// light T the hair lets through.
#include "frame.glsl"
#include "kbuffer.glsl"

layout(location = 0) out vec4 out_color;

// A node's (rg, b alpha) half-float pairs as rgba.
vec4 node_color(uvec2 rg_ba) {
    return vec4(unpackHalf2x16(rg_ba.x), unpackHalf2x16(rg_ba.y));
}

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    uint n = imageLoad(kbuffer_heads, p).r;
    if (n == KBUFFER_END) {
        discard;  // no hair fragment here
    }
    // The K nearest: depth bits (non-negative floats order as their bits) and packed color,
    // nearest first (kept in registers, so each node is read once).
    uint depth[KBUFFER_K];
    uvec2 colors[KBUFFER_K];
    int kept = 0;
    vec3 tail_color = vec3(0.0);  // sum of color x alpha
    float tail_alpha = 0.0;       // sum of alpha
    float tail_light = 1.0;       // product of 1 - alpha
    // Every node is in one list at most, so a walk longer than the pool is a broken list.
    uint steps = uint(kbuffer_nodes.length());
    for (uint s = 0u; n != KBUFFER_END && s < steps; ++s) {
        uvec4 node = kbuffer_nodes[n];
        uint d = node.z;
        n = node.w;
        if (kept == KBUFFER_K && d >= depth[KBUFFER_K - 1]) {
            vec4 c = node_color(node.xy);
            tail_color += c.rgb * c.a;
            tail_alpha += c.a;
            tail_light *= 1.0 - c.a;
            continue;
        }
        if (kept == KBUFFER_K) {
            // The farthest kept one joins the tail.
            vec4 c = node_color(colors[KBUFFER_K - 1]);
            tail_color += c.rgb * c.a;
            tail_alpha += c.a;
            tail_light *= 1.0 - c.a;
            kept -= 1;
        }
        int j = kept;
        while (j > 0 && depth[j - 1] > d) {
            depth[j] = depth[j - 1];
            colors[j] = colors[j - 1];
            j -= 1;
        }
        depth[j] = d;
        colors[j] = node.xy;
        kept += 1;
    }
    vec3 color = vec3(0.0);
    float light = 1.0;
    for (int j = 0; j < kept; ++j) {
        vec4 c = node_color(colors[j]);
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
