#version 450
// The tess technique's follow strands without the geometry shader (`tess-lines`): the
// isolines themselves are rasterized, one pixel wide, for strands a pixel or two wide.
// With analytic coverage on, alpha is the line's coverage (common/coverage.glsl).
#include "frame.glsl"
#include "eval.glsl"
#include "coverage.glsl"

layout(location = 0) out vec3 world_pos;
layout(location = 1) out vec3 tangent;
layout(location = 2) out vec4 color;
layout(location = 3) flat out uint seed;
// > 0 past the strand's (jittered) length: tess/lines.frag discards it.
layout(location = 4) out float past_end;

void main() {
    StrandVertex v = evaluate_strand_vertex();
    world_pos = v.position;
    tangent = v.tangent;
    float alpha = hair.ribbon.z;
    if (coverage_on()) {
        float width = v.thickness * hair.follow.w * (1.0 - hair.ribbon.w * clamp(v.s, 0.0, 1.0));
        alpha *= line_coverage(v.position, v.tangent, width);
    }
    color = vec4(v.color, alpha);
    seed = v.seed;
    past_end = v.s - v.keep;
    gl_Position = frame.view_proj * vec4(v.position, 1.0);
}
