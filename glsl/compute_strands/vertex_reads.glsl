// Reading the follow strands generated this frame (compute_strands/strands.comp): shared by the vertex
// shaders of the lines and ribbons techniques.
#ifndef COMPUTE_STRANDS_VERTEX_READS_GLSL
#define COMPUTE_STRANDS_VERTEX_READS_GLSL
#include "hair.glsl"
#include "strand.glsl"
#include "vertices.glsl"

struct GeneratedVertex {
    vec3 position;
    vec3 tangent;    // unit (to 8-bit precision), toward the tip
    float diameter;  // the fiber's, scene units
    float s;         // 0 at the root, 1 at the tip
    vec3 color;
    float opacity;   // the groom's (1 - transparency), per strand
    uint seed;
};

// Vertex `index` of the buffer (strand index / vertices_per_strand).
GeneratedVertex generated_vertex(uint index) {
    uint per_strand = strand_layout.vertices_per_strand;
    uint line = index / per_strand;
    uint k = index - line * per_strand;
    vec4 p = strand_vertex_at(index);
    GeneratedVertex v;
    v.position = p.xyz;
    v.tangent = unpackSnorm4x8(strand_tangent_at(index)).xyz;
    v.diameter = p.w;
    v.s = float(k) / float(max(per_strand - 1u, 1u));
    // As tess/ribbons.tese: the strand's color and identity, a per-strand brightness jitter.
    v.seed = pcg_hash(line);
    vec4 rgba = unpackUnorm4x8(follow_color_at(line));
    v.color = rgba.rgb * (1.0 + hair.ribbon.y * (strand_random(v.seed, 3u) - 0.5));
    v.opacity = rgba.a;
    return v;
}

#ifndef SHADE_STRANDS
// The color compute_strands/shade.comp lit vertex `index` with.
vec3 lit_color(uint index) {
    uvec2 c = strand_lit_at(index);
    return vec3(unpackHalf2x16(c.x), unpackHalf2x16(c.y).x);
}
#endif

#endif
