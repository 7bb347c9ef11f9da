// Follow strands generated once per frame (hair/generate.comp) and drawn by the lines and
// ribbons techniques: descriptor set 2 and the push constants, mirrored by
// `render::generate_pass`.
#ifndef STRAND_VERTICES_GLSL
#define STRAND_VERTICES_GLSL

// Per follow strand: the guide that owns it.
layout(set = 2, binding = 0, std430) readonly buffer StrandGuides { uint strand_guides[]; };
// Per strand, `vertices_per_strand` points from root to tip: xyz position (scene units),
// w fiber diameter. Strand i's vertex k is entry i * vertices_per_strand + k.
// Per strand vertex: packSnorm4x8 of the unit tangent toward the tip (the curve's derivative).
#if defined(GENERATE_STRANDS)
layout(set = 2, binding = 1, std430) writeonly buffer StrandVertices { vec4 strand_vertices[]; };
layout(set = 2, binding = 3, std430) writeonly buffer StrandTangents { uint strand_tangents[]; };
#else
layout(set = 2, binding = 1, std430) readonly buffer StrandVertices { vec4 strand_vertices[]; };
layout(set = 2, binding = 3, std430) readonly buffer StrandTangents { uint strand_tangents[]; };
#endif

// Per strand vertex, when shaded per vertex (hair/shade.comp): packHalf2x16 of the lit linear
// RGB and 1.
#ifdef SHADE_STRANDS
layout(set = 2, binding = 2, std430) writeonly buffer StrandLit { uvec2 strand_lit[]; };
#else
layout(set = 2, binding = 2, std430) readonly buffer StrandLit { uvec2 strand_lit[]; };
#endif

#ifndef GENERATE_STRANDS
// Texel views of bindings 1-3 for the passes that read them (render::generate_pass): on a CPU
// driver a texel fetch is one load per lane (or a gather), a storage-buffer load one per lane
// and component. SPEC_STRAND_TEXELS: read through them (where every view covers its buffer;
// GeneratedStrands::texel_constant); false, the default: through the storage buffers.
layout(set = 2, binding = 4) uniform samplerBuffer strand_vertex_texels;
layout(set = 2, binding = 5) uniform usamplerBuffer strand_tangent_texels;
layout(set = 2, binding = 6) uniform usamplerBuffer strand_lit_texels;
layout(constant_id = 15) const bool SPEC_STRAND_TEXELS = false;

vec4 strand_vertex_at(uint i) {
    if (SPEC_STRAND_TEXELS) {
        return texelFetch(strand_vertex_texels, int(i));
    }
    return strand_vertices[i];
}

uint strand_tangent_at(uint i) {
    if (SPEC_STRAND_TEXELS) {
        return texelFetch(strand_tangent_texels, int(i)).x;
    }
    return strand_tangents[i];
}

#ifndef SHADE_STRANDS
uvec2 strand_lit_at(uint i) {
    if (SPEC_STRAND_TEXELS) {
        return texelFetch(strand_lit_texels, int(i)).xy;
    }
    return strand_lit[i];
}
#endif
#endif

// STRAND_LAYOUT_DECLARED: the including shader declares its own `strand_layout` block with
// at least strand_count and vertices_per_strand (hair/raster.glsl).
#ifndef STRAND_LAYOUT_DECLARED
layout(push_constant) uniform StrandLayout {
    uint strand_count;
    uint vertices_per_strand;
    // The draw's width multiplier: a pass drawing every n-th strand widens them n times.
    float width_scale;
    // 1: the draw takes its colors from strand_lit (shaded per vertex), 0: shades per fragment.
    uint lit;
} strand_layout;
#endif

#endif
