#version 450
// Per-vertex shading of the generated follow strands, so that pixels cost less: the shading
// model and the shadow lookup of hair_fragment.glsl evaluated once per strand vertex, after the
// light's pass, instead of once per overlapping fragment. Strands are a pixel or two wide and a
// segment a few pixels long, so the fragments between two vertices see the same fiber.
#define SHADE_STRANDS
#include "hair_fragment.glsl"
#include "vertex_reads.glsl"

layout(local_size_x = 64) in;

void main() {
    uint id = gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * gl_NumWorkGroups.x * 64u;
    if (id >= strand_layout.strand_count * strand_layout.vertices_per_strand) {
        return;
    }
    GeneratedVertex v = generated_vertex(id);
    vec3 lit = shade_hair_fragment(v.position, v.tangent, v.color, v.seed);
    strand_lit[id] = uvec2(packHalf2x16(lit.rg), packHalf2x16(vec2(lit.b, 1.0)));
}
