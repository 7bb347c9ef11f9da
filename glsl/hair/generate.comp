#version 450
// Follow strands generated once per frame (issue 13): one invocation per strand vertex
// evaluates the groom interpolation exactly as strands.tese does (the guide's control points
// plus the strand's stored offsets, a uniform cubic B-spline) and its tangent, so every pass
// that draws the buffer sees the same hair.
#define GENERATE_STRANDS
#include "hair.glsl"
#include "strand.glsl"
#include "strand_vertices.glsl"

layout(local_size_x = 64) in;

void main() {
    // Dispatches wider than the 65,535-group limit wrap into y.
    uint id = gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * gl_NumWorkGroups.x * 64u;
    uint per_strand = strand_layout.vertices_per_strand;
    if (id >= strand_layout.strand_count * per_strand) {
        return;
    }
    uint line = id / per_strand;
    uint k = id - line * per_strand;
    uint points = hair.counts.x;
    uint spp = hair.counts.y;
    // Vertex k lies in patch (segment) k / spp; the tip closes the last patch at t = 1.
    uint segment = min(k / spp, points - 2u);
    float t = float(k - segment * spp) / float(spp);
    uint guide = strand_guides[line];
    uint control = guide * (points + 2u) + segment;
    uint offsets = line * (points + 2u) + segment;
    vec4 c[4];
    for (uint j = 0u; j < 4u; ++j) {
        c[j] = follow_control_point(control_points[control + j], guide_frames[control + j], follow_offsets[offsets + j]);
    }
    vec3 p = bspline(c[0].xyz, c[1].xyz, c[2].xyz, c[3].xyz, t);
    vec3 d = bspline_tangent(c[0].xyz, c[1].xyz, c[2].xyz, c[3].xyz, t);
    strand_vertices[id] = vec4(p, mix(c[1].w, c[2].w, t));
    // Once here rather than per draw vertex (a ribbon reads each vertex twice) and per shade.
    vec3 tangent = dot(d, d) > 1e-24 ? normalize(d) : vec3(0.0, -1.0, 0.0);
    strand_tangents[id] = packSnorm4x8(vec4(tangent, 0.0));
}
