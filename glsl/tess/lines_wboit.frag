#version 450
// `tess-lines` fragments into the WBOIT targets: tess/lines_frag.glsl.
#define HAIR_WBOIT
#include "lines_frag.glsl"
