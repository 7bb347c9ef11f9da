#version 450
// vkhair: keep-interface
// Hair shaded per vertex, straight alpha: compute_strands/lit_frag.glsl.
#include "lit_frag.glsl"
