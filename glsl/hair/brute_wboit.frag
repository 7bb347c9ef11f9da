#version 450
// Brute-force hair lines into the WBOIT targets: brute_frag.glsl.
#define HAIR_WBOIT
#include "brute_frag.glsl"
