#version 450
// Shades the strand point each covered pixel of the raster technique kept (raster/points.glsl),
// once per pixel: the point is a segment's first vertex and the position along it
// (raster/rasterize.glsl), the fiber there is the mix of the segment's ends. The color replaces the
// point in the word's low half as sRGB-encoded 8-bit rgb and the opacity (packUnorm4x8; the
// target's own precision), the depth stays; raster/resolve.frag draws it.
#include "layout.glsl"
#include "hair_fragment.glsl"
#include "../compute_strands/vertex_reads.glsl"
#include "points.glsl"
#include "srgb.glsl"

layout(local_size_x = 64) in;

void main() {
    uint stride = gl_NumWorkGroups.x * RASTER_POINTS_GROUP;
    for (uint i = gl_GlobalInvocationID.x; i < covered_count; i += stride) {
        uint pixel = covered_pixels[i];
        uint64_t word = raster_word(pixel);
        uint point = uint(word & 0xffffffffUL);
        uint bits = strand_layout.param_bits;
        uint first = point >> bits;
        float param = (float(point & ((1u << bits) - 1u)) + 0.5) / float(1u << bits);
        // The main pass draws every vertex: the segment ends at the next one.
        GeneratedVertex a = generated_vertex(first);
        vec3 b_position = strand_vertex_at(first + 1u).xyz;
        vec3 b_tangent = unpackSnorm4x8(strand_tangent_at(first + 1u)).xyz;
        vec3 position = mix(a.position, b_position, param);
        vec3 tangent = mix(a.tangent, b_tangent, param);
        vec3 lit = shade_hair_fragment(position, tangent, a.color, a.seed);
        vec4 rgba = vec4(srgb_encode(lit), hair.ribbon.z * a.opacity);
        visibility[pixel] = (word & 0xffffffff00000000UL) | uint64_t(packUnorm4x8(rgba));
    }
}
