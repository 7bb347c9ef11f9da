#version 450
// Brute-force hair lines, straight alpha: brute_frag.glsl.
#include "brute_frag.glsl"
