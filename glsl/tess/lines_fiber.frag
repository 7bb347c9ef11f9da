#version 450
// vkhair: keep-interface
// `tess-lines` fibers for per-pixel shading: tess/lines_frag.glsl.
#define HAIR_FIBER
#include "lines_frag.glsl"
