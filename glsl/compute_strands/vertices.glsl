// Follow strands generated once per frame (compute_strands/strands.comp) and drawn by the lines and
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

// Per strand vertex, when shaded per vertex (compute_strands/shade.comp): packHalf2x16 of the lit linear
// RGB and 1.
#ifdef SHADE_STRANDS
layout(set = 2, binding = 2, std430) writeonly buffer StrandLit { uvec2 strand_lit[]; };
#else
layout(set = 2, binding = 2, std430) readonly buffer StrandLit { uvec2 strand_lit[]; };
#endif

#ifndef GENERATE_STRANDS
// Texel views of bindings 1-3 for the passes that read them (render::generate_pass; see
// texel_reads.glsl), read through them where GeneratedStrands::texel_constants says so.
#include "texel_reads.glsl"
layout(set = 2, binding = 4) uniform samplerBuffer strand_vertex_texels;
layout(set = 2, binding = 5) uniform usamplerBuffer strand_tangent_texels;
layout(set = 2, binding = 6) uniform usamplerBuffer strand_lit_texels;
layout(constant_id = 15) const bool SPEC_STRAND_TEXELS = false;

TEXEL_READ(vec4, strand_vertex_at, SPEC_STRAND_TEXELS, strand_vertex_texels, strand_vertices, xyzw)
TEXEL_READ(uint, strand_tangent_at, SPEC_STRAND_TEXELS, strand_tangent_texels, strand_tangents, x)
#ifndef SHADE_STRANDS
TEXEL_READ(uvec2, strand_lit_at, SPEC_STRAND_TEXELS, strand_lit_texels, strand_lit, xy)
#endif
#endif

// STRAND_LAYOUT_DECLARED: the including shader declares its own `strand_layout` block with
// at least strand_count and vertices_per_strand (raster/rasterize.glsl).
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
