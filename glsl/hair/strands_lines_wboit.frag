#version 450
// `tess-lines` fragments into the WBOIT targets: strands_lines_frag.glsl.
#define HAIR_WBOIT
#include "strands_lines_frag.glsl"
