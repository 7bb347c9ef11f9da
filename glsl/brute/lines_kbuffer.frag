#version 450
// Brute-force hair lines into the k-buffer (per-pixel lists): brute/lines_frag.glsl.
#define HAIR_KBUFFER
#include "lines_frag.glsl"
