#version 450
// Brute-force hair lines into the WBOIT targets: brute/lines_frag.glsl.
#define HAIR_WBOIT
#include "lines_frag.glsl"
