#version 450
// Follow strands generated on the fly (thesis chapter 6), passed to the ribbon geometry shader.
#include "frame.glsl"
#include "eval.glsl"
#include "../camera_ribbons/points.glsl"

void main() {
    StrandVertex v = evaluate_strand_vertex();
    gl_Position = vec4(v.position, v.thickness);
    ribbon_point = vec4(v.color, v.s);
    ribbon_strand = uvec2(v.seed, floatBitsToUint(v.keep));
}
