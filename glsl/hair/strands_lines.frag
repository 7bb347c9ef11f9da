#version 450
// `tess-lines` fragments, straight alpha: strands_lines_frag.glsl.
#include "strands_lines_frag.glsl"
