#version 450
// tess/lines.tese for depth-only passes (the light's shadow map): the same isolines with no
// fragment data, as llvmpipe copies every output slot of every vertex. With no fragment shader
// to discard past a strand's jittered length, the vertices past it move to its end.
#include "frame.glsl"
#include "eval.glsl"

void main() {
    gl_Position = frame.view_proj * vec4(evaluate_strand_vertex_to_end().position, 1.0);
}
