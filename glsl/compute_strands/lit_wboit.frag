#version 450
// vkhair: keep-interface
// Hair shaded per vertex into the WBOIT targets: compute_strands/lit_frag.glsl.
#define HAIR_WBOIT
#include "lit_frag.glsl"
