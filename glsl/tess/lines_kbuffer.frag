#version 450
// `tess-lines` fragments into the k-buffer (per-pixel lists): tess/lines_frag.glsl.
#define HAIR_KBUFFER
#include "lines_frag.glsl"
