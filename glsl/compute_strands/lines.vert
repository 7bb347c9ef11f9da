#version 450
// Generated follow strands as hardware line strips (the `lines` technique): vertex pulling
// from the buffer compute_strands/strands.comp filled, one pixel wide. Outputs as camera_ribbons/expand.geom's, so the
// ribbons' fragment shaders serve; colors shaded per vertex when `lit`.
// With analytic coverage on, alpha is the line's coverage (coverage.glsl).
#include "frame.glsl"
#include "vertex_reads.glsl"
#include "coverage.glsl"

layout(location = 0) out vec3 world_pos;
layout(location = 1) out vec3 tangent;
layout(location = 3) out vec4 color;
layout(location = 4) flat out uint seed;
layout(location = 5) noperspective out vec3 coverage_px;  // full: the alpha holds it

void main() {
    uint index = uint(gl_VertexIndex);
    GeneratedVertex v = generated_vertex(index);
    world_pos = v.position;
    tangent = v.tangent;
    float alpha = hair.ribbon.z * v.opacity;
    if (coverage_on()) {
        float width = v.diameter * hair.follow.w * strand_layout.width_scale * (1.0 - hair.ribbon.w * v.s);
        alpha *= line_coverage(v.position, v.tangent, width);
    }
    color = vec4(strand_layout.lit != 0u ? lit_color(index) : v.color, alpha);
    coverage_px = vec3(0.0, 2.0, 1.0);
    seed = v.seed;
    gl_Position = frame.view_proj * vec4(v.position, 1.0);
}
