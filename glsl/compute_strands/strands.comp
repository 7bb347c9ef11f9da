#version 450
// Follow strands generated once per frame: one invocation per strand vertex
// evaluates the groom interpolation exactly as tess/ribbons.tese does (the guide's control points
// plus the strand's stored offsets, a uniform cubic B-spline) and its tangent, so every pass
// that draws the buffer sees the same hair.
#define GENERATE_STRANDS
#include "hair.glsl"
#include "strand.glsl"
#include "vertices.glsl"

layout(local_size_x = 64) in;

// Control point j of a strand: its guide's (from `guide_control`, the guide's first),
// plus the strand's stored offset (from `strand_offsets`) turned by the guide's frame there.
vec4 strand_control_point(uint guide_control, uint strand_offsets, uint j) {
    return follow_control_point(control_point_at(guide_control + j), guide_frame_at(guide_control + j),
                                follow_offset_at(strand_offsets + j));
}

// Buffer entry `index` at t of the segment's curve.
void write_vertex(uint index, vec4 c0, vec4 c1, vec4 c2, vec4 c3, float t) {
    vec3 p = bspline(c0.xyz, c1.xyz, c2.xyz, c3.xyz, t);
    vec3 d = bspline_tangent(c0.xyz, c1.xyz, c2.xyz, c3.xyz, t);
    strand_vertices[index] = vec4(p, mix(c1.w, c2.w, t));
    // Once here rather than per draw vertex (a ribbon reads each vertex twice) and per shade.
    vec3 tangent = dot(d, d) > 1e-24 ? normalize(d) : vec3(0.0, -1.0, 0.0);
    strand_tangents[index] = packSnorm4x8(vec4(tangent, 0.0));
}

// One invocation per strand, root to tip: each control point is made once and kept for the
// four segments that use it, where one invocation per vertex made four per vertex (on a CPU
// driver every storage load is one per lane). Vertex k lies in segment k / spp; the tip
// closes the last segment at t = 1.
void main() {
    // Dispatches wider than the 65,535-group limit wrap into y.
    uint line = gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * gl_NumWorkGroups.x * 64u;
    if (line >= strand_layout.strand_count) {
        return;
    }
    uint points = hair.counts.x;
    uint spp = hair.counts.y;
    uint control = strand_guides[line] * (points + 2u);
    uint offsets = line * (points + 2u);
    uint first = line * strand_layout.vertices_per_strand;
    vec4 c0 = strand_control_point(control, offsets, 0u);
    vec4 c1 = strand_control_point(control, offsets, 1u);
    vec4 c2 = strand_control_point(control, offsets, 2u);
    vec4 c3 = strand_control_point(control, offsets, 3u);
    for (uint segment = 0u; segment + 1u < points; ++segment) {
        for (uint i = 0u; i < spp; ++i) {
            write_vertex(first + segment * spp + i, c0, c1, c2, c3, float(i) / float(spp));
        }
        if (segment + 2u < points) {
            c0 = c1;
            c1 = c2;
            c2 = c3;
            c3 = strand_control_point(control, offsets, segment + 4u);
        }
    }
    write_vertex(first + (points - 1u) * spp, c0, c1, c2, c3, 1.0);
}
