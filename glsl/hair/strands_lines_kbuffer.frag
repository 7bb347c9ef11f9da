#version 450
// `tess-lines` fragments into the k-buffer (per-pixel lists): strands_lines_frag.glsl.
#define HAIR_KBUFFER
#include "strands_lines_frag.glsl"
