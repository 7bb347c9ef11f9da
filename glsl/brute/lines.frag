#version 450
// Brute-force hair lines, straight alpha: brute/lines_frag.glsl.
#include "lines_frag.glsl"
