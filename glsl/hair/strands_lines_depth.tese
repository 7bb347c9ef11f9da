#version 450
// strands_lines.tese for depth-only passes (the light's shadow map): the same isolines with no
// fragment data, as llvmpipe copies every output slot of every vertex. Like the shaded variant
// without a fragment shader, strands are not cut at their jittered length here.
#include "frame.glsl"
#include "strand_eval.glsl"

void main() {
    gl_Position = frame.view_proj * vec4(evaluate_strand_vertex().position, 1.0);
}
