#version 450
// `tess-lines` fragments, straight alpha: tess/lines_frag.glsl.
#include "lines_frag.glsl"
