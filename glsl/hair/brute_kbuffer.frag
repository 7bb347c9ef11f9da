#version 450
// Brute-force hair lines into the k-buffer (per-pixel lists): brute_frag.glsl.
#define HAIR_KBUFFER
#include "brute_frag.glsl"
