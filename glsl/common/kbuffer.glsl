// The k-buffer's per-pixel linked lists (TressFX; render::kbuffer owns the memory, frame set
// bindings 5 to 7): the head of each pixel's list, the node pool and the count of nodes asked
// for. A node is (rg, b alpha) as half floats, the fragment's window depth (gl_FragCoord.z, in
// [0, 1], nearer is smaller) as float bits, and the next node's index (KBUFFER_END ends a list).
#ifndef KBUFFER_GLSL
#define KBUFFER_GLSL

// Fragments per pixel sorted and blended exactly (render::kbuffer::KBUFFER_K).
const int KBUFFER_K = 8;
const uint KBUFFER_END = 0xffffffffu;

layout(set = 0, binding = 5, r32ui) uniform coherent uimage2D kbuffer_heads;
layout(set = 0, binding = 6, std430) coherent buffer KBufferNodes {
    uvec4 kbuffer_nodes[];
};
layout(set = 0, binding = 7, std430) coherent buffer KBufferCounter {
    uint kbuffer_asked;
};

// Pushes this fragment onto its pixel's list. A fragment that finds the pool used up is
// dropped; the counter still counts it, so the host sees how many were lost. One outside the
// heads (targets larger than the lists, which Renderer::fit prevents) is dropped uncounted.
void kbuffer_insert(vec3 rgb, float alpha) {
    if (alpha <= 0.0) {
        return;
    }
    ivec2 p = ivec2(gl_FragCoord.xy);
    if (any(greaterThanEqual(p, imageSize(kbuffer_heads)))) {
        return;
    }
    uint node = atomicAdd(kbuffer_asked, 1u);
    if (node >= uint(kbuffer_nodes.length())) {
        return;
    }
    uint next = imageAtomicExchange(kbuffer_heads, p, node);
    kbuffer_nodes[node] = uvec4(packHalf2x16(rgb.rg), packHalf2x16(vec2(rgb.b, min(alpha, 1.0))),
                                floatBitsToUint(gl_FragCoord.z), next);
}

#endif
