#version 450
// vkhair: keep-interface
// Hair shaded per vertex into the k-buffer (per-pixel lists): compute_strands/lit_frag.glsl.
#define HAIR_KBUFFER
#include "lit_frag.glsl"
