#version 450
// vkhair: keep-interface
// Brute-force hair lines' fibers for per-pixel shading: brute/lines_frag.glsl.
#define HAIR_FIBER
#include "lines_frag.glsl"
