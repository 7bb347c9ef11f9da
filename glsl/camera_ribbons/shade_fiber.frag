#version 450
// vkhair: keep-interface
// Fibers for per-pixel shading of strands whose vertex stage writes camera_ribbons/expand.geom's
// whole interface (the compute-generated `lines` and `ribbons`): camera_ribbons/shade_frag.glsl.
#define HAIR_FIBER
#include "shade_frag.glsl"
